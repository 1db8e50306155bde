// The Bullet world: hands as articulated btMultiBody (one revolute link per DOF, joint limits,
// colliders per link) and objects as rigid bodies, in double precision
// (btMultiBodyDynamicsWorld). Frames: W is the world; H a hand's frame (hand_model.h);
// O an object's mesh frame.
#pragma once

#include <graspsim/engine/hand_scene.h>
#include <graspsim/engine/scene.h>
#include <graspsim/planner/hand_model.h>
#include <graspsim/planner/mesh.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <deque>
#include <memory>
#include <string>
#include <vector>

class btMultiBodyDynamicsWorld;
class btMultiBody;
class btRigidBody;

namespace gs {

// settings from REFERENCE.md s6 (two-pad pinch tests on this machine): dt = 1/240 s and 50
// solver iterations held a pinched box at every step size tried; 1/60 with 10 dropped it.
struct WorldOptions {
  double time_step = 1.0 / 240.0;  // s, > 0
  int solver_iterations = 50;      // >= 1
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};  // m/s^2
};

struct HandBodyOptions {
  double density = 1100.0;        // kg/m^3 of the finger and palm colliders (soft tissue)
  double friction = 0.8;          // skin on most objects
  bool self_collision = false;    // collisions between links of one hand (off: the palm
                                  // prisms and knuckle capsules overlap by design)
};

struct ObjectOptions {
  bool dynamic = false;        // static: exact triangle mesh; dynamic: convex hull of the mesh
  double mass = 0.1;           // kg, dynamic only, > 0
  double friction = 0.8;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Color color{0.55f, 0.62f, 0.75f, 1.0f};
};

class World {
 public:
  explicit World(const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const WorldOptions& options() const { return options_; }

  // adds a hand (the model is copied) whose frame H sits at X_WH, fixed base (the arm holds
  // the wrist), in its neutral posture. returns the hand id.
  int add_hand(const HandModel& model, const Eigen::Isometry3d& X_WH,
               const HandBodyOptions& options = {});
  int num_hands() const { return static_cast<int>(hands_.size()); }
  const HandModel& hand_model(int hand) const;

  // sets every joint (rad, model order) with zero velocity; collider transforms are updated
  // at once. throws InputError for a wrong size, a non-finite value or a value outside the
  // joint limits (naming the joint and quoting the value in degrees).
  void set_hand_posture(int hand, const Eigen::VectorXd& q);
  Eigen::VectorXd hand_posture(int hand) const;
  void set_hand_pose(int hand, const Eigen::Isometry3d& X_WH);
  Eigen::Isometry3d hand_pose(int hand) const;
  // world pose of link i (-1 = palm) as the DH link frame of the model (not the COM frame)
  Eigen::Isometry3d hand_link_pose(int hand, int link) const;

  // adds an object mesh (copied). throws InputError for an empty mesh or bad options.
  int add_object(const TriangleMesh& mesh, const ObjectOptions& options = {});
  int num_objects() const { return static_cast<int>(objects_.size()); }
  const TriangleMesh& object_mesh(int object) const;
  void set_object_pose(int object, const Eigen::Isometry3d& X_WO);
  Eigen::Isometry3d object_pose(int object) const;

  // advances n steps of options().time_step
  void step(int n = 1);
  double time() const { return time_; }

  // everything drawable: hands (from their current posture and pose) and objects. the
  // scene points into the world: valid until the next add_to_scene call or the world's end.
  void add_to_scene(const HandSceneOptions& hand_options, Scene* scene);

  // escape hatches for the engine's own modules (contacts, physics checks)
  btMultiBodyDynamicsWorld* bullet_world() { return dynamics_.get(); }
  btMultiBody* bullet_hand(int hand);
  btRigidBody* bullet_object(int object);

 private:
  struct Impl;
  struct HandBody;
  struct ObjectBody;
  WorldOptions options_;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<btMultiBodyDynamicsWorld> dynamics_;
  std::vector<std::unique_ptr<HandBody>> hands_;
  std::vector<std::unique_ptr<ObjectBody>> objects_;
  std::deque<TriangleMesh> scene_storage_;
  double time_ = 0.0;

  HandBody& hand(int id) const;
  ObjectBody& object(int id) const;
};

}  // namespace gs
