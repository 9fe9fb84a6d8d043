#pragma once
// What the command line prints when a subcommand ends: the same words for `heed run`, `record`,
// `replay`, `live` and `batch`, kept beside the results they describe.

#include <string>
#include <vector>

#include "heed/app/batch.h"
#include "heed/app/live.h"
#include "heed/app/replay.h"
#include "heed/loop/scorer.h"

namespace heed::app {

/// A scored run: its headline metrics, the medians over seeds when there were several, each
/// expectation with pass / FAIL / known failure and the value measured, where the report is,
/// and, when stopped, that the metrics cover the frames run.
std::string RunSummaryText(const loop::RunResult& run, const std::string& out_dir);

/// An unscored replay (a session without ground truth): what the tracker saw and where it wrote.
std::string TrackSummaryText(const TrackResult& track, const std::string& out_dir);

/// `heed live` / `heed record --camera`: frames, why the run ended, where outputs and recording
/// are.
std::string LiveSummaryText(const LiveSummary& summary, const LiveOptions& options);

/// `heed batch`: how many scenarios passed, failed, or stopped with an error (exit codes 0, 1,
/// anything else).
struct BatchCounts {
  int passed = 0, failed = 0, errors = 0;
};
BatchCounts CountBatch(const std::vector<BatchRow>& rows);

}  // namespace heed::app
