#pragma once
// The virtual stereo head, modelled on the MEGA-DCS (docs/notes.md): two identical rectified
// cameras with a horizontal baseline (default 90 mm, 320x240, f = 577 px from
// heed::CameraModel::MegaDcs320x240()). The right camera R is L translated by the baseline along
// +x_L (geometry.h). It renders a World at a time and a left-camera pose and computes the frame's
// ground truth.

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "heed/sim/ground_truth.h"
#include "heed/sim/renderer.h"
#include "heed/sim/sensor.h"
#include "heed/sim/world.h"
#include "heed/tracker/camera_model.h"

namespace heed::sim {

class Worker;  // sim/src/worker.h

struct StereoHeadConfig {
  CameraModel camera = CameraModel::MegaDcs320x240();  ///< left camera and baseline
  RendererConfig renderer;
  SensorConfig sensor;  ///< applied to both colour images alike
  GroundTruthConfig ground_truth;
  /// Seed of the sensor noise. Each frame's noise comes from a std::mt19937 seeded with
  /// (seed, the frame's time bits, camera index), so a frame's bytes depend only on the scene,
  /// the time and this seed, not on which frames were rendered before.
  std::uint64_t seed = 1;
  /// Heads cast shadows (Lighting::shadow_spheres: each present person's head as a sphere of
  /// half its width, the first Renderer::kMaxShadowSpheres people), so the neck under the chin is
  /// not lit like the face. Off by default: it changes every image with a person in it.
  bool head_shadows = false;
  /// 1: one OSMesa context, everything in the calling thread. 2: a second context on a worker
  /// thread renders the right view while the calling thread renders the left one, and
  /// StartGroundTruth computes the ground truth there. The bytes are the same either way: each
  /// view is rasterised in one thread (LP_NUM_THREADS=0) from the same draws, and each image's
  /// noise has its own seed (tests/sim_scenario/render_threads_test.cc compares the two).
  int threads = 1;

  /// Throws std::invalid_argument naming the field (camera sizes up to 1280x1024).
  void Validate() const;
};

/// One rendered stereo frame.
struct StereoImages {
  double time_s = 0.0;
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  cv::Mat left_bgr;        ///< CV_8UC3, after sensor effects
  cv::Mat right_bgr;       ///< CV_8UC3, after sensor effects; empty if not requested
  cv::Mat depth_mm;        ///< left, CV_32F, z in L (mm), 0 = nothing; ideal (no effects)
  cv::Mat disparity_px16;  ///< left, CV_16S, round(16 f B / z), 0 where nothing
  cv::Mat ids;             ///< left, CV_32S instance ids (world.h), 0 = background
  double exposure = 1.0;   ///< the relative exposure applied (auto exposure's choice when on)
  double gain_db = 0.0;    ///< the gain applied
};

struct RenderRequest {
  bool right = true;         ///< render the right camera
  bool ground_truth = true;  ///< compute FrameGroundTruth (extra id-only renders per head)
};

/// Ground-truth disparity from left depth: round(16 f B / z) in 1/16 px, 0 where z <= 0,
/// saturated at 32767.
cv::Mat DisparityFromDepth(const cv::Mat& depth_mm, const CameraModel& camera);

class StereoHead final {
 public:
  /// Throws std::invalid_argument for a bad config, std::runtime_error if OSMesa fails.
  explicit StereoHead(const StereoHeadConfig& config = {});
  ~StereoHead();
  StereoHead(const StereoHead&) = delete;
  StereoHead& operator=(const StereoHead&) = delete;

  const StereoHeadConfig& Config() const { return config_; }
  const CameraModel& Camera() const { return config_.camera; }

  /// Renders `world` at time t from a left camera at X_WL: PoseWorld + RenderPosed (+ ground
  /// truth into *gt when requested and gt is not null).
  StereoImages Render(const World& world, double t_s, const Eigen::Isometry3d& X_WL,
                      const RenderRequest& request = {}, FrameGroundTruth* gt = nullptr);

  /// Step 1 alone: evaluates the lights at t and poses (skins) every present person. Keeps a
  /// pointer to `world`, which must outlive the following RenderPosed call.
  void PoseWorld(const World& world, double t_s);
  /// Step 2 alone: uploads the posed people once and renders the left (and right) camera.
  StereoImages RenderPosed(const Eigen::Isometry3d& X_WL, const RenderRequest& request = {},
                           FrameGroundTruth* gt = nullptr);

  /// Ground truth of `images` (the last RenderPosed's) without waiting for it: with threads 2
  /// it is computed on the worker thread (from its context's copy of the same draws) while the
  /// caller goes on; FinishGroundTruth waits for it. The world and the posed people must not
  /// change until then (PoseWorld and RenderPosed wait for it themselves). With threads 1 it is
  /// computed here.
  void StartGroundTruth(const StereoImages& images);
  /// The ground truth started last; throws std::logic_error when none was started.
  FrameGroundTruth FinishGroundTruth();

  Renderer& GetRenderer() { return *renderer_; }

 private:
  struct PosedPerson {
    std::vector<Mesh> meshes_M;
    HeadKeypoints head;
    std::vector<std::shared_ptr<const Mesh>> static_meshes;  // StaticMeshes() models
  };
  FrameGroundTruth ComputeGroundTruth(const StereoImages& images, Renderer& renderer);
  // BeginFrame and every draw of the posed world, into `r`.
  void QueueDraws(Renderer& r) const;
  // The right view's colour (sensor effects applied when `sensor` is active).
  cv::Mat RenderRight(Renderer& r, const Eigen::Isometry3d& X_WL, const SensorConfig* sensor) const;
  // Noise and the rest of ApplySensorEffects on image `index` (0 left, 1 right).
  void ApplyEffects(const SensorConfig& sensor, int index, cv::Mat* image) const;
  // Waits for a ground truth in progress on the worker (keeps its result for Finish).
  void SettleGroundTruth();

  StereoHeadConfig config_;
  std::unique_ptr<Renderer> renderer_;
  const World* world_ = nullptr;
  double t_s_ = 0.0;
  Lighting lighting_;
  std::vector<PosedPerson> posed_;             // parallel to world_->People()
  std::optional<AutoExposure> auto_exposure_;  // when config_.sensor.auto_exposure.enabled
  // threads == 2: the worker and the context it owns (made, used and destroyed on it).
  std::unique_ptr<Worker> worker_;
  std::unique_ptr<Renderer> worker_renderer_;
  bool gt_started_ = false, gt_on_worker_ = false;
  FrameGroundTruth gt_;  // StartGroundTruth's result
};

}  // namespace heed::sim
