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

#include <cstdint>
#include <memory>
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

/// A viewer program started with a socket on its standard input. Show() never blocks the caller
/// (the loop): a sender thread writes frames to the socket, which is non-blocking, and a frame
/// the viewer has not taken by the time the next one comes is dropped, so a viewer that lags
/// or is stopped (SIGSTOP, a frozen window) costs the loop nothing and shows the latest frames
/// when it catches up.
class ViewerProcess final {
 public:
  /// Starts `program` with `args`. Throws std::runtime_error naming the program when it cannot
  /// be started.
  ViewerProcess(const std::string& program, const std::vector<std::string>& args);
  ~ViewerProcess();  ///< Close()
  ViewerProcess(const ViewerProcess&) = delete;
  ViewerProcess& operator=(const ViewerProcess&) = delete;

  /// Gives the frames still queued up to 1 s to reach the viewer, closes the socket and waits up
  /// to 1 s for the viewer to exit, then kills it (a stopped viewer never would). Later calls do
  /// nothing; sent() and dropped() keep their final counts.
  void Close();

  /// Queues a frame (CV_8UC3) for the viewer and returns at once; false once the viewer has
  /// gone or was closed (and for every later call). Throws std::invalid_argument for an image that
  /// is not 8-bit BGR.
  bool Show(const cv::Mat& bgr);
  bool open() const;
  /// Frames written whole to the viewer, and frames dropped because it had not taken the one
  /// before (or was gone, or had not taken them when it was closed).
  std::int64_t sent() const;
  std::int64_t dropped() const;

 private:
  struct Sender;
  std::unique_ptr<Sender> sender_;
  int pid_ = -1;
};

}  // namespace heed::view
