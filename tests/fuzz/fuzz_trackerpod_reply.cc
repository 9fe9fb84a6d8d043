// TrackerPod position replies (the bytes of the IN control transfer; placeholder protocol).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include "heed/hardware/trackerpod_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const heed::hw::trackerpod::Position p = heed::hw::trackerpod::DecodePosition(data, size);
    // What decodes re-encodes as a move of the same steps.
    const auto t = heed::hw::trackerpod::EncodeMoveAbsolute(p.pan_steps, p.tilt_steps);
    if (static_cast<int16_t>(t.value) != p.pan_steps) std::abort();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
