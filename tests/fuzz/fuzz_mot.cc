// MOTChallenge text (gt.txt, tracks.txt): parsed, and what parses is written and read back
// identically.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include "heed/scoring/mot_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<heed::scoring::MotRecord> records;
  try {
    records = heed::scoring::ParseMot(in, "fuzz.txt");
  } catch (const std::runtime_error&) {
    return 0;
  }
  std::ostringstream out;
  heed::scoring::WriteMot(out, records);
  std::istringstream back(out.str());
  const std::vector<heed::scoring::MotRecord> again = heed::scoring::ParseMot(back, "back.txt");
  if (again.size() != records.size()) std::abort();
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& a = records[i];
    const auto& b = again[i];
    if (a.frame != b.frame || a.id != b.id || a.box_px.left_px != b.box_px.left_px ||
        a.box_px.top_px != b.box_px.top_px || a.box_px.width_px != b.box_px.width_px ||
        a.box_px.height_px != b.box_px.height_px || a.confidence != b.confidence ||
        a.p_WoH_W_mm != b.p_WoH_W_mm)
      std::abort();  // read-back must be identical
  }
  return 0;
}
