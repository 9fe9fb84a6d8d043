#pragma once
// HOTA with TrackEval's definitions (trackeval/metrics/hota.py): per frame a Hungarian matching
// on similarity weighted by the pair's global alignment score, evaluated at localisation
// thresholds alpha = 0.05, 0.10, ..., 0.95; HOTA_alpha = sqrt(DetA_alpha * AssA_alpha).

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

}  // namespace heed::scoring
