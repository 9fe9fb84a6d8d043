// heed's skin_face_model (channels.h, FaceSkinModel): a skin model learned from a detected face,
// so a head forms and is tracked across the simulator's skin-tone range (the Monk scale, 1 very
// light to 10 very dark), where the fixed HSV bounds reject both ends, without turning
// skin-coloured floors or shirts into heads.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "heed/tracker/channels.h"
#include "heed/tracker/geometry.h"
#include "heed/tracker/head_state.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace skin_model_test {

using testing::DepthSource;

// The Monk Skin Tone Scale's swatches (scenes/src/scenario.cc), as BGR.
cv::Vec3b MonkBgr(int tone) {
  static constexpr unsigned kHex[10] = {0xf6ede4, 0xf3e7db, 0xf7ead0, 0xeadaba, 0xd7bd96,
                                        0xa07e56, 0x825c43, 0x604134, 0x3a312a, 0x292420};
  const unsigned h = kHex[tone - 1];
  return cv::Vec3b(h & 0xff, (h >> 8) & 0xff, (h >> 16) & 0xff);
}

TrackerParams Heed() {
  TrackerParams p;
  p.head_search = false;  // the pan/tilt stays: only the skin is under test
  return p;
}
TrackerParams WithoutModel() {
  TrackerParams p = Heed();
  p.skin_face_model = false;
  return p;
}

const Eigen::Vector3d kHead(0, -100, 1800);

testing::Scene Person(const cv::Vec3b& skin) {
  testing::Scene scene;
  scene.background_z_mm = 3500;
  testing::SceneHead h;
  h.centre_mm = kHead;
  h.bgr = skin;
  h.body = true;
  scene.heads.push_back(h);
  return scene;
}

// Frames of the still scene (the image scaled by `light`), the face known where `face` is
// true. Returns the frames at the end at which a head state lies within 150 mm of the head.
struct SkinRun {
  bool tracked_at_end = false;
  int heads_at_end = 0;
  int frames_tracked = 0;
};
SkinRun RunStill(const TrackerParams& p, const testing::Scene& scene, double light, bool face,
                 int frames = 45) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  SkinRun r;
  for (int i = 0; i < frames; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i / 15.0, DepthSource::kDepth);
    if (light != 1.0) f.left_bgr.convertTo(f.left_bgr, CV_8UC3, light);
    f.known_faces = std::vector<KnownFace>{};
    if (face) f.known_faces->push_back({*FaceRect(cam, kHead, 140, 168)});
    const TrackerOutput out = tracker.Step(f);
    bool near = false;
    for (const HeadReport& h : out.heads)
      if ((h.p_LoH_L_mm - kHead).norm() < 150) near = true;
    r.tracked_at_end = near;
    r.heads_at_end = static_cast<int>(out.heads.size());
    if (near) ++r.frames_tracked;
  }
  return r;
}

TEST(FaceSkinModel, LearnedFromAFaceCoversItAcrossTonesAndLight) {
  const CameraModel cam;
  const cv::Rect face = *FaceRect(cam, kHead, 140, 168);
  const cv::Rect inner = *FaceRect(cam, kHead, 100, 120);  // inside the head's ellipse
  for (int tone = 1; tone <= 10; ++tone) {
    for (double light : {1.0, 0.5}) {
      StereoFrame f = testing::MakeFrame(cam, Person(MonkBgr(tone)), 0.0, DepthSource::kDepth);
      f.left_bgr.convertTo(f.left_bgr, CV_8UC3, light);
      const auto m = LearnFaceSkinModel(f.left_bgr, face);
      ASSERT_TRUE(m) << "tone " << tone;
      cv::Mat mask;
      FaceSkinMask(*m, f.left_bgr, cv::Rect(0, 0, cam.width_px, cam.height_px), 3.0, &mask);
      const double on_face = cv::countNonZero(mask(inner)) / static_cast<double>(inner.area());
      // The grey textured wall and the blue shirt: columns left of the person.
      const cv::Rect wall(0, 0, 60, cam.height_px);
      const double on_wall = cv::countNonZero(mask(wall)) / static_cast<double>(wall.area());
      std::printf("tone %d light %.1f: model %.2f of the face, %.3f of the wall\n", tone, light,
                  on_face, on_wall);
      EXPECT_GT(on_face, 0.8) << "tone " << tone << " light " << light;
      // Tones 4-8 stand clear of a grey wall in chromaticity. The palest and darkest lie within
      // the sensor noise of grey (tone 1: S 19; tone 9: S 70 at V 58), so the model also takes
      // grey pixels there (measured 0.14-0.73 of this wall); J keeps only those at the head's
      // depth, and a wall the head stands before is not at it.
      if (tone >= 4 && tone <= 8) {
        EXPECT_LT(on_wall, 0.02) << "tone " << tone << " light " << light;
      }
    }
  }
}

TEST(FaceSkinModel, AHeadFormsAndIsTrackedAtEverySkinTone) {
  int without = 0;
  for (int tone = 1; tone <= 10; ++tone) {
    const SkinRun heed = RunStill(Heed(), Person(MonkBgr(tone)), 1.0, true);
    const SkinRun seed_bounds = RunStill(WithoutModel(), Person(MonkBgr(tone)), 1.0, true);
    std::printf("tone %d: tracked %d of 45 frames (fixed bounds only: %d)\n", tone,
                heed.frames_tracked, seed_bounds.frames_tracked);
    EXPECT_TRUE(heed.tracked_at_end) << "tone " << tone;
    EXPECT_GE(heed.frames_tracked, 30) << "tone " << tone;
    if (seed_bounds.tracked_at_end) ++without;
  }
  // The fixed bounds reject very light (S < 65: tones 1-4) and very dark (V < 89: 9-10) skin.
  EXPECT_LE(without, 4);
}

TEST(FaceSkinModel, AHeadFormsInDimLight) {
  for (int tone : {1, 3, 5, 7, 9}) {
    const SkinRun heed = RunStill(Heed(), Person(MonkBgr(tone)), 0.4, true);
    std::printf("tone %d at 40 %% light: tracked %d of 45 frames\n", tone, heed.frames_tracked);
    EXPECT_TRUE(heed.tracked_at_end) << "tone " << tone;
  }
}

TEST(FaceSkinModel, SkinColouredFloorsAndShirtsWithoutAFaceMakeNoHead) {
  // Without a face nothing seeds a model: the heads are those of the fixed bounds alone.
  testing::Scene floor;
  floor.background_z_mm = 3500;
  floor.floor = testing::SceneFloor();
  testing::Scene shirt = Person(MonkBgr(9));
  shirt.heads[0].torso_bgr = MonkBgr(9);  // a dark skin-coloured shirt under a dark face
  for (const testing::Scene* s : {&floor, &shirt}) {
    const SkinRun heed = RunStill(Heed(), *s, 1.0, false);
    const SkinRun fixed = RunStill(WithoutModel(), *s, 1.0, false);
    EXPECT_EQ(heed.heads_at_end, fixed.heads_at_end);
  }
  // Tone 9 in a tone-9 shirt with the face known: the head is tracked, on the head.
  const SkinRun dark = RunStill(Heed(), shirt, 1.0, true);
  EXPECT_TRUE(dark.tracked_at_end);
}

// skin_seed_at_every_depth: a dark face (Monk 9, which the fixed bounds reject) beside a
// skin-coloured patch without a face at the same depth (a hand, or the body's highlights): the
// patch's head state, formed by the fixed bounds at that depth, no longer keeps the face search
// away from it, so the face's head forms at the exploration's first pass over the depth.
struct PatchRun {
  int first_on_face = -1;  // the first frame with a head state within 150 mm of the face
  int on_patch = 0;        // frames with a head state on the patch
};
PatchRun RunFaceBesidePatch(const TrackerParams& p, double face_width_scale = 1.0,
                            int face_from = 0) {
  testing::Scene scene = Person(MonkBgr(9));
  testing::SceneHead patch;  // a light skin-coloured disc, no face, at the right hand's place
  patch.centre_mm = kHead + Eigen::Vector3d(300, 200, 0);
  patch.semi_x_mm = 60;
  patch.semi_y_mm = 70;
  scene.heads.push_back(patch);
  // The patch keeps its head state: it stands still without a face, which background_heads
  // would remove after background_after_s (background_test).
  TrackerParams q = p;
  q.background_heads = false;
  Tracker tracker(q, RigGeometry());
  const CameraModel cam;
  const cv::Rect face = *FaceRect(cam, kHead, 140 * face_width_scale, 168 * face_width_scale);
  PatchRun r;
  for (int i = 0; i < 45; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i / 15.0, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    if (i >= face_from) f.known_faces->push_back({face});
    const TrackerOutput out = tracker.Step(f);
    bool on_patch = false;
    for (const HeadReport& h : out.heads) {
      if ((h.p_LoH_L_mm - kHead).norm() < 150 && r.first_on_face < 0) r.first_on_face = i;
      if ((h.p_LoH_L_mm - patch.centre_mm).norm() < 150) on_patch = true;
    }
    if (on_patch) ++r.on_patch;
  }
  return r;
}

TEST(FaceSkinModel, AHeadOfTheFixedBoundsAtTheFacesDepthDoesNotKeepTheFaceSearchAway) {
  TrackerParams before = Heed();
  before.skin_seed_at_every_depth = false;
  const PatchRun heed = RunFaceBesidePatch(Heed());
  const PatchRun old = RunFaceBesidePatch(before);
  std::printf(
      "dark face beside a patch: head on the face from frame %d (%d without the switch), "
      "patch tracked %d frames\n",
      heed.first_on_face, old.first_on_face, heed.on_patch);
  // The patch forms its head where the exploration first reaches 1.8 m (depth 1650, frame 5).
  EXPECT_GT(heed.on_patch, 30);
  EXPECT_GT(old.on_patch, 30);
  // The face's head forms at that pass (1650 or 1900 mm), not a cycle (39 frames) later.
  ASSERT_GE(heed.first_on_face, 0);
  EXPECT_LE(heed.first_on_face, 8);
  EXPECT_TRUE(old.first_on_face < 0 || old.first_on_face > 30);
}

TEST(FaceSkinModel, TheFaceSearchLooksAtTheDepthOfAHeadWithoutAFace) {
  // The face turns to the robot at frame 12, after the exploration passed 1.8 m (frames 5, 6):
  // the face search at the depth of the patch's faceless head state finds it within a face try
  // (0.2 s), where the exploration comes back to that depth only a cycle (39 frames) later.
  TrackerParams before = Heed();
  before.skin_seed_at_every_depth = false;
  const PatchRun heed = RunFaceBesidePatch(Heed(), 1.0, 12);
  const PatchRun old = RunFaceBesidePatch(before, 1.0, 12);
  std::printf(
      "face from frame 12 beside a patch: head on the face from frame %d (%d without the "
      "switch)\n",
      heed.first_on_face, old.first_on_face);
  ASSERT_GE(heed.first_on_face, 12);
  EXPECT_LE(heed.first_on_face, 15);
  EXPECT_TRUE(old.first_on_face < 0 || old.first_on_face > 40);
  // skin_seed_head_rate: the search at the patch's depth runs once per 0.2 s (3 frames), not at
  // every frame; the face is found within those 3 frames of when the search at every frame
  // finds it.
  TrackerParams every_frame = Heed();
  every_frame.skin_seed_head_rate = false;
  const PatchRun each = RunFaceBesidePatch(every_frame, 1.0, 12);
  ASSERT_GE(each.first_on_face, 12);
  EXPECT_GE(heed.first_on_face, each.first_on_face);
  EXPECT_LT(heed.first_on_face, each.first_on_face + 3);
}

TEST(FaceSkinModel, AFaceThatDoesNotFitTheBlobsDepthMakesNoHead) {
  // The known face twice as wide as a face at 1.8 m (a face at 0.9 m seen through the blob's
  // search region): with skin_seed_at_every_depth no head is seeded on the blob.
  TrackerParams before = Heed();
  before.skin_seed_at_every_depth = false;
  const SkinRun fits = RunStill(Heed(), Person(MonkBgr(9)), 1.0, true);
  EXPECT_TRUE(fits.tracked_at_end);
  EXPECT_LT(RunFaceBesidePatch(Heed(), 1.8).first_on_face, 0);
  // Without the check, the very first try on the face's blob (before the patch's head forms
  // there) seeds it: the check is what keeps it out.
  testing::Scene alone = Person(MonkBgr(9));
  auto seeded = [&](const TrackerParams& p) {
    Tracker tracker(p, RigGeometry());
    const CameraModel cam;
    const cv::Rect wide = *FaceRect(cam, kHead, 140 * 1.8, 168 * 1.8);
    int heads = 0;
    for (int i = 0; i < 45; ++i) {
      StereoFrame f = testing::MakeFrame(cam, alone, i / 15.0, DepthSource::kDepth);
      f.known_faces = std::vector<KnownFace>{{wide}};
      heads = std::max(heads, static_cast<int>(tracker.Step(f).heads.size()));
    }
    return heads;
  };
  EXPECT_EQ(seeded(Heed()), 0);
  EXPECT_GE(seeded(before), 1);
}

// table_keeps_face_made: a table of three, full with three light skin-coloured heads on bodies
// at 1.5 m that never show a face nor move (the exploration reaches 1.5 m first), and a
// dark-skinned person (Monk 9, which the fixed bounds reject) 2.6 m away whose face is found
// once on its blob (the known face, given until a head state lies on it: a turned face the
// cascades find on one try in several). The state made from that face is faceless, the farthest
// and the youngest: last in the controlling order, it is the one the seed's table lets go.
struct TableRun {
  int made = -1;         // the first frame with a head state reported on the person's head
  int kept_after = 0;    // frames from 45 on with a head state on the person's head
  int max_heads = 0;     // the most head states reported in a frame
  int discs_at_end = 0;  // head states on the faceless heads in the last frame
};
TableRun RunFullTable(bool keep_face_made) {
  const Eigen::Vector3d head(0, -100, 2600);
  testing::Scene scene = Person(MonkBgr(9));
  scene.heads[0].centre_mm = head;
  std::vector<Eigen::Vector3d> discs;
  for (double x : {-250.0, 0.0, 250.0}) discs.emplace_back(x, 150, 1500);
  for (const Eigen::Vector3d& c : discs) {
    testing::SceneHead d;  // the default light skin colour
    d.centre_mm = c;
    d.body = true;
    scene.heads.push_back(d);
  }
  TrackerParams p = Heed();
  p.background_heads = false;  // the faceless heads stand still (background_test)
  p.table_keeps_face_made = keep_face_made;
  p.max_heads = 3;
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const cv::Rect face = *FaceRect(cam, head, 140, 168);
  TableRun r;
  // The faceless heads' states are the first made (one frame); the next state made is the
  // person's, from the face: from then on the face is not found again.
  int first_new = -1;
  bool seeded = false;
  for (int i = 0; i < 60; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i / 15.0, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    if (!seeded) f.known_faces->push_back({face});
    const TrackerOutput out = tracker.Step(f);
    if (out.new_heads > 0 && first_new >= 0 && i > first_new) seeded = true;
    if (out.new_heads > 0 && first_new < 0) first_new = i;
    bool on_head = false;
    int on_discs = 0;
    for (const HeadReport& h : out.heads) {
      if ((h.p_LoH_L_mm - head).norm() < 150) on_head = true;
      for (const Eigen::Vector3d& c : discs)
        if ((h.p_LoH_L_mm - c).norm() < 150) ++on_discs;
    }
    if (on_head && r.made < 0) r.made = i;
    if (on_head) seeded = true;
    if (on_head && i >= 45) ++r.kept_after;
    r.max_heads = std::max(r.max_heads, static_cast<int>(out.heads.size()));
    r.discs_at_end = on_discs;
  }
  return r;
}

TEST(FaceSkinModel, AHeadMadeFromAFaceKeepsItsPlaceInAFullTable) {
  const TableRun heed = RunFullTable(true);
  const TableRun seed_table = RunFullTable(false);
  std::printf(
      "full table: the face's head made at frame %d, kept %d of the last 15 frames, %d faceless "
      "heads kept (without the switch: reported at %d, kept %d, %d faceless)\n",
      heed.made, heed.kept_after, heed.discs_at_end, seed_table.made, seed_table.kept_after,
      seed_table.discs_at_end);
  EXPECT_LE(heed.max_heads, 3);
  EXPECT_LE(seed_table.max_heads, 3);
  // With the switch a faceless, motionless head gives way to the state the face made, which
  // stays without showing the face again; without it that state is let go as it is made.
  ASSERT_GE(heed.made, 0);
  EXPECT_EQ(heed.kept_after, 15);
  EXPECT_EQ(heed.discs_at_end, 2);
  EXPECT_EQ(seed_table.made, -1);
  EXPECT_EQ(seed_table.kept_after, 0);
  EXPECT_EQ(seed_table.discs_at_end, 3);
}

}  // namespace skin_model_test
}  // namespace heed
