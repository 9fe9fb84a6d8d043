#pragma once
// `heed batch`: many scenarios, each run as its own `heed run` process (so one scenario's crash
// or renderer cannot affect another), a few at a time, with a summary table.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace heed::app {

struct BatchOptions {
  std::vector<std::string> paths;  ///< scenario files, or folders holding *.yaml
  std::string out_dir = "out/batch";
  int jobs = 1;
  int shard_index = 0;  ///< --shard K/N: this process runs scenario i when i % N == K
  int shard_count = 1;
  std::vector<unsigned long long> seeds;  ///< empty: each scenario's own seed
  std::string mode;                       ///< empty: each scenario's own mode
  std::string tracker_profile;            ///< `--tracker`: empty for the scenario's own
  /// Every scenario under both profiles, into OUT/seed and OUT/heed, and OUT/compare.md: one
  /// table per scenario with each metric under seed and heed side by side.
  bool compare_profiles = false;
  std::string heed_binary;  ///< the `heed` executable to run
};

/// "K/N" with 0 <= K < N; throws std::invalid_argument naming the text otherwise.
void ParseShard(const std::string& text, int* index, int* count);

/// The scenario files the paths name, sorted, then this shard's share. Throws
/// std::invalid_argument naming a path that is neither a .yaml file nor a folder.
std::vector<std::string> ListScenarios(const BatchOptions& options);

struct BatchRow {
  std::string scenario;
  std::string seed;     ///< "" for the scenario's own
  std::string profile;  ///< "" for the scenario's own
  int exit_code = 0;    ///< of `heed run`: 0 pass, 1 expectation failed, 2 bad input
  double wall_s = 0.0;
  std::string out_dir;
  nlohmann::json metrics;  ///< metrics.json when written
};

/// Runs everything, writes OUT/summary.json and OUT/summary.md, prints the table, and returns
/// the rows.
std::vector<BatchRow> RunBatch(const BatchOptions& options);

/// The Markdown summary table.
std::string SummaryMarkdown(const std::vector<BatchRow>& rows);

/// --compare-profiles: for each scenario, one table of the summary metrics with the seed and
/// heed profiles side by side (rows of the same scenario and seed paired by profile).
std::string CompareMarkdown(const std::vector<BatchRow>& rows);

}  // namespace heed::app
