#pragma once
// A small stereo sequence that heed generates without the simulator: fronto-parallel planar
// layers (a textured wall, a person's body, a head carrying a public-domain face photo) rendered
// exactly by ray casting for both cameras, so the disparity of every pixel is known. It lets the
// tracker (`heed replay`) run on real image data before, or without, the OSMesa simulator.

#include <cstdint>
#include <string>

namespace heed::app {

struct SyntheticSequenceOptions {
  double duration_s = 8.0;
  double frame_rate_hz = 30.0;
  std::uint32_t seed = 1;  ///< texture noise; the same seed gives byte-identical images
  /// Face photo pasted on the head (public domain, Debian package python-matplotlib-data).
  std::string face_image_path = "/usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg";
  std::string face_cascade_path = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt.xml";
  bool write_disparity = false;  ///< also store the exact disparity (oracle depth)

  void Validate() const;
};

/// Writes the sequence as a session folder (io/session.h) into `dir`, with ground truth (the
/// head's centre and box per frame) in ground_truth.jsonl. The person walks in from the left at
/// 0.25 m/s, stops facing the camera at 1.8 m and stays. Returns the number of frames written.
/// Throws std::runtime_error naming the file when an input cannot be read.
int WriteSyntheticSequence(const std::string& dir, const SyntheticSequenceOptions& options);

}  // namespace heed::app
