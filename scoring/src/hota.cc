#include "heed/scoring/hota.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "heed/scoring/assignment.h"
#include "heed/scoring/spill.h"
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
  HotaStream stream;
  for (const SimilarityFrame& f : sequence.frames) stream.Add(f);
  return stream.Result();
}

// The second pass's input: per frame the id counts, the ids and the similarities (column-major,
// as Eigen holds them), in a file or in memory.
struct HotaStream::Spill {
  std::string path;  ///< empty: in memory
  std::fstream file;
  std::stringstream memory;
  std::iostream& io() { return path.empty() ? static_cast<std::iostream&>(memory) : file; }
  void Fail(const char* what) const {
    throw std::runtime_error(path + ": " + what + " (HOTA's spill file)");
  }
  void Write(const void* data, std::size_t bytes) {
    if (bytes == 0) return;  // an empty frame's ids or similarities: no data pointer
    io().write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
    if (!io()) Fail("cannot write");
  }
  void Read(void* data, std::size_t bytes) {
    if (bytes == 0) return;
    io().read(static_cast<char*>(data), static_cast<std::streamsize>(bytes));
    if (!io()) Fail("cannot read back");
  }
  void Remove() {
    if (path.empty()) return;
    if (file.is_open()) file.close();
    RemoveSpillFile(path);
  }
};

HotaStream::HotaStream(std::string spill_path) : spill_(std::make_unique<Spill>()) {
  spill_->path = std::move(spill_path);
  if (!spill_->path.empty()) {
    spill_->file.open(spill_->path,
                      std::ios::binary | std::ios::in | std::ios::out | std::ios::trunc);
    if (!spill_->file) spill_->Fail("cannot create");
  }
}

HotaStream::~HotaStream() { spill_->Remove(); }

void HotaStream::Add(const SimilarityFrame& frame) {
  ValidateSimilarityFrame(frame, frames_);
  ++frames_;
  const auto& g = frame.gt_ids;
  const auto& k = frame.tracker_ids;
  gt_dets_ += static_cast<int>(g.size());
  tracker_dets_ += static_cast<int>(k.size());
  // Pass 1: per id pair, the sum over frames of a per-frame normalised similarity (no pair
  // when either side is empty; Eigen's row or column sums of an empty matrix would offset a
  // null pointer).
  const Eigen::MatrixXd& sim = frame.similarity;
  if (!g.empty() && !k.empty()) {
    const Eigen::VectorXd row_sum = sim.rowwise().sum();
    const Eigen::RowVectorXd col_sum = sim.colwise().sum();
    for (size_t i = 0; i < g.size(); ++i) {
      for (size_t j = 0; j < k.size(); ++j) {
        const double denom = col_sum(j) + row_sum(i) - sim(i, j);
        double& p = potential_[{g[i], k[j]}];
        if (denom > kEps) p += sim(i, j) / denom;
      }
    }
  }
  for (int id : g) gt_count_[id] += 1.0;
  for (int id : k) tracker_count_[id] += 1.0;
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(g.size()),
                                  static_cast<std::uint32_t>(k.size())};
  spill_->Write(sizes, sizeof sizes);
  static_assert(sizeof(int) == 4, "the spill writes ids as 4 bytes");
  spill_->Write(g.data(), g.size() * sizeof(int));
  spill_->Write(k.data(), k.size() * sizeof(int));
  spill_->Write(sim.data(), static_cast<std::size_t>(sim.size()) * sizeof(double));
}

HotaResult HotaStream::Result() {
  HotaResult r;
  Resize(&r);
  // TrackEval returns early (LocA = 1) if either side is empty throughout.
  if (tracker_dets_ == 0 || gt_dets_ == 0) {
    for (int a = 0; a < kNumAlphas; ++a) {
      r.fn[a] = tracker_dets_ == 0 ? gt_dets_ : 0;
      r.fp[a] = tracker_dets_ == 0 ? 0 : tracker_dets_;
      r.loc_a[a] = 1.0;
    }
    ComputeMeans(&r);
    spill_->Remove();
    return r;
  }
  // Ids in sorted order, as TrackEval's preprocessing indexes them.
  std::map<int, int> gt_index, tracker_index;
  Eigen::VectorXd gt_count(static_cast<Eigen::Index>(gt_count_.size()));
  Eigen::VectorXd tracker_count(static_cast<Eigen::Index>(tracker_count_.size()));
  for (const auto& [id, c] : gt_count_) {
    const int i = static_cast<int>(gt_index.size());
    gt_index[id] = i;
    gt_count(i) = c;
  }
  for (const auto& [id, c] : tracker_count_) {
    const int j = static_cast<int>(tracker_index.size());
    tracker_index[id] = j;
    tracker_count(j) = c;
  }
  const int ng = static_cast<int>(gt_index.size());
  const int nk = static_cast<int>(tracker_index.size());
  Eigen::MatrixXd potential = Eigen::MatrixXd::Zero(ng, nk);
  for (const auto& [pair, p] : potential_) {
    potential(gt_index.at(pair.first), tracker_index.at(pair.second)) = p;
  }
  // Global alignment score: a Jaccard index of each id pair over the sequence.
  Eigen::MatrixXd alignment(ng, nk);
  for (int i = 0; i < ng; ++i) {
    for (int j = 0; j < nk; ++j) {
      alignment(i, j) = potential(i, j) / (gt_count(i) + tracker_count(j) - potential(i, j));
    }
  }

  // Pass 2: per frame, match on alignment * similarity; count per alpha.
  std::iostream& io = spill_->io();
  io.flush();
  if (!io) spill_->Fail("cannot write");
  io.seekg(0);
  std::vector<Eigen::MatrixXd> matches_count(kNumAlphas, Eigen::MatrixXd::Zero(ng, nk));
  std::vector<double> loc_sum(kNumAlphas, 0.0);
  std::vector<int> g, k;
  Eigen::MatrixXd sim;
  for (size_t t = 0; t < frames_; ++t) {
    std::uint32_t sizes[2];
    spill_->Read(sizes, sizeof sizes);
    std::vector<int> g_ids(sizes[0]), k_ids(sizes[1]);
    spill_->Read(g_ids.data(), g_ids.size() * sizeof(int));
    spill_->Read(k_ids.data(), k_ids.size() * sizeof(int));
    sim.resize(sizes[0], sizes[1]);
    spill_->Read(sim.data(), static_cast<std::size_t>(sim.size()) * sizeof(double));
    if (g_ids.empty() || k_ids.empty()) {
      for (int a = 0; a < kNumAlphas; ++a) {
        r.fp[a] += static_cast<int>(k_ids.size());
        r.fn[a] += static_cast<int>(g_ids.size());
      }
      continue;
    }
    g.resize(g_ids.size());
    k.resize(k_ids.size());
    for (size_t i = 0; i < g.size(); ++i) g[i] = gt_index.at(g_ids[i]);
    for (size_t j = 0; j < k.size(); ++j) k[j] = tracker_index.at(k_ids[j]);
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
  spill_->Remove();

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
