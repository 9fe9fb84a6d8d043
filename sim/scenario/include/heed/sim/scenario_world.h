#pragma once
// The scenario compiler: turns a parsed scenario (scenes/) into a simulated world, poses it at
// any time t, and offers the whole of it -- world, simulated (or real) pan/tilt, rendering
// stereo head -- as one StereoCamera port for the loop (heed/loop/loop.h).
//
// One frame of a ScenarioCamera, at t = i / frame_rate_hz (frame i from 0):
//   people, distractors and lights are set from the scenario for time t  ->  the simulated
//   pan/tilt advances to t (a real unit: its reading is taken)  ->  the head renders at the
//   pan/tilt's true pose.
// Ground truth of each frame is kept for scoring (LastTruth), never given to the tracker.
//
// Hardware in the loop: with a real pan/tilt unit the head is rendered at the angles the unit
// reports, and the tracker's commands go to the unit (PanTilt()).

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>

#include <Eigen/Geometry>

#include "heed/io/frame_truth.h"
#include "heed/scenes/scenario.h"
#include "heed/sim/ground_truth.h"
#include "heed/sim/pantilt.h"
#include "heed/sim/sim_stereo_camera.h"
#include "heed/sim/world.h"
#include "heed/tracker/ports.h"

namespace heed::sim {

/// Everything the scenario put into the world, with what changes over time.
struct ScenarioWorld {
  std::shared_ptr<World> world = std::make_shared<World>();
  std::map<int, int> distractor_object;  ///< distractor index -> object id
};

/// Builds the room, props, lights, distractors and people. Generated humanoids are written as
/// glTF into `characters_dir` (person_ID.glb) so a user can inspect them. Throws
/// std::runtime_error naming a file that cannot be read or written.
ScenarioWorld BuildWorld(const scenes::Scenario& scenario,
                         const std::filesystem::path& characters_dir);

/// Sets every person and distractor for time t (the scripts are pure functions of time);
/// people who look at the robot turn their head to `p_WoL_W_mm`, the left camera's position.
void PoseWorld(const scenes::Scenario& scenario, double t_s, const Eigen::Vector3d& p_WoL_W_mm,
               ScenarioWorld* world);

/// What scoring needs of the simulator's ground truth.
io::FrameTruth TruthOf(const FrameGroundTruth& gt);

/// The scenario's pan/tilt dynamics and start angles.
SimulatedPanTiltConfig PanTiltConfigOf(const scenes::Scenario& scenario);

/// The scenario played frame by frame as a camera port.
class ScenarioCamera final : public StereoCamera {
 public:
  /// `real_pantilt` null: the scenario's simulated unit. Throws std::invalid_argument for an
  /// unknown perception mode (before anything is rendered), std::runtime_error when the
  /// renderer cannot start or a file cannot be read. `render_threads` 2: the right view and
  /// the ground truth on a second thread (StereoHeadConfig.threads; the same bytes as 1).
  ScenarioCamera(const scenes::Scenario& scenario, const std::filesystem::path& characters_dir,
                 std::shared_ptr<PanTiltUnit> real_pantilt = nullptr, int render_threads = 1);
  ScenarioCamera(const ScenarioCamera&) = delete;
  ScenarioCamera& operator=(const ScenarioCamera&) = delete;

  /// Poses, advances and renders frame i; false once the scenario's duration is over.
  bool Grab(StereoFrame* frame) override;
  CameraModel Model() const override { return camera_->Model(); }
  std::string Describe() const override { return "sim:" + scenario_.path; }

  /// floor(duration_s * frame_rate_hz).
  std::int64_t frames() const { return frames_; }
  double frame_period_s() const { return 1.0 / scenario_.frame_rate_hz; }
  /// The unit the tracker commands: the simulated one, or the real one.
  PanTiltUnit& PanTilt() { return real_pantilt_ ? *real_pantilt_ : *sim_pantilt_; }
  /// Frames whose images were rendered ahead and used, and rendered ahead in vain (threads 2).
  std::int64_t AheadHits() const { return camera_->Head().AheadHits(); }
  std::int64_t AheadMisses() const { return camera_->Head().AheadMisses(); }
  /// Ground truth of the last Grab (waits for it when it is computed on the render thread).
  io::FrameTruth LastTruth() const { return TruthOf(camera_->LastGroundTruth()); }
  /// The simulator's own ground truth of the last Grab (face angles and visibility too).
  const FrameGroundTruth& LastGroundTruth() const { return camera_->LastGroundTruth(); }
  Eigen::Isometry3d X_WP() const { return camera_->X_WP(); }

 private:
  // Frame `index` to render ahead from where the simulated unit will be then if nothing
  // changes its motion; notes its time and the camera position its world is posed for.
  AheadFrame FrameAhead(std::int64_t index);

  const scenes::Scenario& scenario_;
  ScenarioWorld world_;
  std::shared_ptr<PanTiltUnit> real_pantilt_;
  std::shared_ptr<SimulatedPanTilt> sim_pantilt_;
  std::unique_ptr<SimStereoCamera> camera_;
  std::int64_t frames_ = 0;
  std::int64_t next_ = 0;
  double t_s_ = 0.0;
  PanTiltState reading_;
  // The frame rendered ahead (render_threads 2, the simulated unit): its time and the camera
  // position its world was posed for; ahead_posed_ once its pose_world has run.
  double ahead_t_s_ = 0.0;
  Eigen::Vector3d ahead_p_WoL_ = Eigen::Vector3d::Zero();
  bool ahead_posed_ = false;
};

}  // namespace heed::sim
