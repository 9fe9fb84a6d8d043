#pragma once
// One checked conversion from text or a parsed number to what a parser stores: integers in a
// range (ids, seeds, sizes, counts), finite doubles. Every reader of a user's file or a device's
// reply goes through these, so no value is ever cast out of range (undefined behaviour, and in
// practice INT_MIN) and every message quotes what the input said, not what a cast made of it.
//
// Messages have the form "WHERE: expected WHAT, got 'TEXT'"; WHERE is the caller's
// "file:line: key" prefix. All functions throw std::invalid_argument.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace heed {

/// The integer `v` holds exactly, when it is one of type Int in [lo, hi]; else nullopt.
/// NaN, infinities, fractions and values outside Int never reach a cast.
template <typename Int>
std::optional<Int> IntegerIn(double v, Int lo = std::numeric_limits<Int>::min(),
                             Int hi = std::numeric_limits<Int>::max()) {
  static_assert(std::is_integral_v<Int> && !std::is_same_v<Int, bool>);
  // Int's range as exact doubles: [min, 2^digits). 2^digits is exact; max itself may not be.
  const double top = std::ldexp(1.0, std::numeric_limits<Int>::digits);
  const double bottom = static_cast<double>(std::numeric_limits<Int>::min());
  if (!std::isfinite(v) || v != std::floor(v) || v < bottom || v >= top) return std::nullopt;
  const Int i = static_cast<Int>(v);
  if (i < lo || i > hi) return std::nullopt;
  return i;
}

/// "an integer in [lo, hi]", or "an integer >= lo" when hi is the maximum of a signed or 64-bit
/// Int.
template <typename Int>
std::string IntegerRangeText(Int lo, Int hi) {
  std::ostringstream os;
  os << "an integer";
  constexpr bool kWide = std::is_signed_v<Int> || sizeof(Int) >= 8;  // max() is "any size"
  const bool any_top = kWide && hi == std::numeric_limits<Int>::max();
  if (any_top && std::is_signed_v<Int> && lo == std::numeric_limits<Int>::min()) return os.str();
  if (any_top) {
    os << " >= " << +lo;
  } else {
    os << " in [" << +lo << ", " << +hi << "]";
  }
  return os.str();
}

[[noreturn]] inline void FailNumber(std::string_view where, std::string_view expected,
                                    std::string_view text) {
  std::string m(where);
  m += ": expected ";
  m += expected;
  m += ", got '";
  m += text.size() > 80 ? std::string(text.substr(0, 80)) + "..." : std::string(text);
  m += "'";
  throw std::invalid_argument(m);
}

/// A number already parsed (YAML, JSON) as an integer in [lo, hi]; `text` is the input's own
/// spelling of it, quoted in the message.
template <typename Int>
Int CheckedInteger(double v, std::string_view text, std::string_view where,
                   Int lo = std::numeric_limits<Int>::min(),
                   Int hi = std::numeric_limits<Int>::max()) {
  if (const std::optional<Int> i = IntegerIn<Int>(v, lo, hi)) return *i;
  FailNumber(where, IntegerRangeText(lo, hi), text);
}

/// A finite double; `text` as above.
inline double CheckedFinite(double v, std::string_view text, std::string_view where) {
  if (!std::isfinite(v)) FailNumber(where, "a finite number", text);
  return v;
}

/// Text that is exactly one decimal integer (no spaces, no fraction, no exponent) in [lo, hi].
template <typename Int>
std::optional<Int> ParseIntegerIn(std::string_view text, Int lo = std::numeric_limits<Int>::min(),
                                  Int hi = std::numeric_limits<Int>::max()) {
  std::string_view t = text;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars takes no '+'
  Int v{};
  const char* end = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), end, v);
  if (t.empty() || ec != std::errc() || ptr != end || v < lo || v > hi) return std::nullopt;
  return v;
}

template <typename Int>
Int ParseInteger(std::string_view text, std::string_view where,
                 Int lo = std::numeric_limits<Int>::min(),
                 Int hi = std::numeric_limits<Int>::max()) {
  if (const std::optional<Int> v = ParseIntegerIn<Int>(text, lo, hi)) return *v;
  FailNumber(where, IntegerRangeText(lo, hi), text);
}

/// Text that is exactly one finite decimal number ("1", "-2.5", "3e-4"; not "inf", "nan",
/// "1e400", "0x10" or "1 2").
inline std::optional<double> ParseFiniteIn(std::string_view text) {
  std::string_view t = text;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0;
  const char* end = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), end, v, std::chars_format::general);
  if (t.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

inline double ParseFinite(std::string_view text, std::string_view where) {
  if (const std::optional<double> v = ParseFiniteIn(text)) return *v;
  FailNumber(where, "a finite number", text);
}

}  // namespace heed
