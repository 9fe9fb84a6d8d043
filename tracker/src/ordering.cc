// The controlling order (seed 2.2.4).
#include "heed/tracker/ordering.h"

#include <cmath>

namespace heed {

bool Greater(const HeadState& a, const HeadState& b, const TrackerParams& p) {
  const bool a_face = a.since_face_s < p.gamma_face_s;
  const bool b_face = b.since_face_s < p.gamma_face_s;
  // Only one has seen a face within gamma_face: that one is greater.
  if (a_face != b_face) return a_face;
  if (a_face && b_face) {
    if (std::abs(a.since_face_s - b.since_face_s) > p.beta_face_s)
      return a.since_face_s < b.since_face_s;
  }
  if (std::abs(a.T_mm.z() - b.T_mm.z()) > p.beta_z_mm) return a.T_mm.z() <= b.T_mm.z();
  const double va = a.V_mm_s.norm(), vb = b.V_mm_s.norm();
  if (std::abs(va - vb) > p.beta_v_mm_s) return va < vb;
  if (a.since_motion_s < p.gamma_motion_s && b.since_motion_s < p.gamma_motion_s) {
    if (std::abs(a.since_motion_s - b.since_motion_s) > p.beta_motion_s)
      return a.since_motion_s < b.since_motion_s;
  }
  return a.age_s > b.age_s;
}

std::vector<HeadState> MergeClose(const std::vector<HeadState>& heads,
                                  const std::vector<int>& order, const TrackerParams& p) {
  const auto person = [&](const HeadState& h) {
    return h.since_face_s < p.gamma_face_s || ShownAboveBody(h, p);
  };
  std::vector<HeadState> merged;
  for (int i : order) {
    bool close = false;
    for (HeadState& k : merged) {
      if (!((k.T_mm - heads[i].T_mm).norm() < p.merge_distance_mm)) continue;
      if (!close && p.merge_keeps_person && person(heads[i]) && !person(k)) k = heads[i];
      close = true;
    }
    if (!close) merged.push_back(heads[i]);
  }
  return merged;
}

std::vector<int> OrderHeads(const std::vector<HeadState>& heads, const TrackerParams& params) {
  const int n = static_cast<int>(heads.size());
  std::vector<double> age(n);
  std::vector<int> id(n);
  for (int i = 0; i < n; ++i) {
    age[i] = heads[i].age_s;
    id[i] = heads[i].id;
  }
  return RankByWins(
      n, [&](int i, int j) { return Greater(heads[i], heads[j], params); }, age, id);
}

int TableRank(const HeadState& h, const TrackerParams& p) {
  if (h.since_face_s < p.gamma_face_s) return 0;
  // A head told from its shape in depth (body_silhouette) is a person's as a face's is.
  if (ShownAboveBody(h, p)) return 0;
  if (h.made_by_face && h.age_s < p.gamma_face_s) return 1;
  if (h.since_motion_s < p.gamma_motion_s) return 2;
  return 3;
}

std::vector<bool> KeepInTable(const std::vector<HeadState>& ordered,
                              const std::vector<bool>& in_band, const TrackerParams& p) {
  const std::size_t n = ordered.size();
  std::vector<std::size_t> band;
  for (std::size_t i = 0; i < n; ++i)
    if (in_band[i]) band.push_back(i);
  // By rank, then by the order (the index): a strict total order.
  std::stable_sort(band.begin(), band.end(), [&](std::size_t a, std::size_t b) {
    return TableRank(ordered[a], p) < TableRank(ordered[b], p);
  });
  std::vector<bool> keep(n, false);
  const std::size_t room = static_cast<std::size_t>(std::max(p.max_heads, 0));
  for (std::size_t k = 0; k < band.size() && k < room; ++k) keep[band[k]] = true;
  return keep;
}

bool RevisitBefore(double z_a_mm, double last_a_s, double z_b_mm, double last_b_s,
                   const TrackerParams& p) {
  if (p.seed_revisit_nearest && std::abs(z_a_mm - z_b_mm) > p.beta_z_mm) return z_a_mm < z_b_mm;
  return last_a_s < last_b_s;
}

}  // namespace heed
