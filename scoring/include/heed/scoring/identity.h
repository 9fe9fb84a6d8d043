#pragma once
// Identity metrics (IDF1, IDP, IDR) with TrackEval's definitions (trackeval/metrics/identity.py):
// one global min-cost assignment of ground-truth ids to tracker ids over the whole sequence.

#include <cstddef>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "heed/scoring/sequence.h"

namespace heed::scoring {

struct IdentityParams {
  /// A pair counts as a potential match in a frame if similarity >= min_similarity and
  /// similarity > 0. 0.5 is TrackEval's IoU threshold; 0 for the 3D variant. Range [0, 1].
  double min_similarity = 0.5;
  void Validate() const;
};

struct IdentityPerGt {
  int gt_id = 0;
  int frames = 0;                 ///< frames the id is present in
  std::optional<int> tracker_id;  ///< the tracker id the global assignment gave it
  int idtp = 0;                   ///< frames it matches that tracker id
};

struct IdentityResult {
  int idtp = 0;
  int idfn = 0;
  int idfp = 0;
  double idf1 = 0.0;                  ///< IDTP / max(1, IDTP + IDFP/2 + IDFN/2)
  double idp = 0.0;                   ///< IDTP / max(1, IDTP + IDFP)
  double idr = 0.0;                   ///< IDTP / max(1, IDTP + IDFN)
  std::vector<IdentityPerGt> per_gt;  ///< sorted by gt_id
};

/// Throws std::invalid_argument on invalid params or input (see ValidateSimilarity).
IdentityResult ComputeIdentity(const SimilaritySequence& sequence,
                               const IdentityParams& params = {});

/// The identity metrics reduced frame by frame (ComputeIdentity is this over a sequence): the
/// counts per id and per id pair that could match; the global assignment is made by Result.
class IdentityStream {
 public:
  explicit IdentityStream(const IdentityParams& params = {});
  void Add(const SimilarityFrame& frame);  ///< validated as ValidateSimilarity does
  IdentityResult Result() const;
  /// Elements held: ids and id pairs (for tests).
  std::size_t retained() const {
    return gt_count_.size() + tracker_count_.size() + potential_.size();
  }

 private:
  IdentityParams params_;
  std::size_t frames_ = 0;
  int gt_dets_ = 0, tracker_dets_ = 0;
  std::map<int, double> gt_count_, tracker_count_;
  std::map<std::pair<int, int>, double> potential_;  ///< (gt id, tracker id) -> frames
};

}  // namespace heed::scoring
