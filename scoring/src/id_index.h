#pragma once
// Internal: maps the ids of a sequence to contiguous indices in sorted order, as TrackEval's
// preprocessing does before it evaluates.

#include <algorithm>
#include <map>
#include <vector>

#include "heed/scoring/sequence.h"

namespace heed::scoring::internal {

struct IdIndex {
  std::vector<int> ids;      ///< sorted unique ids; index -> id
  std::map<int, int> index;  ///< id -> index
  int size() const { return static_cast<int>(ids.size()); }
};

/// Sequence frames with ids replaced by indices.
struct IndexedSequence {
  IdIndex gt;
  IdIndex tracker;
  std::vector<std::vector<int>> gt_idx;       ///< per frame
  std::vector<std::vector<int>> tracker_idx;  ///< per frame
  int num_gt_dets = 0;
  int num_tracker_dets = 0;
};

inline IndexedSequence Index(const SimilaritySequence& sequence) {
  IndexedSequence out;
  for (const SimilarityFrame& f : sequence.frames) {
    for (int id : f.gt_ids) out.gt.index[id] = 0;
    for (int id : f.tracker_ids) out.tracker.index[id] = 0;
  }
  for (auto* idx : {&out.gt, &out.tracker}) {
    for (auto& [id, i] : idx->index) {
      i = static_cast<int>(idx->ids.size());
      idx->ids.push_back(id);
    }
  }
  for (const SimilarityFrame& f : sequence.frames) {
    std::vector<int> g;
    std::vector<int> k;
    for (int id : f.gt_ids) g.push_back(out.gt.index.at(id));
    for (int id : f.tracker_ids) k.push_back(out.tracker.index.at(id));
    out.num_gt_dets += static_cast<int>(g.size());
    out.num_tracker_dets += static_cast<int>(k.size());
    out.gt_idx.push_back(std::move(g));
    out.tracker_idx.push_back(std::move(k));
  }
  return out;
}

}  // namespace heed::scoring::internal
