// body_silhouette: a head state that never showed a face is a person's head when it stands free
// before what is behind it, above a body at its depth (a person turned away from the robot); a
// skin-coloured patch on the wall and a skin-coloured shirt below a head are not. Synthetic
// scenes: skin-coloured discs before a textured wall, a neck and a torso below the person's head,
// no face supplied anywhere (the person shows the robot the back of their head).
#include <algorithm>
#include <map>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "heed/tracker/explore.h"
#include "heed/tracker/geometry.h"
#include "heed/tracker/head_state.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace silhouette_test {

using testing::DepthSource;

TrackerParams Heed(bool silhouette) {
  TrackerParams p;
  p.report_head_centre = false;
  p.head_search = false;  // the unit stays still
  p.body_silhouette = silhouette;
  return p;
}

constexpr double kDt = 1 / 15.0;

// What the run showed at a place: the head states reported there, and the frames on which one
// counted as a person by the scoring's rule (a face or the tracker's since_person_s).
struct Place {
  explicit Place(const Eigen::Vector3d& p) : p_mm(p) {}
  Eigen::Vector3d p_mm;
  std::map<int, bool> ids;
  int frames = 0, counted = 0;  // from 4 s on
  int reported = 0;             // head reports there over the run
  bool since_person_reported = false;
};

// Counts from 4 s on (`late`: every head is found by the exploration's first cycle, 2.6 s);
// the heads reported there over the whole run.
void Look(const TrackerOutput& out, Place* place, double gamma_face_s, bool late) {
  place->frames += late;
  for (const HeadReport& h : out.heads) {
    if ((h.p_LoH_L_mm - place->p_mm).head<2>().norm() > 150 ||
        std::abs(h.p_LoH_L_mm.z() - place->p_mm.z()) > 300)
      continue;
    place->ids[h.id] = true;
    ++place->reported;
    if (h.person_told) place->since_person_reported = true;
    if (!late) continue;
    // The scoring's rule (scoring/include/heed/scoring/policy.h, CountsAsPerson).
    if (h.since_face_s < gamma_face_s || (h.person_told && h.since_person_s < gamma_face_s)) {
      ++place->counted;
      break;
    }
  }
}

// 8 s of a still scene, no faces; `person` at 2.5 m on a body, `patch` a disc on the wall at 4 m.
void RunScene(const TrackerParams& p, const testing::Scene& scene, DepthSource source,
              std::vector<Place*> places) {
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  for (int i = 0; i * kDt < 8.0; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i * kDt, source);
    f.known_faces = std::vector<KnownFace>{};
    const TrackerOutput out = tracker.Step(f);
    for (Place* place : places) Look(out, place, p.gamma_face_s, i * kDt >= 4.0);
  }
}

testing::Scene PersonAndPatch(const Eigen::Vector3d& person, const Eigen::Vector3d& patch) {
  testing::Scene scene;
  scene.background_z_mm = 4000;
  testing::SceneHead head;
  head.centre_mm = person;
  head.body = true;
  testing::SceneHead disc;
  disc.centre_mm = patch;
  scene.heads = {head, disc};
  return scene;
}

TEST(BodySilhouette, AFacelessHeadOnABodyCountsAPatchOnTheWallDoesNot) {
  const Eigen::Vector3d person(350, -150, 2500), patch(-550, -150, 3990);
  const testing::Scene scene = PersonAndPatch(person, patch);
  Place on_person(person), on_patch(patch);
  RunScene(Heed(true), scene, DepthSource::kDepth, {&on_person, &on_patch});
  // The person's head: one state, counted on every frame from 4 s on (not background either).
  EXPECT_EQ(on_person.ids.size(), 1u);
  EXPECT_EQ(on_person.counted, on_person.frames);
  EXPECT_TRUE(on_person.since_person_reported);
  // The patch is a head state (the exploration takes it for one), but the wall beside and above
  // it lies at its depth, so it never counts.
  EXPECT_GT(on_patch.reported, 0);
  EXPECT_EQ(on_patch.counted, 0);

  // Off: since_person_s is not reported, and the person's faceless still head is
  // background (removed after background_after_s): nothing counts, as before.
  Place off_person(person), off_patch(patch);
  RunScene(Heed(false), scene, DepthSource::kDepth, {&off_person, &off_patch});
  EXPECT_GT(off_person.reported, 0);
  EXPECT_FALSE(off_person.since_person_reported);
  EXPECT_EQ(off_person.counted, 0);
  EXPECT_EQ(off_patch.counted, 0);
}

TEST(BodySilhouette, MeasuredByStereoTheHeadOnABodyCountsToo) {
  const Eigen::Vector3d person(350, -150, 2500), patch(-550, -150, 3990);
  Place on_person(person), on_patch(patch);
  RunScene(Heed(true), PersonAndPatch(person, patch), DepthSource::kStereo,
           {&on_person, &on_patch});
  EXPECT_EQ(on_person.ids.size(), 1u);
  EXPECT_EQ(on_person.counted, on_person.frames);
  EXPECT_GT(on_patch.reported, 0);
  EXPECT_EQ(on_patch.counted, 0);
}

TEST(BodySilhouette, ASkinColouredPatchBeforeTheChestDoesNotCount) {
  // A faceless person holding a skin-coloured, head-sized patch (a cushion) before their chest:
  // beside the patch lie the arms and the torso, above it the neck and the head, at its depth.
  testing::Scene scene;
  scene.background_z_mm = 4000;
  testing::SceneHead head;
  head.centre_mm = Eigen::Vector3d(0, 0, 2500);
  head.body = true;
  testing::SceneHead patch;
  patch.centre_mm = Eigen::Vector3d(0, 350, 2400);
  scene.heads = {head, patch};
  Place on_head(head.centre_mm), on_patch(patch.centre_mm);
  RunScene(Heed(true), scene, DepthSource::kDepth, {&on_head, &on_patch});
  EXPECT_EQ(on_head.counted, on_head.frames);
  EXPECT_GT(on_patch.reported, 0);
  EXPECT_EQ(on_patch.counted, 0);
}

TEST(BodySilhouette, AHeadOnABodyAtTheViewsEdgeIsStillMeasured) {
  // The faceless person stands until 4 s, then steps right at 0.15 m/s until their head's box
  // is 40 % outside the image (the image's edge at 2.5 m: x = 693 mm), and stands there.
  Tracker tracker(Heed(true), RigGeometry());
  const CameraModel cam;
  std::optional<int> id;
  int edge_frames = 0, edge_counted = 0;
  bool same_id = true;
  for (int i = 0; i * kDt < 9.0; ++i) {
    const double t = i * kDt;
    const double x = std::min(450.0 + 150.0 * std::max(0.0, t - 4.0), 680.0);
    testing::Scene scene;
    scene.background_z_mm = 4000;
    testing::SceneHead head;
    head.centre_mm = Eigen::Vector3d(x, -150, 2500);
    head.body = true;
    scene.heads = {head};
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    const TrackerOutput out = tracker.Step(f);
    const auto box = FaceRect(cam, head.centre_mm, 140, 168);
    ASSERT_TRUE(box.has_value());
    const bool edge = !InsideImage(*box, cam.width_px, cam.height_px);
    if (t < 3.5 || (!edge && t > 4.0)) continue;
    const HeadReport* near = nullptr;
    for (const HeadReport& h : out.heads)
      if ((h.p_LoH_L_mm - head.centre_mm).norm() < 150) near = &h;
    if (!edge) {  // 3.5-4 s: found and counted in the middle of the view
      ASSERT_NE(near, nullptr);
      ASSERT_TRUE(near->person_told);
      EXPECT_LT(near->since_person_s, 20.0);
      id = near->id;
      continue;
    }
    ++edge_frames;
    if (!near) continue;
    same_id = same_id && near->id == id;
    edge_counted += near->person_told && near->since_person_s < 20.0;
  }
  EXPECT_GT(edge_frames, 45);  // from about 5.8 s on
  EXPECT_EQ(edge_counted, edge_frames);
  EXPECT_TRUE(same_id);
}

// walker_silhouette: a faceless person walking sideways at 1 m/s, 2.5 m away, across the view
// from its left edge; the depth is missing in the image's left 50 columns (the stereo matcher's
// blind border, where the walker enters). Returns the frames on which the walker's head was
// wholly in the view and on which a head state near it counted as a person, and the frames on
// which one counted with no walker within 400 mm of it.
struct Walk {
  int in_view = 0, counted = 0, counted_elsewhere = 0;
  int first_counted = -1;  // the first frame counted, from the first frame in the view
  int counted_after = 0;   // frames with a head counted once the walker's box left the image
  int entered = -1;        // the first frame in the view, from the run's start
};

// Options: walker_confirm_s and walker_lose_s (< 0: the defaults) and a frame on which the
// body below the walker's head is hidden (its depth that of the wall: the test fails once).
struct WalkOptions {
  double confirm_s = -1, lose_s = -1;
  int body_hidden_frame = -1;
};

Walk RunWalker(bool walker_silhouette, bool body, bool interval = false,
               const WalkOptions& options = {}) {
  TrackerParams p = Heed(true);
  p.walker_silhouette = walker_silhouette;
  p.silhouette_interval = interval;  // tested on every frame unless asked
  if (options.confirm_s >= 0) p.walker_confirm_s = options.confirm_s;
  if (options.lose_s >= 0) p.walker_lose_s = options.lose_s;
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  Walk walk;
  int first_in_view = -1;
  for (int i = 0; i * kDt < 2.4; ++i) {
    const double t = i * kDt;
    testing::Scene scene;
    scene.background_z_mm = 4000;
    testing::SceneHead head;
    head.centre_mm = Eigen::Vector3d(-900 + 1000 * t, -150, 2500);
    head.body = body;
    scene.heads = {head};
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.depth_mm.colRange(0, 50).setTo(0.0f);
    const auto box = FaceRect(cam, head.centre_mm, 140, 168);
    if (i == options.body_hidden_frame && box) {
      const int below = box->y + box->height;
      f.depth_mm.rowRange(std::min(below, cam.height_px), cam.height_px)
          .setTo(static_cast<float>(scene.background_z_mm));
    }
    f.known_faces = std::vector<KnownFace>{};
    const TrackerOutput out = tracker.Step(f);
    const bool in_view = box && InsideImage(*box, cam.width_px, cam.height_px);
    if (in_view && first_in_view < 0) first_in_view = walk.entered = i;
    walk.in_view += in_view;
    bool counted = false;
    const bool left = box && box->x >= cam.width_px;
    for (const HeadReport& h : out.heads) {
      if (!(h.person_told && h.since_person_s < p.gamma_face_s)) continue;
      walk.counted_after += left;
      if ((h.p_LoH_L_mm - head.centre_mm).norm() < 400)
        counted = true;
      else
        ++walk.counted_elsewhere;
    }
    if (in_view && counted) {
      ++walk.counted;
      if (walk.first_counted < 0) walk.first_counted = i - first_in_view;
    }
  }
  return walk;
}

TEST(WalkerSilhouette, AFacelessWalkerCountsSoonAfterEnteringTheView) {
  const Walk on = RunWalker(true, true), off = RunWalker(false, true);
  // In the view about 1.2 s (18 frames).
  EXPECT_GE(on.in_view, 15);
  // On: counted from at most 6 frames after entering (the state forms three frames in, then
  // walker_confirm_s of walking updates) to the view's edge; off, its left strip lacks depth until
  // it is 110 px into the view and the standing rule then wants 0.4 s more.
  EXPECT_GE(on.first_counted, 0);
  EXPECT_LE(on.first_counted, 6);
  EXPECT_GE(on.counted, on.in_view - 6);
  EXPECT_LT(off.counted, on.counted - 2);
  EXPECT_EQ(on.counted_elsewhere, 0);
  // Told by its walk, the state stops counting as the walker leaves: none counts once the
  // walker's box has left the image (0.6 s of the run).
  EXPECT_EQ(on.counted_after, 0);
  EXPECT_GT(off.counted_after, 0);  // off, the state was reported counted 0.13 s more
  // silhouette_interval: the walker's shape is not settled (new, then a run of passes), so it
  // is tested at every update: counted as soon, and still not once it left.
  const Walk sparse = RunWalker(true, true, true);
  EXPECT_GE(sparse.first_counted, 0);
  EXPECT_LE(sparse.first_counted, 6);
  EXPECT_GE(sparse.counted, on.counted - 1);
  EXPECT_EQ(sparse.counted_elsewhere, 0);
  EXPECT_EQ(sparse.counted_after, 0);
}

TEST(WalkerSilhouette, OneWalkingUpdateCountsAndOneFailingFrameDoesNotEndTheCount) {
  // walker_confirm_s 0.067: counted on the first walking update (the frame after the state
  // forms), one frame sooner than with two.
  const Walk one = RunWalker(true, true), two = RunWalker(true, true, false, {0.13, -1, -1});
  ASSERT_GE(one.first_counted, 0);
  ASSERT_GE(two.first_counted, 0);
  EXPECT_EQ(one.first_counted, two.first_counted - 1);
  EXPECT_EQ(one.counted, two.counted + 1);
  // The body below the head hidden on one frame mid-view: with walker_lose_s 0.13 the count
  // holds through it; with 0.067 that frame ends it (the state is then counted again only after
  // a new walking pass).
  const int hidden = one.entered + one.first_counted + 6;  // mid-view, counted since 6 frames
  const Walk holds = RunWalker(true, true, false, {-1, -1, hidden});
  const Walk ends = RunWalker(true, true, false, {-1, 0.067, hidden});
  EXPECT_EQ(holds.counted, one.counted);
  EXPECT_LT(ends.counted, one.counted);
  EXPECT_EQ(holds.counted_elsewhere, 0);
}

// walk_head_box: a faceless person walking across the view at 1 m/s, 2.5 m away, one walking
// towards the robot from 3.5 m, and the first again showing the robot a frontal face: the
// reported box's width at the reported centre, over the measured frames from 0.5 s on, against
// the box of the head's length and of its breadth.
struct BoxWidths {
  double across_min = 1e9, across_max = 0;  // width / the length's width
  double towards_max = 0;                   // width / the breadth's width
  double frontal_max = 0;                   // width / the breadth's width
  int across = 0, towards = 0, frontal = 0;
};

BoxWidths RunBoxWidths(bool walk_head_box) {
  BoxWidths w;
  const CameraModel cam;
  for (const int run : {0, 1, 2}) {
    const bool across = run != 1, face = run == 2;
    TrackerParams p = Heed(true);
    p.report_head_centre = true;
    p.walk_head_box = walk_head_box;
    Tracker tracker(p, RigGeometry());
    for (int i = 0; i * kDt < 1.2; ++i) {
      const double t = i * kDt;
      testing::Scene scene;
      scene.background_z_mm = 5000;
      testing::SceneHead head;
      head.centre_mm = across ? Eigen::Vector3d(-500 + 1000 * t, -150, 2500)
                              : Eigen::Vector3d(100, -150, 3500 - 1000 * t);
      head.body = true;
      scene.heads = {head};
      StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
      f.known_faces = std::vector<KnownFace>{};
      const auto face_box = FaceRect(cam, head.centre_mm, 140, 168);
      if (face && face_box) f.known_faces->push_back({*face_box});
      const TrackerOutput out = tracker.Step(f);
      if (t < 0.5) continue;
      for (const HeadReport& h : out.heads) {
        if (!h.updated || (h.p_LoH_L_mm - head.centre_mm).norm() > 300) continue;
        const auto length = FaceRect(cam, h.p_LoH_L_mm, p.head_box_length_mm, 228);
        const auto breadth = FaceRect(cam, h.p_LoH_L_mm, p.head_box_width_mm, 228);
        if (!length || !breadth) continue;
        if (face) {
          w.frontal_max =
              std::max(w.frontal_max, h.face_rect_px.width / static_cast<double>(breadth->width));
          ++w.frontal;
        } else if (across) {
          const double r = h.face_rect_px.width / static_cast<double>(length->width);
          w.across_min = std::min(w.across_min, r);
          w.across_max = std::max(w.across_max, r);
          ++w.across;
        } else {
          w.towards_max =
              std::max(w.towards_max, h.face_rect_px.width / static_cast<double>(breadth->width));
          ++w.towards;
        }
      }
    }
  }
  return w;
}

TEST(WalkHeadBox, AWalkerAcrossTheViewIsReportedInProfileOneTowardsTheRobotFromTheFront) {
  const BoxWidths on = RunBoxWidths(true), off = RunBoxWidths(false);
  ASSERT_GE(on.across, 8);
  ASSERT_GE(on.towards, 8);
  // Across: the head's length wide (195 mm; within the box's rounding and the ray's angle).
  EXPECT_GT(on.across_min, 0.9);
  EXPECT_LT(on.across_max, 1.05);
  // Towards the robot: its breadth (154 mm); so is a walker across who shows a frontal face.
  EXPECT_LT(on.towards_max, 1.06);
  ASSERT_GE(on.frontal, 8);
  EXPECT_LT(on.frontal_max, 1.06);
  // Off: the breadth across the view too, 154 / 195 of the length.
  ASSERT_GE(off.across, 8);
  EXPECT_LT(off.across_max, 0.85);
}

TEST(WalkerSilhouette, AHeadSizedDiscWalkingWithoutABodyDoesNotCount) {
  // The same walk of a skin-coloured disc with nothing below it (no neck, no torso).
  const Walk disc = RunWalker(true, false);
  EXPECT_GE(disc.in_view, 15);
  EXPECT_EQ(disc.counted, 0);
  EXPECT_EQ(disc.counted_elsewhere, 0);
}

// silhouette_interval: a faceless person stands on a body until 5 s, then the body goes (a
// disc on its own, as a state that slid onto the room's furniture), 8 s at 30 Hz. Returns the
// times the head state near the person first counted and, after 5 s, first did not.
struct CountTimes {
  double first_counted_s = -1, lost_s = -1;
};

CountTimes RunBodyThenNone(bool interval) {
  TrackerParams p = Heed(true);
  p.silhouette_interval = interval;
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  const Eigen::Vector3d person(350, -150, 2500);
  CountTimes times;
  constexpr double kDt30 = 1 / 30.0;
  for (int i = 0; i * kDt30 < 8.0; ++i) {
    const double t = i * kDt30;
    testing::Scene scene;
    scene.background_z_mm = 4000;
    testing::SceneHead head;
    head.centre_mm = person;
    head.body = t < 5.0;
    scene.heads = {head};
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    const TrackerOutput out = tracker.Step(f);
    bool counted = false;
    for (const HeadReport& h : out.heads)
      counted = counted || ((h.p_LoH_L_mm - person).norm() < 200 && h.person_told &&
                            h.since_person_s < p.gamma_face_s);
    if (counted && times.first_counted_s < 0) times.first_counted_s = t;
    if (!counted && t >= 5.0 && times.lost_s < 0) times.lost_s = t;
  }
  return times;
}

TEST(SilhouetteInterval, ALoneHeadIsCountedAndLostWithinAnInterval) {
  const CountTimes every = RunBodyThenNone(false), sparse = RunBodyThenNone(true);
  const double interval = TrackerParams().silhouette_interval_s, frame = 1 / 30.0;
  ASSERT_GE(every.first_counted_s, 0);
  ASSERT_GE(every.lost_s, 5.0);
  ASSERT_GE(sparse.first_counted_s, 0);
  ASSERT_GE(sparse.lost_s, 5.0);
  // Tested at every update until a run of passes lasted silhouette_confirm_s: counted on the
  // same frame. Then, settled, at intervals, a test's result standing for the updates since
  // the last one: lost once silhouette_confirm_s of them failed on still frames, at most an
  // interval (and a frame's rounding) sooner or later than when every frame is tested.
  EXPECT_NEAR(sparse.first_counted_s, every.first_counted_s, 1e-9);
  EXPECT_NEAR(sparse.lost_s, every.lost_s, interval + frame + 1e-9);
  EXPECT_LT(every.lost_s, 5.0 + TrackerParams().silhouette_confirm_s + interval);
}

// silhouette_box_from_top: a faceless person on a body, 2.5 m away, whose head (the box's 228 mm
// high, so its top is the crown) is measured on itself: T lies at the head's middle, not on the
// neck, and HeadCentre(T)'s raise (measured on faces, whose T lies below the centre) would lift
// the box above the crown. Returns the reported centres' y minus the head's, in mm, over the
// frames from 4 s on on which the head counted as a person, their lowest and highest.
struct CentreOffsets {
  double min_mm = 1e9, max_mm = -1e9;  // (RunHeadAtTheEdge: image columns)
  int frames = 0;
};

CentreOffsets RunFacelessHeadCentre(bool from_top, double wall_z_mm) {
  TrackerParams p = Heed(true);
  p.report_head_centre = true;
  p.silhouette_box_from_top = from_top;
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  testing::Scene scene;
  scene.background_z_mm = wall_z_mm;
  testing::SceneHead head;
  head.centre_mm = Eigen::Vector3d(250, -150, 2500);
  head.semi_y_mm = p.head_box_height_mm / 2;
  head.body = true;
  scene.heads = {head};
  CentreOffsets c;
  for (int i = 0; i * kDt < 8.0; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i * kDt, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    const TrackerOutput out = tracker.Step(f);
    if (i * kDt < 4.0) continue;
    for (const HeadReport& h : out.heads) {
      if (!h.updated || !h.person_told || !(h.since_person_s < p.gamma_face_s) ||
          (h.p_LoH_L_mm - head.centre_mm).head<1>().norm() > 150)
        continue;
      const double dy = h.p_LoH_L_mm.y() - head.centre_mm.y();
      c.min_mm = std::min(c.min_mm, dy);
      c.max_mm = std::max(c.max_mm, dy);
      ++c.frames;
    }
  }
  return c;
}

TEST(SilhouetteBoxFromTop, AFacelessHeadMeasuredOnItselfIsBoxedFromItsCrown) {
  const CentreOffsets on = RunFacelessHeadCentre(true, 4000),
                      off = RunFacelessHeadCentre(false, 4000);
  ASSERT_GE(on.frames, 50);
  ASSERT_GE(off.frames, 50);
  // On: the box hangs from the crown found in depth, its centre within 10 mm (2.4 px at 2.5 m)
  // of the head's. Off: HeadCentre(T)'s raise (27 mm) lifts it about 19 mm above the head's.
  EXPECT_LT(std::max(std::abs(on.min_mm), std::abs(on.max_mm)), 10.0);
  EXPECT_LT(off.max_mm, -15.0);
  // A wall 250 mm behind the head (inside the band, so the top's scan would run up it) leaves
  // the strips beside and above the head at its depth: the head never counts by its shape, and
  // its box is never taken from the top.
  EXPECT_EQ(RunFacelessHeadCentre(true, 2750).frames, 0);
}

// lost_face_box_from_top: a person on a body 2.5 m away shows the face (a known face, the head
// all skin) for 3 s, then turns away: hair covers the head down to 40 mm below its centre, and
// T, the mean of the skin left (the nape, the neck), lies below the head's centre. The reported
// centres' y minus the head's, in mm: `face` over 1.5-3 s (the face shown), `away` from 4 s on
// (the face 1-5 s back, within gamma_face_s: the head counts by it, not by its shape).
struct TurnedAway {
  CentreOffsets face, away;
};

TurnedAway RunTurnedAwayHeadCentre(bool from_top, double wall_z_mm) {
  TrackerParams p = Heed(true);
  p.report_head_centre = true;
  p.lost_face_box_from_top = from_top;
  p.background_heads = false;  // still and faceless from 3 s on: else removed as background
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  testing::SceneHead head;
  head.centre_mm = Eigen::Vector3d(250, -150, 2500);
  head.semi_x_mm = p.head_box_width_mm / 2;
  head.semi_y_mm = p.head_box_height_mm / 2;
  head.body = true;
  TurnedAway c;
  for (int i = 0; i * kDt < 8.0; ++i) {
    const double t = i * kDt;
    testing::Scene scene;
    scene.background_z_mm = wall_z_mm;
    scene.heads = {head};
    if (t >= 3.0) scene.heads[0].hair_to_mm = 40.0;
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    if (t < 3.0) f.known_faces->push_back({*FaceRect(cam, head.centre_mm, 140, 168)});
    const TrackerOutput out = tracker.Step(f);
    CentreOffsets* into = t >= 4.0 ? &c.away : t >= 1.5 && t < 3.0 ? &c.face : nullptr;
    if (!into) continue;
    for (const HeadReport& h : out.heads) {
      if (!h.updated || !(h.since_face_s < p.gamma_face_s) ||
          (h.p_LoH_L_mm - head.centre_mm).head<1>().norm() > 150)
        continue;
      const double dy = h.p_LoH_L_mm.y() - head.centre_mm.y();
      into->min_mm = std::min(into->min_mm, dy);
      into->max_mm = std::max(into->max_mm, dy);
      ++into->frames;
    }
  }
  return c;
}

TEST(LostFaceBoxFromTop, AHeadTurnedAwayIsBoxedFromItsCrown) {
  const TurnedAway on = RunTurnedAwayHeadCentre(true, 4000),
                   off = RunTurnedAwayHeadCentre(false, 4000);
  ASSERT_GE(on.away.frames, 50);
  ASSERT_EQ(on.away.frames, off.away.frames);
  // Turned away: off, the box hangs from HeadCentre(T), T on the nape and the neck, about 100 mm
  // (24 px at 2.5 m) below the head's centre; on, from the crown found in depth, within 10 mm.
  EXPECT_GT(off.away.min_mm, 60.0);
  EXPECT_LT(std::max(std::abs(on.away.min_mm), std::abs(on.away.max_mm)), 10.0);
  // While the face is found the rule leaves the box where the face puts it.
  ASSERT_GE(on.face.frames, 15);
  EXPECT_EQ(on.face.frames, off.face.frames);
  EXPECT_EQ(on.face.min_mm, off.face.min_mm);
  EXPECT_EQ(on.face.max_mm, off.face.max_mm);
}

TEST(LostFaceBoxFromTop, ATopThatRunsUpTheWallBehindIsNotTaken) {
  // A wall 250 mm behind the head lies within the band of its depth: the top's scan runs up it
  // (to two head heights above T), further than half a box from HeadCentre(T), and is not
  // taken: the box stays where it is without the switch.
  const TurnedAway on = RunTurnedAwayHeadCentre(true, 2750),
                   off = RunTurnedAwayHeadCentre(false, 2750);
  ASSERT_GE(on.away.frames, 50);
  EXPECT_EQ(on.away.frames, off.away.frames);
  EXPECT_EQ(on.away.min_mm, off.away.min_mm);
  EXPECT_EQ(on.away.max_mm, off.away.max_mm);
}

// silhouette_box_at_edge: the same person (the head the reported box's size) steps right at
// 0.15 m/s from 4 s until their head runs 40 mm past the image's right edge, and stands there.
// Returns the reported centre's column minus the head's over the frames from 7 s on on which it
// counted, the lowest and highest.
CentreOffsets RunHeadAtTheEdge(bool at_edge) {
  TrackerParams p = Heed(true);
  p.report_head_centre = true;
  p.silhouette_box_at_edge = at_edge;
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  CentreOffsets c;
  for (int i = 0; i * kDt < 9.0; ++i) {
    const double t = i * kDt;
    testing::Scene scene;
    scene.background_z_mm = 4000;
    testing::SceneHead head;
    head.centre_mm =
        Eigen::Vector3d(std::min(450.0 + 150.0 * std::max(0.0, t - 4.0), 655.0), -150, 2500);
    head.semi_x_mm = p.head_box_width_mm / 2;
    head.semi_y_mm = p.head_box_height_mm / 2;
    head.body = true;
    scene.heads = {head};
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    const TrackerOutput out = tracker.Step(f);
    if (t < 7.0) continue;
    for (const HeadReport& h : out.heads) {
      if (!h.updated || !h.person_told || !(h.since_person_s < p.gamma_face_s) ||
          (h.p_LoH_L_mm - head.centre_mm).norm() > 200)
        continue;
      const double du = cam.Project(h.p_LoH_L_mm).x() - cam.Project(head.centre_mm).x();
      c.min_mm = std::min(c.min_mm, du);
      c.max_mm = std::max(c.max_mm, du);
      ++c.frames;
    }
  }
  return c;
}

TEST(SilhouetteBoxAtEdge, AHeadPastTheImagesEdgeIsPlacedByItsInnerSide) {
  const CentreOffsets on = RunHeadAtTheEdge(true), off = RunHeadAtTheEdge(false);
  ASSERT_GE(on.frames, 25);
  ASSERT_GE(off.frames, 25);
  // On: the box's left side on the head's (its centre within 2 px of the head's). Off: T, the
  // mean of the head's visible part, puts it more than 2.5 px inside (3.2 px).
  EXPECT_LT(std::max(std::abs(on.min_mm), std::abs(on.max_mm)), 2.0);
  EXPECT_LT(off.max_mm, -2.5);
}

// explore_after_turn: the unit turns by `turn_rad` over five frames from 1 s on (the test moving
// it as the controlling process or the search would) and stands; a faceless person on a body
// before the wall stands 2.5 m away at the centre of the view it turned to (with 0.45 rad, 26
// degrees to the side of the home view, outside its 31-degree view), there from the first still
// frame on (as if they had walked in behind the turn). Returns the frames from the first still
// frame after the turn to the first with a head state reported on the person (-1: none within the
// run), and the depths the exploration's regular step scanned, frame by frame.
struct AfterTurn {
  int found_after = -1;
  std::vector<double> regular_depths;
};

AfterTurn RunTurnToPerson(bool explore_after_turn, double turn_rad) {
  TrackerParams p = Heed(true);
  p.explore_after_turn = explore_after_turn;
  const RigGeometry rig;
  Tracker tracker(p, rig);
  const CameraModel cam;
  // The person where the view's centre is after the turn (base frame P).
  const Eigen::Vector3d person_P = X_PL(rig, turn_rad, 0.0) * Eigen::Vector3d(0, -150, 2500);
  const int turn_from = 15, turn_frames = 5, still_from = turn_from + turn_frames;
  AfterTurn r;
  for (int i = 0; i * kDt < 5.0; ++i) {
    const double t = i * kDt;
    PanTiltState pt;
    pt.pan_rad = turn_rad * std::clamp(static_cast<double>(i - turn_from) / turn_frames, 0.0, 1.0);
    pt.moving = i >= turn_from && i < still_from;
    testing::Scene scene;
    scene.background_z_mm = 4000;
    testing::SceneHead head;
    head.centre_mm = X_PL(rig, pt.pan_rad, 0.0).inverse() * person_P;
    head.body = true;
    if (i >= still_from) scene.heads = {head};
    StereoFrame f = testing::MakeFrame(cam, scene, t, DepthSource::kDepth, pt);
    f.known_faces = std::vector<KnownFace>{};
    const TrackerOutput out = tracker.Step(f);
    r.regular_depths.push_back(out.explored_depth_mm);
    if (i < still_from) continue;
    for (const HeadReport& h : out.heads)
      if (r.found_after < 0 && (h.p_LoH_L_mm - head.centre_mm).norm() < 200)
        r.found_after = i - still_from;
  }
  return r;
}

TEST(ExploreAfterTurn, APersonTheTurnBroughtIntoTheViewIsFoundWithinOneFastCycle) {
  const AfterTurn on = RunTurnToPerson(true, 0.45), off = RunTurnToPerson(false, 0.45);
  // On: the whole depth cycle in the five still frames after the turn, the person's head found
  // in them. Off: one depth a step, the person found when the 2.6 s cycle reaches 2.5 m again
  // (more than a second later).
  ASSERT_GE(on.found_after, 0);
  EXPECT_LE(on.found_after, 5);
  ASSERT_GE(off.found_after, 0);
  EXPECT_GT(off.found_after, 15);
  // The extra depths come on top of the regular step: its cycle goes on as without the switch.
  EXPECT_EQ(on.regular_depths, off.regular_depths);
  // A turn under explore_turn_fraction of the view (0.03 rad of its 0.54) brings no fast cycle:
  // the person is found when the regular cycle reaches them, as without the switch.
  const AfterTurn small = RunTurnToPerson(true, 0.03), small_off = RunTurnToPerson(false, 0.03);
  ASSERT_GE(small_off.found_after, 0);
  EXPECT_GT(small_off.found_after, 15);
  EXPECT_EQ(small.found_after, small_off.found_after);
}

}  // namespace silhouette_test
}  // namespace heed
