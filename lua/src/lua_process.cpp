// graspsim.process: child processes for batches (Ipopt here is not thread-safe, so a batch runs
// its objects in separate processes). Thin wrappers over posix_spawn and waitpid.
//
//   graspsim.process.spawn(argv [, {stdout = path, stderr = path}]) -> pid | nil, message
//   graspsim.process.wait([pid]) -> {pid, code, signal} | nil, message (no child left)
//   graspsim.process.cpu_count() -> n (online processors, >= 1)
//   graspsim.process.pid() -> this process's id
//   graspsim.process.fork() -> pid, fd (parent: the child's id and the read end of a pipe from
//       it) | 0, fd (child: the write end) | nil, message. Used by graspsim.parallel to run
//       independent pieces of work (Ipopt solves, closings) in worker processes.
//   graspsim.process.write(fd, s) -> true | nil, message (all of s)
//   graspsim.process.read(fd [, n]) -> s | nil, message (n: one read of up to n bytes, "" at the
//       end; without n: everything until the writer closes, then closes fd)
//   graspsim.process.pipe() -> read_fd, write_fd | nil, message;  graspsim.process.close(fd)
//   graspsim.process.exit_now(code) (_exit: no atexit handlers, no destructors, no flushing;
//       what a forked worker must do, as it shares the parent's files and GL context)
#include <graspsim/lua/bindings.h>
#include <graspsim/lua/lua_util.h>
#include <graspsim/planner/error.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

extern char** environ;

namespace gs::lua {

namespace {

// argv as an array of strings (at least the program)
std::vector<std::string> check_argv(lua_State* L, int arg) {
  check_table(L, arg);
  std::vector<std::string> argv;
  const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, arg));
  if (n < 1) throw ArgError(arg, "argv must hold at least the program path");
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, arg, i);
    if (lua_type(L, -1) != LUA_TSTRING) {
      std::string what = describe_value(L, -1);
      lua_pop(L, 1);
      throw ArgError(arg, "argv[" + std::to_string(i) + "] must be a string, got " + what);
    }
    argv.emplace_back(lua_tostring(L, -1));
    lua_pop(L, 1);
  }
  return argv;
}

// the file actions of one redirection: fd to path (created or truncated)
void redirect(posix_spawn_file_actions_t* fa, int fd, const std::string& path) {
  if (path.empty()) return;
  posix_spawn_file_actions_addopen(fa, fd, path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
}

// graspsim.process.spawn(argv [, {stdout, stderr}]) -> pid | nil, message
int l_spawn(lua_State* L) {
  return fallible(L, [&] {
    const std::vector<std::string> argv = check_argv(L, 1);
    check_options(L, 2, {"stdout", "stderr"});
    const std::string out = opt_string(L, 2, "stdout", "");
    const std::string err = opt_string(L, 2, "stderr", "");
    std::vector<char*> cargv;
    for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    redirect(&fa, STDOUT_FILENO, out);
    redirect(&fa, STDERR_FILENO, err);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, cargv[0], &fa, nullptr, cargv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw gs::InputError("cannot start '" + argv[0] + "': " + std::strerror(rc));
    lua_pushinteger(L, pid);
    return 1;
  });
}

// graspsim.process.wait([pid]) -> {pid, code, signal} | nil, message
// code: the exit status (-1 when killed by a signal); signal: the signal number or 0
int l_wait(lua_State* L) {
  return fallible(L, [&] {
    const pid_t want = static_cast<pid_t>(opt_integer(L, 1, -1));
    int status = 0;
    pid_t pid;
    do {
      pid = ::waitpid(want, &status, 0);
    } while (pid < 0 && errno == EINTR);
    if (pid < 0) throw gs::InputError(std::string("wait: ") + std::strerror(errno));
    lua_createtable(L, 0, 3);
    lua_pushinteger(L, pid);
    lua_setfield(L, -2, "pid");
    lua_pushinteger(L, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    lua_setfield(L, -2, "code");
    lua_pushinteger(L, WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    lua_setfield(L, -2, "signal");
    return 1;
  });
}

int l_cpu_count(lua_State* L) {
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  lua_pushinteger(L, n > 0 ? n : 1);
  return 1;
}

// a pipe whose ends close on exec (the batch's plans must not inherit a worker's pipe)
void process_pipe(int fds[2]) {
  if (::pipe2(fds, O_CLOEXEC) != 0) throw gs::InputError(std::string("pipe: ") + std::strerror(errno));
}

// graspsim.process.fork() -> pid, fd | 0, fd | nil, message
int l_fork(lua_State* L) {
  return fallible(L, [&] {
    int fds[2];
    process_pipe(fds);
    // buffered output would be written twice (once by each process)
    std::fflush(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
      const int e = errno;
      ::close(fds[0]);
      ::close(fds[1]);
      throw gs::InputError(std::string("fork: ") + std::strerror(e));
    }
    if (pid == 0) {
      // a worker dies with its parent (a killed plan leaves no worker writing into its folder)
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(1);
      ::close(fds[0]);
      lua_pushinteger(L, 0);
      lua_pushinteger(L, fds[1]);
    } else {
      ::close(fds[1]);
      lua_pushinteger(L, pid);
      lua_pushinteger(L, fds[0]);
    }
    return 2;
  });
}

// graspsim.process.write(fd, s) -> true | nil, message
int l_write(lua_State* L) {
  return fallible(L, [&] {
    const int fd = static_cast<int>(check_integer(L, 1));
    size_t n = 0;
    const char* s = luaL_checklstring(L, 2, &n);
    while (n > 0) {
      const ssize_t k = ::write(fd, s, n);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) throw gs::InputError(std::string("write: ") + std::strerror(errno));
      s += k;
      n -= static_cast<size_t>(k);
    }
    lua_pushboolean(L, 1);
    return 1;
  });
}

// graspsim.process.read(fd [, n]) -> s | nil, message
int l_read(lua_State* L) {
  return fallible(L, [&] {
    const int fd = static_cast<int>(check_integer(L, 1));
    if (!lua_isnoneornil(L, 2)) {
      const lua_Integer n = check_integer(L, 2);
      if (n < 1 || n > (1 << 20)) throw ArgError(2, "read size must be 1..1048576, got " + std::to_string(n));
      std::string buf(static_cast<size_t>(n), '\0');
      ssize_t k;
      do {
        k = ::read(fd, buf.data(), buf.size());
      } while (k < 0 && errno == EINTR);
      if (k < 0) throw gs::InputError(std::string("read: ") + std::strerror(errno));
      lua_pushlstring(L, buf.data(), static_cast<size_t>(k));
      return 1;
    }
    std::string out;
    char buf[1 << 16];
    for (;;) {
      const ssize_t k = ::read(fd, buf, sizeof buf);
      if (k < 0 && errno == EINTR) continue;
      if (k < 0) {
        const int e = errno;
        ::close(fd);
        throw gs::InputError(std::string("read: ") + std::strerror(e));
      }
      if (k == 0) break;
      out.append(buf, static_cast<size_t>(k));
    }
    ::close(fd);
    lua_pushlstring(L, out.data(), out.size());
    return 1;
  });
}

// graspsim.process.pipe() -> read_fd, write_fd | nil, message
int l_pipe(lua_State* L) {
  return fallible(L, [&] {
    int fds[2];
    process_pipe(fds);
    lua_pushinteger(L, fds[0]);
    lua_pushinteger(L, fds[1]);
    return 2;
  });
}

int l_close(lua_State* L) {
  ::close(static_cast<int>(luaL_checkinteger(L, 1)));
  return 0;
}

[[noreturn]] int l_exit_now(lua_State* L) {
  const int code = static_cast<int>(luaL_optinteger(L, 1, 0));
  ::_exit(code);
}

int l_pid(lua_State* L) {
  lua_pushinteger(L, ::getpid());
  return 1;
}

}  // namespace

void open_process(lua_State* L) {
  static const luaL_Reg funcs[] = {
      {"spawn", l_spawn}, {"wait", l_wait}, {"cpu_count", l_cpu_count}, {"pid", l_pid},
      {"fork", l_fork},   {"write", l_write}, {"read", l_read},           {"exit_now", l_exit_now},
      {"pipe", l_pipe},   {"close", l_close},
      {nullptr, nullptr}};
  register_module(L, "process", funcs);
}

}  // namespace gs::lua
