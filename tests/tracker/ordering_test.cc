// The controlling order greater(a, b) (seed 2.2.4) and the ranking that is well defined for an
// intransitive relation.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "heed/tracker/ordering.h"

namespace heed {
namespace ordering_test {

HeadState Head(int id, double z_mm, double age_s) {
  HeadState h;
  h.id = id;
  h.T_mm = Eigen::Vector3d(0, 0, z_mm);
  h.age_s = age_s;
  return h;
}

TEST(Ordering, EachBranchOfTheSeedsRelation) {
  const TrackerParams p;
  HeadState a = Head(1, 2000, 1), b = Head(2, 2000, 5);
  // Both saw a face within 20 s and differ by > 5 s: the more recent face wins.
  a.since_face_s = 1;
  b.since_face_s = 7;
  EXPECT_TRUE(Greater(a, b, p));
  EXPECT_FALSE(Greater(b, a, p));
  // Only one saw a face within 20 s: that one wins, even if further away.
  b.since_face_s = 25;
  a.T_mm.z() = 5000;
  EXPECT_TRUE(Greater(a, b, p));
  EXPECT_FALSE(Greater(b, a, p));
  // Faces 4 s apart (<= beta_face): depth decides, nearer wins when > 300 mm apart.
  b.since_face_s = 5;
  EXPECT_FALSE(Greater(a, b, p));
  EXPECT_TRUE(Greater(b, a, p));
  // Depths within 300 mm: speed decides when the norms differ by > 100 mm/s.
  a.T_mm.z() = 2200;
  a.V_mm_s = Eigen::Vector3d(0, 150, 0);
  EXPECT_FALSE(Greater(a, b, p));
  EXPECT_TRUE(Greater(b, a, p));
  // Similar speeds: motion recency when both moved within 7 s and differ by > 3 s.
  a.V_mm_s = Eigen::Vector3d(50, 0, 0);
  a.since_motion_s = 0.5;
  b.since_motion_s = 4.0;
  EXPECT_TRUE(Greater(a, b, p));
  EXPECT_FALSE(Greater(b, a, p));
  // Otherwise the older one.
  b.since_motion_s = 8.0;  // not within gamma_motion
  EXPECT_FALSE(Greater(a, b, p));
  EXPECT_TRUE(Greater(b, a, p));
  EXPECT_FALSE(Greater(a, a, p));
  // Neither saw a face: depth.
  a.since_face_s = b.since_face_s = kNever;
  a.T_mm.z() = 1000;
  EXPECT_TRUE(Greater(a, b, p));
}

// a > b (age), b > c (age), c > a (depth): a cycle.
std::vector<HeadState> Cycle() { return {Head(1, 1300, 3), Head(2, 1145, 2), Head(3, 990, 1)}; }

TEST(Ordering, TheRelationIsIntransitive) {
  const TrackerParams p;
  const auto h = Cycle();
  EXPECT_TRUE(Greater(h[0], h[1], p));
  EXPECT_TRUE(Greater(h[1], h[2], p));
  EXPECT_TRUE(Greater(h[2], h[0], p));
}

std::vector<int> Ids(const std::vector<HeadState>& heads, const std::vector<int>& order) {
  std::vector<int> ids;
  for (int i : order) ids.push_back(heads[i].id);
  return ids;
}

TEST(Ordering, RankingIsDeterministicAndPermutationInvariant) {
  const TrackerParams p;
  auto heads = Cycle();
  heads.push_back(Head(4, 4000, 10));  // far away: loses against all three by depth
  heads.push_back(Head(5, 1200, 0.5));
  heads[4].since_face_s = 2;  // the only one with a recent face: wins against all
  std::sort(heads.begin(), heads.end(),
            [](const HeadState& a, const HeadState& b) { return a.id < b.id; });
  const std::vector<int> want = Ids(heads, OrderHeads(heads, p));
  EXPECT_EQ(want.front(), 5);
  EXPECT_EQ(want.back(), 4);
  // Wins of 1, 2, 3 are equal (1 each within the cycle, + the far one): ties by age.
  EXPECT_EQ(want, (std::vector<int>{5, 1, 2, 3, 4}));
  std::vector<int> perm = {0, 1, 2, 3, 4};
  do {
    std::vector<HeadState> shuffled;
    for (int i : perm) shuffled.push_back(heads[i]);
    EXPECT_EQ(Ids(shuffled, OrderHeads(shuffled, p)), want);
  } while (std::next_permutation(perm.begin(), perm.end()));
}

TEST(Ordering, RandomIntransitiveRelationsNeverCrash) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = std::uniform_int_distribution<int>(0, 40)(rng);
    // A random tournament: i beats j by a coin flip, j beats i otherwise (cycles abound), plus
    // sometimes both or neither.
    std::vector<std::vector<int>> beats(n, std::vector<int>(n, 0));
    std::bernoulli_distribution coin(0.5);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (i != j) beats[i][j] = coin(rng);
    std::vector<double> age(n);
    std::vector<int> id(n);
    for (int i = 0; i < n; ++i) {
      age[i] = std::uniform_int_distribution<int>(0, 3)(rng);  // many ties
      id[i] = 100 + i;
    }
    const auto order = RankByWins(
        n, [&](int i, int j) { return beats[i][j] != 0; }, age, id);
    ASSERT_EQ(static_cast<int>(order.size()), n);
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i);  // a permutation
    // Wins never increase along the order.
    auto wins = [&](int i) {
      int w = 0;
      for (int j = 0; j < n; ++j) w += beats[i][j];
      return w;
    };
    for (int k = 1; k < n; ++k) EXPECT_GE(wins(order[k - 1]), wins(order[k]));
    // Same result on a shuffled copy.
    std::vector<int> perm(n);
    for (int i = 0; i < n; ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<double> age2(n);
    std::vector<int> id2(n);
    for (int i = 0; i < n; ++i) {
      age2[i] = age[perm[i]];
      id2[i] = id[perm[i]];
    }
    const auto order2 = RankByWins(
        n, [&](int i, int j) { return beats[perm[i]][perm[j]] != 0; }, age2, id2);
    for (int k = 0; k < n; ++k) EXPECT_EQ(id2[order2[k]], id[order[k]]);
  }
}

TEST(Ordering, ATotalOrderComesOutSorted) {
  const TrackerParams p;
  std::vector<HeadState> heads;
  for (int i = 0; i < 6; ++i) heads.push_back(Head(10 + i, 1000 + 400 * ((i * 5) % 6), i));
  const auto ids = Ids(heads, OrderHeads(heads, p));
  for (std::size_t k = 1; k < ids.size(); ++k) {
    const auto& a =
        *std::find_if(heads.begin(), heads.end(), [&](auto& h) { return h.id == ids[k - 1]; });
    const auto& b =
        *std::find_if(heads.begin(), heads.end(), [&](auto& h) { return h.id == ids[k]; });
    EXPECT_LT(a.T_mm.z(), b.T_mm.z());
  }
}

// table_keeps_face_made: who gives way when more than max_heads states remain.
TEST(Ordering, TheFullTableKeepsFacesFaceMadeAndMovingStatesFirst) {
  TrackerParams p;
  p.max_heads = 4;
  // In the controlling order: a face (rank 0), two faceless motionless states nearer than the
  // rest (3), one that moved lately (2), one made from a face 1 s ago (1), a far faceless one (3).
  std::vector<HeadState> ordered = {Head(1, 2900, 2), Head(2, 2850, 2), Head(3, 2880, 0.3),
                                    Head(4, 3000, 2), Head(5, 3400, 1), Head(6, 6600, 1.5)};
  ordered[0].since_face_s = 1.9;
  ordered[3].since_motion_s = 1.5;
  ordered[4].made_by_face = true;
  EXPECT_EQ(TableRank(ordered[0], p), 0);
  EXPECT_EQ(TableRank(ordered[4], p), 1);
  EXPECT_EQ(TableRank(ordered[3], p), 2);
  EXPECT_EQ(TableRank(ordered[1], p), 3);
  EXPECT_EQ(TableRank(ordered[5], p), 3);
  const std::vector<bool> all(ordered.size(), true);
  // Ranks 0, 1, 2 stay, then the first faceless one in the order; the rest give way.
  EXPECT_EQ(KeepInTable(ordered, all, p),
            (std::vector<bool>{true, true, false, true, true, false}));
  // Outside the height band nothing stays, and the room goes to the next in rank and order.
  std::vector<bool> band = all;
  band[0] = false;
  EXPECT_EQ(KeepInTable(ordered, band, p),
            (std::vector<bool>{false, true, true, true, true, false}));
  // A face seen after gamma_face_s, or made from one longer ago, no longer counts.
  ordered[0].since_face_s = 25;
  ordered[4].age_s = 25;
  EXPECT_EQ(TableRank(ordered[0], p), 3);
  EXPECT_EQ(TableRank(ordered[4], p), 3);
  // A moving state outranks the faceless ones; within a rank the order decides.
  EXPECT_EQ(KeepInTable(ordered, all, p),
            (std::vector<bool>{true, true, true, true, false, false}));
  // With room for all, all stay.
  p.max_heads = 6;
  EXPECT_EQ(KeepInTable(ordered, all, p), all);
  // A faceless head told from its shape in depth (body_silhouette) ranks with the faces.
  ordered[5].since_silhouette_s = 0.5;
  EXPECT_EQ(TableRank(ordered[5], p), p.body_silhouette ? 0 : 3);
  p.body_silhouette = true;
  EXPECT_EQ(TableRank(ordered[5], p), 0);
  p.body_silhouette = false;
  EXPECT_EQ(TableRank(ordered[5], p), 3);
}

// merge_keeps_person: of two states closer than delta_q, a person's takes the place of one that
// is not; otherwise the first in the order stays, as the seed's merge.
std::vector<int> MergedIds(const std::vector<HeadState>& heads, const TrackerParams& p) {
  std::vector<int> order(heads.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::vector<int> ids;
  for (const HeadState& h : MergeClose(heads, order, p)) ids.push_back(h.id);
  return ids;
}

TEST(Ordering, TheMergeKeepsTheStateCountedAsAPerson) {
  TrackerParams p;
  p.body_silhouette = true;
  // In the order: an older state off the body (2), the walker's state counted by its shape 30 mm
  // from it (4), a state 400 mm away (5).
  std::vector<HeadState> heads = {Head(2, 1761, 0.4), Head(4, 1790, 0.2), Head(5, 2200, 1)};
  heads[1].since_silhouette_s = 0.0;
  EXPECT_EQ(MergedIds(heads, p), (std::vector<int>{4, 5}));
  p.merge_keeps_person = false;  // the seed's: the first in the order stays
  EXPECT_EQ(MergedIds(heads, p), (std::vector<int>{2, 5}));
  p.merge_keeps_person = true;
  // A face counts as well; when both are persons (or neither), the first stays.
  heads[1].since_silhouette_s = kNever;
  EXPECT_EQ(MergedIds(heads, p), (std::vector<int>{2, 5}));
  heads[1].since_face_s = 1.0;
  EXPECT_EQ(MergedIds(heads, p), (std::vector<int>{4, 5}));
  heads[0].since_face_s = 0.5;
  EXPECT_EQ(MergedIds(heads, p), (std::vector<int>{2, 5}));
  // Farther apart than delta_q, both stay.
  heads[1].T_mm.z() = 1761 + p.merge_distance_mm + 1;
  EXPECT_EQ(MergedIds(heads, p), (std::vector<int>{2, 4, 5}));
}

// seed_revisit_nearest: which due place the revisit takes.
TEST(Ordering, TheRevisitTakesTheNearerPlaceBeyondBetaZ) {
  TrackerParams p;
  // The third person's chest at 3.5 m, tried at 3.2 s, and the far wall at 6.9 m, tried at 3.0 s.
  EXPECT_TRUE(RevisitBefore(3500, 3.2, 6900, 3.0, p));
  EXPECT_FALSE(RevisitBefore(6900, 3.0, 3500, 3.2, p));
  // Within beta_z (300 mm) the one tried longest ago, either way round.
  EXPECT_TRUE(RevisitBefore(3700, 3.0, 3500, 3.2, p));
  EXPECT_FALSE(RevisitBefore(3500, 3.2, 3700, 3.0, p));
  // Without the switch always the one tried longest ago.
  p.seed_revisit_nearest = false;
  EXPECT_FALSE(RevisitBefore(3500, 3.2, 6900, 3.0, p));
  EXPECT_TRUE(RevisitBefore(6900, 3.0, 3500, 3.2, p));
}

}  // namespace ordering_test
}  // namespace heed
