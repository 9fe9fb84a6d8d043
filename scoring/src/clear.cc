#include "heed/scoring/clear.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "heed/scoring/assignment.h"
#include "id_index.h"
#include "numeric.h"

namespace heed::scoring {
namespace {

using internal::kEps;
using internal::Ratio;
constexpr double kContinueBonus = 1000.0;  // TrackEval: prefer last frame's pairs

// TrackEval CLEAR._compute_final_fields.
void ComputeFinalFields(ClearResult* r) {
  const double num_gt_ids = r->mt + r->ml + r->pt;
  r->mtr = Ratio(r->mt, num_gt_ids);
  r->mlr = Ratio(r->ml, num_gt_ids);
  r->ptr = Ratio(r->pt, num_gt_ids);
  r->recall = Ratio(r->tp, r->tp + r->fn);
  r->precision = Ratio(r->tp, r->tp + r->fp);
  r->moda = Ratio(r->tp - r->fp, r->tp + r->fn);
  r->mota = Ratio(r->tp - r->fp - r->idsw, r->tp + r->fn);
  r->motp = Ratio(r->motp_sum, r->tp);
  r->smota = Ratio(r->motp_sum - r->fp - r->idsw, r->tp + r->fn);
  r->f1 = Ratio(r->tp, r->tp + 0.5 * r->fn + 0.5 * r->fp);
  r->fp_per_frame = Ratio(r->fp, r->frames);
  const double safe_log_idsw = r->idsw > 0 ? std::log10(r->idsw) : 0.0;
  r->motal = Ratio(r->tp - r->fp - safe_log_idsw, r->tp + r->fn);
}

}  // namespace

void ClearParams::Validate() const {
  if (!(min_similarity >= 0.0 && min_similarity <= 1.0)) {
    throw std::invalid_argument("ClearParams.min_similarity = " + std::to_string(min_similarity) +
                                ", expected a value in [0, 1]");
  }
}

const char* ToString(TrackedStatus status) {
  switch (status) {
    case TrackedStatus::kMostlyTracked:
      return "MT";
    case TrackedStatus::kPartiallyTracked:
      return "PT";
    case TrackedStatus::kMostlyLost:
      return "ML";
  }
  return "?";
}

ClearResult ComputeClear(const SimilaritySequence& sequence, const ClearParams& params,
                         std::vector<FrameMatches>* matches) {
  params.Validate();
  ValidateSimilarity(sequence);
  const internal::IndexedSequence seq = internal::Index(sequence);
  const int num_gt = seq.gt.size();
  const size_t num_frames = sequence.frames.size();
  if (matches != nullptr) matches->assign(num_frames, FrameMatches{});

  std::vector<int> gt_count(num_gt, 0);       // frames present (MT/PT/ML)
  std::vector<int> matched_count(num_gt, 0);  // frames matched
  std::vector<int> frag_count(num_gt, 0);     // times a track (re)started
  std::vector<int> idsw_count(num_gt, 0);
  for (const auto& g : seq.gt_idx) {
    for (int i : g) ++gt_count[i];
  }

  ClearResult r;
  auto fill_per_gt = [&]() {
    r.per_gt.clear();
    for (int g = 0; g < num_gt; ++g) {
      ClearPerGt p;
      p.gt_id = seq.gt.ids[g];
      p.frames = gt_count[g];
      p.matched = matched_count[g];
      p.tracked_ratio = p.frames > 0 ? static_cast<double>(p.matched) / p.frames : 0.0;
      p.status = p.tracked_ratio > 0.8    ? TrackedStatus::kMostlyTracked
                 : p.tracked_ratio >= 0.2 ? TrackedStatus::kPartiallyTracked
                                          : TrackedStatus::kMostlyLost;
      p.idsw = idsw_count[g];
      p.frag = std::max(0, frag_count[g] - 1);
      r.per_gt.push_back(p);
    }
  };

  // TrackEval returns early, without the derived fields, if either side is empty throughout.
  if (seq.num_tracker_dets == 0) {
    r.fn = seq.num_gt_dets;
    r.ml = num_gt;
    r.mlr = 1.0;
    fill_per_gt();
    return r;
  }
  if (seq.num_gt_dets == 0) {
    r.fp = seq.num_tracker_dets;
    r.mlr = 1.0;
    fill_per_gt();
    return r;
  }

  // IDSW compares with the last tracker id each gt had (any number of frames back); matching
  // prefers the tracker id it had in the previous frame that had both gt and tracker output.
  std::vector<int> prev_tracker(num_gt, -1);
  std::vector<int> prev_step_tracker(num_gt, -1);
  for (size_t t = 0; t < num_frames; ++t) {
    const std::vector<int>& g = seq.gt_idx[t];
    const std::vector<int>& k = seq.tracker_idx[t];
    const Eigen::MatrixXd& sim = sequence.frames[t].similarity;
    // Frames with one side empty leave prev_step_tracker untouched (as TrackEval does).
    if (g.empty()) {
      r.fp += static_cast<int>(k.size());
      continue;
    }
    if (k.empty()) {
      r.fn += static_cast<int>(g.size());
      continue;
    }
    Eigen::MatrixXd neg_score(g.size(), k.size());
    for (size_t i = 0; i < g.size(); ++i) {
      for (size_t j = 0; j < k.size(); ++j) {
        const double s = sim(i, j);
        double score = (prev_step_tracker[g[i]] == k[j] ? kContinueBonus : 0.0) + s;
        if (s < params.min_similarity - kEps || s <= kEps) score = 0.0;
        neg_score(i, j) = -score;
      }
    }
    const Assignment a = SolveAssignment(neg_score);

    std::vector<int> matched_rows;
    for (size_t i = 0; i < g.size(); ++i) {
      const int j = a.col_for_row[i];
      if (j >= 0 && -neg_score(i, j) > kEps) matched_rows.push_back(static_cast<int>(i));
    }
    for (int i : matched_rows) {
      const int gi = g[i];
      const int kj = k[a.col_for_row[i]];
      if (prev_tracker[gi] >= 0 && prev_tracker[gi] != kj) {
        ++r.idsw;
        ++idsw_count[gi];
      }
    }
    std::vector<char> was_tracked(num_gt);
    for (int gi = 0; gi < num_gt; ++gi) was_tracked[gi] = prev_step_tracker[gi] >= 0;
    std::fill(prev_step_tracker.begin(), prev_step_tracker.end(), -1);
    for (int i : matched_rows) {
      const int gi = g[i];
      const int kj = k[a.col_for_row[i]];
      ++matched_count[gi];
      prev_tracker[gi] = kj;
      prev_step_tracker[gi] = kj;
      if (!was_tracked[gi]) ++frag_count[gi];
      r.motp_sum += sim(i, a.col_for_row[i]);
      if (matches != nullptr) {
        (*matches)[t].push_back(
            Match{seq.gt.ids[gi], seq.tracker.ids[kj], sim(i, a.col_for_row[i])});
      }
    }
    const int m = static_cast<int>(matched_rows.size());
    r.tp += m;
    r.fn += static_cast<int>(g.size()) - m;
    r.fp += static_cast<int>(k.size()) - m;
  }

  fill_per_gt();
  for (const ClearPerGt& p : r.per_gt) {
    if (p.frames == 0) continue;
    if (p.status == TrackedStatus::kMostlyTracked) ++r.mt;
    if (p.status == TrackedStatus::kPartiallyTracked) ++r.pt;
    r.frag += p.frag;
  }
  r.ml = num_gt - r.mt - r.pt;
  r.frames = static_cast<int>(num_frames);
  ComputeFinalFields(&r);
  return r;
}

}  // namespace heed::scoring
