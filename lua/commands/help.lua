-- summary: list the commands, or show the help of one command (graspsim help COMMAND)
-- usage: graspsim help [COMMAND]
--
-- Without an argument, lists the commands: `run` (built in) and every lua/commands/*.lua of
-- the data directory with the `-- summary:` line that starts the file. With a command name,
-- prints the leading comment block of that command's file (like this one).
local gs = graspsim

local RUN_HELP = [==[
usage: graspsim run [--timeout SECONDS] [--sandbox [--allow DIR]... [--memory MB]] SCRIPT.lua [args...]

Runs a Lua 5.4 script with the graspsim API (the global table `graspsim`; see docs/lua_api.md).
The script gets its arguments in the global table `arg` (arg[0] = SCRIPT.lua, arg[1..n] = args)
and as `...`. SCRIPT.lua may be "-" to read the script from standard input. Modules are found
with require "graspsim.<name>" in <data dir>/lua/. --timeout SECONDS stops the script once it has
run that long (wall time): an error in its Lua code (exit 1), and the process ends 2 s later
whatever the script does (a script that catches the error, a long call into the planner).
--sandbox runs a scenario received from someone else: no programs (os.execute, io.popen,
graspsim.process.spawn), no native code or binary chunks, no debug library, files only below
the script's folder and the --allow folders (and the graspsim data folder, read only), at most
--memory MB of Lua memory (default 1024); docs/sandbox.md says what it guarantees and what not.

exit codes: 0 ok (or the integer the script's main chunk returns, or os.exit(n)),
            1 script error (message file:line and a stack traceback on stderr),
            2 usage or bad input (script file missing, graspsim.usage_error(msg))]==]

local function find_command(name)
  for _, c in ipairs(gs.commands()) do
    if c.name == name then return c end
  end
  return nil
end

-- the leading comment block of a command file, without the comment markers
local function comment_block(path)
  local f, err = io.open(path, "r")
  if not f then gs.usage_error("help: " .. err) end
  local lines = {}
  local first = true
  for line in f:lines() do
    if not (first and line:sub(1, 2) == "#!") then
      if line:sub(1, 2) ~= "--" then break end
      local text = line:gsub("^%-%- ?", ""):gsub("^summary: ", "")
      lines[#lines + 1] = text
    end
    first = false
  end
  f:close()
  return table.concat(lines, "\n")
end

local name = ...
if name == nil then
  local cmds = gs.commands()
  local rows = { { "run", "run a Lua script with the graspsim API (graspsim run SCRIPT.lua [args...])" } }
  for _, c in ipairs(cmds) do
    if c.name ~= "run" then rows[#rows + 1] = { c.name, c.summary } end
  end
  local width = 0
  for _, r in ipairs(rows) do width = math.max(width, #r[1]) end
  print(("graspsim %s: grasp planning and simulation for digital humans"):format(gs.version))
  print()
  print("usage: graspsim <command> [args...]")
  print()
  print("commands:")
  for _, r in ipairs(rows) do
    print(("  %-" .. width .. "s   %s"):format(r[1], r[2]))
  end
  print()
  print("'graspsim help COMMAND' shows the help of one command.")
  print("exit codes: 0 ok, 1 script error, 2 usage or bad input")
  print("data dir: " .. gs.data_dir)
  return 0
end

if name == "run" then
  print(RUN_HELP)
  return 0
end
local cmd = find_command(name)
if cmd == nil then
  gs.usage_error("help: unknown command '" .. tostring(name) .. "' (see 'graspsim help')")
end
print(comment_block(cmd.path))
return 0
