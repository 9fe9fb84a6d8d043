#include "heed/hardware/ptu46.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <numbers>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include "heed/hardware/pantilt_limits.h"

namespace heed::hw {

namespace {

constexpr double kRadPerArcSecond = std::numbers::pi / (180.0 * 3600.0);

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    default:
      return B9600;
  }
}

/// The last number in a reply ("* 185.1428", "* Current Pan position is 100").
bool LastNumber(const std::string& text, double* value) {
  static const std::regex kNumber(R"([-+]?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)");
  bool found = false;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kNumber);
       it != std::sregex_iterator(); ++it) {
    *value = std::stod(it->str());
    found = true;
  }
  return found;
}

}  // namespace

struct Ptu46::Impl {
  std::string port;
  PanTiltOptions options;
  int fd = -1;
  std::string pending;  ///< bytes read past the last reply line
  double pan_rad_per_step = 0.0;
  double tilt_rad_per_step = 0.0;
  bool have_target = false;
  int target_pan_steps = 0, target_tilt_steps = 0;

  ~Impl() {
    if (fd >= 0) close(fd);
  }

  std::string Name() const { return "ptu46:" + port; }

  void WriteAll(const std::string& bytes, const std::string& command) {
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t w = write(fd, bytes.data() + done, bytes.size() - done);
      if (w < 0 && (errno == EAGAIN || errno == EINTR)) {
        pollfd p{fd, POLLOUT, 0};
        if (poll(&p, 1, options.timeout_ms) <= 0)
          throw std::runtime_error(Name() + ": cannot send '" + command + "' within " +
                                   std::to_string(options.timeout_ms) + " ms");
        continue;
      }
      if (w < 0)
        throw std::runtime_error(Name() + ": write of '" + command +
                                 "' failed: " + std::strerror(errno));
      done += static_cast<size_t>(w);
    }
  }

  /// The next line holding '*' or '!' (echoed text before it is skipped). Times out when the
  /// port stays silent for timeout_ms.
  std::string ReadReply(const std::string& command) {
    for (;;) {
      size_t nl;
      while ((nl = pending.find('\n')) != std::string::npos) {
        std::string line = pending.substr(0, nl);
        pending.erase(0, nl + 1);
        const size_t mark = line.find_first_of("*!");
        if (mark == std::string::npos) continue;  // echo or blank line
        line = line.substr(mark);
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        return line;
      }
      pollfd p{fd, POLLIN, 0};
      const int r = poll(&p, 1, options.timeout_ms);
      if (r < 0 && errno == EINTR) continue;
      if (r == 0)
        throw std::runtime_error(Name() + ": no answer to '" + command + "' within " +
                                 std::to_string(options.timeout_ms) +
                                 " ms (is the PTU powered, on this port, at " +
                                 std::to_string(options.ptu46.baud) + " baud?)");
      if (r < 0 || (p.revents & (POLLERR | POLLNVAL)))
        throw std::runtime_error(Name() + ": port failed while waiting for '" + command + "'");
      char buf[256];
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
      if (n <= 0)
        throw std::runtime_error(Name() + ": port closed while waiting for '" + command +
                                 "' (device unplugged?)");
      pending.append(buf, static_cast<size_t>(n));
    }
  }

  /// Drops bytes left over from an earlier command (e.g. a reply that came after a timeout).
  void Drain() {
    pending.clear();
    char buf[256];
    while (read(fd, buf, sizeof buf) > 0) {
    }
  }

  std::string Command(const std::string& command) {
    if (fd < 0) throw std::runtime_error(Name() + " is closed");
    Drain();
    WriteAll(command + " ", command);
    const std::string reply = ReadReply(command);
    if (reply[0] == '!') throw std::runtime_error(Name() + " rejected '" + command + "': " + reply);
    size_t b = 1;
    while (b < reply.size() && reply[b] == ' ') ++b;
    return reply.substr(b);
  }

  double Number(const std::string& command) {
    const std::string reply = Command(command);
    double v = 0;
    if (!LastNumber(reply, &v))
      throw std::runtime_error(Name() + ": reply '* " + reply + "' to '" + command +
                               "' holds no number");
    return v;
  }

  int Steps(const std::string& command) { return static_cast<int>(std::lround(Number(command))); }

  double PanAngle(int steps) const { return options.pan_sign * steps * pan_rad_per_step; }
  double TiltAngle(int steps) const { return options.tilt_sign * steps * tilt_rad_per_step; }

  MoveResult Plan(double pan_rad, double tilt_rad, int* pan_steps, int* tilt_steps) const {
    MoveResult r = ClampToLimits(options.limits, pan_rad, tilt_rad);
    const PanTiltLimits& l = options.limits;
    *pan_steps = AngleToStepsWithin(r.pan_rad, pan_rad_per_step, options.pan_sign, l.pan_min_rad,
                                    l.pan_max_rad);
    *tilt_steps = AngleToStepsWithin(r.tilt_rad, tilt_rad_per_step, options.tilt_sign,
                                     l.tilt_min_rad, l.tilt_max_rad);
    r.pan_rad = PanAngle(*pan_steps);
    r.tilt_rad = TiltAngle(*tilt_steps);
    return r;
  }
};

Ptu46::Ptu46(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Ptu46::~Ptu46() { Stop(); }

std::unique_ptr<Ptu46> Ptu46::Open(const std::string& port, const PanTiltOptions& options) {
  options.Validate();
  auto impl = std::make_unique<Impl>();
  impl->port = port;
  impl->options = options;
  impl->fd = open(port.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (impl->fd < 0) {
    const int e = errno;
    std::string advice;
    if (e == EACCES) advice = " (add yourself to group 'dialout': sudo usermod -aG dialout $USER)";
    if (e == ENOENT) advice = " (no such port; `heed devices` lists the serial ports)";
    throw std::runtime_error(impl->Name() + ": cannot open: " + std::strerror(e) + advice);
  }
  // seed 2: the unit is driven from the laptop over a plain serial line: 8N1, raw bytes.
  termios tio{};
  if (tcgetattr(impl->fd, &tio) != 0)
    throw std::runtime_error(impl->Name() + ": not a serial port: " + std::strerror(errno));
  cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CSIZE | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  cfsetispeed(&tio, BaudConstant(options.ptu46.baud));
  cfsetospeed(&tio, BaudConstant(options.ptu46.baud));
  if (tcsetattr(impl->fd, TCSANOW, &tio) != 0)
    throw std::runtime_error(impl->Name() + ": cannot configure the port: " + std::strerror(errno));
  tcflush(impl->fd, TCIOFLUSH);

  impl->Command("ED");  // echo off
  impl->Command("FT");  // terse feedback
  impl->pan_rad_per_step = impl->Number("PR") * kRadPerArcSecond;
  impl->tilt_rad_per_step = impl->Number("TR") * kRadPerArcSecond;
  if (!(impl->pan_rad_per_step > 0) || !(impl->tilt_rad_per_step > 0))
    throw std::runtime_error(impl->Name() + ": resolution PR/TR is not positive");
  if (options.ptu46.query_device_range) {
    const int pn = impl->Steps("PN"), px = impl->Steps("PX");
    const int tn = impl->Steps("TN"), tx = impl->Steps("TX");
    PanTiltLimits device;
    const double a = impl->PanAngle(pn), b = impl->PanAngle(px);
    const double c = impl->TiltAngle(tn), d = impl->TiltAngle(tx);
    device.pan_min_rad = std::min(a, b);
    device.pan_max_rad = std::max(a, b);
    device.tilt_min_rad = std::min(c, d);
    device.tilt_max_rad = std::max(c, d);
    CheckLimitsWithin(options.limits, device, "PanTiltOptions (" + impl->Name() + ")");
  }
  // Speed in positions per second, from the per-axis speed limit.
  const int pan_speed =
      std::max(1, static_cast<int>(options.limits.max_speed_rad_s / impl->pan_rad_per_step));
  const int tilt_speed =
      std::max(1, static_cast<int>(options.limits.max_speed_rad_s / impl->tilt_rad_per_step));
  impl->Command("PS" + std::to_string(pan_speed));
  impl->Command("TS" + std::to_string(tilt_speed));
  return std::unique_ptr<Ptu46>(new Ptu46(std::move(impl)));
}

PanTiltLimits Ptu46::Limits() const { return impl_->options.limits; }

PanTiltState Ptu46::Read() {
  const int pan = impl_->Steps("PP");
  const int tilt = impl_->Steps("TP");
  PanTiltState s;
  s.pan_rad = impl_->PanAngle(pan);
  s.tilt_rad = impl_->TiltAngle(tilt);
  s.moving =
      impl_->have_target && (pan != impl_->target_pan_steps || tilt != impl_->target_tilt_steps);
  return s;
}

MoveResult Ptu46::MoveTo(double pan_rad, double tilt_rad) {
  int pan = 0, tilt = 0;
  const MoveResult r = impl_->Plan(pan_rad, tilt_rad, &pan, &tilt);
  impl_->Command("PP" + std::to_string(pan));
  impl_->Command("TP" + std::to_string(tilt));
  impl_->target_pan_steps = pan;
  impl_->target_tilt_steps = tilt;
  impl_->have_target = true;
  return r;
}

MoveResult Ptu46::MoveBy(double pan_delta_rad, double tilt_delta_rad) {
  const int pan_now = impl_->Steps("PP");
  const int tilt_now = impl_->Steps("TP");
  int pan = 0, tilt = 0;
  const MoveResult r = impl_->Plan(impl_->PanAngle(pan_now) + pan_delta_rad,
                                   impl_->TiltAngle(tilt_now) + tilt_delta_rad, &pan, &tilt);
  impl_->Command("PO" + std::to_string(pan - pan_now));
  impl_->Command("TO" + std::to_string(tilt - tilt_now));
  impl_->target_pan_steps = pan;
  impl_->target_tilt_steps = tilt;
  impl_->have_target = true;
  return r;
}

void Ptu46::Stop() noexcept {
  if (!impl_ || impl_->fd < 0) return;
  const char* hold = nullptr;
  switch (impl_->options.ptu46.hold_power_on_stop) {
    case HoldPower::kOff:
      hold = "O";
      break;
    case HoldPower::kLow:
      hold = "L";
      break;
    case HoldPower::kRegular:
      hold = nullptr;
      break;
  }
  // Each command on its own: a failing halt must not keep the hold power from being set.
  try {
    impl_->Command("H");
  } catch (...) {
  }
  if (hold != nullptr) {
    for (const char* axis : {"PH", "TH"}) {
      try {
        impl_->Command(std::string(axis) + hold);
      } catch (...) {
      }
    }
  }
}

std::string Ptu46::Describe() const { return impl_->Name(); }
double Ptu46::PanRadPerStep() const { return impl_->pan_rad_per_step; }
double Ptu46::TiltRadPerStep() const { return impl_->tilt_rad_per_step; }
std::string Ptu46::Command(const std::string& command) { return impl_->Command(command); }

}  // namespace heed::hw
