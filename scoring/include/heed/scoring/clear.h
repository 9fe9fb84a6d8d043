#pragma once
// CLEAR MOT metrics with TrackEval's definitions (trackeval/metrics/clear.py): per frame a
// Hungarian matching that first keeps last frame's pairs (a bonus of 1000 per continuing pair),
// then maximises similarity; a pair counts only if its similarity reaches the threshold.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "heed/scoring/sequence.h"

namespace heed::scoring {

struct ClearParams {
  /// A pair can match if similarity >= min_similarity (less float eps) and similarity > eps.
  /// 0.5 is TrackEval's IoU threshold. 0 admits any pair with positive similarity (the 3D
  /// variant: distance below its threshold). Range [0, 1].
  double min_similarity = 0.5;
  void Validate() const;
};

/// Mostly tracked (> 80% of its frames matched), partially tracked (>= 20%), mostly lost.
enum class TrackedStatus { kMostlyTracked, kPartiallyTracked, kMostlyLost };
const char* ToString(TrackedStatus status);

/// CLEAR counts for one ground-truth id.
struct ClearPerGt {
  int gt_id = 0;
  int frames = 0;              ///< frames the id is present in
  int matched = 0;             ///< frames it was matched
  double tracked_ratio = 0.0;  ///< matched / frames
  TrackedStatus status = TrackedStatus::kMostlyLost;
  int idsw = 0;  ///< its identity switches
  int frag = 0;  ///< its fragmentations (times tracking resumed after a gap)
};

/// Field names follow TrackEval (CLR_TP -> tp, CLR_Re -> recall, ...).
struct ClearResult {
  int tp = 0;
  int fn = 0;
  int fp = 0;
  int idsw = 0;
  int mt = 0;
  int pt = 0;
  int ml = 0;
  int frag = 0;
  int frames = 0;     ///< TrackEval's CLR_Frames: 0 when gt or tracker output is empty throughout
  double mota = 0.0;  ///< (TP - FP - IDSW) / max(1, TP + FN)
  double motp = 0.0;  ///< mean similarity of matched pairs
  double moda = 0.0;  ///< (TP - FP) / max(1, TP + FN)
  double recall = 0.0;
  double precision = 0.0;
  double mtr = 0.0;
  double ptr = 0.0;
  double mlr = 0.0;
  double smota = 0.0;  ///< (MOTP_sum - FP - IDSW) / max(1, TP + FN)
  double f1 = 0.0;     ///< TP / max(1, TP + FN/2 + FP/2)
  double fp_per_frame = 0.0;
  double motal = 0.0;  ///< MOTA with log10(IDSW)
  double motp_sum = 0.0;
  std::vector<ClearPerGt> per_gt;  ///< sorted by gt_id
};

/// CLEAR MOT of one sequence. If `matches` is given it receives each frame's matched pairs
/// (one FrameMatches per frame), e.g. to map the tracker's attended head to a person.
/// Throws std::invalid_argument on invalid params or input (see ValidateSimilarity).
ClearResult ComputeClear(const SimilaritySequence& sequence, const ClearParams& params = {},
                         std::vector<FrameMatches>* matches = nullptr);

/// CLEAR MOT reduced frame by frame as the frames arrive (ComputeClear is this over a
/// sequence): what it keeps is per ground-truth id (its counts, its last and its previous
/// frame's tracker id), not per frame.
class ClearStream {
 public:
  /// Throws std::invalid_argument on invalid params.
  explicit ClearStream(const ClearParams& params = {});
  /// The next frame (validated as ValidateSimilarity does); returns its matched pairs.
  FrameMatches Add(const SimilarityFrame& frame);
  /// The metrics of the frames added so far.
  ClearResult Result() const;
  std::size_t frames() const { return frames_; }
  /// Elements held: ground-truth ids (for tests: bounded by the ids, not the frames).
  std::size_t retained() const { return gt_.size(); }

 private:
  struct Gt {
    int frames = 0, matched = 0, starts = 0, idsw = 0;
    std::optional<int> last_tracker;  ///< any number of frames back
    std::optional<int> step_tracker;  ///< in the previous frame with both sides present
  };
  ClearParams params_;
  std::map<int, Gt> gt_;  // by id: per_gt comes out sorted
  std::size_t frames_ = 0;
  int gt_dets_ = 0, tracker_dets_ = 0;
  int tp_ = 0, fn_ = 0, fp_ = 0, idsw_ = 0;
  double motp_sum_ = 0.0;
};

}  // namespace heed::scoring
