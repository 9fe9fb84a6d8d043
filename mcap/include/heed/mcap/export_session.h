#pragma once
// A session folder (io/README.md), with a run's outputs.jsonl, as one MCAP file for Foxglove:
// what `heed export-mcap SESSION FILE [--run OUT_DIR]` does (mcap/README.md). Each stored PNG
// goes into the file as it is; depth comes from the session's disparity, else from the tracker's
// stereo matcher at the horopter offset the tracker used.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "heed/tracker/params.h"

namespace heed::mcap {

/// What a simulator session's run.json tells about the run (io/README.md): the tracker
/// parameters engagement is derived with, where the rig stood (world x, y in mm and yaw; the
/// height is the session's), and metadata (scenario_path, seed, mode). run.json holds a scenario,
/// which this module does not read: the caller does (heed::app::ExportMcap).
struct SessionRun {
  TrackerParams params;
  double rig_x_mm = 0.0, rig_y_mm = 0.0, rig_yaw_rad = 0.0;
  std::map<std::string, std::string> metadata;
};

struct ExportOptions {
  std::string session_dir;  ///< a session folder (io/README.md)
  std::string file;         ///< the MCAP file to write
  /// A run's output folder holding outputs.jsonl (heed run/replay --out). Empty: the session
  /// folder's own outputs.jsonl when it has one, else none.
  std::string run_dir;
  /// The session's run.json, read; nullopt: a session without one (defaults of RunInfo).
  std::optional<SessionRun> run;
};

struct ExportSummary {
  std::int64_t frames = 0;
  std::uint64_t messages = 0;
  std::uint32_t channels = 0, chunks = 0;
  std::string outputs;  ///< the outputs.jsonl used ("" : none)
  bool ground_truth = false;
};

/// Writes the file. Throws std::invalid_argument / std::runtime_error naming the file, line and
/// key for bad input (a folder that is a run's outputs or one session per seed, an outputs.jsonl
/// of another run); no half-written file is left behind.
ExportSummary ExportSession(const ExportOptions& options);

}  // namespace heed::mcap
