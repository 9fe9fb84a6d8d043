#include "heed/app/progress.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace heed::app {

Progress::Progress(std::string label)
    : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) == 1) {}

void Progress::Update(std::int64_t done, std::int64_t total) {
  if (!enabled_) return;
  // Wall time only paces the display; it never reaches a result.
  const double now_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (done != total && now_s - last_shown_s_ < 0.1) return;
  last_shown_s_ = now_s;
  if (total > 0) {
    std::fprintf(stderr, "\r%s  %lld/%lld frames  %3.0f%%", label_.c_str(),
                 static_cast<long long>(done), static_cast<long long>(total),
                 100.0 * static_cast<double>(done) / static_cast<double>(total));
  } else {
    std::fprintf(stderr, "\r%s  %lld frames", label_.c_str(), static_cast<long long>(done));
  }
  std::fflush(stderr);
}

void Progress::Finish() {
  if (enabled_ && last_shown_s_ >= 0) std::fprintf(stderr, "\n");
}

}  // namespace heed::app
