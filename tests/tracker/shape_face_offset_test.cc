// heed's shape_face_offset (params.h): on frames without a face detection the head shape's
// rectangle is moved by its offset from the face found on the last face frames, so T does not
// jump between the face (every face try) and where the head's J is densest (hair of the skin's
// colour above the face, which a skin model learnt from the face takes in).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "heed/tracker/geometry.h"
#include "heed/tracker/tracker.h"
#include "synthetic_scene.h"

namespace heed {
namespace shape_face_offset_test {

using testing::DepthSource;

const Eigen::Vector3d kHead(0, -100, 1800);
const cv::Vec3b kTone9(42, 49, 58);  // Monk 9 (0x3a312a): the fixed bounds reject it (V < 89)

// A dark face (the fixed bounds reject it, so its head uses the skin model learnt from the face)
// on a body, with a wide cap of hair of the skin's colour (a little darker, a little redder) in
// a disc standing 40 mm behind the face and reaching 70 mm above it, as an afro does.
testing::Scene PersonWithHair(const cv::Vec3b& skin = kTone9,
                              const cv::Vec3b& hair_bgr = {36, 44, 56}) {
  testing::Scene scene;
  scene.background_z_mm = 3500;
  testing::SceneHead face;
  face.centre_mm = kHead;
  face.bgr = skin;
  face.body = true;
  testing::SceneHead hair;
  hair.centre_mm = kHead + Eigen::Vector3d(0, -45, 40);
  hair.semi_x_mm = 100;
  hair.semi_y_mm = 110;
  hair.bgr = hair_bgr;
  scene.heads.push_back(face);
  scene.heads.push_back(hair);
  return scene;
}

struct OffsetRun {
  int face_frames = 0, shape_frames = 0;
  double face_y_mm = 0.0, shape_y_mm = 0.0;  // mean T_y on each kind of frame
  std::vector<std::string> lines;            // every output, for comparing two runs
};

// T (report_head_centre off) of the head near the face over a still scene, the face given as
// a known face when `face` is true, from the second second on.
OffsetRun RunStill(bool offset, bool face, const testing::Scene& scene, int frames = 60) {
  TrackerParams p = testing::ParamsReportingT();
  p.head_search = false;
  p.shape_face_offset = offset;
  Tracker tracker(p, RigGeometry());
  const CameraModel cam;
  OffsetRun r;
  for (int i = 0; i < frames; ++i) {
    StereoFrame f = testing::MakeFrame(cam, scene, i / 15.0, DepthSource::kDepth);
    f.known_faces = std::vector<KnownFace>{};
    if (face) f.known_faces->push_back({*FaceRect(cam, kHead, 140, 168)});
    const TrackerOutput out = tracker.Step(f);
    for (const HeadReport& h : out.heads) {
      char line[160];
      std::snprintf(line, sizeof line, "%d %d %.3f %.3f %.3f", i, h.id, h.p_LoH_L_mm.x(),
                    h.p_LoH_L_mm.y(), h.p_LoH_L_mm.z());
      r.lines.push_back(line);
      if (i < 15 || !h.updated || std::abs(h.p_LoH_L_mm.x() - kHead.x()) > 100 ||
          std::abs(h.p_LoH_L_mm.z() - kHead.z()) > 200)
        continue;
      if (h.face_found) {
        r.face_y_mm += h.p_LoH_L_mm.y();
        ++r.face_frames;
      } else {
        r.shape_y_mm += h.p_LoH_L_mm.y();
        ++r.shape_frames;
      }
    }
  }
  if (r.face_frames > 0) r.face_y_mm /= r.face_frames;
  if (r.shape_frames > 0) r.shape_y_mm /= r.shape_frames;
  return r;
}

TEST(ShapeFaceOffset, TBetweenFaceTriesStaysWhereTheFacePlacesIt) {
  const OffsetRun off = RunStill(false, true, PersonWithHair());
  const OffsetRun on = RunStill(true, true, PersonWithHair());
  std::printf(
      "T_y on face frames / shape frames: without %.1f / %.1f mm (%d / %d), with %.1f / "
      "%.1f mm (%d / %d)\n",
      off.face_y_mm, off.shape_y_mm, off.face_frames, off.shape_frames, on.face_y_mm, on.shape_y_mm,
      on.face_frames, on.shape_frames);
  ASSERT_GE(off.face_frames, 10);
  ASSERT_GE(off.shape_frames, 20);
  ASSERT_GE(on.face_frames, 10);
  ASSERT_GE(on.shape_frames, 20);
  // Without the offset the shape's rectangle climbs into the hair between face tries.
  EXPECT_LT(off.shape_y_mm, off.face_y_mm - 10.0);  // 13 mm
  // With it T between face tries stays where the face places it.
  EXPECT_NEAR(on.shape_y_mm, on.face_y_mm, 3.0);  // 0 mm
}

TEST(ShapeFaceOffset, AHeadWithoutAFaceIsAsBefore) {
  // No face is found, so no offset is learnt: every output is the same with the switch. (A skin
  // the fixed bounds pass, so the head forms without a face.)
  const testing::Scene light = PersonWithHair({100, 140, 200}, {90, 125, 180});
  const OffsetRun off = RunStill(false, false, light, 45);
  const OffsetRun on = RunStill(true, false, light, 45);
  ASSERT_FALSE(off.lines.empty());
  EXPECT_EQ(on.lines, off.lines);
}

}  // namespace shape_face_offset_test
}  // namespace heed
