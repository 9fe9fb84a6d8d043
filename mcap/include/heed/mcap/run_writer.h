#pragma once
// One heed run (or session) as an MCAP file that Foxglove opens as it is: images, depth,
// calibration, the frames W, P, N, L, R, the tracker's boxes and decisions, the ground truth and
// ROS4HRI's per-person topics. Per-frame API, so `heed export-mcap` and a live run's sink share
// it: Open, then WriteFrame once per frame in time order, then Close. Topics and schemas are
// listed in mcap/README.md.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "heed/mcap/writer.h"
#include "heed/tracker/camera_model.h"
#include "heed/tracker/engagement.h"
#include "heed/tracker/frame.h"
#include "heed/tracker/geometry.h"
#include "heed/tracker/output.h"
#include "heed/tracker/params.h"

namespace heed::mcap {

struct RunInfo {
  CameraModel camera;
  RigGeometry rig;
  /// Pose of the pan/tilt base in the world (mm). Default: on the world's origin at the rig's
  /// base height, looking along +x_W (what a session without a scenario knows).
  Eigen::Isometry3d X_WP = heed::X_WP(0.0, 0.0, RigGeometry{}.base_height_mm, 0.0);
  /// The interest thresholds engagement is derived with (the run's tracker parameters).
  TrackerParams params;
  /// Stored in the file's "heed" Metadata record (source, seed, mode, ...).
  std::map<std::string, std::string> metadata;
};

/// One frame's content. Everything but `frame` is optional.
struct RunFrame {
  const StereoFrame* frame = nullptr;  ///< time, pan/tilt reading, images, disparity
  /// The images as PNG files already encoded (a session's files): stored as they are. Empty:
  /// frame->left_bgr / right_bgr are encoded as PNG.
  std::string left_png, right_png;
  /// Depth of the left image, CV_32F mm (0 or NaN invalid), e.g. the tracker's debug depth.
  /// Empty: derived from frame->disparity_px16 when that is given; else no depth message.
  cv::Mat depth_mm;
  const TrackerOutput* output = nullptr;         ///< the tracker's decisions this frame
  const nlohmann::json* ground_truth = nullptr;  ///< a ground_truth.jsonl line (io/README.md)
  std::string ground_truth_where;                ///< "DIR/ground_truth.jsonl:12", for errors
};

class RunWriter final {
 public:
  RunWriter();
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  /// Creates the file; throws std::runtime_error naming it when it cannot.
  void Open(const std::string& path, const RunInfo& info, const WriterOptions& options = {});
  /// Appends one frame; times must not decrease. Throws std::invalid_argument for a malformed
  /// ground-truth line (naming RunFrame::ground_truth_where and the key).
  void WriteFrame(const RunFrame& frame);
  /// Finishes the file (summary, index, footer).
  void Close();

  std::int64_t frames_written() const { return frames_; }
  const Statistics& statistics() const { return writer_.statistics(); }

 private:
  std::uint16_t Channel(const std::string& topic, const std::string& schema);
  void Publish(const std::string& topic, const std::string& schema, std::uint64_t t_ns,
               const nlohmann::json& message);
  void PublishBytes(const std::string& topic, const std::string& schema, std::uint64_t t_ns,
                    const nlohmann::json& fields, const std::string& base64);
  void WriteImages(const RunFrame& f, std::uint64_t t_ns);
  void WriteTransforms(const RunFrame& f, std::uint64_t t_ns);
  void WriteTracker(const RunFrame& f, std::uint64_t t_ns);
  void WriteGroundTruth(const RunFrame& f, std::uint64_t t_ns);

  Writer writer_;
  RunInfo info_;
  std::map<std::string, std::uint16_t> schemas_;
  std::map<std::string, std::uint16_t> channels_;
  std::unique_ptr<EngagementTracker> engagement_;
  std::int64_t frames_ = 0;
  std::uint64_t last_t_ns_ = 0;
};

/// The JSON schema (jsonschema encoding) of a schema name used in heed's files:
/// "foxglove.CompressedImage", ..., "hri_msgs/EngagementLevel", "heed.HeadStates", ...
/// Throws std::invalid_argument for a name heed does not write.
std::string JsonSchemaFor(const std::string& name);

/// Seconds to MCAP nanoseconds (rounded); throws std::invalid_argument for negative or
/// non-finite times.
std::uint64_t ToNanoseconds(double t_s);

}  // namespace heed::mcap
