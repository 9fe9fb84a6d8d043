#pragma once
// Internal to heed_hardware (its tests and fuzz targets use it too): decoding PTU-D46 replies.
// A reply is one line starting with '*' (done) or '!' (error); in terse mode a query's reply is
// "* 185.1428", in verbose mode "* Current Pan position is 100". Nothing here reads a clock or
// a port, so every byte sequence a unit can send can be tried on it.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace heed::hw::ptu46 {

/// Longest reply line heed accepts; the longest the PTU-D46 sends is well under 100 bytes.
constexpr std::size_t kMaxLineBytes = 256;

/// Takes the next reply line out of `pending` (bytes read so far): lines without '*' or '!'
/// (echo, blank) are dropped; the reply starts at its mark and has no trailing CR or spaces.
/// nullopt when no complete reply line is there yet. Throws std::runtime_error "... longer than
/// 256 bytes" when a line (complete or not) exceeds kMaxLineBytes.
std::optional<std::string> TakeReplyLine(std::string* pending);

/// The one number in a '*' reply's text after the mark ("185.1428", "Current Pan position is
/// 100", "185.1428 seconds arc per position"): exactly one token that is a finite number, every
/// other token letters only. nullopt for anything else (garbled, two numbers, 1e999, 12#4).
std::optional<double> ReplyNumber(std::string_view text);

}  // namespace heed::hw::ptu46
