#include "heed/sim/sim_stereo_camera.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace heed::sim {

std::string ToString(PerceptionMode mode) {
  switch (mode) {
    case PerceptionMode::kFull:
      return "full";
    case PerceptionMode::kOracleDepth:
      return "oracle-depth";
    case PerceptionMode::kOracleFaces:
      return "oracle-faces";
    case PerceptionMode::kOracle:
      return "oracle";
  }
  return "?";
}

PerceptionMode ParsePerceptionMode(const std::string& text) {
  for (PerceptionMode m : {PerceptionMode::kFull, PerceptionMode::kOracleDepth,
                           PerceptionMode::kOracleFaces, PerceptionMode::kOracle})
    if (text == ToString(m)) return m;
  throw std::invalid_argument("perception mode '" + text +
                              "': expected one of full, oracle-depth, oracle-faces, oracle");
}

void SimStereoCameraConfig::Validate() const {
  head.Validate();
  auto fail = [](const char* f, double v, const char* e) {
    std::ostringstream os;
    os << "SimStereoCameraConfig." << f << " = " << v << ": expected " << e;
    throw std::invalid_argument(os.str());
  };
  // RigGeometry's own Validate lives in the tracker; the simulator checks what it uses.
  if (!(rig.base_height_mm > 0 && rig.base_height_mm < 5000))
    fail("rig.base_height_mm", rig.base_height_mm, "0..5000 mm");
  if (!rig.p_NoL_N_mm.allFinite() || rig.p_NoL_N_mm.norm() > 1000)
    fail("rig.p_NoL_N_mm (norm)", rig.p_NoL_N_mm.norm(), "finite and within 1000 mm of the axes");
  if (!std::isfinite(base_x_mm)) fail("base_x_mm", base_x_mm, "a finite position");
  if (!std::isfinite(base_y_mm)) fail("base_y_mm", base_y_mm, "a finite position");
  if (!std::isfinite(base_yaw_rad)) fail("base_yaw_rad", base_yaw_rad, "a finite angle");
}

namespace {
const SimStereoCameraConfig& Checked(const SimStereoCameraConfig& c) {
  c.Validate();
  return c;
}
}  // namespace

namespace {
HeadPoseSource PoseOf(const std::shared_ptr<SimulatedPanTilt>& pantilt) {
  if (!pantilt)
    throw std::invalid_argument("SimStereoCamera: pantilt: expected a SimulatedPanTilt, got null");
  SimulatedPanTilt* unit = pantilt.get();
  return {[unit] { return unit->TimeS(); }, [unit] { return unit->TrueState(); },
          [unit] { return unit->Read(); }};
}
}  // namespace

SimStereoCamera::SimStereoCamera(const SimStereoCameraConfig& config,
                                 std::shared_ptr<const World> world,
                                 std::shared_ptr<SimulatedPanTilt> pantilt)
    : SimStereoCamera(config, std::move(world), PoseOf(pantilt)) {
  pantilt_ = std::move(pantilt);
}

SimStereoCamera::SimStereoCamera(const SimStereoCameraConfig& config,
                                 std::shared_ptr<const World> world, HeadPoseSource pose)
    : config_(Checked(config)),
      world_(std::move(world)),
      pose_(std::move(pose)),
      head_(config_.head) {
  if (!world_) throw std::invalid_argument("SimStereoCamera: world: expected a World, got null");
  if (!pose_.time_s || !pose_.true_state || !pose_.reading)
    throw std::invalid_argument(
        "SimStereoCamera: pose: expected time_s, true_state and reading functions");
}

Eigen::Isometry3d SimStereoCamera::X_WP() const {
  return heed::X_WP(config_.base_x_mm, config_.base_y_mm, config_.rig.base_height_mm,
                    config_.base_yaw_rad);
}

Eigen::Isometry3d SimStereoCamera::X_WL() const { return X_WLAt(pose_.true_state()); }

Eigen::Isometry3d SimStereoCamera::X_WLAt(const PanTiltState& s) const {
  return X_WP() * heed::X_PL(config_.rig, s.pan_rad, s.tilt_rad);
}

bool SimStereoCamera::OracleDepth() const {
  return config_.mode == PerceptionMode::kOracleDepth || config_.mode == PerceptionMode::kOracle;
}

void SimStereoCamera::StartFirstAhead(AheadFrame ahead) {
  if (grabbed_) throw std::logic_error("SimStereoCamera::StartFirstAhead: after a Grab");
  ahead.right = !OracleDepth() || config_.render_right_in_oracle_depth;  // as Grab asks
  head_.StartAhead(*world_, std::move(ahead));
}

bool SimStereoCamera::Grab(StereoFrame* frame) {
  if (frame == nullptr) throw std::invalid_argument("SimStereoCamera::Grab: frame is null");
  const double t = pose_.time_s();
  if (grabbed_ && !(t > last_t_s_)) {
    std::ostringstream os;
    os << "sim: Grab at t = " << t << " s, not after the previous frame's t = " << last_t_s_
       << " s: advance the pan/tilt's time between frames";
    throw std::runtime_error(os.str());
  }
  const bool oracle_depth = OracleDepth();
  const bool oracle_faces =
      config_.mode == PerceptionMode::kOracleFaces || config_.mode == PerceptionMode::kOracle;
  RenderRequest req;
  req.right = !oracle_depth || config_.render_right_in_oracle_depth;
  req.ground_truth = false;  // started below: on the head's worker thread when it has one
  last_images_ = head_.Render(*world_, t, X_WL(), req);
  std::optional<AheadFrame> ahead;
  if (lookahead_) ahead = lookahead_();
  if (ahead) ahead->right = req.right;
  head_.StartGroundTruth(last_images_, std::move(ahead));
  gt_pending_ = true;
  pantilt_true_ = pose_.true_state();
  grabbed_ = true;
  last_t_s_ = t;

  *frame = StereoFrame{};
  frame->timestamp_s = t;
  frame->left_bgr = last_images_.left_bgr;
  frame->right_bgr = last_images_.right_bgr;
  if (oracle_depth) frame->disparity_px16 = last_images_.disparity_px16;
  if (oracle_faces) {
    std::vector<KnownFace> faces;
    for (const PersonGroundTruth& p : LastGroundTruth().people)
      if (p.face_visible) faces.push_back(KnownFace{p.face_box_pixels});
    frame->known_faces = faces;
  }
  frame->pantilt = pose_.reading();  // the run loop may overwrite it with its own reading
  frame->camera = config_.head.camera;
  return true;
}

const FrameGroundTruth& SimStereoCamera::LastGroundTruth() {
  if (gt_pending_) {
    gt_pending_ = false;
    last_gt_ = head_.FinishGroundTruth();
    last_gt_.pantilt_true = pantilt_true_;
  }
  return last_gt_;
}

}  // namespace heed::sim
