// The live view's wire format (heed -> heed-view): frames read from a stream until its end.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "heed/view/stream.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = memfd_create("heed_fuzz_view", 0);
  if (fd < 0) return 0;
  if (size > 0 && write(fd, data, size) != static_cast<ssize_t>(size)) {
    close(fd);
    return 0;
  }
  lseek(fd, 0, SEEK_SET);
  try {
    cv::Mat frame;
    while (heed::view::ReadViewFrame(fd, &frame)) {
    }
  } catch (const std::runtime_error&) {
  }
  close(fd);
  return 0;
}
