#pragma once
// The loop's ordinary sinks (heed/loop/loop.h). Each is one small class; the scorer is in
// heed/loop/scorer.h.
//
//   OutputsSink   outputs.jsonl: one JSON line per frame, everything the tracker decided, and
//                 each head's ROS4HRI engagement level (heed/tracker/engagement.h)
//   RecorderSink  a session folder (io/session.h), with each frame's ground truth when known
//   TracksSink    tracks.txt (MOTChallenge) of the heads scored as persons, and a summary
//   CallbackSink  a function per frame: the live view, a progress line

#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <set>
#include <string>

#include "heed/io/session.h"
#include "heed/loop/loop.h"
#include "heed/tracker/engagement.h"
#include "heed/tracker/params.h"

namespace heed::loop {

class OutputsSink final : public Sink {
 public:
  /// Creates the folder of `path`; `flush_each_frame` keeps the file whole if the process dies
  /// (live runs). Throws std::runtime_error naming the file when it cannot be written.
  /// The first line is the header naming the tracker's profile and parameters
  /// (io::OutputsHeaderLine). Each frame's line is io::ToJson(output) plus `engagement`: every
  /// head's level, [{"id": 3, "level": "ENGAGED"}, ...] (EngagementTracker::Update; a head
  /// that is gone is listed once as UNKNOWN).
  OutputsSink(const std::string& path, const TrackerParams& params, bool flush_each_frame = false);
  void OnFrame(const FrameEvent& event) override;
  void OnEnd(const Result& result) override;

 private:
  std::string path_;
  bool flush_each_frame_;
  std::ofstream out_;
  EngagementTracker engagement_;
};

/// Records each frame (and its ground truth when known) as a session folder. A frame that
/// cannot be written (a full disk, the folder gone) stops the recording, never the run: the
/// session keeps every frame before it, error() says what happened, and the other sinks (the
/// scorer's metrics) go on to the end.
class RecorderSink final : public Sink {
 public:
  /// Opens the session folder (io::SessionWriter; it must not hold a session yet).
  RecorderSink(const std::string& dir, const io::SessionInfo& info);
  /// Records through `append` instead (tests: one that fails as a full disk does).
  using Append = std::function<void(const StereoFrame& frame, const nlohmann::json* truth)>;
  explicit RecorderSink(Append append);
  void OnFrame(const FrameEvent& event) override;
  /// Frames recorded whole.
  std::int64_t frames() const { return frames_; }
  /// Why the recording stopped, naming the file; empty while it records.
  const std::string& error() const { return error_; }

 private:
  std::unique_ptr<io::SessionWriter> writer_;
  Append append_;
  std::int64_t frames_ = 0;
  std::string error_;
};

/// What TracksSink saw.
struct TrackSummary {
  std::int64_t frames = 0;
  std::int64_t frames_with_heads = 0;
  std::int64_t frames_interested = 0;
  int distinct_ids = 0;
};

class TracksSink final : public Sink {
 public:
  /// tracks.txt: frame,id,left,top,width,height,conf,-1,-1,-1 with frames from 1, of the heads
  /// that count as persons under `params` (scoring/policy.h). Throws std::runtime_error naming
  /// the file when it cannot be written.
  TracksSink(const std::string& path, const TrackerParams& params);
  void OnFrame(const FrameEvent& event) override;
  TrackSummary Summary() const;

 private:
  std::string path_;
  TrackerParams params_;
  std::ofstream out_;
  TrackSummary summary_;
  std::set<int> ids_;
};

class CallbackSink final : public Sink {
 public:
  explicit CallbackSink(std::function<void(const FrameEvent&)> on_frame)
      : on_frame_(std::move(on_frame)) {}
  void OnFrame(const FrameEvent& event) override {
    if (on_frame_) on_frame_(event);
  }

 private:
  std::function<void(const FrameEvent&)> on_frame_;
};

}  // namespace heed::loop
