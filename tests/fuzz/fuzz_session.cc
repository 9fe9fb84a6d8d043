// Session folders (io/README.md): the first byte chooses which file the rest of the input
// replaces (session.json, frames.jsonl or ground_truth.jsonl) in an otherwise valid two-frame
// session; the reader opens it and grabs every frame.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "heed/io/session.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kHeader =
    R"({"format": "heed-session", "version": 1, "camera": {"width_px": 32, "height_px": 24,)"
    R"( "fx_px": 40, "fy_px": 40, "cx_px": 15.5, "cy_px": 11.5, "baseline_mm": 90,)"
    R"( "rectified": true}, "rig": {"base_height_mm": 1300, "p_NoL_N_mm": [0, -45, 60]},)"
    R"( "source": "fuzz"})";
constexpr const char* kFrames =
    R"({"index": 0, "t_s": 0.0, "left": "left/000000.png", "right": "right/000000.png",)"
    R"( "pan_rad": 0.1, "tilt_rad": -0.05, "moving": false, "known_faces": [[1, 2, 8, 8]]})"
    "\n"
    R"({"index": 1, "t_s": 0.066, "left": "left/000000.png", "disparity": "disparity/000000.png"})"
    "\n";
constexpr const char* kTruth =
    R"({"t_s": 0.0, "pan_true_rad": 0.0, "tilt_true_rad": 0.0, "moving_true": false, "people": []})"
    "\n"
    R"({"t_s": 0.066, "pan_true_rad": 0.0, "tilt_true_rad": 0.0, "moving_true": false, "people":)"
    R"( [{"id": 1, "intent": true, "in_front": true, "visible_fraction": 0.5, "head_box_px":)"
    R"( [1, 2, 3, 4], "face_box_px": [1, 2, 3, 4], "p_WoH_W_mm": [2000, 0, 1600]}]})"
    "\n";

const fs::path& Dir() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("heed_fuzz_session_" + std::to_string(getpid()));
    fs::create_directories(d / "left");
    fs::create_directories(d / "right");
    fs::create_directories(d / "disparity");
    const cv::Mat bgr(24, 32, CV_8UC3, cv::Scalar(10, 120, 200));
    cv::imwrite((d / "left/000000.png").string(), bgr);
    cv::imwrite((d / "right/000000.png").string(), bgr);
    cv::imwrite((d / "disparity/000000.png").string(), cv::Mat(24, 32, CV_16U, cv::Scalar(320)));
    return d;
  }();
  return dir;
}

void Write(const fs::path& path, const char* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const fs::path& dir = Dir();
  const char* files[] = {"session.json", "frames.jsonl", "ground_truth.jsonl"};
  const char* valid[] = {kHeader, kFrames, kTruth};
  const int which = data[0] % 3;
  for (int i = 0; i < 3; ++i) {
    if (i == which) {
      Write(dir / files[i], reinterpret_cast<const char*>(data + 1), size - 1);
    } else {
      Write(dir / files[i], valid[i], std::char_traits<char>::length(valid[i]));
    }
  }
  try {
    heed::io::SessionReader reader(dir.string());
    heed::StereoFrame frame;
    while (reader.Grab(&frame)) reader.LastGroundTruth();
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {  // both are exit 2; anything else escapes: a finding
  }
  return 0;
}
