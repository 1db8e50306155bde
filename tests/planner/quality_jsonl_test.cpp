// The JSON Lines driver of `graspsim quality FILE`: outputs, order, error messages.
#include <graspsim/planner/quality_jsonl.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace gs {
namespace {

struct RunOut {
  int code;
  std::string out, err;
};

RunOut run(const std::string& input) {
  std::istringstream in(input);
  std::ostringstream out, err;
  const int code = run_quality_jsonl(in, out, err);
  return {code, out.str(), err.str()};
}

std::vector<nlohmann::json> lines(const std::string& s) {
  std::vector<nlohmann::json> v;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) v.push_back(nlohmann::json::parse(l));
  return v;
}

const char* kCube12 =
    R"({"contacts":[{"p":[1,0,0.5],"n":[-1,0,0]},{"p":[1,0,-0.5],"n":[-1,0,0]},)"
    R"({"p":[-1,0,0.5],"n":[1,0,0]},{"p":[-1,0,-0.5],"n":[1,0,0]},)"
    R"({"p":[0.5,1,0],"n":[0,-1,0]},{"p":[-0.5,1,0],"n":[0,-1,0]},)"
    R"({"p":[0.5,-1,0],"n":[0,1,0]},{"p":[-0.5,-1,0],"n":[0,1,0]},)"
    R"({"p":[0,0.5,1],"n":[0,0,-1]},{"p":[0,-0.5,1],"n":[0,0,-1]},)"
    R"({"p":[0,0.5,-1],"n":[0,0,1]},{"p":[0,-0.5,-1],"n":[0,0,1]}],"mu":0,"volume":true})";

TEST(QualityJsonl, OneOutputLinePerGraspInOrder) {
  const std::string input =
      std::string(kCube12) + "\n\n" +
      R"({"contacts":[{"p":[0.02,0,0],"n":[-1,0,0]},{"p":[-0.02,0,0],"n":[1,0,0]}]})" "\n" +
      R"({"wrenches":[[1,0,0],[-1,0,0],[0,1,0],[0,-1,0],[0,0,1],[0,0,-1]],"planar":true})" "\n";
  const RunOut r = run(input);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0]["line"], 1);
  EXPECT_EQ(out[0]["status"], "ok");
  EXPECT_TRUE(out[0]["force_closure"].get<bool>());
  EXPECT_NEAR(out[0]["epsilon"].get<double>(), 0.5 / std::sqrt(1.25) / std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(out[0]["volume"].is_number());
  EXPECT_EQ(out[0]["weakest_direction"].size(), 6u);
  EXPECT_TRUE(out[0]["time_ms"].is_number());
  EXPECT_EQ(out[1]["line"], 3);  // the blank line 2 is skipped
  EXPECT_EQ(out[1]["status"], "degenerate");
  EXPECT_EQ(out[1]["epsilon"], 0.0);
  EXPECT_FALSE(out[1]["force_closure"].get<bool>());
  EXPECT_TRUE(out[1]["volume"].is_null());
  EXPECT_EQ(out[2]["status"], "ok");
  EXPECT_NEAR(out[2]["epsilon"].get<double>(), 1 / std::sqrt(3.0), 1e-14);
  EXPECT_EQ(out[2]["weakest_direction"].size(), 3u);
}

// every bad line is reported with its number; nothing is computed or printed
void expect_bad(const std::string& bad_line, const std::string& needle) {
  const RunOut r = run(std::string(kCube12) + "\n" + bad_line + "\n" + kCube12 + "\n");
  EXPECT_EQ(r.code, 2) << bad_line;
  EXPECT_EQ(r.out, "") << bad_line;
  EXPECT_NE(r.err.find("line 2: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in "
                                                   << r.err;
}

TEST(QualityJsonl, BadInputNamesLineAndProblem) {
  expect_bad(R"({"contacts":[{"p":[0,0,0],"n":[0,0,0]}]})", "contacts[0].n: zero normal");
  expect_bad(R"({"contacts":[{"p":[0,0,0],"n":[1,0,0]}],"mu":NaN})", "malformed JSON");
  expect_bad(R"({"contacts":[{"p":[0,0,1e999],"n":[1,0,0]}]})", "overflow parsing '1e999'");
  expect_bad(R"({"contacts":[{"p":[0,0],"n":[1,0,0]}]})", "contacts[0].p: expected 3");
  expect_bad(R"({"contacts":[{"n":[1,0,0]}]})", "contacts[0]: missing field \"p\"");
  expect_bad(R"({"mu":0.5})", "missing field \"contacts\"");
  expect_bad(R"({"contacts":[{"p":[0,0,0],"n":[1,0,0]}],"MU":0.5})", "unknown field \"MU\"");
  expect_bad(R"({"contacts":[{"p":[0,0,0],"n":[1,0,0]}],"mu":"high"})", "mu: expected a number");
  expect_bad(R"({"contacts":[{"p":[0,0,0],"n":[1,0,0]}],"edges":2})", "edges");
  expect_bad(R"({"contacts":[{"p":[0,0,0],"n":[1,0,0]}],"edges":7.5})", "integer");
  expect_bad(R"({"wrenches":[[1,0,0]]})", "wrenches[0]: expected 6 numbers");
  expect_bad(R"({"wrenches":[[1,0,0,0,0,0]],"mu":1})", "unknown field \"mu\"");
  expect_bad(R"({"contacts":[{"p":[0,0,0],"n":[1,0,0]}])", "malformed JSON");
  expect_bad(R"([1,2,3])", "expected a JSON object");
}

TEST(QualityJsonl, ReportsEveryBadLine) {
  const RunOut r = run("{}\n{\"contacts\":[]}\n" + std::string(kCube12) + "\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("line 1: "), std::string::npos);
  EXPECT_NE(r.err.find("line 2: contacts"), std::string::npos);
  EXPECT_EQ(r.err.find("line 3"), std::string::npos);
}

TEST(QualityJsonl, EmptyInputPrintsNothing) {
  const RunOut r = run("\n  \n");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "");
}

}  // namespace
}  // namespace gs
