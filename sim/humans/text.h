#pragma once

#include <cctype>
#include <sstream>
#include <string>

// Small text helpers the character, face and humanoid sources share (file names, messages).
namespace heed::sim::internal {

/// s in lower case (ASCII), e.g. to compare file extensions and material names.
inline std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// v as the default stream formatting writes it (shortest of 6 significant digits), for messages.
inline std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace heed::sim::internal
