#pragma once
// The live view's wire format and the viewer process.
//
// heed renders with OSMesa; a window needs OpenCV's highgui, which pulls in libGL, and the two
// must never share a binary (docs/notes.md). So `heed run|live|replay --view` draws the view panel
// itself and sends it over a local socket to a separate program, heed-view, which only shows it.
//
// One frame on the wire: the 4 bytes "HVF1", then width and height as 32-bit unsigned integers
// in the host's byte order (both ends run on one machine), then width x height x 3 bytes of BGR
// pixels, row by row.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace heed::view {

/// Writes one frame (CV_8UC3) to a socket or pipe. Returns false when the reader has gone away
/// (the window was closed); never raises SIGPIPE. Throws std::invalid_argument for an image that
/// is not 8-bit BGR.
bool WriteViewFrame(int fd, const cv::Mat& bgr);

/// Reads the next frame. Returns false at a clean end of the stream (before a frame starts);
/// throws std::runtime_error for a stream that is cut inside a frame or is not a view stream.
bool ReadViewFrame(int fd, cv::Mat* bgr);

/// Why no window can be opened here ("DISPLAY and WAYLAND_DISPLAY are not set"), or empty.
std::string NoDisplayReason();

/// A viewer program started with a socket on its standard input.
class ViewerProcess final {
 public:
  /// Starts `program` with `args`. Throws std::runtime_error naming the program when it cannot
  /// be started.
  ViewerProcess(const std::string& program, const std::vector<std::string>& args);
  ~ViewerProcess();  ///< closes the socket and waits for the viewer to exit
  ViewerProcess(const ViewerProcess&) = delete;
  ViewerProcess& operator=(const ViewerProcess&) = delete;

  /// Sends a frame; false once the viewer has gone (and for every later call).
  bool Show(const cv::Mat& bgr);
  bool open() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
  int pid_ = -1;
};

}  // namespace heed::view
