#pragma once
// The virtual stereo head, modelled on the MEGA-DCS (docs/notes.md): two identical rectified
// cameras with a horizontal baseline (default 90 mm, 320x240, f = 577 px from
// heed::CameraModel::MegaDcs320x240()). The right camera R is L translated by the baseline along
// +x_L (geometry.h). It renders a World at a time and a left-camera pose and computes the frame's
// ground truth.

#include <cstdint>
#include <functional>
#include <future>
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

/// The next frame, for StartGroundTruth to render ahead on the worker thread (threads 2) while
/// the caller works on the current one (sim/README.md, "Determinism").
struct AheadFrame {
  double t_s = 0.0;  ///< the next frame's time
  /// Where the left camera will be if nothing changes its motion (e.g. no pan/tilt command).
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  bool right = true;  ///< RenderRequest::right of the next frame
  /// Sets the world's state for t_s (people, objects): run on the worker after the current
  /// frame's ground truth, so the world must not be touched by anyone else until the next
  /// Render (or DiscardAhead) has waited for it.
  std::function<void()> pose_world;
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
  ///
  /// `ahead` (threads 2; ignored with 1): after the ground truth, the worker poses the world
  /// for the next frame (`ahead->pose_world`, then PoseWorld) and renders it on its own context
  /// at `ahead->X_WL`. The next Render uses those images only when its world, time and X_WL
  /// are bit-identical to the ones rendered ahead (and the request's right view the same);
  /// otherwise it renders again. The images are then the bytes Render would have made: each
  /// view is rasterised by one thread from the same draws, auto exposure continues from a copy
  /// of its state, and the noise is seeded by the frame's time.
  void StartGroundTruth(const StereoImages& images, std::optional<AheadFrame> ahead = {});
  /// The first frame ahead (threads 2; nothing with 1), at start-up: poses `world` for it
  /// (`ahead.pose_world`, then PoseWorld) and has the worker render it on its own context at
  /// `ahead.X_WL` (and its ground truth once, dropped) while the caller goes on with its
  /// start-up; this thread's context renders it too, dropping the images, so both contexts
  /// have compiled their shaders before the first frame. The first Render takes the worker's
  /// images under the same bit-identity rules as StartGroundTruth's frame ahead. The world
  /// must not be changed until then (or until DiscardAhead or WaitForWorker). A failure is not
  /// kept: the frame is rendered again in order, where the error shows.
  void StartAhead(const World& world, AheadFrame ahead);
  /// Forgets a frame rendered ahead (waits for it first): call it when the world was changed
  /// otherwise than by the AheadFrame's pose_world.
  void DiscardAhead();
  /// Waits until the worker is idle (the world and the posed people may then be changed).
  void WaitForWorker();
  /// Frames whose images rendered ahead were used, and frames rendered ahead in vain.
  std::int64_t AheadHits() const { return ahead_hits_; }
  std::int64_t AheadMisses() const { return ahead_misses_; }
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
  // Waits for the worker (a ground truth and a frame ahead in progress); keeps the ground
  // truth's result for Finish and rethrows its error.
  void SettleGroundTruth();
  // PoseWorld without waiting for the worker (runs on it for a frame ahead).
  void PoseWorldHere(const World& world, double t_s);
  // The whole pair on one context: RenderLeft, and the right view when asked.
  StereoImages RenderAll(Renderer& r, const Eigen::Isometry3d& X_WL, bool right,
                         std::optional<AutoExposure>* ae) const;
  // The left view of a frame on `r`: this frame's sensor settings into *sensor (auto
  // exposure's come from the frames before), then `start(effects)` if given (the two-thread
  // path starts the worker's job there; `effects` is sensor, or null when the sensor is
  // inactive), then the draws, the left view (colour, depth, ids, disparity), auto exposure's
  // update into *ae and the sensor effects. *sensor must outlive what `start` started.
  StereoImages RenderLeft(Renderer& r, const Eigen::Isometry3d& X_WL,
                          std::optional<AutoExposure>* ae, SensorConfig* sensor,
                          const std::function<void(const SensorConfig* effects)>& start) const;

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
  FrameGroundTruth gt_;        // StartGroundTruth's result
  std::future<void> gt_done_;  // gt_on_worker_: set once gt_ is written (or its error)
  // A frame rendered ahead on the worker: written there, read after worker_->Wait().
  bool worker_job_ = false;  // StartGroundTruth's job was started and not waited for
  struct Ahead {
    bool ready = false;  // images rendered (the job ended without an error)
    const World* world = nullptr;
    double t_s = 0.0;
    Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
    bool right = true;
    StereoImages images;
    std::optional<AutoExposure> auto_exposure;  // the state after the frame
  } ahead_;
  std::int64_t ahead_hits_ = 0, ahead_misses_ = 0;
};

}  // namespace heed::sim
