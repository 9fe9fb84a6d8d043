#pragma once
// Internal to heed_hardware (and its tests): message texts of the TrackerPod backend.

#include <string>

namespace heed::hw::internal {

/// The message for a failed libusb_open (libusb error code `error`), with the udev advice for
/// LIBUSB_ERROR_ACCESS.
std::string TrackerPodOpenError(int error, int bus, int address, int vendor, int product);

}  // namespace heed::hw::internal
