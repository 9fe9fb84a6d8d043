// blazeface_faces on rendered people and pictures: BlazeFace and the frontal Haar cascade, side by
// side, on the same face tries (each person's ground-truth head box as the expected face, the
// region a head width wider on each side, every third frame of the first 8 s, pan/tilt at home).
// A try counts as found when the detection's centre lies in the person's head box; any other
// detection is a false face. Faces are split by the simulator's own label: frontal (face_visible:
// |yaw| and |pitch| <= 30 degrees, half the head visible) and turned (the rest with |yaw| <= 90).
// Pictures: the picture's visible box as the region, half its width as the expected face.
// Printed besides: BlazeFace's width and centre against the cascade's on the same face
// (blazeface_box_ratio, blazeface_box_shift), its scores on heads and pictures
// (blazeface_min_score) and its turn by the true yaw (blazeface_max_turn).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "heed/scenes/scenario.h"
#include "heed/sim/scenario_world.h"
#include "heed/tracker/face_detector.h"
#include "source_tree.h"

namespace heed::sim {
namespace blazeface_rendered_test {

namespace fs = std::filesystem;

struct Tally {
  int tries = 0, found = 0, false_faces = 0;
};
struct Counts {
  Tally frontal, turned, pictures;
  bool same_on_two_threads = true;
  int threads_checked = 0;
  double width_ratio_sum = 0, dy_sum = 0;
  int width_ratios = 0;
  // |turn| of BlazeFace's detections on the head by the true |yaw| in 15 degree bins.
  double turn_sum[6] = {}, turn_max[6] = {}, turn_min[6] = {9, 9, 9, 9, 9, 9};
  int turn_n[6] = {};
  float person_score_min = 1, picture_score_max = 0, picture_turn_min = 9;
};

void Count(const std::optional<cv::Rect>& face, const cv::Rect2d& head, Tally* t) {
  ++t->tries;
  if (!face) return;
  const cv::Point2d c(face->x + face->width / 2.0, face->y + face->height / 2.0);
  if (head.contains(c))
    ++t->found;
  else
    ++t->false_faces;
}

// [0]: Haar, [1]: BlazeFace.
std::array<Counts, 2> Measure(const std::string& scene, int frames) {
  scenes::Scenario s = scenes::LoadScenario(heed::test::SourceDir() + "/scenes/" + scene + ".yaml");
  s.seed = 1;
  const fs::path dir = fs::temp_directory_path() / ("heed_blazeface_" + scene);
  ScenarioCamera camera(s, dir, nullptr, 1);
  TrackerParams haar_params, blaze_params;
  blaze_params.blazeface_faces = true;
  blaze_params.blazeface_box_ratio = 1.0;  // the boxes as the model gives them
  blaze_params.blazeface_box_shift = 0.0;
  FaceDetector haar{haar_params}, blaze{blaze_params};
  EXPECT_TRUE(blaze.UsesBlazeFace());
  std::array<Counts, 2> counts;
  StereoFrame frame;
  cv::Mat grey;
  for (int i = 0; i < frames && camera.Grab(&frame); ++i) {
    if (i % 3 != 0) continue;
    cv::cvtColor(frame.left_bgr, grey, cv::COLOR_BGR2GRAY);
    const cv::Rect image(0, 0, grey.cols, grey.rows);
    const FrameGroundTruth& gt = camera.LastGroundTruth();
    for (const PersonGroundTruth& p : gt.people) {
      if (!p.in_front || p.head_box_pixels.area() < 64 || p.visible_fraction < 0.5) continue;
      if (!p.face_visible && std::fabs(p.face_yaw_deg) > 90) continue;
      const cv::Rect B(cvRound(p.head_box_px.x), cvRound(p.head_box_px.y),
                       cvRound(p.head_box_px.width), cvRound(p.head_box_px.height));
      const cv::Rect region =
          cv::Rect(B.x - B.width, B.y - B.width / 2, 3 * B.width, B.height + B.width) & image;
      std::optional<cv::Rect> faces[2];
      for (int k = 0; k < 2; ++k) {
        FaceDetector& d = k == 0 ? haar : blaze;
        faces[k] = d.Detect(grey, region, B, frame.left_bgr);
        Count(faces[k], p.head_box_px, p.face_visible ? &counts[k].frontal : &counts[k].turned);
      }
      for (const auto& d : blaze.BlazeFaceDetections(frame.left_bgr, region, B)) {
        const cv::Point2d c(d.box.x + d.box.width / 2.0, d.box.y + d.box.height / 2.0);
        if (!p.head_box_px.contains(c)) continue;
        const int bin = std::min(5, static_cast<int>(std::fabs(p.face_yaw_deg) / 15));
        counts[1].person_score_min = std::min(counts[1].person_score_min, d.score);
        counts[1].turn_sum[bin] += std::fabs(d.turn);
        counts[1].turn_max[bin] =
            std::max(counts[1].turn_max[bin], static_cast<double>(std::fabs(d.turn)));
        counts[1].turn_min[bin] =
            std::min(counts[1].turn_min[bin], static_cast<double>(std::fabs(d.turn)));
        ++counts[1].turn_n[bin];
      }
      if (faces[0] && faces[1]) {  // BlazeFace's width over the cascade's, on the same face
        counts[1].width_ratio_sum += static_cast<double>(faces[1]->width) / faces[0]->width;
        counts[1].dy_sum +=
            (faces[1]->y + faces[1]->height / 2.0 - faces[0]->y - faces[0]->height / 2.0) /
            faces[1]->width;
        ++counts[1].width_ratios;
      }
      // The same boxes whatever OpenCV's thread count, on rendered faces.
      if (p.face_visible && counts[1].threads_checked < 3) {
        const int threads = cv::getNumThreads();
        cv::setNumThreads(1);
        const auto one = blaze.BlazeFaceBoxes(frame.left_bgr, region, B);
        cv::setNumThreads(2);
        const auto two = blaze.BlazeFaceBoxes(frame.left_bgr, region, B);
        cv::setNumThreads(threads);
        if (!one.empty()) ++counts[1].threads_checked;
        counts[1].same_on_two_threads = counts[1].same_on_two_threads && one == two;
      }
    }
    for (const ObjectGroundTruth& o : gt.objects) {
      if (o.kind != ObjectKind::kPicture || o.visible_box_pixels.area() < 400) continue;
      const cv::Rect& v = o.visible_box_pixels;
      const cv::Rect B(v.x + v.width / 4, v.y + v.height / 6, v.width / 2, v.width / 2);
      for (int k = 0; k < 2; ++k) {
        FaceDetector& d = k == 0 ? haar : blaze;
        // Any face on a picture is a false face of a person.
        ++counts[k].pictures.tries;
        if (k == 1)
          for (const auto& f : blaze.BlazeFaceDetections(frame.left_bgr, v & image, B)) {
            counts[1].picture_score_max = std::max(counts[1].picture_score_max, f.score);
            counts[1].picture_turn_min = std::min(counts[1].picture_turn_min, std::fabs(f.turn));
          }
        if (d.Detect(grey, v & image, B, frame.left_bgr)) ++counts[k].pictures.false_faces;
      }
    }
  }
  fs::remove_all(dir);
  for (int k = 0; k < 2; ++k) {
    const Counts& c = counts[k];
    std::printf(
        "%-16s %-9s frontal %3d/%3d (false %d)  turned %3d/%3d (false %d)  "
        "pictures %d/%d\n",
        scene.c_str(), k == 0 ? "haar" : "blazeface", c.frontal.found, c.frontal.tries,
        c.frontal.false_faces, c.turned.found, c.turned.tries, c.turned.false_faces,
        c.pictures.false_faces, c.pictures.tries);
  }
  if (counts[1].width_ratios > 0)
    std::printf("%-16s width blazeface / haar %.3f, centre %.3f widths lower, over %d faces\n",
                scene.c_str(), counts[1].width_ratio_sum / counts[1].width_ratios,
                counts[1].dy_sum / counts[1].width_ratios, counts[1].width_ratios);
  std::printf("%-16s scores: on heads >= %.3f, on pictures <= %.3f (|turn| >= %.2f)\n",
              scene.c_str(), counts[1].person_score_min, counts[1].picture_score_max,
              counts[1].picture_turn_min);
  for (int b = 0; b < 6; ++b)
    if (counts[1].turn_n[b] > 0)
      std::printf("%-16s |yaw| %2d-%2d deg: |turn| mean %.2f min %.2f max %.2f (%d)\n",
                  scene.c_str(), 15 * b, 15 * b + 15, counts[1].turn_sum[b] / counts[1].turn_n[b],
                  counts[1].turn_min[b], counts[1].turn_max[b], counts[1].turn_n[b]);
  return counts;
}

TEST(BlazeFaceRenderedTest, FindsRenderedFacesAndIsTheSameOnTwoThreads) {
  std::array<Counts, 2> total;
  for (const char* scene : {"default", "group_face_turn", "dark_skin", "child_near", "walker_by",
                            "painted_face", "cartoon_face"}) {
    const std::array<Counts, 2> c = Measure(scene, 120);
    for (int k = 0; k < 2; ++k) {
      for (auto [a, b] :
           {std::pair{&total[k].frontal, &c[k].frontal}, std::pair{&total[k].turned, &c[k].turned},
            std::pair{&total[k].pictures, &c[k].pictures}}) {
        a->tries += b->tries;
        a->found += b->found;
        a->false_faces += b->false_faces;
      }
    }
    EXPECT_TRUE(c[1].same_on_two_threads) << scene;
    total[1].threads_checked += c[1].threads_checked;
  }
  for (int k = 0; k < 2; ++k)
    std::printf(
        "%-16s %-9s frontal %3d/%3d (false %d)  turned %3d/%3d (false %d)  "
        "pictures %d/%d\n",
        "all", k == 0 ? "haar" : "blazeface", total[k].frontal.found, total[k].frontal.tries,
        total[k].frontal.false_faces, total[k].turned.found, total[k].turned.tries,
        total[k].turned.false_faces, total[k].pictures.false_faces, total[k].pictures.tries);
  EXPECT_GT(total[1].threads_checked, 0);
  ASSERT_GT(total[1].frontal.tries, 50);
  // BlazeFace finds most rendered frontal faces and no fewer than the cascade.
  EXPECT_GT(total[1].frontal.found, total[1].frontal.tries / 2);
  EXPECT_GE(total[1].frontal.found, total[0].frontal.found);
}

}  // namespace blazeface_rendered_test
}  // namespace heed::sim
