-- graspsim.stats: summary statistics for benchmarks and reports (pure Lua).
local M = {}

-- the median of an array of numbers (nil for an empty one); the array is not changed
function M.median(t)
  if #t == 0 then return nil end
  local s = {}
  for i, v in ipairs(t) do s[i] = v end
  table.sort(s)
  local m = #s
  return m % 2 == 1 and s[(m + 1) // 2] or (s[m // 2] + s[m // 2 + 1]) / 2
end

return M
