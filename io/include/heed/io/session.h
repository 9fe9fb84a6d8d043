#pragma once
// Session folders: what `heed record` writes, and what `heed replay` (alias `track`) reads.
// The format (documented in io/README.md):
//
//   DIR/session.json       {"format": "heed-session", "version": 1, "camera": {...},
//                           "rig": {...}, "source": "..."}
//   DIR/frames.jsonl       one line per frame: {"index", "t_s", "left", "right"?,
//                           "disparity"?, "pan_rad", "tilt_rad", "moving", "known_faces"?}
//   DIR/left/NNNNNN.png    left colour image, lossless
//   DIR/right/NNNNNN.png   right colour image (absent when the source gave disparity only)
//   DIR/disparity/NNNNNN.png  16-bit PNG of the disparity in 1/16 px (0 = invalid)
//   DIR/ground_truth.jsonl optional, one line per frame, written by simulator sources
//
// Paths in frames.jsonl are relative to DIR. Frames are appended and flushed one at a time, so a
// run that ends early keeps every frame written before it ended.

#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "heed/tracker/frame.h"
#include "heed/tracker/geometry.h"
#include "heed/tracker/ports.h"

namespace heed::io {

struct SessionInfo {
  CameraModel camera;
  RigGeometry rig;
  std::string source;  ///< what produced the session ("sim:scenes/x.yaml", "megadcs:GUID", ...)
};

/// Writes a session folder frame by frame.
class SessionWriter final {
 public:
  /// Creates DIR (and its parents) and writes session.json. Throws std::runtime_error naming the
  /// folder when it exists and already holds a session, or cannot be written.
  SessionWriter(const std::string& dir, const SessionInfo& info);
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  /// Appends one frame (images as PNG) and, optionally, its ground truth as one JSON line.
  void Append(const StereoFrame& frame, const nlohmann::json* ground_truth = nullptr);
  std::int64_t frames_written() const { return frames_written_; }

 private:
  std::string dir_;
  std::ofstream index_;
  std::ofstream ground_truth_;
  std::int64_t frames_written_ = 0;
};

/// Reads a session folder as a StereoCamera. Every frame's index line and image files are checked
/// when the session is opened (each PNG's header, size and end, without decoding it), so a broken
/// session fails before a run starts, naming the file and line. What an interrupted recording
/// leaves is accepted with a warning (warnings()): a last line of frames.jsonl or
/// ground_truth.jsonl cut short, ground truth one line short (the last frame is left out) or
/// one line long.
class SessionReader final : public StereoCamera {
 public:
  explicit SessionReader(const std::string& dir);

  /// Fills the frame including the recorded pan/tilt state and known faces.
  bool Grab(StereoFrame* frame) override;
  CameraModel Model() const override { return info_.camera; }
  std::string Describe() const override { return "session:" + dir_; }

  const SessionInfo& info() const { return info_; }
  /// What was accepted from an interrupted recording, one message each, naming file and line.
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::size_t frame_count() const { return entries_.size(); }
  /// The ground-truth line of the frame last grabbed, if the session has ground truth.
  const nlohmann::json* LastGroundTruth() const;

 private:
  struct Entry {
    double t_s = 0.0;
    std::string left, right, disparity;
    PanTiltState pantilt;
    std::optional<std::vector<KnownFace>> known_faces;
  };
  std::string dir_;
  SessionInfo info_;
  std::vector<Entry> entries_;
  std::vector<nlohmann::json> ground_truth_;
  std::vector<std::string> warnings_;
  std::size_t next_ = 0;
};

}  // namespace heed::io
