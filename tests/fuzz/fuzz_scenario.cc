// Scenario files (scenes/*.yaml): the parser, with tracker overrides and scripts, and every
// person's script evaluated over the scenario's time span.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "heed/scenes/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  heed::scenes::Scenario s;
  try {
    s = heed::scenes::ParseScenario(text, "fuzz.yaml");
  } catch (const std::invalid_argument&) {
    return 0;  // the one way bad input may end
  }
  for (const heed::scenes::PersonSpec& p : s.people) {
    for (int i = 0; i <= 8; ++i) heed::scenes::EvaluatePerson(p, s.duration_s * i / 8.0);
  }
  for (const heed::scenes::LightSpec& l : s.lights) l.intensity.At(s.duration_s / 2);
  for (const heed::scenes::DistractorSpec& d : s.distractors) d.position_W_mm.At(1.0);
  return 0;
}
