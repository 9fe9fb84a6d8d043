#include "heed/view/stream.h"

#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace heed::view {

namespace {

constexpr char kMagic[4] = {'H', 'V', 'F', '1'};
// Larger frames than this are not a view stream (the panel is about 1k x 1k).
constexpr std::uint32_t kMaxSide = 8192;

bool SendAll(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    // send() with MSG_NOSIGNAL on a socket; write() otherwise (the caller ignores SIGPIPE then).
    ssize_t n = send(fd, p, size, MSG_NOSIGNAL);
    if (n < 0 && errno == ENOTSOCK) n = write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// Reads exactly `size` bytes; returns how many were read before the end of the stream.
std::size_t ReadAll(int fd, void* data, std::size_t size) {
  auto* p = static_cast<char*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = read(fd, p + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw std::runtime_error(std::string("view stream: read failed: ") + strerror(errno));
    if (n == 0) break;
    done += static_cast<std::size_t>(n);
  }
  return done;
}

}  // namespace

bool WriteViewFrame(int fd, const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.empty()) {
    throw std::invalid_argument("WriteViewFrame: expected a non-empty CV_8UC3 image");
  }
  const cv::Mat dense = bgr.isContinuous() ? bgr : bgr.clone();
  char header[12];
  const auto w = static_cast<std::uint32_t>(dense.cols), h = static_cast<std::uint32_t>(dense.rows);
  std::memcpy(header, kMagic, 4);
  std::memcpy(header + 4, &w, 4);
  std::memcpy(header + 8, &h, 4);
  return SendAll(fd, header, sizeof(header)) && SendAll(fd, dense.data, dense.total() * 3);
}

bool ReadViewFrame(int fd, cv::Mat* bgr) {
  char header[12];
  const std::size_t got = ReadAll(fd, header, sizeof(header));
  if (got == 0) return false;
  if (got < sizeof(header)) throw std::runtime_error("view stream: cut inside a frame header");
  if (std::memcmp(header, kMagic, 4) != 0) {
    throw std::runtime_error(
        "view stream: a frame does not start with HVF1 (not a heed view stream)");
  }
  std::uint32_t w = 0, h = 0;
  std::memcpy(&w, header + 4, 4);
  std::memcpy(&h, header + 8, 4);
  if (w == 0 || h == 0 || w > kMaxSide || h > kMaxSide) {
    throw std::runtime_error("view stream: frame size " + std::to_string(w) + "x" +
                             std::to_string(h) + " is out of range 1.." + std::to_string(kMaxSide));
  }
  bgr->create(static_cast<int>(h), static_cast<int>(w), CV_8UC3);
  const std::size_t bytes = std::size_t{w} * h * 3;
  if (ReadAll(fd, bgr->data, bytes) != bytes) {
    throw std::runtime_error("view stream: cut inside a frame's pixels");
  }
  return true;
}

std::string NoDisplayReason() {
  const char* x = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((x == nullptr || *x == '\0') && (wayland == nullptr || *wayland == '\0')) {
    return "no display: DISPLAY and WAYLAND_DISPLAY are not set (the live view needs a desktop "
           "session; run without --view, or use --video for an annotated MP4)";
  }
  return "";
}

ViewerProcess::ViewerProcess(const std::string& program, const std::vector<std::string>& args) {
  int fds[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    throw std::runtime_error(program +
                             ": cannot create a socket for the viewer: " + strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDIN_FILENO);
  std::vector<std::string> argv_text = {program};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    throw std::runtime_error(program + ": cannot start the viewer: " + strerror(rc));
  }
  fd_ = fds[0];
  pid_ = pid;
}

ViewerProcess::~ViewerProcess() {
  if (fd_ >= 0) close(fd_);
  if (pid_ > 0) {
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

bool ViewerProcess::Show(const cv::Mat& bgr) {
  if (fd_ < 0) return false;
  if (WriteViewFrame(fd_, bgr)) return true;
  close(fd_);
  fd_ = -1;
  return false;
}

}  // namespace heed::view
