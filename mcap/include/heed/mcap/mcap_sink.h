#pragma once
// The loop's MCAP sink (heed/loop/loop.h): `heed run/replay/live --mcap FILE` write the run as
// it happens, through the same RunWriter as `heed export-mcap`, so a run opens in Foxglove
// without a recording and an export. Each frame carries the images, the tracker's depth, its
// decisions and, in the simulator, the ground truth.

#include <string>

#include "heed/loop/loop.h"
#include "heed/mcap/run_writer.h"

namespace heed::mcap {

class McapSink final : public loop::Sink {
 public:
  /// Creates the file (throws std::runtime_error naming it when it cannot).
  McapSink(const std::string& path, const RunInfo& info, const WriterOptions& options = {});
  void OnFrame(const loop::FrameEvent& event) override;
  /// Finishes the file (summary and index), also after a stop or a device error, so what was
  /// run until then opens.
  void OnEnd(const loop::Result& result) override;

  std::int64_t frames_written() const { return writer_.frames_written(); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  RunWriter writer_;
  bool closed_ = false;
};

}  // namespace heed::mcap
