// A recording that fails part-way (a full disk) stops recording, never the run: the session
// keeps every whole frame before the failure and the sinks after the recorder (the scorer, its
// metrics) see every frame to the end.

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/io/session.h"
#include "heed/loop/loop.h"
#include "heed/loop/sinks.h"

namespace heed::loop {
namespace recorder_test {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class FakeCamera final : public StereoCamera {
 public:
  explicit FakeCamera(int frames) : frames_(frames) {}
  bool Grab(StereoFrame* f) override {
    if (grabs_ >= frames_) return false;
    f->camera = CameraModel::MegaDcs320x240();
    f->timestamp_s = 0.1 * grabs_++;
    f->left_bgr = cv::Mat(f->camera.height_px, f->camera.width_px, CV_8UC3, cv::Scalar::all(90));
    f->right_bgr = f->left_bgr.clone();
    return true;
  }
  CameraModel Model() const override { return CameraModel::MegaDcs320x240(); }
  std::string Describe() const override { return "fake"; }

 private:
  int frames_, grabs_ = 0;
};

TEST(RecorderTest, AFullDiskStopsTheRecordingNotTheRun) {
  const fs::path dir = fs::temp_directory_path() / "heed_recorder_full_disk";
  fs::remove_all(dir);
  io::SessionWriter writer((dir / "session").string(),
                           io::SessionInfo{CameraModel::MegaDcs320x240(), {}, "fake"});
  // The real writer for four frames; the fifth fails half-way, after its left image was begun,
  // as a write refused by a full disk does.
  int calls = 0;
  RecorderSink recorder([&](const StereoFrame& frame, const nlohmann::json* truth) {
    if (++calls == 5) {
      std::ofstream(dir / "session" / "left" / "000004.png") << "\x89PNG\r\n";
      throw std::runtime_error((dir / "session" / "left" / "000004.png").string() +
                               ": cannot write image (No space left on device)");
    }
    writer.Append(frame, truth);
  });
  std::int64_t after_recorder = 0;
  bool ended = false;
  CallbackSink scorer_stand_in([&](const FrameEvent&) { ++after_recorder; });
  struct End final : Sink {
    bool* ended;
    void OnFrame(const FrameEvent&) override {}
    void OnEnd(const Result& r) override { *ended = r.reason == EndReason::kEndOfStream; }
  } end;
  end.ended = &ended;

  FakeCamera camera(10);
  Tracker tracker(TrackerParams{}, RigGeometry{});
  Loop loop(camera, nullptr, tracker, {});
  loop.AddSink(&recorder);
  loop.AddSink(&scorer_stand_in);
  loop.AddSink(&end);
  const Result r = loop.Run();

  EXPECT_EQ(r.reason, EndReason::kEndOfStream);
  EXPECT_EQ(r.frames, 10);
  EXPECT_EQ(after_recorder, 10);
  EXPECT_TRUE(ended);
  EXPECT_EQ(recorder.frames(), 4);
  EXPECT_EQ(calls, 5);  // no further attempt after the failure
  EXPECT_THAT(recorder.error(), HasSubstr("000004.png: cannot write image (No space left"));
  EXPECT_THAT(recorder.error(), HasSubstr("recording stopped after 4 frames"));
  // The session holds the four whole frames and opens without complaint.
  const io::SessionReader session((dir / "session").string());
  EXPECT_EQ(session.frame_count(), 4u);
  EXPECT_TRUE(session.warnings().empty());
  fs::remove_all(dir);
}

}  // namespace recorder_test
}  // namespace heed::loop
