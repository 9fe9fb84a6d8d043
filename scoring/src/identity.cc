#include "heed/scoring/identity.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "heed/scoring/assignment.h"
#include "id_index.h"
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
  params.Validate();
  ValidateSimilarity(sequence);
  const internal::IndexedSequence seq = internal::Index(sequence);
  const int ng = seq.gt.size();
  const int nk = seq.tracker.size();

  // Frames in which each gt / tracker id is present, and in which each pair could match.
  Eigen::MatrixXd potential = Eigen::MatrixXd::Zero(ng, nk);
  std::vector<double> gt_count(ng, 0.0);
  std::vector<double> tracker_count(nk, 0.0);
  for (size_t t = 0; t < sequence.frames.size(); ++t) {
    const auto& g = seq.gt_idx[t];
    const auto& k = seq.tracker_idx[t];
    const Eigen::MatrixXd& sim = sequence.frames[t].similarity;
    for (size_t i = 0; i < g.size(); ++i) {
      for (size_t j = 0; j < k.size(); ++j) {
        const double s = sim(i, j);
        if (s >= params.min_similarity && s > 0.0) potential(g[i], k[j]) += 1.0;
      }
    }
    for (int i : g) gt_count[i] += 1.0;
    for (int j : k) tracker_count[j] += 1.0;
  }

  IdentityResult r;
  auto init_per_gt = [&]() {
    for (int i = 0; i < ng; ++i) {
      IdentityPerGt p;
      p.gt_id = seq.gt.ids[i];
      p.frames = static_cast<int>(gt_count[i]);
      r.per_gt.push_back(p);
    }
  };
  // TrackEval returns early if either side is empty throughout.
  if (seq.num_tracker_dets == 0) {
    r.idfn = seq.num_gt_dets;
    init_per_gt();
    return r;
  }
  if (seq.num_gt_dets == 0) {
    r.idfp = seq.num_tracker_dets;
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
      r.per_gt[i].tracker_id = seq.tracker.ids[j];
      r.per_gt[i].idtp = static_cast<int>(potential(i, j));
    }
  }
  return r;
}

}  // namespace heed::scoring
