// heed export-mcap SESSION FILE [--run OUT_DIR]: app::ExportMcap (heed/app/export_mcap.h).

#include <cstdio>
#include <memory>

#include "commands.h"
#include "heed/app/export_mcap.h"

namespace heed::cmd {

void AddExportMcapCommand(CLI::App& app, Commands& commands) {
  auto options = std::make_shared<mcap::ExportOptions>();
  auto* cmd = app.add_subcommand(
      "export-mcap", "Write a session (and a run's outputs) as an MCAP file for Foxglove");
  cmd->add_option("SESSION", options->session_dir, "Session folder (io/README.md)")->required();
  cmd->add_option("FILE", options->file, "MCAP file to write")->required();
  cmd->add_option("--run", options->run_dir,
                  "A run's --out folder whose outputs.jsonl to include (default: SESSION's own "
                  "outputs.jsonl, if any)");
  commands.Add(cmd, [options] {
    const mcap::ExportSummary s = app::ExportMcap(*options);
    std::printf(
        "wrote %s: %lld frames, %llu messages on %u channels in %u chunks; tracker outputs: "
        "%s; ground truth: %s\n",
        options->file.c_str(), static_cast<long long>(s.frames),
        static_cast<unsigned long long>(s.messages), s.channels, s.chunks,
        s.outputs.empty() ? "none" : s.outputs.c_str(), s.ground_truth ? "yes" : "none");
    return 0;
  });
}

}  // namespace heed::cmd
