#include "heed/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace heed::io {

namespace fs = std::filesystem;

void WriteFileAtomically(const std::string& path, std::string_view content) {
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string temp_name = ".";
  temp_name += target.filename().string();
  temp_name += ".tmp-XXXXXX";
  const std::string pattern = (folder / temp_name).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = mkostemp(name.data(), O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  const std::string temp(name.data());
  auto fail = [&](const char* what, int error) {
    close(fd);
    unlink(temp.c_str());
    throw std::runtime_error(path + ": " + what + ": " + std::strerror(error));
  };
  for (std::size_t done = 0; done < content.size();) {
    const ssize_t n = write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot write", n < 0 ? errno : ENOSPC);
    done += static_cast<std::size_t>(n);
  }
  // rw-r--r--, as the other files heed writes (mkstemp makes it private).
  if (fchmod(fd, 0644) != 0) fail("cannot set permissions", errno);
  if (fsync(fd) != 0) fail("cannot write", errno);
  if (close(fd) != 0) {
    const int e = errno;
    unlink(temp.c_str());
    throw std::runtime_error(path + ": cannot write: " + std::strerror(e));
  }
  if (rename(temp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    unlink(temp.c_str());
    throw std::runtime_error(path + ": cannot replace: " + std::strerror(e));
  }
}

}  // namespace heed::io
