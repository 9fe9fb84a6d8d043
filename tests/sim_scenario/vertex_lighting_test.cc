// The people lit per vertex (RendererConfig::vertex_lighting_dynamic) in the suite's own scenes:
// frames of `default`, `dim_light`, `dark_skin` and `drink_cup_front` (a person at 1.4 m, the
// largest triangles) every 2 s, rendered with the lights per vertex and per pixel from the rig's
// start pose, no sensor effects. The people's pixels differ by about a grey level on average
// and by 6 levels at the 99th percentile (sim/README.md, Renderer, gives the figures); the depth
// and the ids are the same bytes.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "heed/scenes/scenario.h"
#include "heed/sim/scenario_world.h"
#include "heed/sim/stereo_head.h"
#include "heed/tracker/geometry.h"
#include "source_tree.h"

namespace heed::sim {
namespace vertex_lighting_test {

namespace fs = std::filesystem;

TEST(VertexLighting, SuiteScenesPeopleBarelyChange) {
  for (const std::string name : {"default", "dim_light", "dark_skin", "drink_cup_front"}) {
    const scenes::Scenario s =
        scenes::LoadScenario(test::SourceDir() + "/scenes/" + name + ".yaml");
    const fs::path dir = fs::temp_directory_path() / ("heed_vertex_lighting_" + name);
    ScenarioWorld w = BuildWorld(s, dir);
    StereoHeadConfig config;
    config.camera = s.rig.camera;
    config.renderer.vertex_lighting_dynamic = true;
    StereoHead vertex(config);
    config.renderer.vertex_lighting_dynamic = false;
    StereoHead pixel(config);
    const Eigen::Isometry3d X_WL =
        heed::X_WP(s.rig.position_W_mm.x(), s.rig.position_W_mm.y(), s.rig.geometry.base_height_mm,
                   s.rig.yaw_rad) *
        heed::X_PL(s.rig.geometry, s.rig.initial_pan_rad, s.rig.initial_tilt_rad);
    std::vector<int> hist(256, 0);
    long long pixels = 0, sum = 0, large = 0, large_on_edge = 0;
    for (double t = 0.5; t < s.duration_s; t += 2.0) {
      PoseWorld(s, t, X_WL.translation(), &w);
      const RenderRequest only_left{false, false};
      const StereoImages a = vertex.Render(*w.world, t, X_WL, only_left);
      const StereoImages b = pixel.Render(*w.world, t, X_WL, only_left);
      ASSERT_EQ(cv::norm(a.ids, b.ids, cv::NORM_INF), 0.0) << name << " t " << t;
      EXPECT_EQ(cv::norm(a.depth_mm, b.depth_mm, cv::NORM_INF), 0.0) << name << " t " << t;
      cv::Mat ga, gb, diff;
      cv::cvtColor(a.left_bgr, ga, cv::COLOR_BGR2GRAY);
      cv::cvtColor(b.left_bgr, gb, cv::COLOR_BGR2GRAY);
      cv::absdiff(ga, gb, diff);
      for (int r = 0; r < diff.rows; ++r)
        for (int c = 0; c < diff.cols; ++c) {
          if (static_cast<std::uint32_t>(a.ids.at<int>(r, c)) < kPersonInstanceBase) continue;
          const int d = diff.at<unsigned char>(r, c);
          ++hist[d];
          ++pixels;
          sum += d;
          if (d <= 16) continue;
          ++large;
          const int id = a.ids.at<int>(r, c);
          bool edge = false;  // a 4-neighbour shows another surface
          for (const auto& [dr, dc] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
            const int rr = std::clamp(r + dr, 0, diff.rows - 1);
            const int cc = std::clamp(c + dc, 0, diff.cols - 1);
            edge |= a.ids.at<int>(rr, cc) != id;
          }
          large_on_edge += edge;
        }
    }
    fs::remove_all(dir);
    ASSERT_GT(pixels, 1000) << name;
    int max_diff = 255, p99 = 0;
    while (hist[max_diff] == 0) --max_diff;
    for (long long below = 0; p99 < 255 && (below += hist[p99]) < 0.99 * pixels;) ++p99;
    const double mean = static_cast<double>(sum) / static_cast<double>(pixels);
    std::printf(
        "%s: %lld people's pixels, grey difference mean %.2f, 99th percentile %d, max %d; "
        "%lld differ by more than 16, %lld of them on an outline\n",
        name.c_str(), pixels, mean, p99, max_diff, large, large_on_edge);
    EXPECT_LT(mean, 2.0) << name;
    EXPECT_LE(p99, 12) << name;
  }
}

}  // namespace vertex_lighting_test
}  // namespace heed::sim
