#pragma once
// `heed export-mcap SESSION FILE [--run OUT_DIR]`: a session folder (and a run's outputs.jsonl)
// as one MCAP file for Foxglove (mcap/README.md).

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.h"

namespace heed::cli {

struct ExportMcapOptions {
  std::string session_dir;  ///< a session folder (io/README.md)
  std::string file;         ///< the MCAP file to write
  /// A run's output folder holding outputs.jsonl (heed run/replay --out). Empty: the session
  /// folder's own outputs.jsonl when it has one, else none.
  std::string run_dir;
};

struct ExportMcapSummary {
  std::int64_t frames = 0;
  std::uint64_t messages = 0;
  std::uint32_t channels = 0, chunks = 0;
  std::string outputs;  ///< the outputs.jsonl used ("" : none)
  bool ground_truth = false;
};

/// Throws std::invalid_argument / std::runtime_error naming the file, line and key for bad input.
ExportMcapSummary ExportMcap(const ExportMcapOptions& options);

/// Adds the subcommand to `app` (commands.h); bad input is thrown and main turns it into exit 2.
void AddExportMcapCommand(CLI::App& app, cmd::Commands& commands);

}  // namespace heed::cli
