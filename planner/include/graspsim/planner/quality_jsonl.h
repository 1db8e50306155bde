// The `graspsim quality FILE` command: grasp quality for a JSON Lines file of grasps.
#pragma once

#include <iosfwd>

namespace gs {

// Reads JSON Lines from in: one grasp per non-blank line, either
//   {"contacts": [{"p": [x,y,z], "n": [x,y,z]}, ...], "mu": 0.5, "edges": 8,
//    "com": [x,y,z], "torque_scale": L, "planar": false, "volume": false}
// (all but "contacts" optional; defaults as in QualityOptions) or
//   {"wrenches": [[6 numbers], ...], "planar": false, "volume": false}
// (3 numbers per wrench when "planar": true) for the hull of given wrenches.
// Unknown keys are errors (a misspelt option must not be silently ignored); blank lines
// are skipped (they are not grasps). Every line is validated before anything is computed:
// on bad input (malformed JSON, missing or mistyped field, NaN/inf, zero normal, wrong
// wrench size, ...) one message per bad line, "line N: <problem>", goes to err, nothing
// goes to out, and the return value is 2. Otherwise out gets one JSON object per grasp,
// in input order:
//   {"line":N,"status":"ok"|"degenerate"|"failed","epsilon":e,"signed_distance":s,
//    "force_closure":b,"volume":v|null,"weakest_direction":[...],"rank":r,
//    "num_wrenches":k,"message":"...","warnings":[...],"time_ms":t}
// (epsilon/signed_distance are null when status is "failed") and the return value is 0
// (a "failed" grasp is a reported outcome, not an input error).
int run_quality_jsonl(std::istream& in, std::ostream& out, std::ostream& err);

}  // namespace gs
