#pragma once
// The controlling process's order relation (seed 2.2.4) and a sort that is well defined for it.
//
// greater(a, b), with the seed's pseudocode read as (one `if` guards the line below it):
//   if only one of a, b has Delta_face < gamma_face:   return that one is a      (brief's reading)
//   if both have Delta_face < gamma_face and |a.Df - b.Df| > beta_face: return a.Df < b.Df
//   if |a.Tz - b.Tz| > beta_z:                         return a.Tz <= b.Tz
//   if | |a.V| - |b.V| | > beta_V:                     return |a.V| < |b.V|
//   if both have Delta_motion < gamma_motion and |a.Dm - b.Dm| > beta_motion: return a.Dm < b.Dm
//   return a.age > b.age
// (gamma_face 20 s, gamma_motion 7 s, beta_face 5 s, beta_motion 3 s, beta_z 300 mm, beta_V
// 100 mm/s; the last two are not given by the seed.)
//
// Thresholded differences make this relation intransitive (a > b > c > a is possible), so it is
// not a strict weak ordering and std::sort with it is undefined behaviour. OrderHeads ranks
// instead: each head scores the number of other heads it is greater than ("wins"); heads are
// listed by wins (most first), ties by age (older first), then id (smaller first). The result is
// deterministic, well defined for any relation, does not depend on the input order, and equals
// the sorted order whenever the relation happens to be a strict total order on the input.

#include <algorithm>
#include <vector>

#include "heed/tracker/head_state.h"
#include "heed/tracker/params.h"

namespace heed {

/// The seed's greater(a, b) (2.2.4).
bool Greater(const HeadState& a, const HeadState& b, const TrackerParams& params);

/// Indices into `heads` in the controlling order (see above).
std::vector<int> OrderHeads(const std::vector<HeadState>& heads, const TrackerParams& params);

/// heed (body_silhouette): the head state was shown to stand above a body (a person's head
/// without a face) within gamma_face_s; always false with the switch off.
inline bool ShownAboveBody(const HeadState& h, const TrackerParams& params) {
  return params.body_silhouette && h.since_silhouette_s < params.gamma_face_s;
}

/// seed 2.2.4: `heads` in `order` (OrderHeads), each dropped when closer than delta_q
/// (merge_distance_mm) to one listed before it. heed (merge_keeps_person): a state counted as a
/// person (a face, or ShownAboveBody, within gamma_face_s) takes the place of the first such
/// earlier state that is not, instead of being dropped.
std::vector<HeadState> MergeClose(const std::vector<HeadState>& heads,
                                  const std::vector<int>& order, const TrackerParams& params);

/// heed (table_keeps_face_made): which of the head states that remain after the merge and the
/// height band stay when more than max_heads do. 0: a face within gamma_face_s (or, with
/// body_silhouette, a head told from its shape in depth within it); 1: made from a
/// face on a candidate blob within gamma_face_s (HeadState::made_by_face, age_s); 2: motion
/// within gamma_motion_s; 3: neither (a body, a skin-coloured patch of the room). Lower stays.
int TableRank(const HeadState& h, const TrackerParams& params);

/// `ordered` in the controlling order, `in_band[i]` whether ordered[i] lies in the height band:
/// true for the states that stay, at most max_heads of those in the band, the lowest TableRank
/// first and, within one rank, the first in the order (false for those outside the band).
std::vector<bool> KeepInTable(const std::vector<HeadState>& ordered,
                              const std::vector<bool>& in_band, const TrackerParams& params);

/// seed_revisit_blobs: whether a due place at depth z_a_mm (frame L), last tried at last_a_s,
/// is revisited before one at z_b_mm, last tried at last_b_s. The one tried longest ago; with
/// seed_revisit_nearest, a place nearer by more than beta_z_mm first (the order's depth rule).
bool RevisitBefore(double z_a_mm, double last_a_s, double z_b_mm, double last_b_s,
                   const TrackerParams& params);

/// The same ranking for any relation greater(i, j) on n items, with tie keys age (larger first)
/// and id (smaller first): used by OrderHeads and by the tests with intransitive inputs.
template <typename GreaterFn>
std::vector<int> RankByWins(int n, GreaterFn&& greater, const std::vector<double>& age,
                            const std::vector<int>& id) {
  std::vector<int> wins(n, 0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j && greater(i, j)) ++wins[i];
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  // (wins, age, -id) is a strict total order (ids are unique), so std::sort is well defined.
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    if (wins[i] != wins[j]) return wins[i] > wins[j];
    if (age[i] != age[j]) return age[i] > age[j];
    return id[i] < id[j];
  });
  return order;
}

}  // namespace heed
