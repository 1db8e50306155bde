#!/usr/bin/env bash
# graspsim.stats on cases with known answers: ranks with ties, Spearman, Kendall's tau-b, the
# ROC AUC, percentiles, a table column, the seeded generator (the same stream for the same
# seed) and the bootstrap interval (around the statistic, inside [-1, 1]); and
# graspsim.image.scatter, which the benchmarks plot with: a PNG, or nil and a message
set -u
exe=$1 out=$2
mkdir -p "$out"
cat >"$out/stats.lua" <<LUA
local s = require "graspsim.stats"
local function near(a, b, what) assert(math.abs(a - b) < 1e-12, ("%s: %s, expected %s"):format(what, a, b)) end
local r = s.ranks { 10, 20, 20, 5 }
near(r[1], 2, "rank"); near(r[2], 3.5, "tied rank"); near(r[3], 3.5, "tied rank"); near(r[4], 1, "rank")
near(s.spearman({ 1, 2, 3, 4 }, { 10, 20, 30, 45 }), 1, "monotone spearman")
near(s.spearman({ 1, 2, 3, 4 }, { 4, 3, 2, 1 }), -1, "reversed spearman")
near(s.kendall({ 1, 2, 3, 4 }, { 1, 3, 2, 4 }), 4 / 6, "kendall: 5 concordant, 1 discordant")
-- tau-b with a tie in y: pairs (1,2)... x 1..4, y 1,1,2,3: concordant 5, tied in y 1 -> 5 / sqrt(6 * 5)
near(s.kendall({ 1, 2, 3, 4 }, { 1, 1, 2, 3 }), 5 / math.sqrt(30), "kendall tau-b with a tie")
near(s.roc_auc({ 0.1, 0.4, 0.35, 0.8 }, { false, false, true, true }), 0.75, "auc")
near(s.roc_auc({ 1, 1 }, { true, false }), 0.5, "auc of a tie")
near(s.percentile({ 1, 2, 3, 4, 5 }, 90), 4.6, "percentile"); near(s.median({ 3, 1, 2 }), 2, "median")
local a, b = s.generator(7), s.generator(7)
for _ = 1, 5 do local x = a(); assert(x == b() and x >= 0 and x < 1, "generator") end
local x, y = {}, {}
local g = s.generator(1)
for i = 1, 50 do x[i] = i; y[i] = i + 20 * g() end
local rho = s.spearman(x, y)
local lo, hi = s.bootstrap(s.spearman, x, y, 300, 0.95, s.generator(2))
assert(lo <= rho and rho <= hi and lo >= -1 and hi <= 1 and hi - lo < 0.5, ("bootstrap %s [%s, %s]"):format(rho, lo, hi))
local col = s.column({ { a = 1 }, { a = 5 }, { a = 3 } }, "a")
assert(#col == 3 and col[2] == 5, "column")
local png = "$out/scatter.png"
assert(graspsim.image.scatter(png, { { label = "x", colour = { 200, 0, 0 }, points = { { 1, 2 }, { 3, 4 } } } },
  { title = "t", x_label = "m", y_label = "p" }))
local f = assert(io.open(png, "rb"))
assert(f:read(8) == "\137PNG\r\n\26\n", "not a PNG")
f:close()
local ok, msg = graspsim.image.scatter("$out/none.png", { { points = { { -1, 2 } } } })
assert(ok == nil and tostring(msg):find("no point to plot"), "an empty plot: " .. tostring(msg))
print("ok")
LUA
"$exe" run "$out/stats.lua" || { echo "FAIL: stats" >&2; exit 1; }
