// tests of engine/include/graspsim/engine/contacts.h
#include <graspsim/engine/contacts.h>
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_io.h>
#include <graspsim/planner/mesh_primitives.h>
#include <graspsim/planner/mesh_properties.h>

#include <gtest/gtest.h>

namespace gs {
namespace {

// the thumb and index pads of the pinch posture, in the hand frame
void contacts_pinch_pads(const HandModel& m, Eigen::Vector3d* thumb, Eigen::Vector3d* index) {
  KinematicState s;
  forward_kinematics(m.tree, m.posture("pinch"), &s);
  *thumb = point_position(s, m.fingertips[0].link, m.fingertips[0].p_L);
  *index = point_position(s, m.fingertips[1].link, m.fingertips[1].p_L);
}

TEST(Contacts, PinchedBoxTouchesThumbAndIndexWithOpposingNormals) {
  const HandModel model = load_hand_model();
  World world;
  const int hand = world.add_hand(model, Eigen::Isometry3d::Identity());
  world.set_hand_posture(hand, model.posture("pinch"));
  Eigen::Vector3d pt, pi;
  contacts_pinch_pads(model, &pt, &pi);
  // a thin plate between the pads, its faces 1 mm into each pad
  const Eigen::Vector3d axis = (pi - pt).normalized();
  const double gap = (pi - pt).norm();
  ObjectOptions o;
  o.X_WO.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  o.X_WO.translation() = 0.5 * (pt + pi);
  const int box = world.add_object(make_box(Eigen::Vector3d(0.02, 0.02, gap + 0.002)), o);
  const std::vector<WorldContact> contacts = world_contacts(world, hand, box);
  // the pads may also touch the plate's rim; their mean normals push towards each other
  Eigen::Vector3d n_thumb = Eigen::Vector3d::Zero(), n_index = Eigen::Vector3d::Zero();
  for (const WorldContact& c : contacts) {
    EXPECT_NEAR(c.n_W.norm(), 1.0, 1e-9);
    if (c.link == model.fingertips[0].link) n_thumb += c.n_W;
    if (c.link == model.fingertips[1].link) n_index += c.n_W;
    EXPECT_FALSE(c.link_name.empty());
  }
  ASSERT_GT(n_thumb.norm(), 0.0) << "the thumb pad touches";
  ASSERT_GT(n_index.norm(), 0.0) << "the index pad touches";
  EXPECT_GT(n_thumb.normalized().dot(axis), 0.7) << "thumb pushes towards the index";
  EXPECT_LT(n_index.normalized().dot(axis), -0.7) << "index pushes towards the thumb";
  // points of one link on one spot are merged: at most a few contacts per pad
  int on_thumb = 0;
  for (const WorldContact& c : contacts) on_thumb += c.link == model.fingertips[0].link;
  EXPECT_LE(on_thumb, 3);
  const PenetrationReport pen = world_penetration(world, hand, box);
  EXPECT_GT(pen.max_depth, 0.0005);
  EXPECT_LT(pen.max_depth, 0.01);
}

TEST(Contacts, NoContactsWhenApartAndSensorsSeeTheRealMesh) {
  const HandModel model = load_hand_model();
  World world;
  const int hand = world.add_hand(model, Eigen::Isometry3d::Identity());
  ObjectOptions far;
  far.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  const MeshLoadResult ball = load_mesh(std::string(GRASPSIM_SHARED_MESHES_DIR) + "/ycb_056_tennis_ball.obj");
  const int obj = world.add_object(ball.mesh, far);
  EXPECT_TRUE(world_contacts(world, hand, obj).empty());
  EXPECT_EQ(world_penetration(world, hand, obj).link, -2);
  // the ball pressed into the palm: sensors and manifolds both report the palm
  const MeshProperties props = mesh_properties(ball.mesh);
  const double radius = 0.5 * props.max_extent;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const double palm_z = -0.19 * model.size.breadth;  // palmar face of the palm prisms
  X.translation() = Eigen::Vector3d(0.05, 0.0, palm_z - radius + 0.003) - props.volume_centroid;
  world.set_object_pose(obj, X);
  ContactOptions only_sensors;
  only_sensors.use_manifolds = false;
  bool palm = false;
  for (const WorldContact& c : world_contacts(world, hand, obj, only_sensors)) {
    EXPECT_EQ(c.source, ContactSource::kSensor);
    palm |= c.link == -1;
  }
  EXPECT_TRUE(palm);
  const PenetrationReport pen = world_penetration(world, hand, obj);
  EXPECT_GT(pen.max_depth, 0.001);
}

}  // namespace
}  // namespace gs
