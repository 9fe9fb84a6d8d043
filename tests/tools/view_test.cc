// The live view: its wire format between heed and heed-view, the viewer process going away
// without killing heed, the panel's layout, and heed-view refusing to start without a display.

#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/view/panel.h"
#include "heed/view/stream.h"

namespace heed::view {
namespace view_test {

using ::testing::HasSubstr;

cv::Mat Pattern(int w, int h) {
  cv::Mat m(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<cv::Vec3b>(y, x) = cv::Vec3b(x % 256, y % 256, (x + y) % 256);
  return m;
}

TEST(ViewTest, FramesRoundTripOverASocket) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  const cv::Mat a = Pattern(97, 31), b = Pattern(320, 240);
  std::thread writer([&] {
    EXPECT_TRUE(WriteViewFrame(fds[0], a));
    EXPECT_TRUE(WriteViewFrame(fds[0], b(cv::Rect(10, 10, 50, 40))));  // a non-continuous view
    close(fds[0]);
  });
  cv::Mat got;
  ASSERT_TRUE(ReadViewFrame(fds[1], &got));
  EXPECT_EQ(cv::norm(got, a, cv::NORM_INF), 0.0);
  ASSERT_TRUE(ReadViewFrame(fds[1], &got));
  EXPECT_EQ(got.size(), cv::Size(50, 40));
  EXPECT_EQ(cv::norm(got, b(cv::Rect(10, 10, 50, 40)), cv::NORM_INF), 0.0);
  EXPECT_FALSE(ReadViewFrame(fds[1], &got));  // clean end
  writer.join();
  close(fds[1]);
}

TEST(ViewTest, GarbageAndCutStreamsAreNamed) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  ASSERT_EQ(write(fds[0], "P6\n320 240\n255\n", 15), 15);
  close(fds[0]);
  cv::Mat got;
  try {
    ReadViewFrame(fds[1], &got);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not start with HVF1"));
  }
  close(fds[1]);

  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  const char header[12] = {'H', 'V', 'F', '1', 4, 0, 0, 0, 4, 0, 0, 0};
  ASSERT_EQ(write(fds[0], header, 12), 12);
  ASSERT_EQ(write(fds[0], "abc", 3), 3);  // 48 bytes announced, 3 sent
  close(fds[0]);
  try {
    ReadViewFrame(fds[1], &got);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cut inside a frame's pixels"));
  }
  close(fds[1]);
}

// Found by fuzzing: the header alone of an 8192 x 8192 frame made the reader allocate 200 MB
// before the first pixel (a timeout under ASan). A frame cut short leaves the last one as it was;
// frames larger than the reader's 1 MB steps, and of a changing size, still arrive whole.
TEST(ViewTest, ACutFrameClaimsNoMemoryForPixelsThatNeverCame) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  const cv::Mat big = Pattern(1024, 700), small = Pattern(64, 48);
  std::thread writer([&] {
    EXPECT_TRUE(WriteViewFrame(fds[0], big));
    EXPECT_TRUE(WriteViewFrame(fds[0], big));  // the same size: read in place
    EXPECT_TRUE(WriteViewFrame(fds[0], small));
    const char header[12] = {'H', 'V', 'F', '1', 0, 0x20, 0, 0, 0, 0x20, 0, 0};  // 8192 x 8192
    EXPECT_EQ(write(fds[0], header, 12), 12);
    EXPECT_EQ(write(fds[0], "\2", 1), 1);
    close(fds[0]);
  });
  cv::Mat got;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(ReadViewFrame(fds[1], &got));
    EXPECT_EQ(cv::norm(got, big, cv::NORM_INF), 0.0) << i;
  }
  ASSERT_TRUE(ReadViewFrame(fds[1], &got));
  EXPECT_EQ(cv::norm(got, small, cv::NORM_INF), 0.0);
  EXPECT_THAT([&] { ReadViewFrame(fds[1], &got); }, ::testing::ThrowsMessage<std::runtime_error>(
                                                        HasSubstr("cut inside a frame's pixels")));
  EXPECT_EQ(got.size(), small.size());
  EXPECT_EQ(cv::norm(got, small, cv::NORM_INF), 0.0);
  writer.join();
  close(fds[1]);
}

TEST(ViewTest, AViewerThatGoesAwayDoesNotKillTheSender) {
  // This viewer reads 100 bytes and exits, as heed-view does when its window is closed.
  ViewerProcess viewer("/bin/sh", {"-c", "head -c 100 >/dev/null"});
  const cv::Mat frame = Pattern(320, 240);
  bool gone = false;
  for (int i = 0; i < 500 && !gone; ++i) {
    gone = !viewer.Show(frame);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone);
  EXPECT_FALSE(viewer.open());
  EXPECT_FALSE(viewer.Show(frame));
}

// A viewer that never reads (stopped with SIGSTOP, a frozen window) must not block the sender:
// every Show returns at once and the frames it cannot take are dropped, and closing does not
// wait for it forever. (With a blocking write the first frame larger than the socket's buffer
// would hang here; the test then fails on ctest's timeout instead of passing.)
TEST(ViewTest, AStoppedViewerNeverBlocksTheSender) {
  const cv::Mat frame = Pattern(640, 480);  // 921,612 bytes: more than the socket buffers hold
  ViewerProcess viewer("/bin/sh", {"-c", "kill -STOP $$; cat >/dev/null"});
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(viewer.Show(frame)) << i;
  EXPECT_TRUE(viewer.open());
  EXPECT_EQ(viewer.sent(), 0);
  EXPECT_GE(viewer.dropped(), 98);  // all but the one being written and the one queued
  viewer.Close();                   // gives up on the stopped viewer after 1 s and kills it
  EXPECT_FALSE(viewer.open());
  EXPECT_FALSE(viewer.Show(frame));
  EXPECT_EQ(viewer.sent(), 0);
  EXPECT_EQ(viewer.dropped(), 100);
}

// A viewer that reads gets every frame when the sender is no faster than it.
TEST(ViewTest, AViewerThatKeepsUpGetsEveryFrame) {
  ViewerProcess viewer("/bin/sh", {"-c", "cat >/dev/null"});
  const cv::Mat frame = Pattern(64, 48);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(viewer.Show(frame));
    // Wait until the sender has written it before the next (at most 5 s).
    for (int k = 0; k < 500 && viewer.sent() + viewer.dropped() <= i; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  viewer.Close();
  EXPECT_EQ(viewer.sent(), 20);
  EXPECT_EQ(viewer.dropped(), 0);
}

TEST(ViewTest, AMissingViewerIsNamed) {
  try {
    ViewerProcess viewer("/nonexistent/heed-view", {});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/heed-view: cannot start the viewer"));
  }
}

TEST(ViewTest, PanelShowsTheImageAndTheMasksInTheirTiles) {
  const cv::Mat left(240, 320, CV_8UC3, cv::Scalar(0, 0, 200));  // red
  TrackerOutput out;
  HeadReport h;
  h.id = 4;
  h.face_rect_px = {100, 60, 40, 50};
  h.search_rect_px = {80, 40, 80, 90};
  out.heads.push_back(h);
  out.interested_id = 4;
  TrackerDebugImages debug;
  debug.skin_mask = cv::Mat(240, 320, CV_8U, cv::Scalar(0));
  debug.skin_mask(cv::Rect(160, 120, 160, 120)).setTo(255);  // bottom-right quarter is skin
  debug.depth_mm = cv::Mat(240, 320, CV_32F, cv::Scalar(1500.0f));
  const cv::Mat panel = ComposeViewPanel(left, out, debug, {0.2, -0.1, true}, "test");
  ASSERT_EQ(panel.size(), cv::Size(kPanelWidthPx, kPanelHeightPx));
  // Main tile: the red image, scaled x2 (a pixel away from every drawing).
  EXPECT_EQ(panel.at<cv::Vec3b>(400, 500), cv::Vec3b(0, 0, 200));
  // Skin tile (x 640..960, y 0..240): black top-left, white bottom-right.
  EXPECT_EQ(panel.at<cv::Vec3b>(60, 700), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(panel.at<cv::Vec3b>(200, 900), cv::Vec3b(255, 255, 255));
  // Motion tile: none given, so the grey "off" tile.
  EXPECT_EQ(panel.at<cv::Vec3b>(300, 900), cv::Vec3b(70, 70, 70));
  // Depth tile: 1.5 m is a valid depth, so coloured (not black, not grey).
  const cv::Vec3b d = panel.at<cv::Vec3b>(600, 900);
  EXPECT_NE(d, cv::Vec3b(0, 0, 0));
  EXPECT_NE(d, cv::Vec3b(70, 70, 70));
  // The interested head's box is drawn in green around the face rectangle (x2).
  EXPECT_EQ(panel.at<cv::Vec3b>(120 + 50, 200), cv::Vec3b(60, 220, 60));
}

#ifdef HEED_VIEWER
TEST(ViewTest, ViewerRefusesToStartWithoutADisplay) {
  const std::string command =
      std::string("env -u DISPLAY -u WAYLAND_DISPLAY ") + HEED_VIEWER + " </dev/null 2>&1";
  FILE* p = popen(command.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buffer[512] = {};
  const std::size_t n = fread(buffer, 1, sizeof(buffer) - 1, p);
  const int status = pclose(p);
  EXPECT_THAT(std::string(buffer, n), HasSubstr("no display: DISPLAY and WAYLAND_DISPLAY"));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}
#endif

}  // namespace view_test
}  // namespace heed::view
