#include "heed/view/stream.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

extern char** environ;

namespace heed::view {

namespace {

constexpr char kMagic[4] = {'H', 'V', 'F', '1'};
// Larger frames than this are not a view stream (the panel is about 1k x 1k).
constexpr std::uint32_t kMaxSide = 8192;
using namespace std::chrono_literals;
// How long closing waits for queued frames to reach the viewer, and then for it to exit.
constexpr std::chrono::milliseconds kCloseWait = 1000ms;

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

// The 12-byte frame header.
void EncodeHeader(const cv::Mat& bgr, char* header) {
  if (bgr.type() != CV_8UC3 || bgr.empty()) {
    throw std::invalid_argument("WriteViewFrame: expected a non-empty CV_8UC3 image");
  }
  const auto w = static_cast<std::uint32_t>(bgr.cols), h = static_cast<std::uint32_t>(bgr.rows);
  std::memcpy(header, kMagic, 4);
  std::memcpy(header + 4, &w, 4);
  std::memcpy(header + 8, &h, 4);
}

// One whole frame on the wire, as bytes.
std::vector<char> EncodeFrame(const cv::Mat& bgr) {
  std::vector<char> bytes(12);
  EncodeHeader(bgr, bytes.data());
  bytes.reserve(12 + bgr.total() * 3);
  for (int y = 0; y < bgr.rows; ++y) {
    const char* row = reinterpret_cast<const char*>(bgr.ptr(y));
    bytes.insert(bytes.end(), row, row + std::size_t(bgr.cols) * 3);
  }
  return bytes;
}

}  // namespace

bool WriteViewFrame(int fd, const cv::Mat& bgr) {
  char header[12];
  EncodeHeader(bgr, header);
  const cv::Mat dense = bgr.isContinuous() ? bgr : bgr.clone();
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
  const std::size_t bytes = std::size_t{w} * h * 3;
  const int rows = static_cast<int>(h), cols = static_cast<int>(w);
  if (bgr->rows == rows && bgr->cols == cols && bgr->type() == CV_8UC3 && bgr->isContinuous()) {
    // The size of the frame before (the usual case): read in place.
    if (ReadAll(fd, bgr->data, bytes) != bytes) {
      throw std::runtime_error("view stream: cut inside a frame's pixels");
    }
    return true;
  }
  // A new size: memory follows the bytes that arrive, not what 12 bytes of header claim (an
  // 8192 x 8192 frame cut short would otherwise take 200 MB first), and *bgr stays as it was
  // when the frame is cut short.
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  std::vector<unsigned char> pixels;
  while (pixels.size() < bytes) {
    const std::size_t at = pixels.size(), want = std::min(kChunk, bytes - at);
    pixels.resize(at + want);
    if (ReadAll(fd, pixels.data() + at, want) != want) {
      throw std::runtime_error("view stream: cut inside a frame's pixels");
    }
  }
  bgr->create(rows, cols, CV_8UC3);
  std::memcpy(bgr->data, pixels.data(), bytes);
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

// The sender thread and the one-frame mailbox between Show() and it.
struct ViewerProcess::Sender {
  enum class Outcome { kSent, kGone, kQuit };

  int fd = -1;
  int wake[2] = {-1, -1};  // a byte here ends a send in progress (closing)
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<char> next;  // the frame waiting for the thread
  bool has_next = false;
  bool busy = false;  // the thread is writing a frame
  bool quit = false;
  std::atomic<bool> gone{false};
  std::atomic<std::int64_t> sent{0}, dropped{0};
  std::thread thread;

  // Writes all of `bytes` to the non-blocking socket, waiting in poll() for room (or a wake).
  Outcome Send(const std::vector<char>& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        pollfd p[2] = {{fd, POLLOUT, 0}, {wake[0], POLLIN, 0}};
        if (poll(p, 2, -1) < 0 && errno != EINTR) return Outcome::kGone;
        if (p[1].revents != 0) return Outcome::kQuit;
        continue;  // room, or an error the next send() reports
      }
      return Outcome::kGone;  // EPIPE, ECONNRESET: the viewer has gone
    }
    return Outcome::kSent;
  }

  void Run() {
    for (;;) {
      std::vector<char> frame;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [this] { return has_next || quit; });
        if (quit) return;
        frame.swap(next);
        has_next = false;
        busy = true;
      }
      const Outcome outcome = Send(frame);
      {
        std::lock_guard lock(mutex);
        busy = false;
        if (outcome == Outcome::kSent) {
          ++sent;
        } else {
          ++dropped;
          if (outcome == Outcome::kGone) gone = true;
        }
      }
      changed.notify_all();
      if (outcome != Outcome::kSent) return;
    }
  }
};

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
  pid_ = pid;
  // heed's end only: the viewer reads a blocking stream.
  fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  sender_ = std::make_unique<Sender>();
  sender_->fd = fds[0];
  if (pipe2(sender_->wake, O_CLOEXEC | O_NONBLOCK) != 0) {
    const int e = errno;
    close(fds[0]);
    throw std::runtime_error(program + ": cannot create a pipe for the viewer: " + strerror(e));
  }
  sender_->thread = std::thread([s = sender_.get()] { s->Run(); });
}

ViewerProcess::~ViewerProcess() { Close(); }

void ViewerProcess::Close() {
  Sender& s = *sender_;
  if (s.fd < 0) return;
  {
    // What is queued gets a little time to reach a viewer that is only slow.
    std::unique_lock lock(s.mutex);
    s.changed.wait_for(lock, kCloseWait, [&s] { return (!s.has_next && !s.busy) || s.gone; });
    s.quit = true;
    if (s.has_next) ++s.dropped;
    s.has_next = false;
  }
  s.changed.notify_all();
  (void)!write(s.wake[1], "x", 1);
  s.thread.join();
  close(s.wake[0]);
  close(s.wake[1]);
  close(s.fd);
  s.fd = -1;
  // The viewer ends at the end of its stream; a stopped or hung one is killed.
  if (pid_ > 0) {
    int status = 0;
    pid_t r = 0;
    for (auto waited = std::chrono::milliseconds(0); waited < kCloseWait; waited += 10ms) {
      r = waitpid(pid_, &status, WNOHANG);
      if (r != 0 && !(r < 0 && errno == EINTR)) break;
      std::this_thread::sleep_for(10ms);
    }
    if (r == 0) {
      kill(pid_, SIGKILL);
      while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
    }
    pid_ = -1;
  }
}

bool ViewerProcess::Show(const cv::Mat& bgr) {
  std::vector<char> frame = EncodeFrame(bgr);  // before any check: bad images always throw
  Sender& s = *sender_;
  std::lock_guard lock(s.mutex);
  if (s.gone || s.quit) return false;
  if (s.has_next) ++s.dropped;  // the viewer has not taken the last one yet
  s.next.swap(frame);
  s.has_next = true;
  s.changed.notify_all();
  return true;
}

bool ViewerProcess::open() const {
  std::lock_guard lock(sender_->mutex);
  return !sender_->gone && !sender_->quit;
}
std::int64_t ViewerProcess::sent() const { return sender_->sent; }
std::int64_t ViewerProcess::dropped() const { return sender_->dropped; }

}  // namespace heed::view
