// Headless rendering of a Scene with OSMesa (software OpenGL, no display needed).
#pragma once

#include <graspsim/engine/image.h>
#include <graspsim/engine/scene.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gs {

/// Quality settings for render_scene. The defaults are meant for judging hand postures.
struct RenderOptions {
  /// Supersampling factor per axis: the scene is drawn at supersample x the camera size and
  /// box-filtered down (2 = 4 samples per pixel). 1 disables antialiasing. Range [1, 4].
  /// Reduced automatically if the enlarged size would exceed the OSMesa limit.
  int supersample = 2;
  /// Segments around the circumference of capsules and spheres (>= 8); a hemisphere gets
  /// segments / 4 latitude bands.
  int round_segments = 32;
  /// Smooth-shaded meshes average normals only across edges whose faces meet at less than
  /// this angle (degrees, in [0, 180]); 180 smooths everything.
  double smooth_crease_angle_deg = 60.0;
  /// Darken the background towards the bottom of the image (by background_gradient, a
  /// fraction in [0, 1]; the top row keeps Scene::background exactly). 0 = plain background.
  double background_gradient = 0.12;
  /// Per-pixel (GLSL) Blinn-Phong lighting. false = fixed-function per-vertex lighting. If the
  /// shader cannot be built the renderer falls back to fixed function by itself.
  bool per_pixel_lighting = true;
};

/// Renders scene as seen by camera into a camera.width_px x camera.height_px RGBA image
/// (row 0 = top). Lighting: ambient plus two directional lights fixed relative to the camera
/// (a key light from the upper left, a weaker fill light from the right), Blinn-Phong with a
/// weak specular highlight; depth-tested; capsules and spheres are tessellated smooth; boxes
/// and meshes are flat-shaded (meshes smooth if ScenePrimitiveMesh::smooth_shading); lines are
/// unlit, width in output pixels. The back faces of opaque capsules, spheres and boxes (closed,
/// wound counter-clockwise from outside) are culled; meshes are drawn two-sided. Primitives with colour alpha < 1 are blended after all
/// opaque ones and after lines, back to front by the view depth of their centres, each with
/// its back faces first, without writing depth. The near and far clip planes are fitted to the
/// scene. The output alpha channel is the background alpha composited with the primitives.
///
/// Uses one OSMesa context per calling thread, created on first use and destroyed when the
/// thread exits (the main thread's at process exit); GL state is set from scratch on every
/// call, so any number of renders in one process is fine and leaks nothing per call.
///
/// @throws InputError if the camera is degenerate (size not positive or larger than the
///         OSMesa maximum, fov_y_deg not in (0, 180), eye == target, up parallel to the view
///         direction, non-finite values), a primitive has a negative or non-finite radius or
///         half extent, a mesh primitive has no mesh or a triangle index out of range (the
///         message names the mesh), or options are out of range.
/// @throws std::runtime_error if the OSMesa context cannot be created.
Image render_scene(const Scene& scene, const Camera& camera, const RenderOptions& options = {});

/// Whether this process has created an OSMesa context (on any thread). A process that forks
/// after that should not render in the child: the child makes a context of its own, but the
/// parent's renderer threads are not there and Mesa's shared state was copied mid-use.
bool render_context_made();
/// The largest image width and height OSMesa can render here (queried from OSMesa once).
Eigen::Vector2i max_render_size();

/// Axis-aligned bounding box (world, m) of everything in scene, including capsule and sphere
/// radii, box corners, mesh vertices and line end points. Empty (isEmpty()) for an empty scene.
/// @throws InputError if a mesh primitive has no mesh.
Eigen::AlignedBox3d scene_bounding_box(const Scene& scene);

/// A camera looking along view_direction_W that frames the box [min_W, max_W] (world, m): all
/// 8 corners lie inside the view, centred, and on the limiting image axis the box's projection
/// fills 1 / margin of the half-field of view (1.1 = about 10% free space; exact for the
/// tangent of the half angle). The target lies on the optical axis at the depth of the box's
/// middle; up_W is made orthogonal to the view direction.
/// @param up_W roughly up in the image; if (nearly) parallel to view_direction_W another axis
///        is used (world y, or x if the view is along y).
/// @throws InputError if min_W > max_W in any coordinate, view_direction_W is zero or not
///         finite, width_px or height_px is not positive, fov_y_deg not in (0, 180), or
///         margin < 1.
Camera camera_looking_at_bbox(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W,
                              const Eigen::Vector3d& view_direction_W, int width_px,
                              int height_px, double fov_y_deg = 35.0,
                              const Eigen::Vector3d& up_W = Eigen::Vector3d::UnitZ(),
                              double margin = 1.1);

/// Like camera_looking_at_bbox, but fits the primitives themselves rather than their bounding
/// box (capsule and sphere balls exactly, box corners, mesh vertices, line end points), which
/// frames oblique views much tighter.
/// @throws InputError as camera_looking_at_bbox, if the scene is empty, or a mesh primitive
///         has no mesh.
Camera camera_framing_scene(const Scene& scene, const Eigen::Vector3d& view_direction_W,
                            int width_px, int height_px, double fov_y_deg = 35.0,
                            const Eigen::Vector3d& up_W = Eigen::Vector3d::UnitZ(),
                            double margin = 1.1);

}  // namespace gs
