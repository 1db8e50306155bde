-- graspsim.args: command-line options for scripts and commands.
--
--   local args = require "graspsim.args"
--   local opt, files = args.parse({...}, {
--     out = "string", seed = "integer", scale = "number", verbose = "flag",
--   }, "graspsim run plan.lua MESH... [--out DIR] [--seed N] [--verbose]")
--   local out = opt.out or "out"
--
-- Accepts `--name value` and `--name=value`; a "flag" takes no value and is true when given;
-- dashes in names match underscores in the spec (--max-grasps sets opt.max_grasps); a repeated
-- option keeps the last value; `--` ends the options; every other word is positional, in order.
-- Misuse (unknown option, missing or malformed value) raises graspsim.usage_error, so the
-- program prints the message (and the usage line, when given) and exits with code 2.
-- `--help` (or `-h`), unless the spec defines a help option, prints the usage line on
-- stdout and exits with code 0. args.numbers(text, n) reads an option's comma-separated
-- numbers ("0.45,-0.2,0.9").
local M = {}

local KINDS = { string = true, number = true, integer = true, flag = true }

local function fail(msg, usage)
  if usage then msg = msg .. "\nusage: " .. usage end
  graspsim.usage_error(msg)
end

-- argv: array of strings; spec: {name = kind}; usage: optional usage line for messages.
-- returns the options table (only the given options are set) and the positional array.
function M.parse(argv, spec, usage)
  assert(type(argv) == "table", "args.parse: argv must be a table")
  assert(type(spec) == "table", "args.parse: spec must be a table")
  for name, kind in pairs(spec) do
    if not KINDS[kind] then
      error(("args.parse: option '%s' has unknown kind %q (string, number, integer, flag)")
        :format(tostring(name), tostring(kind)), 2)
    end
  end
  local opt, positional = {}, {}
  local i, only_positional = 1, false
  while i <= #argv do
    local word = argv[i]
    if not only_positional and (word == "--help" or word == "-h") and spec.help == nil then
      -- asking for help is not misuse: the usage line on stdout, exit 0
      print(usage and ("usage: " .. usage) or "no usage line for this script")
      if usage and usage:match("^graspsim %a") then
        print(("more: graspsim help %s"):format(usage:match("^graspsim (%S+)")))
      end
      os.exit(0, true)
    elseif only_positional or word:sub(1, 2) ~= "--" or word == "-" then
      positional[#positional + 1] = word
    elseif word == "--" then
      only_positional = true
    else
      local name, value = word:match("^%-%-([^=]+)=(.*)$")
      if not name then name = word:sub(3) end
      local key = name:gsub("-", "_")
      local kind = spec[key]
      if not kind then fail(("unknown option '--%s'"):format(name), usage) end
      if kind == "flag" then
        if value ~= nil then fail(("option '--%s' takes no value"):format(name), usage) end
        opt[key] = true
      else
        if value == nil then
          i = i + 1
          value = argv[i]
          if value == nil then fail(("option '--%s' needs a value"):format(name), usage) end
        end
        if kind == "number" then
          local v = tonumber(value)
          if not v then fail(("option '--%s' must be a number, got '%s'"):format(name, value), usage) end
          opt[key] = v
        elseif kind == "integer" then
          local v = math.tointeger(tonumber(value))
          if not v then fail(("option '--%s' must be an integer, got '%s'"):format(name, value), usage) end
          opt[key] = v
        else
          opt[key] = value
        end
      end
    end
    i = i + 1
  end
  return opt, positional
end

-- the n finite numbers of a comma-separated value ("0.45,-0.2,0.9"), or nil when it is not
-- exactly n of them
function M.numbers(text, n)
  local t = {}
  for w in tostring(text):gmatch("[^,]+") do
    local v = tonumber(w)
    if not v or v ~= v or math.abs(v) == math.huge then return nil end
    t[#t + 1] = v
  end
  if #t ~= n then return nil end
  return t
end

return M
