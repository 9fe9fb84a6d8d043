#include "heed/scoring/clear.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "heed/scoring/assignment.h"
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
  ClearStream stream(params);
  ValidateSimilarity(sequence);  // every frame before any is scored, as before
  if (matches != nullptr) matches->assign(sequence.frames.size(), FrameMatches{});
  for (size_t t = 0; t < sequence.frames.size(); ++t) {
    FrameMatches m = stream.Add(sequence.frames[t]);
    if (matches != nullptr) (*matches)[t] = std::move(m);
  }
  return stream.Result();
}

ClearStream::ClearStream(const ClearParams& params) : params_(params) { params_.Validate(); }

FrameMatches ClearStream::Add(const SimilarityFrame& frame) {
  ValidateSimilarityFrame(frame, frames_);
  ++frames_;
  const std::vector<int>& g = frame.gt_ids;
  const std::vector<int>& k = frame.tracker_ids;
  gt_dets_ += static_cast<int>(g.size());
  tracker_dets_ += static_cast<int>(k.size());
  std::vector<Gt*> gt(g.size());
  for (size_t i = 0; i < g.size(); ++i) {
    gt[i] = &gt_[g[i]];
    ++gt[i]->frames;
  }
  FrameMatches matches;
  // Frames with one side empty leave the previous frame's pairs untouched (as TrackEval does).
  if (g.empty()) {
    fp_ += static_cast<int>(k.size());
    return matches;
  }
  if (k.empty()) {
    fn_ += static_cast<int>(g.size());
    return matches;
  }
  // IDSW compares with the last tracker id each gt had (any number of frames back); matching
  // prefers the tracker id it had in the previous frame that had both gt and tracker output.
  const Eigen::MatrixXd& sim = frame.similarity;
  Eigen::MatrixXd neg_score(g.size(), k.size());
  for (size_t i = 0; i < g.size(); ++i) {
    for (size_t j = 0; j < k.size(); ++j) {
      const double s = sim(i, j);
      double score = (gt[i]->step_tracker == k[j] ? kContinueBonus : 0.0) + s;
      if (s < params_.min_similarity - kEps || s <= kEps) score = 0.0;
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
    const int kj = k[a.col_for_row[i]];
    if (gt[i]->last_tracker && *gt[i]->last_tracker != kj) {
      ++idsw_;
      ++gt[i]->idsw;
    }
  }
  // Whether each id was matched in the previous such frame, then only this frame's pairs.
  std::vector<char> was_tracked(g.size());
  for (size_t i = 0; i < g.size(); ++i) was_tracked[i] = gt[i]->step_tracker.has_value();
  for (auto& [id, state] : gt_) state.step_tracker.reset();
  for (int i : matched_rows) {
    const int kj = k[a.col_for_row[i]];
    Gt& state = *gt[i];
    ++state.matched;
    state.last_tracker = kj;
    state.step_tracker = kj;
    if (!was_tracked[i]) ++state.starts;
    motp_sum_ += sim(i, a.col_for_row[i]);
    matches.push_back(Match{g[i], kj, sim(i, a.col_for_row[i])});
  }
  const int m = static_cast<int>(matched_rows.size());
  tp_ += m;
  fn_ += static_cast<int>(g.size()) - m;
  fp_ += static_cast<int>(k.size()) - m;
  return matches;
}

ClearResult ClearStream::Result() const {
  ClearResult r;
  for (const auto& [id, state] : gt_) {
    ClearPerGt p;
    p.gt_id = id;
    p.frames = state.frames;
    p.matched = state.matched;
    p.tracked_ratio = p.frames > 0 ? static_cast<double>(p.matched) / p.frames : 0.0;
    p.status = p.tracked_ratio > 0.8    ? TrackedStatus::kMostlyTracked
               : p.tracked_ratio >= 0.2 ? TrackedStatus::kPartiallyTracked
                                        : TrackedStatus::kMostlyLost;
    p.idsw = state.idsw;
    p.frag = std::max(0, state.starts - 1);
    r.per_gt.push_back(p);
  }
  const int num_gt = static_cast<int>(gt_.size());
  // TrackEval returns early, without the derived fields, if either side is empty throughout.
  if (tracker_dets_ == 0) {
    r.fn = gt_dets_;
    r.ml = num_gt;
    r.mlr = 1.0;
    return r;
  }
  if (gt_dets_ == 0) {
    r.fp = tracker_dets_;
    r.mlr = 1.0;
    return r;
  }
  r.tp = tp_;
  r.fn = fn_;
  r.fp = fp_;
  r.idsw = idsw_;
  r.motp_sum = motp_sum_;
  for (const ClearPerGt& p : r.per_gt) {
    if (p.frames == 0) continue;
    if (p.status == TrackedStatus::kMostlyTracked) ++r.mt;
    if (p.status == TrackedStatus::kPartiallyTracked) ++r.pt;
    r.frag += p.frag;
  }
  r.ml = num_gt - r.mt - r.pt;
  r.frames = static_cast<int>(frames_);
  ComputeFinalFields(&r);
  return r;
}

}  // namespace heed::scoring
