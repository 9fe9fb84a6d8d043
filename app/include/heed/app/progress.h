#pragma once
// Progress on a terminal: one line rewritten in place, only when stderr is a terminal.

#include <cstdint>
#include <string>

namespace heed::app {

class Progress final {
 public:
  explicit Progress(std::string label);
  /// Shows "label  done/total  percent" (or just done when total is 0), at most 10 times a second.
  void Update(std::int64_t done, std::int64_t total);
  /// Ends the line.
  void Finish();

 private:
  std::string label_;
  bool enabled_;
  double last_shown_s_ = -1.0;
};

}  // namespace heed::app
