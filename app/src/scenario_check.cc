// heed check and heed new (scenario_check.h).

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "heed/app/scenario_check.h"
#include "heed/io/atomic_file.h"
#include "heed/scoring/report.h"
#include "heed/tracker/params_fields.h"

namespace heed::app {

namespace fs = std::filesystem;

CheckResult CheckScenario(const std::string& path, const std::string& plan_path) {
  CheckResult r{scenes::LoadScenario(path), plan_path};
  // The tracker: overrides are text until converted; a run would refuse them, so check does too.
  MakeTrackerParams(r.scenario.tracker_params);
  if (!plan_path.empty()) {
    const fs::path parent = fs::path(plan_path).parent_path();
    if (!parent.empty()) fs::create_directories(parent);
    const std::vector<std::uint8_t> png = PlanViewPng(r.scenario);
    io::WriteFileAtomically(plan_path, std::string(png.begin(), png.end()));
  }
  return r;
}

std::string CheckSummaryText(const CheckResult& r) {
  const scenes::Scenario& s = r.scenario;
  std::ostringstream o;
  const auto frames = static_cast<long long>(std::floor(s.duration_s * s.frame_rate_hz));
  o << s.path << ": ok, \"" << s.name << "\": " << scoring::FormatFixed(s.duration_s, 1) << " s at "
    << scoring::FormatFixed(s.frame_rate_hz, 1) << " Hz (" << frames << " frames), ";
  if (s.seeds.empty()) {
    o << "seed " << s.seed;
  } else {
    o << s.seeds.size() << " seeds";
  }
  o << ", mode " << s.mode << "\n";
  for (const scenes::PersonSpec& p : s.people) {
    o << "  person " << p.id << ": " << p.script.size() << " actions, intent";
    if (p.intent_s.empty()) o << " never";
    for (const auto& [a, b] : p.intent_s) {
      o << " " << scoring::FormatFixed(a, 1) << "-" << scoring::FormatFixed(b, 1) << " s";
    }
    o << "\n";
  }
  o << "  " << s.props.size() << " props, " << s.distractors.size() << " distractors, "
    << s.expectations.size() << " expectations\n";
  if (!r.plan_path.empty()) o << "plan view: " << r.plan_path << "\n";
  return o.str();
}

std::string NewScenarioText(const std::string& name) {
  return "# A scenario for heed run (scenes/README.md documents every key). Units: metres,\n"
         "# seconds, degrees. World frame: z up, floor at z = 0; the rig stands at the origin\n"
         "# and at pan 0 looks along +x; +y is to its left. `heed check` reads this file and\n"
         "# draws its plan view without running it.\n"
         "name: " +
         name +
         "\n"
         "description: One visitor walks up, faces the robot, looks away and leaves.\n"
         "duration_s: 12          # simulated seconds\n"
         "frame_rate_hz: 15       # the fixed time step is 1 / this\n"
         "seeds: [1, 2, 3]        # played once per seed; expectations checked on the medians\n"
         "mode: full              # full, oracle-depth, oracle-faces or oracle\n"
         "room: {size_m: [8, 6, 2.8], floor: carpet, walls: plaster}  # depth, width, height\n"
         "rig:\n"
         "  height_m: 1.45        # pan/tilt axes above the floor\n"
         "  pan_deg: 0            # start angles: pan > 0 turns right, tilt > 0 up\n"
         "  tilt_deg: 0\n"
         "props:\n"
         "  # A table to the rig's left; a picture on the far wall facing the rig.\n"
         "  - {type: box, position_m: [2.5, 1.8, 0.375], size_m: [0.8, 0.8, 0.75], material: "
         "wood}\n"
         "  - {type: picture, image: photo, position_m: [6.9, -1.5, 1.5], size_m: [0.4, 0.5], "
         "yaw_deg: 180}\n"
         "people:\n"
         "  - id: 1                # ground-truth id, unique, >= 1\n"
         "    character: {height_m: 1.75, face: photo}\n"
         "    start_m: [5.0, 1.0]  # where the person appears on the floor\n"
         "    script:              # timed actions, in time order\n"
         "      - {at_s: 0, do: walk_to, target_m: [1.8, 0.1], speed_m_s: 0.8}\n"
         "      - {at_s: 4.5, do: face_robot}\n"
         "      - {at_s: 9, do: look_away, yaw_deg: 70}\n"
         "      - {at_s: 10, do: leave, target_m: [3, -2.8], speed_m_s: 1.0}\n"
         "    intent: [[5, 9]]     # when the person wants to interact: [start_s, end_s]\n"
         "# Thresholds on metrics.json (docs/metrics.md defines every key); heed run exits 1 when\n"
         "# one fails. `check: report` measures without failing.\n"
         "expect:\n"
         "  - {metric: tracking_3d.identity.idf1, op: \">=\", value: 0.8}\n"
         "  - {metric: interest.f1, op: \">=\", value: 0.5}\n"
         "  - {metric: interest.attention_without_intent_s, check: report}\n";
}

void WriteNewScenario(const std::string& path, bool overwrite) {
  const fs::path p(path);
  if (p.extension() != ".yaml") {
    throw std::invalid_argument(path + ": a scenario file name ends in .yaml");
  }
  if (fs::exists(p) && !overwrite) {
    throw std::invalid_argument(path + ": exists; give --force to overwrite it");
  }
  if (!p.parent_path().empty()) fs::create_directories(p.parent_path());
  io::WriteFileAtomically(path, NewScenarioText(p.stem().string()));
}

}  // namespace heed::app
