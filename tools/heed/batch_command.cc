// heed batch PATH...: many scenarios, each in its own heed process, and a summary.

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "heed/app/batch.h"
#include "heed/app/run_summary.h"

namespace heed::cmd {

void AddBatchCommand(CLI::App& app, Commands& commands) {
  struct Args {
    app::BatchOptions batch;
    std::string shard;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("batch", "Run many scenarios and summarise them");
  cmd->add_option("PATH", a->batch.paths, "Scenario files or folders")->required();
  cmd->add_option("--jobs,-j", a->batch.jobs, "Scenarios at once")->capture_default_str();
  cmd->add_option("--shard", a->shard, "K/N: run only this machine's share of a sweep");
  cmd->add_option("--seeds", a->batch.seeds, "Run each scenario with each of these seeds");
  cmd->add_option("--mode", a->batch.mode, "Override every scenario's perception mode")
      ->check(CLI::IsMember(kModeChoices));
  cmd->add_option("--out", a->batch.out_dir, "Output folder")->capture_default_str();
  AddTrackerOption(cmd, &a->batch.tracker_profile);
  cmd->add_flag("--compare-profiles", a->batch.compare_profiles,
                "Run under both profiles (OUT/seed, OUT/heed); OUT/compare.md side by side");
  commands.Add(cmd, [a] {
    app::BatchOptions& batch = a->batch;
    if (!a->shard.empty()) app::ParseShard(a->shard, &batch.shard_index, &batch.shard_count);
    batch.heed_binary = std::filesystem::read_symlink("/proc/self/exe").string();
    const auto rows = app::RunBatch(batch);
    const app::BatchCounts c = app::CountBatch(rows);
    std::printf("%zu scenarios: %d passed, %d failed, %d errors; summary in %s/summary.md\n",
                rows.size(), c.passed, c.failed, c.errors, batch.out_dir.c_str());
    if (c.errors > 0) return kExitBadInput;
    return c.failed > 0 ? kExitExpectationFailed : 0;
  });
}

}  // namespace heed::cmd
