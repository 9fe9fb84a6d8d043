#pragma once
// Plain data the metrics read: per-frame head boxes and head centres (ground truth or tracker
// output), and the per-frame similarity matrices every tracking metric works on. Nothing here
// knows the simulator or the tracker; the runner fills these structs.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace heed::scoring {

/// An axis-aligned box in the left image, MOTChallenge layout (left, top, width, height), pixels.
struct Box2d {
  double left_px = 0.0;
  double top_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;
};

/// Intersection over union as TrackEval computes it: corners (left, top) and
/// (left + width, top + height), continuous coordinates; 0 if either box has no area.
double BoxIou(const Box2d& a, const Box2d& b);

/// One head in one frame, as ground truth knows it or as a tracker reports it.
struct HeadObservation {
  int id = 0;    ///< person id (ground truth) or head-state id (tracker); unique within a frame
  Box2d box_px;  ///< the head box in the left image (2D metrics)
  /// Head centre in a fixed frame W shared by ground truth and tracker output (3D metrics); the
  /// runner converts both to the same frame (e.g. world, or the fixed pan/tilt base P).
  Eigen::Vector3d p_WoH_W_mm = Eigen::Vector3d::Zero();
  double confidence = 1.0;  ///< the MOTChallenge conf column; the metrics ignore it
};

/// A sequence: frames[t] holds the heads of frame t (MOTChallenge frame t + 1), in any order.
struct HeadSequence {
  std::vector<std::vector<HeadObservation>> frames;
};

/// The input of every tracking metric for one frame: ids present and their similarities.
struct SimilarityFrame {
  std::vector<int> gt_ids;       ///< unique within the frame
  std::vector<int> tracker_ids;  ///< unique within the frame
  Eigen::MatrixXd similarity;    ///< gt_ids.size() x tracker_ids.size(), values in [0, 1]
};

struct SimilaritySequence {
  std::vector<SimilarityFrame> frames;
};

/// Throws std::invalid_argument naming the frame (1-based) if ids repeat within a frame, the
/// matrix shape does not match the ids, or a similarity is outside [0, 1] or not finite.
void ValidateSimilarity(const SimilaritySequence& sequence);
/// The same checks on one frame, `frame` its index from 0 (named 1-based in the message).
void ValidateSimilarityFrame(const SimilarityFrame& frame, std::size_t index);

/// Per frame, IoU of every ground-truth box with every tracker box. Throws std::invalid_argument
/// if the sequences differ in length, a frame repeats an id, or a box is not finite or has a
/// negative size.
SimilaritySequence BoxIouSimilarity(const HeadSequence& gt, const HeadSequence& tracker);

/// Per frame, max(0, 1 - d / threshold_mm) with d the distance between head centres in mm.
/// Same checks as BoxIouSimilarity; threshold_mm must be > 0.
SimilaritySequence CentreDistanceSimilarity(const HeadSequence& gt, const HeadSequence& tracker,
                                            double threshold_mm);

/// One frame of BoxIouSimilarity (frame `index` from 0, for the messages): what a streaming
/// scorer computes as each frame arrives, the same arithmetic.
SimilarityFrame BoxIouSimilarityFrame(const std::vector<HeadObservation>& gt,
                                      const std::vector<HeadObservation>& tracker,
                                      std::size_t index);
/// One frame of CentreDistanceSimilarity.
SimilarityFrame CentreDistanceSimilarityFrame(const std::vector<HeadObservation>& gt,
                                              const std::vector<HeadObservation>& tracker,
                                              double threshold_mm, std::size_t index);

/// One ground-truth / tracker pair the CLEAR matching made in a frame.
struct Match {
  int gt_id = 0;
  int tracker_id = 0;
  double similarity = 0.0;
};
using FrameMatches = std::vector<Match>;  ///< in the order of the frame's gt_ids

}  // namespace heed::scoring
