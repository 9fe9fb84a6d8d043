// HEED_BUILD_SIM=OFF: a scenario is played in the simulator, which this build does not have.
// `heed run`, `demo` and `record --scenario` say so (exit 2) instead of failing to link.
#include <stdexcept>

#include "heed/app/run.h"

namespace heed::app {

namespace {
[[noreturn]] void NoSimulator(const RunOptions& options) {
  throw std::invalid_argument(options.scenario_path +
                              ": playing a scenario needs the simulator, and this heed was "
                              "built without it (HEED_BUILD_SIM=OFF)");
}
}  // namespace

RunResult RunScenario(const RunOptions& options) { NoSimulator(options); }
RunResult RunScenarioOverSeeds(const RunOptions& options) { NoSimulator(options); }

}  // namespace heed::app
