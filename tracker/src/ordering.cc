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

}  // namespace heed
