// background_heads: a head state that shows neither a face nor motion over background_after_s of
// still frames is background (a skin-coloured patch of the wall behind the people): it is
// removed and not created there again unless motion is seen there. A person with a face, and a
// faceless head that sways, keep their states; a patch that starts to move is a head again.
// Synthetic scenes: skin-coloured discs before a textured wall, faces supplied where a person
// faces the robot.
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "heed/tracker/head_state.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace background_test {

using testing::DepthSource;

TrackerParams Heed(bool background) {
  TrackerParams p;
  p.report_head_centre = false;
  p.head_search = false;  // the unit stays still: motion can be seen on every frame
  p.background_heads = background;
  return p;
}

struct Disc {
  Eigen::Vector3d centre_mm;
  bool face = false;  // a face is supplied (the person faces the robot)
};

// One still frame of the discs before a textured wall at 4 m.
TrackerOutput StepWith(Tracker* tracker, const std::vector<Disc>& discs, double t_s) {
  const CameraModel cam;
  testing::Scene scene;
  scene.background_z_mm = 4000;
  std::vector<KnownFace> faces;
  for (const Disc& d : discs) {
    testing::SceneHead h;
    h.centre_mm = d.centre_mm;
    scene.heads.push_back(h);
    if (d.face) faces.push_back({*FaceRect(cam, d.centre_mm, 140, 168)});
  }
  StereoFrame f = testing::MakeFrame(cam, scene, t_s, DepthSource::kDepth);
  f.known_faces = faces;
  return tracker->Step(f);
}

// The head reported nearest to p (within 150 mm), if any.
const HeadReport* Near(const TrackerOutput& out, const Eigen::Vector3d& p) {
  const HeadReport* best = nullptr;
  for (const HeadReport& h : out.heads)
    if ((h.p_LoH_L_mm - p).norm() < 150 &&
        (!best || (h.p_LoH_L_mm - p).norm() < (best->p_LoH_L_mm - p).norm()))
      best = &h;
  return best;
}

constexpr double kDt = 1 / 15.0;

struct PatchRun {
  int frames_reported_late = 0;  // frames from 4 s on with a head on the patch
  int ids_on_patch = 0;          // head states created on it over the run
  int frames_late = 0;
};

// A still skin-coloured patch (a disc without a face) at 3 m for 8 s.
PatchRun StillPatch(bool background) {
  Tracker tracker(Heed(background), RigGeometry());
  const Eigen::Vector3d patch(400, 0, 3000);
  PatchRun r;
  std::map<int, bool> ids;
  for (int i = 0; i * kDt < 8.0; ++i) {
    const double t = i * kDt;
    const TrackerOutput out = StepWith(&tracker, {{patch}}, t);
    const HeadReport* h = Near(out, patch);
    if (h) ids[h->id] = true;
    if (t >= 4.0) {
      ++r.frames_late;
      if (h) ++r.frames_reported_late;
    }
  }
  r.ids_on_patch = static_cast<int>(ids.size());
  return r;
}

TEST(BackgroundHeads, AStillFacelessPatchIsRemovedAndNotCreatedAgain) {
  const PatchRun off = StillPatch(false);
  const PatchRun on = StillPatch(true);
  // Off: the patch is a head state for the whole run.
  EXPECT_EQ(off.frames_reported_late, off.frames_late);
  // On: removed after background_after_s of still frames and never created there again, though
  // the exploration's cycle (2.6 s) passes its depth twice more.
  EXPECT_EQ(on.frames_reported_late, 0);
  EXPECT_EQ(on.ids_on_patch, 1);
}

TEST(BackgroundHeads, APersonWithAFaceAndASwayingHeadKeepTheirStates) {
  Tracker tracker(Heed(true), RigGeometry());
  const Eigen::Vector3d person(-350, -100, 2000);
  std::optional<int> person_id, sway_id;
  bool person_kept = true, sway_kept = true;
  for (int i = 0; i * kDt < 8.0; ++i) {
    const double t = i * kDt;
    // Someone standing turned away sways: 30 mm sideways at 0.4 Hz.
    const Eigen::Vector3d sway(450 + 30 * std::sin(2 * M_PI * 0.4 * t), 0, 2500);
    const TrackerOutput out = StepWith(&tracker, {{person, true}, {sway, false}}, t);
    if (t < 3.0) continue;  // both found by the exploration's first cycle
    const HeadReport* p = Near(out, person);
    const HeadReport* s = Near(out, sway);
    if (!person_id && p) person_id = p->id;
    if (!sway_id && s) sway_id = s->id;
    person_kept = person_kept && p && p->id == person_id;
    sway_kept = sway_kept && s && s->id == sway_id;
  }
  EXPECT_TRUE(person_kept);
  EXPECT_TRUE(sway_kept);
}

TEST(BackgroundHeads, APatchThatStartsToMoveIsAHeadAgain) {
  Tracker tracker(Heed(true), RigGeometry());
  const Eigen::Vector3d still(400, 0, 3000);
  bool gone_before = false;
  std::optional<double> found_s;
  for (int i = 0; i * kDt < 9.0; ++i) {
    const double t = i * kDt;
    // Still until 5 s, then walking to the left at 0.3 m/s.
    const Eigen::Vector3d p =
        t < 5.0 ? still : Eigen::Vector3d(still - Eigen::Vector3d(300 * (t - 5.0), 0, 0));
    const TrackerOutput out = StepWith(&tracker, {{p}}, t);
    if (t >= 4.0 && t < 5.0 && out.heads.empty()) gone_before = true;
    if (t >= 5.0 && !found_s && Near(out, p)) found_s = t;
  }
  EXPECT_TRUE(gone_before);
  ASSERT_TRUE(found_s.has_value());
  // Found again within one exploration cycle (39 depths, 2.6 s) of starting to move.
  EXPECT_LT(*found_s - 5.0, 2.8);
}

// background_surface_test: a skin-coloured panel (a wooden shelf on the far wall) and a far
// head to its left, both at 6.5 m before a grey wall at 8 m, the depth map as noisy as stereo is
// there (disparity +-0.5 px in 4 px cells: 6.1-6.9 m). The exploration's J at 6.5 m +- 250
// mm holds the panel in patches, which pass the template score; on the skin mask within the
// depth a pixel of disparity spans the panel fills the strips, the head does not.
struct SurfaceRun {
  int on_panel = 0;  // head states created on the panel
  bool far_head = false;
};

SurfaceRun FarPanel(bool surface_test) {
  TrackerParams p = Heed(false);
  p.background_surface_test = surface_test;
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  testing::Scene scene;
  scene.background_z_mm = 8000;
  testing::SceneHead panel;
  // An ellipse 6 m across whose edge crosses the view at x = 1.1 m: the panel fills the view's
  // right part, its border about straight and vertical, like a shelf's side.
  panel.centre_mm = Eigen::Vector3d(4100, 0, 6500);
  panel.semi_x_mm = 3000;
  panel.semi_y_mm = 3000;
  testing::SceneHead head;
  head.centre_mm = Eigen::Vector3d(-900, -100, 6500);
  scene.heads = {panel, head};
  SurfaceRun r;
  std::map<int, bool> panel_ids;
  for (int i = 0; i * kDt < 6.0; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i * kDt, DepthSource::kDepth);
    for (int v = 0; v < f.depth_mm.rows; ++v)
      for (int u = 0; u < f.depth_mm.cols; ++u) {
        float& z = f.depth_mm.at<float>(v, u);
        if (z > 7000) continue;  // the wall at 8 m is not skin-coloured: left exact
        const double d = cam.DisparityPx(z) + testing::Noise(u, v, 4, 3) - 0.5;
        z = static_cast<float>(cam.DepthMm(d));
      }
    f.known_faces = std::vector<KnownFace>{};
    const TrackerOutput out = tracker.Step(f);
    for (const HeadReport& h : out.heads) {
      const Eigen::Vector3d& q = h.p_LoH_L_mm;
      if (q.x() > 1000 && q.z() > 5500) {
        panel_ids[h.id] = true;
      }
      if ((q - head.centre_mm).head<2>().norm() < 150 && std::abs(q.z() - 6500) < 800)
        r.far_head = true;
    }
  }
  r.on_panel = static_cast<int>(panel_ids.size());
  return r;
}

TEST(BackgroundSurfaceTest, ASkinColouredSurfaceAtANoisyDepthMakesNoHeadAFarHeadDoes) {
  const SurfaceRun off = FarPanel(false);
  const SurfaceRun on = FarPanel(true);
  EXPECT_GT(off.on_panel, 0);  // the panel's patches pass the exploration's template
  EXPECT_TRUE(off.far_head);
  EXPECT_EQ(on.on_panel, 0);
  EXPECT_TRUE(on.far_head);
}

}  // namespace background_test
}  // namespace heed
