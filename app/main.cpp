// graspsim: the command-line program. All of it lives in the Lua host (lua/src/host.cpp):
//   graspsim run [--timeout S] SCRIPT.lua [args...]   run a script with the graspsim Lua API
//   graspsim <command> [args...]        run lua/commands/<command>.lua
//   graspsim help [command]             list the commands / show one command's help
// exit codes: 0 ok, 1 script error, 2 usage or bad input.
#include <graspsim/lua/host.h>

int main(int argc, char** argv) { return gs::lua::run_cli(argc, argv); }
