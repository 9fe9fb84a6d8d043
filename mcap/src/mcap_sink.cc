// McapSink (mcap_sink.h): one RunFrame per loop frame.
#include "heed/mcap/mcap_sink.h"

#include <nlohmann/json.hpp>

#include "heed/io/frame_truth.h"

namespace heed::mcap {

McapSink::McapSink(const std::string& path, const RunInfo& info, const WriterOptions& options)
    : path_(path) {
  writer_.Open(path, info, options);
}

void McapSink::OnFrame(const loop::FrameEvent& event) {
  RunFrame f;
  f.frame = &event.frame;
  f.depth_mm = event.debug.depth_mm;  // what the tracker saw; empty: from the frame's disparity
  f.output = &event.output;
  nlohmann::json truth;
  if (event.truth) {
    truth = io::ToJson(*event.truth);
    f.ground_truth = &truth;
    f.ground_truth_where = path_ + ": ground truth of frame " + std::to_string(event.index);
  }
  writer_.WriteFrame(f);
}

void McapSink::OnEnd(const loop::Result& /*result*/) {
  if (closed_) return;
  closed_ = true;
  writer_.Close();
}

}  // namespace heed::mcap
