#include "ptu46_reply.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "heed/common/checked_number.h"

namespace heed::hw::ptu46 {

std::optional<std::string> TakeReplyLine(std::string* pending) {
  for (;;) {
    const std::size_t nl = pending->find('\n');
    if (nl == std::string::npos) {
      if (pending->size() > kMaxLineBytes)
        throw std::runtime_error("reply longer than " + std::to_string(kMaxLineBytes) +
                                 " bytes without a line end (a babbling unit or the wrong baud?)");
      return std::nullopt;
    }
    if (nl > kMaxLineBytes)
      throw std::runtime_error("reply line of " + std::to_string(nl) + " bytes, longer than " +
                               std::to_string(kMaxLineBytes));
    std::string line = pending->substr(0, nl);
    pending->erase(0, nl + 1);
    const std::size_t mark = line.find_first_of("*!");
    if (mark == std::string::npos) continue;  // echo or blank line
    line.erase(0, mark);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    return line;
  }
}

std::optional<double> ReplyNumber(std::string_view text) {
  std::optional<double> number;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == ' ' || text[i] == '\t' || text[i] == '\r') {
      ++i;
      continue;
    }
    const std::size_t end = std::min(text.find_first_of(" \t\r", i), text.size());
    const std::string_view token = text.substr(i, end - i);
    i = end;
    const bool word = std::all_of(token.begin(), token.end(), [](char c) {
      return std::isalpha(static_cast<unsigned char>(c)) != 0;
    });
    if (word) continue;
    const std::optional<double> v = ParseFiniteIn(token);
    if (!v || number) return std::nullopt;  // garbled, or a second number
    number = v;
  }
  return number;
}

}  // namespace heed::hw::ptu46
