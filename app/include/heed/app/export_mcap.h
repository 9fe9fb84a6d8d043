#pragma once
// `heed export-mcap SESSION FILE [--run OUT_DIR]`: mcap::ExportSession (heed/mcap/export_session.h)
// with what the session's run.json says when it has one (a simulator session: the scenario's
// rig pose, the run's tracker parameters, seed and mode).

#include <string>

#include "heed/mcap/export_session.h"

namespace heed::app {

/// Reads SESSION/run.json when there is one (ReadRunRecord) into options.run, then exports.
/// Throws std::invalid_argument / std::runtime_error naming the file, line and key for bad input.
mcap::ExportSummary ExportMcap(mcap::ExportOptions options);

}  // namespace heed::app
