#include "heed/hardware/trackerpod.h"

#include <fcntl.h>
#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <libusb.h>

#include "heed/hardware/pantilt_limits.h"
#include "heed/hardware/trackerpod_protocol.h"
#include "trackerpod_internal.h"

namespace heed::hw {

namespace tp = trackerpod;

namespace internal {

std::string TrackerPodOpenError(int error, int bus, int address, int vendor, int product) {
  char id[16];
  std::snprintf(id, sizeof id, "%04x:%04x", vendor & 0xFFFF, product & 0xFFFF);
  std::ostringstream os;
  os << "cannot open the TrackerPod (USB bus " << bus << " device " << address << ", " << id
     << "): " << libusb_error_name(error);
  if (error == LIBUSB_ERROR_ACCESS) {
    os << ". Permission denied: install the udev rule shipped with heed and replug the device:\n"
          "  sudo cp hardware/udev/60-heed-trackerpod.rules /etc/udev/rules.d/\n"
          "  sudo udevadm control --reload-rules && sudo udevadm trigger\n"
          "(the rule gives group 'plugdev' access to USB vendor 0c35; add yourself with "
          "'sudo usermod -aG plugdev $USER' and log in again)";
  } else if (error == LIBUSB_ERROR_BUSY) {
    os << ". Another program (or a kernel driver) holds the device";
  }
  return os.str();
}

}  // namespace internal

struct TrackerPod::Impl {
  PanTiltOptions options;
  libusb_context* ctx = nullptr;
  libusb_device_handle* handle = nullptr;
  bool claimed = false;
  bool lost = false;  ///< the device went away; no more transfers
  int bus = 0, address = 0;
  uint16_t vendor = 0, product = 0;
  bool have_target = false;
  tp::Position target;
  int crash_fd = -1;                      ///< the device node, for StopFromSignalHandler
  usbdevfs_ctrltransfer crash_stop = {};  ///< motors_off, prepared at Open

  ~Impl() {
    if (crash_fd >= 0) close(crash_fd);
    if (handle != nullptr) {
      if (claimed && !lost) libusb_release_interface(handle, tp::kInterface);
      libusb_close(handle);
    }
    if (ctx != nullptr) libusb_exit(ctx);
  }

  std::string Name() const {
    char id[16];
    std::snprintf(id, sizeof id, "%04x:%04x", vendor, product);
    std::ostringstream os;
    os << "trackerpod (USB bus " << bus << " device " << address << ", " << id << ")";
    return os.str();
  }

  /// Sends one control transfer; returns the reply bytes for IN transfers.
  std::vector<uint8_t> Transfer(const tp::ControlTransfer& t) {
    if (lost) throw std::runtime_error(Name() + " was disconnected; reopen it");
    std::vector<uint8_t> buffer = t.IsIn() ? std::vector<uint8_t>(t.length, 0) : t.payload;
    const int r = libusb_control_transfer(handle, t.request_type, t.request, t.value, t.index,
                                          buffer.empty() ? nullptr : buffer.data(),
                                          static_cast<uint16_t>(buffer.size()),
                                          static_cast<unsigned>(options.timeout_ms));
    if (r < 0) {
      std::ostringstream os;
      os << Name() << ": " << t.Describe() << " failed: ";
      switch (r) {
        case LIBUSB_ERROR_NO_DEVICE:
          lost = true;
          os << "the device disappeared (unplugged?)";
          break;
        case LIBUSB_ERROR_TIMEOUT:
          os << "no answer within " << options.timeout_ms << " ms";
          break;
        case LIBUSB_ERROR_IO:
          os << "I/O error (a cable fault, or the device being unplugged)";
          break;
        case LIBUSB_ERROR_PIPE:
          os << "the device stalled (rejected the request); the TrackerPod USB encoding is "
                "UNVERIFIED, see hardware/README.md";
          break;
        default:
          os << libusb_error_name(r);
      }
      throw std::runtime_error(os.str());
    }
    buffer.resize(static_cast<size_t>(r));
    return buffer;
  }

  /// The crash path's transfer (StopFromSignalHandler): motors_off on the usbfs node libusb
  /// opened, through a descriptor of our own (libusb does not give out its). A vendor request to
  /// the device needs no claimed interface on that descriptor.
  void PrepareCrashStop() {
    char node[32];
    std::snprintf(node, sizeof node, "/dev/bus/usb/%03d/%03d", bus, address);
    crash_fd = open(node, O_RDWR | O_CLOEXEC);
    const tp::ControlTransfer t = tp::EncodeMotorsOff();
    crash_stop.bRequestType = t.request_type;
    crash_stop.bRequest = t.request;
    crash_stop.wValue = t.value;
    crash_stop.wIndex = t.index;
    crash_stop.wLength = 0;  // motors_off carries no data
    crash_stop.timeout = static_cast<uint32_t>(std::min(options.timeout_ms, 200));
    crash_stop.data = nullptr;
  }

  tp::Position ReadSteps() {
    const std::vector<uint8_t> reply = Transfer(tp::EncodeGetPosition());
    tp::Position p;
    try {
      p = tp::DecodePosition(reply.data(), reply.size());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(Name() + ": " + e.what());
    }
    // A reply of the right length can still be impossible: beyond the mechanical range.
    const TrackerPodSettings& s = options.trackerpod;
    if (std::abs(p.pan_steps) > s.pan_range_steps || std::abs(p.tilt_steps) > s.tilt_range_steps)
      throw std::runtime_error(Name() + ": position reply pan " + std::to_string(p.pan_steps) +
                               ", tilt " + std::to_string(p.tilt_steps) +
                               " steps is outside the device's range (+-" +
                               std::to_string(s.pan_range_steps) + ", +-" +
                               std::to_string(s.tilt_range_steps) + "): a garbled reply");
    return p;
  }

  double PanAngle(int steps) const {
    return options.pan_sign * steps * options.trackerpod.pan_rad_per_step;
  }
  double TiltAngle(int steps) const {
    return options.tilt_sign * steps * options.trackerpod.tilt_rad_per_step;
  }

  /// Clamped target -> whole steps inside the limits.
  MoveResult Plan(double pan_rad, double tilt_rad, tp::Position* steps) const {
    MoveResult r = ClampToLimits(options.limits, pan_rad, tilt_rad);
    const PanTiltLimits& l = options.limits;
    steps->pan_steps = AngleToStepsWithin(r.pan_rad, options.trackerpod.pan_rad_per_step,
                                          options.pan_sign, l.pan_min_rad, l.pan_max_rad);
    steps->tilt_steps = AngleToStepsWithin(r.tilt_rad, options.trackerpod.tilt_rad_per_step,
                                           options.tilt_sign, l.tilt_min_rad, l.tilt_max_rad);
    r.pan_rad = PanAngle(steps->pan_steps);
    r.tilt_rad = TiltAngle(steps->tilt_steps);
    return r;
  }
};

TrackerPod::TrackerPod(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

TrackerPod::~TrackerPod() { Stop(); }

std::unique_ptr<TrackerPod> TrackerPod::Open(const PanTiltOptions& options) {
  options.Validate();
  const TrackerPodSettings& s = options.trackerpod;
  PanTiltLimits device;
  device.pan_min_rad = -s.pan_range_steps * s.pan_rad_per_step;
  device.pan_max_rad = s.pan_range_steps * s.pan_rad_per_step;
  device.tilt_min_rad = -s.tilt_range_steps * s.tilt_rad_per_step;
  device.tilt_max_rad = s.tilt_range_steps * s.tilt_rad_per_step;
  CheckLimitsWithin(options.limits, device, "PanTiltOptions (trackerpod)");

  auto impl = std::make_unique<Impl>();
  impl->options = options;
  if (const int r = libusb_init(&impl->ctx); r != 0) {
    impl->ctx = nullptr;
    throw std::runtime_error(std::string("trackerpod: libusb_init failed: ") +
                             libusb_error_name(r));
  }
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(impl->ctx, &list);
  if (n < 0)
    throw std::runtime_error(std::string("trackerpod: cannot list USB devices: ") +
                             libusb_error_name(static_cast<int>(n)));
  libusb_device* found = nullptr;
  int other_products = 0;
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) != 0 || d.idVendor != tp::kVendorId) continue;
    if (s.product_id != 0 && d.idProduct != s.product_id) {
      ++other_products;
      continue;
    }
    found = list[i];
    impl->vendor = d.idVendor;
    impl->product = d.idProduct;
    impl->bus = libusb_get_bus_number(list[i]);
    impl->address = libusb_get_device_address(list[i]);
    break;
  }
  int open_error = 0;
  if (found != nullptr) open_error = libusb_open(found, &impl->handle);
  libusb_free_device_list(list, 1);
  if (found == nullptr) {
    std::ostringstream os;
    os << "no TrackerPod found: no USB device with vendor id 0x0c35";
    if (s.product_id != 0) {
      char pid[8];
      std::snprintf(pid, sizeof pid, "%04x", s.product_id);
      os << " and product id 0x" << pid << " (" << other_products
         << " device(s) of vendor 0x0c35 with other product ids)";
    }
    os << ". Is it plugged in? `heed devices` lists what is connected";
    throw std::runtime_error(os.str());
  }
  if (open_error != 0) {
    impl->handle = nullptr;
    throw std::runtime_error(internal::TrackerPodOpenError(open_error, impl->bus, impl->address,
                                                           impl->vendor, impl->product));
  }
  if (libusb_kernel_driver_active(impl->handle, tp::kInterface) == 1)
    libusb_detach_kernel_driver(impl->handle, tp::kInterface);
  if (const int r = libusb_claim_interface(impl->handle, tp::kInterface); r != 0)
    throw std::runtime_error(impl->Name() + ": cannot claim interface " +
                             std::to_string(tp::kInterface) + ": " + libusb_error_name(r) +
                             (r == LIBUSB_ERROR_BUSY ? " (another program holds it)" : ""));
  impl->claimed = true;
  impl->PrepareCrashStop();
  std::unique_ptr<TrackerPod> pod(new TrackerPod(std::move(impl)));
  pod->SetStepSize(s.step_size);
  pod->impl_->ReadSteps();  // the device answers
  return pod;
}

PanTiltLimits TrackerPod::Limits() const { return impl_->options.limits; }

PanTiltState TrackerPod::Read() {
  const tp::Position p = impl_->ReadSteps();
  PanTiltState state;
  state.pan_rad = impl_->PanAngle(p.pan_steps);
  state.tilt_rad = impl_->TiltAngle(p.tilt_steps);
  state.moving = p.moving;
  return state;
}

MoveResult TrackerPod::MoveTo(double pan_rad, double tilt_rad) {
  tp::Position steps;
  const MoveResult r = impl_->Plan(pan_rad, tilt_rad, &steps);
  impl_->Transfer(tp::EncodeMoveAbsolute(steps.pan_steps, steps.tilt_steps));
  impl_->target = steps;
  impl_->have_target = true;
  return r;
}

MoveResult TrackerPod::MoveBy(double pan_delta_rad, double tilt_delta_rad) {
  const tp::Position now = impl_->ReadSteps();
  tp::Position steps;
  const MoveResult r = impl_->Plan(impl_->PanAngle(now.pan_steps) + pan_delta_rad,
                                   impl_->TiltAngle(now.tilt_steps) + tilt_delta_rad, &steps);
  impl_->Transfer(
      tp::EncodeMoveRelative(steps.pan_steps - now.pan_steps, steps.tilt_steps - now.tilt_steps));
  impl_->target = steps;
  impl_->have_target = true;
  return r;
}

void TrackerPod::SetStepSize(int step_size) {
  tp::ControlTransfer t;
  try {
    t = tp::EncodeSetStepSize(step_size);
  } catch (const std::out_of_range& e) {
    throw std::invalid_argument(e.what());
  }
  impl_->Transfer(t);
}

void TrackerPod::SetLed(bool on) { impl_->Transfer(tp::EncodeSetLed(on)); }

void TrackerPod::MotorsOff() { impl_->Transfer(tp::EncodeMotorsOff()); }

void TrackerPod::Stop() noexcept {
  if (!impl_ || impl_->handle == nullptr || impl_->lost) return;
  try {
    MotorsOff();
  } catch (...) {
    // Stop must not throw: a device that no longer answers is already stopped or gone.
  }
}

void TrackerPod::StopFromSignalHandler() noexcept {
  // ioctl(2) is not on POSIX's list of async-signal-safe functions, but glibc's is the bare
  // system call, as write(2) is; the kernel bounds the transfer by crash_stop.timeout. A copy of
  // the prepared request: the kernel does not write an OUT request back, but need not be trusted.
  if (!impl_ || impl_->crash_fd < 0) return;
  usbdevfs_ctrltransfer t = impl_->crash_stop;
  ioctl(impl_->crash_fd, USBDEVFS_CONTROL, &t);
}

std::string TrackerPod::Describe() const { return impl_->Name(); }

}  // namespace heed::hw
