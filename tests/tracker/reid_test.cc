// reidentify_heads (reid.h): a person whose head state was lost gets the same id back when they
// return; a different person does not, nor does someone who was in view at the same time.
#include "heed/tracker/reid.h"

#include <set>

#include <gtest/gtest.h>

#include "heed/tracker/head_state.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace reid_test {

using testing::DepthSource;

const cv::Vec3b kBlue{150, 70, 40};
const cv::Vec3b kRed{40, 50, 160};
const cv::Vec3b kGreen{60, 140, 50};

testing::SceneHead Person(const Eigen::Vector3d& head_mm, const cv::Vec3b& shirt) {
  testing::SceneHead h;
  h.centre_mm = head_mm;
  h.body = true;
  h.torso_bgr = shirt;
  return h;
}

ChestHistogram ChestOf(const Eigen::Vector3d& head_mm, const cv::Vec3b& shirt) {
  testing::Scene scene;
  scene.background_z_mm = 3500;
  scene.heads.push_back(Person(head_mm, shirt));
  const CameraModel cam;
  const StereoFrame f = testing::MakeFrame(cam, scene, 0.0, DepthSource::kDepth);
  const auto h = MeasureChest(f.left_bgr, cam, head_mm, TrackerParams());
  EXPECT_TRUE(h.has_value());
  return h ? *h : ChestHistogram{};
}

TEST(Reid, ChestColourTellsShirtsApartAndKeepsOneAcrossPositions) {
  const ChestHistogram blue_a = ChestOf({-200, -150, 1800}, kBlue);
  const ChestHistogram blue_b = ChestOf({250, -120, 2400}, kBlue);
  const ChestHistogram red = ChestOf({-200, -150, 1800}, kRed);
  const ChestHistogram green = ChestOf({250, -120, 2400}, kGreen);
  const TrackerParams p;
  EXPECT_GE(Similarity(blue_a, blue_b), p.reid_min_similarity);
  EXPECT_LT(Similarity(blue_a, red), p.reid_min_similarity);
  EXPECT_LT(Similarity(blue_b, green), p.reid_min_similarity);
  EXPECT_NEAR(Similarity(red, red), 1.0, 1e-6);
}

DormantHead Lost(int id, double t, const Eigen::Vector3d& p, const ChestHistogram& chest) {
  DormantHead d;
  d.id = id;
  d.lost_t_s = t;
  d.p_P_mm = p;
  d.height_mm = 1600;
  d.face_t_s = t;
  d.chest.Add(chest);
  return d;
}

TEST(Reid, ClaimNeedsTheSameColourAHeightAndABirthAfterTheLoss) {
  const TrackerParams p;
  const ChestHistogram blue = ChestOf({0, -150, 2000}, kBlue);
  const ChestHistogram red = ChestOf({0, -150, 2000}, kRed);
  ChestAppearance blue_now, red_now, none;
  blue_now.Add(blue);
  red_now.Add(red);
  ReidQuery q;
  q.born_t_s = 6.0;
  q.p_P_mm = {800, 0, 2000};
  q.height_mm = 1620;
  q.chest = &blue_now;
  {
    Reidentifier r(p);
    r.Lose(Lost(7, 2.0, {0, 0, 2000}, blue));
    ReidQuery red_q = q;
    red_q.chest = &red_now;
    DormantHead d;
    EXPECT_FALSE(r.Claim(red_q, 6.0, &d));  // another shirt: someone else
    ReidQuery tall = q;
    tall.height_mm = 1900;
    EXPECT_FALSE(r.Claim(tall, 6.0, &d));  // another height
    ReidQuery early = q;
    early.born_t_s = 1.5;  // measured while the lost head still was: two people
    EXPECT_FALSE(r.Claim(early, 6.0, &d));
    EXPECT_FALSE(r.Claim(q, 2.0 + p.reid_memory_s + 0.1, &d));  // forgotten
    ASSERT_TRUE(r.Claim(q, 6.0, &d));
    EXPECT_EQ(d.id, 7);
    EXPECT_FALSE(r.Claim(q, 6.0, &d));  // consumed: never given twice
  }
  {
    // Without a colour: only where it was lost, shortly after.
    Reidentifier r(p);
    DormantHead d;
    r.Lose(Lost(3, 2.0, {0, 0, 2000}, blue));
    ReidQuery blind = q;
    blind.chest = &none;
    blind.born_t_s = 2.5;
    EXPECT_FALSE(r.Claim(blind, 2.6, &d));  // 800 mm away
    blind.p_P_mm = {150, 0, 2000};
    EXPECT_FALSE(r.Claim(blind, 2.0 + p.reid_blind_s + 0.1, &d));  // too late
    EXPECT_TRUE(r.Claim(blind, 2.6, &d));
  }
  {
    // Two lost people: the one of the same colour.
    Reidentifier r(p);
    r.Lose(Lost(4, 2.0, {0, 0, 2000}, red));
    r.Lose(Lost(5, 2.0, {0, 0, 2000}, blue));
    DormantHead d;
    ASSERT_TRUE(r.Claim(q, 6.0, &d));
    EXPECT_EQ(d.id, 5);
  }
}

// Closed loop: people (heads on a neck and a torso, their faces supplied) stand, leave the view
// (their head state is removed after delta_inv), and someone walks back in. Returns the ids that
// counted as a person (a face seen) while each scripted person was in view, by person.
struct Visit {
  testing::SceneHead person;
  double from_s, to_s;
  int key;  // who it is (several visits of the same person share it)
};
std::vector<std::set<int>> IdsByPerson(const TrackerParams& p, const std::vector<Visit>& visits,
                                       double end_s, int persons) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  std::vector<std::set<int>> ids(persons);
  const double dt = 1 / 15.0;
  for (int i = 0; i * dt < end_s; ++i) {
    const double t = i * dt;
    testing::Scene scene;
    scene.background_z_mm = 3500;
    std::vector<KnownFace> faces;
    std::vector<int> keys;
    for (const Visit& v : visits) {
      if (t < v.from_s || t >= v.to_s) continue;
      scene.heads.push_back(v.person);
      faces.push_back({*FaceRect(cam, v.person.centre_mm, 140, 168)});
      keys.push_back(v.key);
    }
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = faces;
    const TrackerOutput out = tracker.Step(f);
    std::set<int> seen;
    for (const HeadReport& h : out.heads) {
      EXPECT_TRUE(seen.insert(h.id).second) << "id " << h.id << " twice at " << t;
      if (!(h.since_face_s < 20)) continue;
      // The person nearest to the head (within 300 mm).
      for (std::size_t k = 0; k < scene.heads.size(); ++k)
        if ((h.p_LoH_L_mm - scene.heads[k].centre_mm).norm() < 300) ids[keys[k]].insert(h.id);
    }
  }
  return ids;
}

TrackerParams Heed() {
  TrackerParams p;
  p.report_head_centre = false;
  return p;
}

TEST(Reid, APersonWhoLeavesAndReturnsGetsTheIdBack) {
  const std::vector<Visit> visits = {
      {Person({-150, -150, 2000}, kBlue), 0.0, 3.0, 0},
      {Person({200, -130, 2100}, kBlue), 6.5, 11.0, 0},  // back 3.5 s later, elsewhere
  };
  TrackerParams off = Heed();
  off.reidentify_heads = false;
  const auto on_ids = IdsByPerson(Heed(), visits, 11.0, 1);
  const auto off_ids = IdsByPerson(off, visits, 11.0, 1);
  EXPECT_EQ(on_ids[0].size(), 1u);
  EXPECT_EQ(off_ids[0].size(), 2u);  // the seed's lifecycle: someone new
}

TEST(Reid, AnotherPersonWhoComesGetsANewId) {
  const std::vector<Visit> visits = {
      {Person({-150, -150, 2000}, kBlue), 0.0, 3.0, 0},
      {Person({200, -130, 2100}, kRed), 6.5, 11.0, 1},
  };
  const auto ids = IdsByPerson(Heed(), visits, 11.0, 2);
  ASSERT_EQ(ids[0].size(), 1u);
  ASSERT_EQ(ids[1].size(), 1u);
  EXPECT_NE(*ids[0].begin(), *ids[1].begin());
}

TEST(Reid, TwoPeopleInViewAtOnceAreNeverMerged) {
  // Same shirts: A leaves while B, who came while A was there, stays; then A comes back. B keeps
  // its id, A gets A's.
  const std::vector<Visit> visits = {
      {Person({-250, -150, 2000}, kBlue), 0.0, 4.0, 0},
      {Person({250, -140, 2200}, kBlue), 1.0, 11.0, 1},
      {Person({-200, -150, 1900}, kBlue), 6.5, 11.0, 0},
  };
  const auto ids = IdsByPerson(Heed(), visits, 11.0, 2);
  ASSERT_EQ(ids[1].size(), 1u);
  EXPECT_EQ(ids[0].count(*ids[1].begin()), 0u);
  EXPECT_EQ(ids[0].size(), 1u);
}

}  // namespace reid_test
}  // namespace heed
