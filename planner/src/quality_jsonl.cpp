// JSON Lines driver of the grasp quality measures (the `graspsim quality FILE` command).
#include <graspsim/planner/quality_jsonl.h>

#include <graspsim/planner/error.h>
#include <graspsim/planner/quality.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <istream>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace gs {
namespace {

using nlohmann::json;

// one validated grasp
struct Job {
  int line = 0;
  bool is_wrenches = false;
  std::vector<Contact> contacts;
  QualityOptions options;
  std::vector<Eigen::VectorXd> wrenches;
};

std::string type_name(const json& v) { return v.type_name(); }

double number(const json& v, const std::string& what) {
  if (!v.is_number())
    throw InputError(what + ": expected a number, got " + type_name(v) + " " + v.dump());
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(what + ": not a finite number: " + v.dump());
  return x;
}

Eigen::VectorXd numbers(const json& v, const std::string& what, int n) {
  if (!v.is_array())
    throw InputError(what + ": expected an array of " + std::to_string(n) + " numbers, got " +
                     type_name(v));
  if (static_cast<int>(v.size()) != n)
    throw InputError(what + ": expected " + std::to_string(n) + " numbers, got " +
                     std::to_string(v.size()));
  Eigen::VectorXd out(n);
  for (int k = 0; k < n; ++k) out(k) = number(v[k], what + "[" + std::to_string(k) + "]");
  return out;
}

bool boolean(const json& v, const std::string& what) {
  if (!v.is_boolean()) throw InputError(what + ": expected true or false, got " + v.dump());
  return v.get<bool>();
}

// validates one parsed line into a job (throws InputError naming the field)
Job make_job(const json& j, int line) {
  if (!j.is_object()) throw InputError("expected a JSON object, got " + type_name(j));
  Job job;
  job.line = line;
  const bool has_c = j.contains("contacts"), has_w = j.contains("wrenches");
  if (has_c && has_w) throw InputError("give either \"contacts\" or \"wrenches\", not both");
  if (!has_c && !has_w) throw InputError("missing field \"contacts\" (or \"wrenches\")");
  job.is_wrenches = has_w;
  const std::set<std::string> allowed =
      has_c ? std::set<std::string>{"contacts", "mu", "edges", "com", "torque_scale",
                                    "planar", "volume"}
            : std::set<std::string>{"wrenches", "planar", "volume"};
  for (const auto& [key, value] : j.items())
    if (!allowed.count(key))
      throw InputError("unknown field \"" + key + "\"" +
                       (has_w ? std::string(" (with \"wrenches\" only \"planar\" and "
                                            "\"volume\" apply)")
                              : std::string()));
  bool planar = false, volume = false;
  if (j.contains("planar")) planar = boolean(j["planar"], "planar");
  if (j.contains("volume")) volume = boolean(j["volume"], "volume");
  if (has_w) {
    const json& w = j["wrenches"];
    if (!w.is_array()) throw InputError("wrenches: expected an array, got " + type_name(w));
    if (w.empty()) throw InputError("wrenches: the wrench set is empty");
    const int dim = planar ? 3 : 6;
    for (std::size_t i = 0; i < w.size(); ++i)
      job.wrenches.push_back(numbers(w[i], "wrenches[" + std::to_string(i) + "]", dim));
    job.options.compute_volume = volume;
    return job;
  }
  const json& c = j["contacts"];
  if (!c.is_array()) throw InputError("contacts: expected an array, got " + type_name(c));
  if (c.empty()) throw InputError("contacts: a grasp needs at least one contact");
  for (std::size_t i = 0; i < c.size(); ++i) {
    const std::string name = "contacts[" + std::to_string(i) + "]";
    const json& ci = c[i];
    if (!ci.is_object()) throw InputError(name + ": expected an object {\"p\":..,\"n\":..}");
    for (const auto& [key, value] : ci.items())
      if (key != "p" && key != "n") throw InputError(name + ": unknown field \"" + key + "\"");
    if (!ci.contains("p")) throw InputError(name + ": missing field \"p\"");
    if (!ci.contains("n")) throw InputError(name + ": missing field \"n\"");
    Contact ct;
    ct.p = numbers(ci["p"], name + ".p", 3);
    ct.n = numbers(ci["n"], name + ".n", 3);
    job.contacts.push_back(ct);
  }
  QualityOptions& o = job.options;
  o.planar = planar;
  o.compute_volume = volume;
  if (j.contains("mu")) o.mu = number(j["mu"], "mu");
  if (j.contains("edges")) {
    const double e = number(j["edges"], "edges");
    if (e != std::floor(e) || std::abs(e) > 1e9)
      throw InputError("edges: expected an integer, got " + j["edges"].dump());
    o.edges = static_cast<int>(e);
  }
  if (j.contains("com")) o.com = Eigen::Vector3d(numbers(j["com"], "com", 3));
  if (j.contains("torque_scale")) o.torque_scale = number(j["torque_scale"], "torque_scale");
  // the remaining checks (zero normal, mu < 0, edges range, planar normals, ...)
  (void)grasp_wrenches(job.contacts, o);
  return job;
}

json num_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json to_json(const QualityResult& r, int line) {
  json o;
  o["line"] = line;
  o["status"] = to_string(r.status);
  o["epsilon"] = num_or_null(r.epsilon);
  o["signed_distance"] = num_or_null(r.signed_distance);
  o["force_closure"] = r.force_closure;
  o["volume"] = r.volume ? num_or_null(*r.volume) : json(nullptr);
  json wd = json::array();
  for (int k = 0; k < r.weakest_direction.size(); ++k) wd.push_back(r.weakest_direction(k));
  o["weakest_direction"] = wd;
  o["rank"] = r.rank;
  o["num_wrenches"] = r.num_wrenches;
  o["message"] = r.message;
  o["warnings"] = r.warnings;
  o["time_ms"] = r.time_ms;
  return o;
}

}  // namespace

int run_quality_jsonl(std::istream& in, std::ostream& out, std::ostream& err) {
  std::vector<Job> jobs;
  int bad = 0;
  std::string text;
  int line = 0;
  // pass 1: parse and validate every line
  while (std::getline(in, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) continue;
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception& e) {  // parse_error, out_of_range (number overflow)
      err << "line " << line << ": malformed JSON: " << e.what() << "\n";
      ++bad;
      continue;
    }
    try {
      jobs.push_back(make_job(j, line));
    } catch (const InputError& e) {
      err << "line " << line << ": " << e.what() << "\n";
      ++bad;
    }
  }
  if (bad > 0) {
    err << bad << " bad line" << (bad == 1 ? "" : "s") << "; nothing computed\n";
    return 2;
  }
  // pass 2: compute, in input order
  for (const Job& job : jobs) {
    const QualityResult r = job.is_wrenches
                                ? wrench_hull_quality(job.wrenches, job.options.compute_volume)
                                : grasp_quality(job.contacts, job.options);
    out << to_json(r, job.line).dump() << "\n";
  }
  out.flush();
  return 0;
}

}  // namespace gs
