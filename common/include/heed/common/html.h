#pragma once
// Text placed in an HTML page (a report's labels, a file name, a device's message): the five
// characters that HTML gives a meaning (& < > " ') written as their entities, so any text shows
// as it is and cannot end an attribute or open a tag.

#include <string>
#include <string_view>

namespace heed {

inline std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace heed
