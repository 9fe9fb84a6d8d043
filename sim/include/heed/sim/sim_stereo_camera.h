#pragma once
// The simulator's StereoCamera port (heed/tracker/ports.h): renders the World at the simulated
// pan/tilt's true pose at the pan/tilt's current time and fills a heed::StereoFrame.
//
// Time: the pan/tilt holds the simulation's clock. One tick of the run loop is
//   runner sets the World's state for time t  ->  pantilt.AdvanceTo(t)  ->  camera.Grab(&frame)
//   ->  tracker.Step(frame)  ->  pantilt.MoveTo(command)
// Grab() stamps frame.timestamp_s = pantilt.TimeS() and throws if that time did not advance.
//
// Camera pose: X_WL = X_WP(base) * X_PL(rig, pan, tilt) from heed/tracker/geometry.h, with the
// pan/tilt's true (unquantised) angles; the right camera is L moved by the baseline along +x_L.
//
// Perception modes (the oracle lives here, not in the tracker; docs/notes.md):
//   kFull         rendered left and right images; the tracker does stereo matching and Haar.
//   kOracleDepth  + frame.disparity_px16 from ground truth (the right image is not rendered
//                 unless render_right_in_oracle_depth).
//   kOracleFaces  + frame.known_faces = the face_box_pixels of every person whose face is
//                 visible (FrameGroundTruth face_visible: visible fraction >= 0.5, |yaw| <= 30
//                 deg, |pitch| <= 30 deg, at least half the face box in the image).
//   kOracle       both.
// Ground truth of the last frame is available from LastGroundTruth() for scoring only.

#include <functional>
#include <memory>
#include <string>

#include "heed/sim/ground_truth.h"
#include "heed/sim/pantilt.h"
#include "heed/sim/stereo_head.h"
#include "heed/sim/world.h"
#include "heed/tracker/geometry.h"
#include "heed/tracker/ports.h"

namespace heed::sim {

enum class PerceptionMode { kFull, kOracleDepth, kOracleFaces, kOracle };

/// "full", "oracle-depth", "oracle-faces", "oracle"; ParsePerceptionMode throws
/// std::invalid_argument naming the text and the choices.
std::string ToString(PerceptionMode mode);
PerceptionMode ParsePerceptionMode(const std::string& text);

struct SimStereoCameraConfig {
  StereoHeadConfig head;  ///< camera model, renderer, sensor effects, noise seed
  RigGeometry rig;        ///< base height and the left camera's offset from the axes
  /// The pan/tilt base on the floor: X_WP = heed::X_WP(base_x_mm, base_y_mm,
  /// rig.base_height_mm, base_yaw_rad).
  double base_x_mm = 0.0;
  double base_y_mm = 0.0;
  double base_yaw_rad = 0.0;
  PerceptionMode mode = PerceptionMode::kFull;
  bool render_right_in_oracle_depth = false;
  void Validate() const;  ///< throws std::invalid_argument naming the field
};

/// Where the simulated head points and what time it is at each Grab. A SimulatedPanTilt gives
/// all three; a real pan/tilt unit in the loop (hardware in the loop) gives its reading as both
/// the true state and the reading, and the run loop gives the time.
struct HeadPoseSource {
  std::function<double()> time_s;
  std::function<PanTiltState()> true_state;  ///< the angles the head is rendered at
  std::function<PanTiltState()> reading;     ///< what frame.pantilt reports
};

class SimStereoCamera final : public StereoCamera {
 public:
  /// Throws std::invalid_argument for a bad config or null world/pantilt, std::runtime_error
  /// if the renderer cannot start.
  SimStereoCamera(const SimStereoCameraConfig& config, std::shared_ptr<const World> world,
                  std::shared_ptr<SimulatedPanTilt> pantilt);
  /// The same with any pose source; throws std::invalid_argument when a function is empty.
  SimStereoCamera(const SimStereoCameraConfig& config, std::shared_ptr<const World> world,
                  HeadPoseSource pose);
  SimStereoCamera(const SimStereoCamera&) = delete;
  SimStereoCamera& operator=(const SimStereoCamera&) = delete;

  // StereoCamera
  bool Grab(StereoFrame* frame) override;  ///< always true (the stream does not end)
  CameraModel Model() const override { return config_.head.camera; }
  std::string Describe() const override { return "sim:" + ToString(config_.mode); }

  /// Ground truth of the last Grab (for scoring; never give it to the tracker). With
  /// config.head.threads 2 it is computed on the head's worker thread while the caller goes on
  /// (the tracker's step): this waits for it. The world must not change between a Grab and
  /// this call (the next Grab calls it first).
  const FrameGroundTruth& LastGroundTruth();
  /// The last frame's rendered images including depth and ids (debugging, recording).
  const StereoImages& LastImages() const { return last_images_; }
  /// The left camera pose at the pan/tilt's current true angles.
  Eigen::Isometry3d X_WL() const;
  /// The left camera pose at angles `s`.
  Eigen::Isometry3d X_WLAt(const PanTiltState& s) const;
  /// The next frame to render ahead while the caller works on this one (config.head.threads
  /// 2; StereoHead::AheadFrame): asked for at the end of each Grab; nullopt: none. Whoever
  /// sets it poses the world in the frame's pose_world and must call Head().DiscardAhead()
  /// when it changes the world otherwise before the next Grab.
  void SetLookahead(std::function<std::optional<AheadFrame>()> next) {
    lookahead_ = std::move(next);
  }
  /// The first frame rendered ahead, before any Grab (config.head.threads 2; nothing with 1):
  /// StereoHead::StartAhead with this camera's world and right view; the first Grab uses it
  /// under the same rules as the lookahead's frames.
  void StartFirstAhead(AheadFrame ahead);
  Eigen::Isometry3d X_WP() const;
  const SimStereoCameraConfig& Config() const { return config_; }
  StereoHead& Head() { return head_; }

 private:
  bool OracleDepth() const;  // the mode gives the tracker the true disparity

  SimStereoCameraConfig config_;
  std::shared_ptr<const World> world_;
  std::shared_ptr<SimulatedPanTilt> pantilt_;  ///< kept alive for `pose_` (may be null)
  HeadPoseSource pose_;
  StereoHead head_;
  FrameGroundTruth last_gt_;
  bool gt_pending_ = false;    // started by the last Grab, not fetched yet
  PanTiltState pantilt_true_;  // the true state at the last Grab
  StereoImages last_images_;
  bool grabbed_ = false;
  double last_t_s_ = 0.0;
  std::function<std::optional<AheadFrame>()> lookahead_;
};

}  // namespace heed::sim
