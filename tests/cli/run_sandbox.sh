#!/usr/bin/env bash
# graspsim run --sandbox: every escape a shared scenario could try is refused (programs, native
# code, binary chunks, the debug library, files outside its folders, directly, through "..", a
# symbolic link or a graspsim function, too much memory), while the planner's API still works
set -u
exe=$1 out=$2
rm -rf "$out"
mkdir -p "$out/box"
fail() { echo "FAIL: $*" >&2; exit 1; }
ln -s /etc "$out/box/etc_link"
cat >"$out/box/escape.lua" <<LUA
local box = "$out/box"
local function refused(name, f, text)
  local ok, err = pcall(f)
  if ok then error(name .. ": allowed", 0) end
  if text and not tostring(err):find(text, 1, true) then error(name .. ": " .. tostring(err), 0) end
end
refused("os.execute", function() return os.execute("id") end, "nil value")
refused("io.popen", function() return io.popen("id") end, "nil value")
refused("package.loadlib", function() return package.loadlib("libc.so.6", "*") end, "nil value")
refused("a C module", function() package.cpath = "/usr/lib/x86_64-linux-gnu/lua/5.4/?.so"; return require("lpeg") end, "not found")
refused("a binary chunk", function() return assert(load(string.dump(function() return 1 end))) end, "binary chunk")
refused("debug", function() return debug.getregistry() end, "nil value")
refused("graspsim.process.spawn", function() return graspsim.process.spawn({ "/bin/id" }) end, "nil value")
refused("read /etc/passwd", function() return assert(io.open("/etc/passwd")) end, "outside the folders this script may read")
refused("read through a link", function() return assert(io.open(box .. "/etc_link/passwd")) end, "outside")
refused("write outside", function() return assert(io.open("$out/outside.txt", "w")) end, "may write")
refused("write through ..", function() return assert(io.open(box .. "/../outside.txt", "w")) end, "may write")
refused("os.remove outside", function() return os.remove("$out/x") end, "may write")
refused("os.rename outside", function() return os.rename(box .. "/a", "$out/b") end, "may write")
refused("dofile outside", function() return dofile("/etc/hostname") end, "may read")
refused("graspsim.mesh.load outside", function() return graspsim.mesh.load("/etc/hostname") end, "may read")
refused("graspsim.mkdir_p outside", function() return graspsim.mkdir_p("$out/made") end, "may write")
refused("graspsim.write_file_atomic outside", function() return graspsim.write_file_atomic("$out/w", "x") end, "may write")
refused("too much memory", function() local t = {} for i = 1, 1e9 do t[i] = ("x"):rep(1000) .. i end end, "not enough memory")
-- allowed: files in its own folder, the graspsim API and its pure-Lua modules
local f = assert(io.open(box .. "/inside.txt", "w")); f:write("ok"); f:close()
assert(io.open(box .. "/inside.txt"):read("a") == "ok")
local pipeline = require "graspsim.pipeline"
local ctx = pipeline.setup{}
assert(ctx.hand:info().num_joints == 25)
local cyl = assert(pipeline.object(ctx, graspsim.mesh.cylinder{ radius = 0.02, height = 0.1 }))
assert(#pipeline.align(ctx, cyl, "small_diameter").alignments > 0)
print("sandbox ok")
LUA
"$exe" run --sandbox --memory 300 "$out/box/escape.lua" >"$out/stdout" 2>"$out/stderr" || fail "$(cat "$out/stderr")"
grep -q "sandbox ok" "$out/stdout" || fail "$(cat "$out/stdout")"
[ ! -e "$out/outside.txt" ] && [ ! -e "$out/made" ] && [ ! -e "$out/w" ] || fail "something was written outside"
# without the sandbox the same script is not refused (the test above is not vacuous)
printf 'assert(os.execute ~= nil and io.popen ~= nil and debug ~= nil)\nassert(io.open("/etc/hostname"))\n' >"$out/box/plain.lua"
"$exe" run "$out/box/plain.lua" || fail "the unsandboxed run refused the standard library"
# --allow opens another folder; --allow without --sandbox is refused
printf 'local f = assert(io.open(arg[1] .. "/allowed.txt", "w")); f:write("x"); f:close()\n' >"$out/box/allow.lua"
mkdir -p "$out/other"
"$exe" run --sandbox --allow "$out/other" "$out/box/allow.lua" "$out/other" || fail "--allow: $(cat "$out/stderr")"
[ -e "$out/other/allowed.txt" ] || fail "--allow did not allow"
"$exe" run --allow "$out/other" "$out/box/allow.lua" "$out/other" 2>"$out/stderr"
[ $? -eq 2 ] || fail "--allow without --sandbox accepted"
echo ok
