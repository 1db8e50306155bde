#include <graspsim/engine/world_render.h>

namespace gs {

Image render_world(World& world, const WorldRenderOptions& options) {
  Scene scene;
  world.add_to_scene(options.hand, &scene);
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
