#pragma once
// HOTA with TrackEval's definitions (trackeval/metrics/hota.py): per frame a Hungarian matching
// on similarity weighted by the pair's global alignment score, evaluated at localisation
// thresholds alpha = 0.05, 0.10, ..., 0.95; HOTA_alpha = sqrt(DetA_alpha * AssA_alpha).

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "heed/scoring/sequence.h"

namespace heed::scoring {

struct HotaResult {
  std::vector<double> alphas;  ///< 19 thresholds, 0.05 + k * 0.05 as numpy's arange gives them
  // Per alpha (same length as alphas):
  std::vector<int> tp;
  std::vector<int> fn;
  std::vector<int> fp;
  std::vector<double> hota;
  std::vector<double> det_a;
  std::vector<double> ass_a;
  std::vector<double> det_re;
  std::vector<double> det_pr;
  std::vector<double> ass_re;
  std::vector<double> ass_pr;
  std::vector<double> loc_a;
  // Means over alpha (what TrackEval's summary prints as HOTA, DetA, ...):
  double hota_mean = 0.0;
  double det_a_mean = 0.0;
  double ass_a_mean = 0.0;
  double det_re_mean = 0.0;
  double det_pr_mean = 0.0;
  double ass_re_mean = 0.0;
  double ass_pr_mean = 0.0;
  double loc_a_mean = 0.0;
  double hota0 = 0.0;   ///< HOTA(0): HOTA at alpha = 0.05
  double loc_a0 = 0.0;  ///< LocA(0)
};

/// Throws std::invalid_argument on invalid input (see ValidateSimilarity).
HotaResult ComputeHota(const SimilaritySequence& sequence);

/// HOTA from frames as they arrive (ComputeHota is this over a sequence). The first pass
/// (the id pairs' alignment sums) is reduced frame by frame; the second needs the final
/// alignment, so each frame's ids and similarities are kept compactly (4 B an id, 8 B a
/// similarity) in a spill file that Result reads back and removes, or in memory when no path
/// is given.
class HotaStream {
 public:
  /// Throws std::runtime_error naming the spill file if it cannot be created.
  explicit HotaStream(std::string spill_path = "");
  ~HotaStream();
  HotaStream(const HotaStream&) = delete;
  HotaStream& operator=(const HotaStream&) = delete;
  /// Validated as ValidateSimilarity does; throws std::runtime_error naming the spill file when
  /// it cannot be written.
  void Add(const SimilarityFrame& frame);
  /// The metrics of the frames added (once: it consumes the spill, and removes its file).
  HotaResult Result();
  /// Elements held in memory: ids and id pairs (the spill in memory aside; for tests).
  std::size_t retained() const {
    return gt_count_.size() + tracker_count_.size() + potential_.size();
  }

 private:
  struct Spill;
  std::unique_ptr<Spill> spill_;
  std::size_t frames_ = 0;
  int gt_dets_ = 0, tracker_dets_ = 0;
  std::map<int, double> gt_count_, tracker_count_;
  std::map<std::pair<int, int>, double> potential_;  ///< pass 1, (gt id, tracker id)
};

}  // namespace heed::scoring
