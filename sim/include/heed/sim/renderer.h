#pragma once
// The offscreen renderer: OSMesa (llvmpipe, GL 4.5 core), one camera view at a time, reading back
// colour, metric depth and instance ids. OSMesa and GL headers stay inside sim/src.
//
// Frames and units: world W (mm), camera C with the axes of camera_model.h (x right, y down,
// z forward). The projection is built from CameraModel's fx, fy, cx, cy so that a point renders
// at the pixel CameraModel::Project gives (pixel centres at integer (u, v), (0, 0) top-left).
//
// Determinism: the first Renderer of a process sets LP_NUM_THREADS=0 (rasterise in the calling
// thread) and MESA_SHADER_CACHE_DIR (a temp folder) unless the user set them; with those, the same
// draws give byte-identical images (tests/sim/renderer_test.cc checks).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "heed/sim/mesh.h"
#include "heed/tracker/camera_model.h"

namespace heed::sim {

/// A light. Colours are linear 0..1; the renderer adds ambient + Lambert + Blinn-Phong specular.
struct Light {
  enum class Kind { kPoint, kDirectional };
  Kind kind = Kind::kPoint;
  Eigen::Vector3d position_W_mm{0.0, 0.0, 2400.0};  ///< kPoint: where the light is
  Eigen::Vector3d direction_W{0.0, 0.0, -1.0};      ///< kDirectional: the way the light travels
  Eigen::Vector3f colour_rgb{1.0f, 1.0f, 1.0f};
  float intensity = 1.0f;  ///< multiplies colour_rgb; 0 = off
  /// kPoint only: attenuation 1 / (1 + (d / range_mm)^2); 0 = no attenuation.
  double range_mm = 0.0;

  void Validate() const;  ///< throws std::invalid_argument naming the field
};

/// A sphere that casts a shadow (an analytic equivalent of a shadow map for the heads: the
/// neck under the chin, the chest, the wall behind are not lit by a light the head hides).
struct ShadowSphere {
  Eigen::Vector3d centre_W_mm = Eigen::Vector3d::Zero();
  double radius_mm = 0.0;
  std::uint32_t skip_id = 0;  ///< draws with this instance id (the head itself) are not shadowed
};

/// The lights of one frame.
struct Lighting {
  Eigen::Vector3f ambient_rgb{0.35f, 0.35f, 0.35f};
  std::vector<Light> lights;  ///< at most Renderer::kMaxLights
  /// Direct light is blocked where the way to the light passes through one of these (soft edge
  /// from 0.8 to 1.1 radii); at most Renderer::kMaxShadowSpheres. Empty: no shadows (and the
  /// shaders are the ones without them).
  std::vector<ShadowSphere> shadow_spheres;
  /// Only draws with an instance id from this one up are shadowed (0: all).
  std::uint32_t shadow_receivers_from_id = 0;

  void Validate() const;
};

struct RendererConfig {
  double near_mm = 50.0;                             ///< nothing closer than this is drawn
  double far_mm = 30000.0;                           ///< nor further than this
  Eigen::Vector3f background_rgb{0.0f, 0.0f, 0.0f};  ///< where nothing is drawn (id 0, depth 0)
  /// Where Mesa keeps compiled shaders when MESA_SHADER_CACHE_DIR is unset; empty = a folder
  /// "heed-mesa-cache" under the system temp directory.
  std::string shader_cache_dir;
  /// Keep the image of a view's static tail (the static draws that come after every moving one
  /// in the draw order: the room's walls, floor and ceiling, furniture behind the people) and
  /// start the next view with the same camera, lights and tail from it, drawing only the rest.
  /// The bytes are those of a full render (see Renderer::Render); false draws everything.
  bool reuse_static_tail = true;
  /// Light the dynamic (skinned) meshes per vertex: ambient, diffuse and specular evaluated at
  /// the vertices and interpolated, the texture still per pixel. Their triangles are about
  /// 2 px on screen, so the image barely changes and the lights' per-pixel code is saved
  /// (sim/README.md, Renderer): the pair renders in about x0.78 the time. Shadow spheres act
  /// per vertex on them too. true by default (every scenario renders so); false: every draw is
  /// lit per pixel (the images before the switch, byte for byte).
  bool vertex_lighting_dynamic = true;

  void Validate() const;  ///< throws std::invalid_argument naming the field
};

/// What one view reads back. All images are top-down (row 0 is v = 0).
struct RenderedView {
  cv::Mat bgr;       ///< CV_8UC3
  cv::Mat depth_mm;  ///< CV_32F: z of the visible surface in the camera frame (mm); 0 = nothing
  cv::Mat ids;       ///< CV_32S: instance id of the visible surface; 0 = background
};

/// Which images Render() reads back (each costs a glReadPixels). With depth and ids both off the
/// view does not write them either (cheaper shading; the right camera's case).
struct ViewOutputs {
  bool colour = true;
  bool depth = true;
  bool ids = true;
};

/// One OSMesa context with its framebuffers, shaders and GPU caches. Not copyable. Every method
/// makes the context current in the calling thread; use one Renderer per thread.
///
/// A frame: BeginFrame(lighting), then DrawStatic/DrawDynamic for everything in the scene, then
/// Render() once per camera (the draws stay queued until the next BeginFrame).
class Renderer final {
 public:
  static constexpr int kMaxLights = 8;
  static constexpr int kMaxShadowSpheres = 4;

  /// Throws std::runtime_error when the OSMesa context or the framebuffer cannot be created,
  /// std::invalid_argument for a bad config.
  explicit Renderer(const RendererConfig& config = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// "GL_VERSION / GL_RENDERER" of the context, e.g. "4.5 (Core Profile) Mesa 22.3.6 / llvmpipe".
  std::string GlDescription() const;

  /// Clears the draw queue and sets the lights for the next Render() calls.
  void BeginFrame(const Lighting& lighting);
  /// Queues a mesh whose contents never change: uploaded (with its texture) the first time this
  /// shared_ptr's mesh is seen and reused afterwards. The renderer keeps a weak reference only.
  void DrawStatic(const std::shared_ptr<const Mesh>& mesh_M, const Eigen::Isometry3d& X_WM,
                  std::uint32_t instance_id);
  /// Queues a mesh whose vertices change every frame (skinned): uploaded now into a pooled
  /// buffer. Textures are still cached by the material's texture pointer.
  void DrawDynamic(const Mesh& mesh_M, const Eigen::Isometry3d& X_WM, std::uint32_t instance_id);

  /// Renders the queued draws seen from a camera at X_WC (camera axes of camera_model.h).
  RenderedView Render(const CameraModel& camera, const Eigen::Isometry3d& X_WC,
                      const ViewOutputs& outputs = {});
  /// Renders only the queued draws with the given instance id, ids only, and returns the number
  /// of pixels showing that id. Used for "pixels if unoccluded" in ground truth.
  int CountUnoccludedPixels(const CameraModel& camera, const Eigen::Isometry3d& X_WC,
                            std::uint32_t instance_id);

  /// Number of meshes and textures currently held on the GPU (for tests of the caches).
  int CachedStaticMeshes() const;
  int CachedTextures() const;
  /// Bytes uploaded by DrawDynamic since construction (tests check static meshes stay cached;
  /// a pooled buffer keeps indices that did not change since its last use).
  std::int64_t DynamicBytesUploaded() const;
  /// Queued draws the last Render/CountUnoccludedPixels skipped because their bounding sphere
  /// lay wholly outside the view (tests check the frustum test).
  int LastViewCulledDraws() const;
  /// Views that started from a kept static tail, and tails kept
  /// (RendererConfig::reuse_static_tail).
  std::int64_t StaticTailHits() const;
  std::int64_t StaticTailsKept() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed::sim
