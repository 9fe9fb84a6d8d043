#include "heed/scoring/hota.h"

#include <cmath>
#include <numeric>

#include "heed/scoring/assignment.h"
#include "id_index.h"
#include "numeric.h"

namespace heed::scoring {
namespace {

using internal::kEps;
constexpr int kNumAlphas = 19;

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

void Resize(HotaResult* r) {
  r->alphas.resize(kNumAlphas);
  // numpy: np.arange(0.05, 0.99, 0.05) gives start + k * step.
  for (int a = 0; a < kNumAlphas; ++a) r->alphas[a] = 0.05 + a * 0.05;
  for (auto* v : {&r->tp, &r->fn, &r->fp}) v->assign(kNumAlphas, 0);
  for (auto* v : {&r->hota, &r->det_a, &r->ass_a, &r->det_re, &r->det_pr, &r->ass_re, &r->ass_pr,
                  &r->loc_a}) {
    v->assign(kNumAlphas, 0.0);
  }
}

void ComputeMeans(HotaResult* r) {
  r->hota_mean = Mean(r->hota);
  r->det_a_mean = Mean(r->det_a);
  r->ass_a_mean = Mean(r->ass_a);
  r->det_re_mean = Mean(r->det_re);
  r->det_pr_mean = Mean(r->det_pr);
  r->ass_re_mean = Mean(r->ass_re);
  r->ass_pr_mean = Mean(r->ass_pr);
  r->loc_a_mean = Mean(r->loc_a);
  r->hota0 = r->hota[0];
  r->loc_a0 = r->loc_a[0];
}

}  // namespace

HotaResult ComputeHota(const SimilaritySequence& sequence) {
  ValidateSimilarity(sequence);
  const internal::IndexedSequence seq = internal::Index(sequence);
  const int ng = seq.gt.size();
  const int nk = seq.tracker.size();
  HotaResult r;
  Resize(&r);

  // TrackEval returns early (LocA = 1) if either side is empty throughout.
  if (seq.num_tracker_dets == 0 || seq.num_gt_dets == 0) {
    for (int a = 0; a < kNumAlphas; ++a) {
      r.fn[a] = seq.num_tracker_dets == 0 ? seq.num_gt_dets : 0;
      r.fp[a] = seq.num_tracker_dets == 0 ? 0 : seq.num_tracker_dets;
      r.loc_a[a] = 1.0;
    }
    ComputeMeans(&r);
    return r;
  }

  // Pass 1: per id pair, the sum over frames of a per-frame normalised similarity.
  Eigen::MatrixXd potential = Eigen::MatrixXd::Zero(ng, nk);
  Eigen::VectorXd gt_count = Eigen::VectorXd::Zero(ng);
  Eigen::VectorXd tracker_count = Eigen::VectorXd::Zero(nk);
  for (size_t t = 0; t < sequence.frames.size(); ++t) {
    const auto& g = seq.gt_idx[t];
    const auto& k = seq.tracker_idx[t];
    const Eigen::MatrixXd& sim = sequence.frames[t].similarity;
    const Eigen::VectorXd row_sum = sim.rowwise().sum();
    const Eigen::RowVectorXd col_sum = sim.colwise().sum();
    for (size_t i = 0; i < g.size(); ++i) {
      for (size_t j = 0; j < k.size(); ++j) {
        const double denom = col_sum(j) + row_sum(i) - sim(i, j);
        if (denom > kEps) potential(g[i], k[j]) += sim(i, j) / denom;
      }
    }
    for (int i : g) gt_count(i) += 1.0;
    for (int j : k) tracker_count(j) += 1.0;
  }
  // Global alignment score: a Jaccard index of each id pair over the sequence.
  Eigen::MatrixXd alignment(ng, nk);
  for (int i = 0; i < ng; ++i) {
    for (int j = 0; j < nk; ++j) {
      alignment(i, j) = potential(i, j) / (gt_count(i) + tracker_count(j) - potential(i, j));
    }
  }

  // Pass 2: per frame, match on alignment * similarity; count per alpha.
  std::vector<Eigen::MatrixXd> matches_count(kNumAlphas, Eigen::MatrixXd::Zero(ng, nk));
  std::vector<double> loc_sum(kNumAlphas, 0.0);
  for (size_t t = 0; t < sequence.frames.size(); ++t) {
    const auto& g = seq.gt_idx[t];
    const auto& k = seq.tracker_idx[t];
    const Eigen::MatrixXd& sim = sequence.frames[t].similarity;
    if (g.empty() || k.empty()) {
      for (int a = 0; a < kNumAlphas; ++a) {
        r.fp[a] += static_cast<int>(k.size());
        r.fn[a] += static_cast<int>(g.size());
      }
      continue;
    }
    Eigen::MatrixXd neg_score(g.size(), k.size());
    for (size_t i = 0; i < g.size(); ++i) {
      for (size_t j = 0; j < k.size(); ++j) neg_score(i, j) = -alignment(g[i], k[j]) * sim(i, j);
    }
    const Assignment asg = SolveAssignment(neg_score);
    for (int a = 0; a < kNumAlphas; ++a) {
      int num_matches = 0;
      for (size_t i = 0; i < g.size(); ++i) {
        const int j = asg.col_for_row[i];
        if (j < 0 || sim(i, j) < r.alphas[a] - kEps) continue;
        ++num_matches;
        loc_sum[a] += sim(i, j);
        matches_count[a](g[i], k[j]) += 1.0;
      }
      r.tp[a] += num_matches;
      r.fn[a] += static_cast<int>(g.size()) - num_matches;
      r.fp[a] += static_cast<int>(k.size()) - num_matches;
    }
  }

  for (int a = 0; a < kNumAlphas; ++a) {
    const Eigen::MatrixXd& mc = matches_count[a];
    const double tp = std::max(1, r.tp[a]);
    double ass_a = 0.0;
    double ass_re = 0.0;
    double ass_pr = 0.0;
    for (int i = 0; i < ng; ++i) {
      for (int j = 0; j < nk; ++j) {
        const double m = mc(i, j);
        if (m == 0.0) continue;
        ass_a += m * m / std::max(1.0, gt_count(i) + tracker_count(j) - m);
        ass_re += m * m / std::max(1.0, gt_count(i));
        ass_pr += m * m / std::max(1.0, tracker_count(j));
      }
    }
    r.ass_a[a] = ass_a / tp;
    r.ass_re[a] = ass_re / tp;
    r.ass_pr[a] = ass_pr / tp;
    r.loc_a[a] = std::max(1e-10, loc_sum[a]) / std::max(1e-10, static_cast<double>(r.tp[a]));
    r.det_re[a] = static_cast<double>(r.tp[a]) / std::max(1, r.tp[a] + r.fn[a]);
    r.det_pr[a] = static_cast<double>(r.tp[a]) / std::max(1, r.tp[a] + r.fp[a]);
    r.det_a[a] = static_cast<double>(r.tp[a]) / std::max(1, r.tp[a] + r.fn[a] + r.fp[a]);
    r.hota[a] = std::sqrt(r.det_a[a] * r.ass_a[a]);
  }
  ComputeMeans(&r);
  return r;
}

}  // namespace heed::scoring
