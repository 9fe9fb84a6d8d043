// PTU-D46 serial replies: the input is what the unit sends, arriving in chunks (the first byte
// sets the chunk size); every reply line is decoded as a number.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

#include "ptu46_reply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  std::string pending;
  try {
    for (std::size_t i = 1; i < size; i += chunk) {
      pending.append(reinterpret_cast<const char*>(data + i), std::min(chunk, size - i));
      while (const std::optional<std::string> line = heed::hw::ptu46::TakeReplyLine(&pending)) {
        if (line->size() > heed::hw::ptu46::kMaxLineBytes) std::abort();
        if ((*line)[0] == '*') heed::hw::ptu46::ReplyNumber(std::string_view(*line).substr(1));
      }
      if (pending.size() > heed::hw::ptu46::kMaxLineBytes + 64) std::abort();  // bounded
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
