// Rendering a World (world_render.h): its scene, the contact markers and force arrows, the caption.
#include <graspsim/engine/world_render.h>

#include <graspsim/planner/error.h>
#include <graspsim/planner/format.h>
#include <graspsim/planner/units.h>

#include <algorithm>
#include <cmath>

namespace gs {

Image render_world(World& world, const WorldRenderOptions& options) {
  Scene scene;
  world.add_to_scene(options.hand, &scene);
  if (!(options.contact_force_scale >= 0.0) || !std::isfinite(options.contact_force_scale))
    throw InputError("render: contact_force_scale must be finite and >= 0 (m per N), got " +
                     format_number(options.contact_force_scale));
  auto line = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    ScenePrimitiveLine l;
    l.p0_W = a;
    l.p1_W = b;
    l.color = options.contact_color;
    l.width_px = 3.0f;
    scene.lines.push_back(l);
  };
  for (const WorldContact& c : options.contacts) {
    ScenePrimitiveSphere s;
    s.p_W = c.p_W;
    s.radius = options.contact_radius;
    s.color = options.contact_color;
    scene.spheres.push_back(s);
    const bool force = options.contact_force_scale > 0.0;
    const double length = force ? std::max(0.0, c.normal_force) * options.contact_force_scale : options.contact_normal_length;
    if (!(length > 0.0)) continue;
    line(c.p_W - length * c.n_W, c.p_W);  // outside, pointing in
    if (force) {
      // the arrow's head: four barbs at the contact point, 25 deg off the shaft
      const double head = std::min(0.3 * length, 0.006);
      const Eigen::Vector3d u = c.n_W.unitOrthogonal(), w = c.n_W.cross(u);
      for (const Eigen::Vector3d& side : {u, Eigen::Vector3d(-u), w, Eigen::Vector3d(-w)})
        line(c.p_W, c.p_W - head * c.n_W + head * std::tan(25.0 * kDeg) * side);
    }
  }
  Camera camera;
  if (options.camera) {
    camera = *options.camera;
  } else {
    camera = camera_framing_scene(scene, options.view_W, options.width_px, options.height_px,
                                  options.fov_y_deg, options.up_W);
  }
  Image image = render_scene(scene, camera);
  if (!options.caption.empty()) draw_text(image, 10, image.height - 26, options.caption, {0, 0, 0, 255}, 2);
  return image;
}

}  // namespace gs
