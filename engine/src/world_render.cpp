#include <graspsim/engine/world_render.h>

namespace gs {

Image render_world(World& world, const WorldRenderOptions& options) {
  Scene scene;
  world.add_to_scene(options.hand, &scene);
  for (const WorldContact& c : options.contacts) {
    ScenePrimitiveSphere s;
    s.p_W = c.p_W;
    s.radius = options.contact_radius;
    s.color = options.contact_color;
    scene.spheres.push_back(s);
    ScenePrimitiveLine l;
    l.p0_W = c.p_W - options.contact_normal_length * c.n_W;  // outside, pointing in
    l.p1_W = c.p_W;
    l.color = options.contact_color;
    l.width_px = 3.0f;
    scene.lines.push_back(l);
  }
  Camera camera;
  if (options.camera) {
    camera = *options.camera;
  } else {
    camera = camera_framing_scene(scene, options.view_W, options.width_px, options.height_px,
                                  options.fov_y_deg, options.up_W);
  }
  return render_scene(scene, camera);
}

}  // namespace gs
