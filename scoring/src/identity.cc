#include "heed/scoring/identity.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "heed/scoring/assignment.h"
#include "numeric.h"

namespace heed::scoring {
namespace {

constexpr double kForbidden = 1e10;  // TrackEval's cost for impossible pairings

using internal::Ratio;

}  // namespace

void IdentityParams::Validate() const {
  if (!(min_similarity >= 0.0 && min_similarity <= 1.0)) {
    throw std::invalid_argument("IdentityParams.min_similarity = " +
                                std::to_string(min_similarity) + ", expected a value in [0, 1]");
  }
}

IdentityResult ComputeIdentity(const SimilaritySequence& sequence, const IdentityParams& params) {
  IdentityStream stream(params);
  ValidateSimilarity(sequence);
  for (const SimilarityFrame& f : sequence.frames) stream.Add(f);
  return stream.Result();
}

IdentityStream::IdentityStream(const IdentityParams& params) : params_(params) {
  params_.Validate();
}

void IdentityStream::Add(const SimilarityFrame& frame) {
  ValidateSimilarityFrame(frame, frames_);
  ++frames_;
  // Frames in which each gt / tracker id is present, and in which each pair could match.
  const Eigen::MatrixXd& sim = frame.similarity;
  for (size_t i = 0; i < frame.gt_ids.size(); ++i) {
    for (size_t j = 0; j < frame.tracker_ids.size(); ++j) {
      const double s = sim(i, j);
      if (s >= params_.min_similarity && s > 0.0) {
        potential_[{frame.gt_ids[i], frame.tracker_ids[j]}] += 1.0;
      }
    }
  }
  for (int id : frame.gt_ids) gt_count_[id] += 1.0;
  for (int id : frame.tracker_ids) tracker_count_[id] += 1.0;
  gt_dets_ += static_cast<int>(frame.gt_ids.size());
  tracker_dets_ += static_cast<int>(frame.tracker_ids.size());
}

IdentityResult IdentityStream::Result() const {
  // Ids in sorted order, as TrackEval's preprocessing indexes them.
  std::vector<int> gt_ids, tracker_ids;
  std::vector<double> gt_count, tracker_count;
  std::map<int, int> tracker_index;
  for (const auto& [id, c] : gt_count_) {
    gt_ids.push_back(id);
    gt_count.push_back(c);
  }
  for (const auto& [id, c] : tracker_count_) {
    tracker_index[id] = static_cast<int>(tracker_ids.size());
    tracker_ids.push_back(id);
    tracker_count.push_back(c);
  }
  const int ng = static_cast<int>(gt_ids.size());
  const int nk = static_cast<int>(tracker_ids.size());
  Eigen::MatrixXd potential = Eigen::MatrixXd::Zero(ng, nk);
  {
    int i = -1, last_gt = 0;
    for (const auto& [pair, c] : potential_) {
      if (i < 0 || pair.first != last_gt) {
        i = static_cast<int>(std::lower_bound(gt_ids.begin(), gt_ids.end(), pair.first) -
                             gt_ids.begin());
        last_gt = pair.first;
      }
      potential(i, tracker_index.at(pair.second)) = c;
    }
  }

  IdentityResult r;
  auto init_per_gt = [&]() {
    for (int i = 0; i < ng; ++i) {
      IdentityPerGt p;
      p.gt_id = gt_ids[i];
      p.frames = static_cast<int>(gt_count[i]);
      r.per_gt.push_back(p);
    }
  };
  // TrackEval returns early if either side is empty throughout.
  if (tracker_dets_ == 0) {
    r.idfn = gt_dets_;
    init_per_gt();
    return r;
  }
  if (gt_dets_ == 0) {
    r.idfp = tracker_dets_;
    init_per_gt();
    return r;
  }

  // (ng + nk) square cost: gt rows x tracker columns, plus a dummy column per gt (gt left
  // unassigned: all its detections are IDFN) and a dummy row per tracker id (all IDFP).
  const int n = ng + nk;
  Eigen::MatrixXd fn = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd fp = Eigen::MatrixXd::Zero(n, n);
  fp.block(ng, 0, nk, nk).setConstant(kForbidden);
  fn.block(0, nk, ng, ng).setConstant(kForbidden);
  for (int i = 0; i < ng; ++i) {
    fn.block(i, 0, 1, nk).setConstant(gt_count[i]);
    fn(i, nk + i) = gt_count[i];
  }
  for (int j = 0; j < nk; ++j) {
    fp.block(0, j, ng, 1).setConstant(tracker_count[j]);
    fp(ng + j, j) = tracker_count[j];
  }
  fn.block(0, 0, ng, nk) -= potential;
  fp.block(0, 0, ng, nk) -= potential;
  const Assignment a = SolveAssignment(fn + fp);

  double idfn = 0.0;
  double idfp = 0.0;
  double total_gt = 0.0;
  for (int i = 0; i < n; ++i) {
    const int j = a.col_for_row[i];
    idfn += fn(i, j);
    idfp += fp(i, j);
  }
  for (double c : gt_count) total_gt += c;
  r.idfn = static_cast<int>(idfn);
  r.idfp = static_cast<int>(idfp);
  r.idtp = static_cast<int>(total_gt - r.idfn);
  r.idr = Ratio(r.idtp, r.idtp + r.idfn);
  r.idp = Ratio(r.idtp, r.idtp + r.idfp);
  r.idf1 = Ratio(r.idtp, r.idtp + 0.5 * r.idfp + 0.5 * r.idfn);

  init_per_gt();
  for (int i = 0; i < ng; ++i) {
    const int j = a.col_for_row[i];
    // A pairing without a single common frame scores as if both were unassigned: report none.
    if (j < nk && potential(i, j) > 0.0) {
      r.per_gt[i].tracker_id = tracker_ids[j];
      r.per_gt[i].idtp = static_cast<int>(potential(i, j));
    }
  }
  return r;
}

}  // namespace heed::scoring
