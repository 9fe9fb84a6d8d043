#include "heed/scoring/sequence.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "numeric.h"

namespace heed::scoring {
namespace {

using internal::kEps;

void CheckUniqueIds(const std::vector<int>& ids, const char* what, size_t frame) {
  std::set<int> seen;
  for (int id : ids) {
    if (!seen.insert(id).second) {
      throw std::invalid_argument(std::string(what) + " has id " + std::to_string(id) +
                                  " more than once in frame " + std::to_string(frame + 1));
    }
  }
}

std::vector<int> IdsOf(const std::vector<HeadObservation>& heads, const char* what, size_t frame) {
  std::vector<int> ids;
  ids.reserve(heads.size());
  for (const HeadObservation& h : heads) ids.push_back(h.id);
  CheckUniqueIds(ids, what, frame);
  return ids;
}

void CheckBox(const HeadObservation& h, const char* what, size_t frame) {
  const Box2d& b = h.box_px;
  const bool finite = std::isfinite(b.left_px) && std::isfinite(b.top_px) &&
                      std::isfinite(b.width_px) && std::isfinite(b.height_px);
  if (!finite || b.width_px < 0.0 || b.height_px < 0.0) {
    throw std::invalid_argument(std::string(what) + " frame " + std::to_string(frame + 1) + " id " +
                                std::to_string(h.id) +
                                ": box must be finite with width_px, height_px >= 0");
  }
}

void CheckPosition(const HeadObservation& h, const char* what, size_t frame) {
  if (!h.p_WoH_W_mm.allFinite()) {
    throw std::invalid_argument(std::string(what) + " frame " + std::to_string(frame + 1) + " id " +
                                std::to_string(h.id) + ": p_WoH_W_mm is not finite");
  }
}

void CheckLengths(const HeadSequence& gt, const HeadSequence& tracker) {
  if (gt.frames.size() != tracker.frames.size()) {
    throw std::invalid_argument("ground truth has " + std::to_string(gt.frames.size()) +
                                " frames but the tracker output has " +
                                std::to_string(tracker.frames.size()));
  }
}

}  // namespace

double BoxIou(const Box2d& a, const Box2d& b) {
  // TrackEval _calculate_box_ious: zero-area boxes and empty unions give 0.
  const double ax1 = a.left_px + a.width_px;
  const double ay1 = a.top_px + a.height_px;
  const double bx1 = b.left_px + b.width_px;
  const double by1 = b.top_px + b.height_px;
  const double iw = std::max(std::min(ax1, bx1) - std::max(a.left_px, b.left_px), 0.0);
  const double ih = std::max(std::min(ay1, by1) - std::max(a.top_px, b.top_px), 0.0);
  const double intersection = iw * ih;
  const double area_a = (ax1 - a.left_px) * (ay1 - a.top_px);
  const double area_b = (bx1 - b.left_px) * (by1 - b.top_px);
  const double union_area = area_a + area_b - intersection;
  if (area_a <= kEps || area_b <= kEps || union_area <= kEps) return 0.0;
  return intersection / union_area;
}

void ValidateSimilarityFrame(const SimilarityFrame& f, std::size_t t) {
  CheckUniqueIds(f.gt_ids, "ground truth", t);
  CheckUniqueIds(f.tracker_ids, "tracker output", t);
  if (f.similarity.rows() != static_cast<Eigen::Index>(f.gt_ids.size()) ||
      f.similarity.cols() != static_cast<Eigen::Index>(f.tracker_ids.size())) {
    throw std::invalid_argument("frame " + std::to_string(t + 1) + ": similarity is " +
                                std::to_string(f.similarity.rows()) + "x" +
                                std::to_string(f.similarity.cols()) + ", expected " +
                                std::to_string(f.gt_ids.size()) + "x" +
                                std::to_string(f.tracker_ids.size()) + " (gt ids x tracker ids)");
  }
  for (Eigen::Index i = 0; i < f.similarity.rows(); ++i) {
    for (Eigen::Index j = 0; j < f.similarity.cols(); ++j) {
      const double s = f.similarity(i, j);
      if (!(s >= 0.0 && s <= 1.0)) {
        throw std::invalid_argument("frame " + std::to_string(t + 1) + ": similarity(" +
                                    std::to_string(i) + ", " + std::to_string(j) +
                                    ") = " + std::to_string(s) + ", expected a value in [0, 1]");
      }
    }
  }
}

void ValidateSimilarity(const SimilaritySequence& sequence) {
  for (size_t t = 0; t < sequence.frames.size(); ++t)
    ValidateSimilarityFrame(sequence.frames[t], t);
}

namespace {

// One frame's similarity matrix: `check(head, side, t)` validates each observation and
// `similarity(gt_head, tracker_head)` scores a pair.
template <typename Check, typename Similarity>
SimilarityFrame PairwiseFrame(const std::vector<HeadObservation>& g,
                              const std::vector<HeadObservation>& k, size_t t, Check check,
                              Similarity similarity) {
  SimilarityFrame f;
  f.gt_ids = IdsOf(g, "ground truth", t);
  f.tracker_ids = IdsOf(k, "tracker output", t);
  for (const auto& h : g) check(h, "ground truth", t);
  for (const auto& h : k) check(h, "tracker output", t);
  f.similarity.resize(static_cast<Eigen::Index>(g.size()), static_cast<Eigen::Index>(k.size()));
  for (size_t i = 0; i < g.size(); ++i) {
    for (size_t j = 0; j < k.size(); ++j) f.similarity(i, j) = similarity(g[i], k[j]);
  }
  return f;
}

// Every frame's.
template <typename Check, typename Similarity>
SimilaritySequence PairwiseSimilarity(const HeadSequence& gt, const HeadSequence& tracker,
                                      Check check, Similarity similarity) {
  CheckLengths(gt, tracker);
  SimilaritySequence out;
  out.frames.resize(gt.frames.size());
  for (size_t t = 0; t < gt.frames.size(); ++t) {
    out.frames[t] = PairwiseFrame(gt.frames[t], tracker.frames[t], t, check, similarity);
  }
  return out;
}

double IouOf(const HeadObservation& a, const HeadObservation& b) {
  return BoxIou(a.box_px, b.box_px);
}

void CheckThreshold(double threshold_mm) {
  if (!(threshold_mm > 0.0) || !std::isfinite(threshold_mm)) {
    throw std::invalid_argument("CentreDistanceSimilarity: threshold_mm = " +
                                std::to_string(threshold_mm) + ", expected a finite value > 0");
  }
}

struct CentreSimilarity {
  double threshold_mm;
  double operator()(const HeadObservation& a, const HeadObservation& b) const {
    const double d_mm = (a.p_WoH_W_mm - b.p_WoH_W_mm).norm();
    return std::max(0.0, 1.0 - d_mm / threshold_mm);
  }
};

}  // namespace

SimilaritySequence BoxIouSimilarity(const HeadSequence& gt, const HeadSequence& tracker) {
  return PairwiseSimilarity(gt, tracker, CheckBox, IouOf);
}

SimilaritySequence CentreDistanceSimilarity(const HeadSequence& gt, const HeadSequence& tracker,
                                            double threshold_mm) {
  CheckThreshold(threshold_mm);
  return PairwiseSimilarity(gt, tracker, CheckPosition, CentreSimilarity{threshold_mm});
}

SimilarityFrame BoxIouSimilarityFrame(const std::vector<HeadObservation>& gt,
                                      const std::vector<HeadObservation>& tracker, size_t index) {
  return PairwiseFrame(gt, tracker, index, CheckBox, IouOf);
}

SimilarityFrame CentreDistanceSimilarityFrame(const std::vector<HeadObservation>& gt,
                                              const std::vector<HeadObservation>& tracker,
                                              double threshold_mm, size_t index) {
  CheckThreshold(threshold_mm);
  return PairwiseFrame(gt, tracker, index, CheckPosition, CentreSimilarity{threshold_mm});
}

}  // namespace heed::scoring
