// Rendering a World to an image: its hands and objects, optionally the sensor spheres, the
// hand surface samples and link frames, from a camera given by the caller or framed
// automatically from a view direction.
#pragma once

#include <graspsim/engine/contacts.h>
#include <graspsim/engine/image.h>
#include <graspsim/engine/render.h>
#include <graspsim/engine/world.h>

#include <optional>
#include <string>

namespace gs {

struct WorldRenderOptions {
  int width_px = 800;
  int height_px = 600;
  double fov_y_deg = 35.0;
  // when camera is not set, the camera looks along view_W at the whole scene
  std::optional<Camera> camera;
  Eigen::Vector3d view_W{-0.4, 1.0, -0.5};
  Eigen::Vector3d up_W{0.0, 0.0, 1.0};
  HandSceneOptions hand;
  // contact markers: a sphere at each contact point and a line along its normal (into the
  // object), e.g. the contacts of a closed grasp (grasp_physics.h)
  std::vector<WorldContact> contacts;
  double contact_radius = 0.003;       // m
  double contact_normal_length = 0.02;  // m
  // m per N (> 0): each contact's line is an arrow of its normal force (WorldContact::
  // normal_force) x this, pushing into the object; 0: lines of contact_normal_length
  double contact_force_scale = 0.0;
  Color contact_color{0.9f, 0.1f, 0.1f, 1.0f};
  // text written at the image's lower left (e.g. the arrows' scale); empty: none
  std::string caption;
};

// throws InputError for a bad camera or sizes (see render_scene)
Image render_world(World& world, const WorldRenderOptions& options);

}  // namespace gs
