#pragma once
// The ground truth of one frame, as scoring needs it: plain data, no simulator types. A
// simulator session carries it as the lines of ground_truth.jsonl (io/README.md), so a replayed
// recording is scored from exactly what the run was scored from.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "heed/tracker/frame.h"

namespace heed::io {

/// One person's ground truth in one frame (sim/ground_truth.h defines the quantities).
struct PersonTruth {
  int id = 0;
  bool intent = false;
  bool in_front = false;
  double visible_fraction = 0.0;
  cv::Rect2d head_box_px;  ///< empty when !in_front
  cv::Rect2d face_box_px;
  Eigen::Vector3d p_WoH_W_mm = Eigen::Vector3d::Zero();
};

/// One picture (a poster, a painted face) in one frame: whether the left camera sees it whole.
struct PictureTruth {
  std::string name;  ///< the simulator's object name ("picture_0": the scenario's props[0])
  int pixels_visible = 0;
  bool wholly_in_view = false;  ///< visible, and none of its pixels on the image's border
};

struct FrameTruth {
  double t_s = 0.0;
  PanTiltState pantilt_true;  ///< the pan/tilt's true angles (a real unit: its reading)
  std::vector<PersonTruth> people;
  std::vector<PictureTruth> pictures;  ///< in the order the scenario lists them
};

/// One line of a simulator session's ground_truth.jsonl.
nlohmann::json ToJson(const FrameTruth& truth);
/// `where` names the file and line in errors ("DIR/ground_truth.jsonl:12"); throws
/// std::invalid_argument naming the key that is missing or of the wrong type.
FrameTruth FrameTruthFromJson(const nlohmann::json& j, const std::string& where);

}  // namespace heed::io
