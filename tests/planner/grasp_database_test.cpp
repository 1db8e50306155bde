// tests of planner/include/graspsim/planner/grasp_database.h
#include <graspsim/planner/error.h>
#include <graspsim/planner/grasp_database.h>
#include <graspsim/planner/mesh_primitives.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

namespace gs {
namespace {

std::string out_dir() {
  const char* e = std::getenv("GRASPSIM_TEST_OUT");
  std::string d = (e && *e) ? e : "/tmp";
  d += "/grasp_database_test";
  std::filesystem::create_directories(d);
  return d;
}

TEST(GraspDatabase, HasTheSixteenCutkoskyGraspsWithinLimits) {
  const HandModel hand = load_hand_model(HandSide::kRight, HandSize{});
  const GraspDatabase db = load_grasp_database(default_grasp_database_path(), hand);
  std::set<int> numbers;
  for (const GraspShape& g : db.grasps) {
    if (g.cutkosky > 0) numbers.insert(g.cutkosky);
    EXPECT_LT(hand.first_limit_violation(g.q, 1e-9), 0) << g.name;
    EXPECT_GE(g.samples_H.size(), 3u) << g.name;
    EXPECT_EQ(g.features.size(), static_cast<int>(g.samples_H.size() * (g.samples_H.size() - 1) / 2));
  }
  EXPECT_EQ(numbers.size(), 16u);
  EXPECT_EQ(*numbers.begin(), 1);
  EXPECT_EQ(*numbers.rbegin(), 16);
}

// samples are computed for the loaded hand: a larger hand gives proportionally longer features
TEST(GraspDatabase, SamplesFollowTheAnthropometry) {
  const HandModel small = load_hand_model(HandSide::kRight, hand_preset(default_hand_model_path(), "female5"));
  const HandModel large = load_hand_model(HandSide::kRight, hand_preset(default_hand_model_path(), "male95"));
  const GraspDatabase a = load_grasp_database(default_grasp_database_path(), small);
  const GraspDatabase b = load_grasp_database(default_grasp_database_path(), large);
  const int i = a.find("large_diameter");
  ASSERT_GE(i, 0);
  double da = 0, dbb = 0;
  for (const auto& f : a.grasps[i].features.f) da = std::max(da, f[0]);
  for (const auto& f : b.grasps[i].features.f) dbb = std::max(dbb, f[0]);
  EXPECT_GT(dbb, da * 1.1);
  // the left hand uses the same file: mirrored samples (y flips)
  const HandModel left = load_hand_model(HandSide::kLeft, HandSize{});
  const HandModel right = load_hand_model(HandSide::kRight, HandSize{});
  const GraspDatabase l = load_grasp_database(default_grasp_database_path(), left);
  const GraspDatabase r = load_grasp_database(default_grasp_database_path(), right);
  const auto& pl = l.grasps[i].samples_H[0].p;
  const auto& pr = r.grasps[i].samples_H[0].p;
  EXPECT_NEAR(pl.x(), pr.x(), 1e-9);
  EXPECT_NEAR(pl.y(), -pr.y(), 1e-9);
}

TEST(GraspDatabase, AddingAPosedHandSavesIt) {
  const HandModel hand = load_hand_model(HandSide::kRight, HandSize{});
  const std::string path = out_dir() + "/db.json";
  std::filesystem::copy_file(default_grasp_database_path(), path, std::filesystem::copy_options::overwrite_existing);
  const int before = static_cast<int>(load_grasp_database(path, hand).grasps.size());
  // a hand closed on a box: its contacts are found from the object
  GraspShape g;
  g.name = "box_hold";
  g.label = "Box hold";
  g.kind = "power";
  g.q = hand.posture("flat");
  const TriangleMesh box = make_box(Eigen::Vector3d(0.3, 0.3, 0.02));
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.translation() = Eigen::Vector3d(-0.08, 0.0, 0.01 + 0.19 * hand.size.breadth + 0.001);
  g.contact_samples = contact_samples_near(hand, g.q, MeshDistance(box), X_OH, 0.004);
  EXPECT_GE(g.contact_samples.size(), 9u);
  add_grasp_to_file(path, hand, g);
  const GraspDatabase after = load_grasp_database(path, hand);
  ASSERT_EQ(static_cast<int>(after.grasps.size()), before + 1);
  const GraspShape& saved = after.grasps[after.find("box_hold")];
  EXPECT_EQ(saved.contact_samples, g.contact_samples);
  EXPECT_NEAR((saved.q - g.q).norm(), 0.0, 1e-3);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  // the same name again is refused unless replacing
  EXPECT_THROW(add_grasp_to_file(path, hand, g), InputError);
  EXPECT_NO_THROW(add_grasp_to_file(path, hand, g, true));
  EXPECT_EQ(load_grasp_database(path, hand).grasps.size(), after.grasps.size());
}

TEST(GraspDatabase, EveryShapeSaysWhatItNeedsAndWhatItIsFor) {
  const HandModel hand = load_hand_model(HandSide::kRight, HandSize{});
  const GraspDatabase db = load_grasp_database(default_grasp_database_path(), hand);
  for (const GraspShape& g : db.grasps) {
    EXPECT_FALSE(g.object.forms.empty()) << g.name;
    EXPECT_LT(g.object.size_min, g.object.size_max) << g.name;
    EXPECT_LT(g.object.size_max, 1.0) << g.name;
  }
  const GraspShape& wrap = db.grasps[static_cast<size_t>(db.find("large_diameter"))];
  EXPECT_TRUE(wrap.needs.palm && wrap.needs.thumb);
  EXPECT_EQ(wrap.needs.fingers, 3);
  EXPECT_NEAR(wrap.object.size_min, 0.055, 1e-12);
  const GraspShape& pinch = db.grasps[static_cast<size_t>(db.find("lateral_pinch"))];
  EXPECT_FALSE(pinch.needs.palm);
  EXPECT_EQ(pinch.needs.fingers, 1);
  EXPECT_EQ(pinch.object.forms, std::vector<std::string>{"thin"});
}

TEST(GraspDatabase, RequirementsDefaultFromTheContactsAndSurviveASave) {
  const HandModel hand = load_hand_model(HandSide::kRight, HandSize{});
  const std::string path = out_dir() + "/needs.json";
  std::string q = "[0";
  for (int i = 1; i < 25; ++i) q += ", 0";
  q += "]";
  std::ofstream(path) << "{\"format\": \"graspsim-grasps-1\", \"grasps\": [{\"name\": \"x\", \"kind\": \"power\", "
                         "\"q_deg\": " << q << ", \"contacts\": [\"palm_1\", \"palm_2\", \"index_distal\"]}]}";
  GraspDatabase db = load_grasp_database(path, hand);
  EXPECT_TRUE(db.grasps[0].needs.palm);
  EXPECT_FALSE(db.grasps[0].needs.thumb);
  EXPECT_EQ(db.grasps[0].needs.fingers, 1);
  EXPECT_TRUE(db.grasps[0].object.forms.empty());
  // a saved shape keeps its requirement and its objects
  GraspShape g = db.grasps[0];
  g.name = "y";
  g.needs.fingers = 2;
  g.object.forms = {"prismatic"};
  g.object.size_min = 0.02;
  g.object.size_max = 0.04;
  add_grasp_to_file(path, hand, g);
  db = load_grasp_database(path, hand);
  const GraspShape& y = db.grasps[static_cast<size_t>(db.find("y"))];
  EXPECT_EQ(y.needs.fingers, 2);
  EXPECT_EQ(y.object.forms, std::vector<std::string>{"prismatic"});
  EXPECT_NEAR(y.object.size_max, 0.04, 1e-12);
  // bad values name the key
  std::ofstream(path) << "{\"format\": \"graspsim-grasps-1\", \"grasps\": [{\"name\": \"x\", \"q_deg\": " << q
                      << ", \"contacts\": [\"palm_1\", \"palm_2\", \"index_distal\"], \"for\": {\"forms\": [\"cube\"]}}]}";
  try {
    load_grasp_database(path, hand);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("for.forms: \"cube\""), std::string::npos) << e.what();
  }
}

TEST(GraspDatabase, BadFilesNameTheProblem) {
  const HandModel hand = load_hand_model(HandSide::kRight, HandSize{});
  const std::string path = out_dir() + "/bad.json";
  auto write = [&](const std::string& text) {
    std::ofstream(path) << text;
  };
  write("{\"format\": \"graspsim-grasps-1\", \"grasps\": [{\"name\": \"x\", \"q_deg\": [1, 2], \"contacts\": []}]}");
  try {
    load_grasp_database(path, hand);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("q_deg"), std::string::npos) << e.what();
  }
  std::string q = "[0";
  for (int i = 1; i < 25; ++i) q += ", 0";
  q += "]";
  write("{\"format\": \"graspsim-grasps-1\", \"grasps\": [{\"name\": \"x\", \"q_deg\": " + q +
        ", \"contacts\": [\"palm_1\", \"palm_2\", \"nose\"]}]}");
  try {
    load_grasp_database(path, hand);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'nose'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_grasp_database(out_dir() + "/missing.json", hand), InputError);
}

}  // namespace
}  // namespace gs
