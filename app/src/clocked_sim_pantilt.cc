// --pantilt sim for a real camera: the simulated unit on the wall clock (app/live.h).
#include <algorithm>
#include <functional>
#include <memory>
#include <string>

#include "heed/app/live.h"
#include "heed/sim/pantilt.h"

namespace heed::app {

namespace {

// The simulated unit, advanced to the clock's time before each call.
class ClockedSimPanTilt final : public PanTiltUnit {
 public:
  explicit ClockedSimPanTilt(std::function<double()> clock_s)
      : clock_s_(std::move(clock_s)), start_s_(clock_s_()) {}
  PanTiltLimits Limits() const override { return unit_.Limits(); }
  PanTiltState Read() override {
    Sync();
    return unit_.Read();
  }
  MoveResult MoveTo(double pan_rad, double tilt_rad) override {
    Sync();
    return unit_.MoveTo(pan_rad, tilt_rad);
  }
  void Stop() noexcept override { unit_.Stop(); }
  std::string Describe() const override { return "sim-pantilt (wall clock)"; }

 private:
  void Sync() { unit_.AdvanceTo(std::max(unit_.TimeS(), clock_s_() - start_s_)); }
  std::function<double()> clock_s_;
  double start_s_;
  sim::SimulatedPanTilt unit_;
};

}  // namespace

std::unique_ptr<PanTiltUnit> MakeClockedSimPanTilt(std::function<double()> clock_s) {
  return std::make_unique<ClockedSimPanTilt>(std::move(clock_s));
}

}  // namespace heed::app
