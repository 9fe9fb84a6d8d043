#include "heed/app/export_mcap.h"

#include <filesystem>

#include "heed/app/replay.h"
#include "heed/tracker/params_fields.h"

namespace heed::app {

mcap::ExportSummary ExportMcap(mcap::ExportOptions options) {
  const std::filesystem::path run_json = std::filesystem::path(options.session_dir) / "run.json";
  if (std::filesystem::exists(run_json)) {
    const RunRecord record = ReadRunRecord(run_json.string());
    const scenes::Scenario& s = record.scenario;
    mcap::SessionRun run;
    run.params = MakeTrackerParams(s.tracker_params, record.tracker_profile);
    run.rig_x_mm = s.rig.position_W_mm.x();
    run.rig_y_mm = s.rig.position_W_mm.y();
    run.rig_yaw_rad = s.rig.yaw_rad;
    run.metadata = {{"scenario_path", s.path}, {"mode", s.mode}, {"seed", std::to_string(s.seed)}};
    options.run = run;
  }
  return mcap::ExportSession(options);
}

}  // namespace heed::app
