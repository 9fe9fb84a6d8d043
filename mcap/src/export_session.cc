// mcap::ExportSession (export_session.h): reads the session frame by frame through the same
// SessionReader as heed replay, pairs each frame with its outputs.jsonl line and ground truth,
// and hands it to the run writer.
#include "heed/mcap/export_session.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "heed/io/session.h"
#include "heed/io/tracker_output_json.h"
#include "heed/mcap/run_writer.h"
#include "heed/tracker/stereo_matcher.h"

namespace heed::mcap {

namespace fs = std::filesystem;

namespace {

// The stored PNG files of every frame (frames.jsonl, already checked by SessionReader), so the
// images go into the MCAP file as they are instead of being decoded and encoded again.
struct StoredImages {
  std::string left, right;
};
std::vector<StoredImages> StoredImageFiles(const fs::path& dir) {
  std::ifstream in(dir / "frames.jsonl");
  std::vector<StoredImages> files;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const nlohmann::json j = nlohmann::json::parse(line);
    StoredImages f;
    f.left = (dir / j.value("left", "")).string();
    if (j.contains("right")) f.right = (dir / j.value("right", "")).string();
    files.push_back(f);
  }
  return files;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A folder that is not a session but a run's outputs, or one session per seed: say what to give.
void CheckIsSession(const fs::path& dir) {
  if (!fs::is_directory(dir) || fs::exists(dir / "session.json")) return;
  if (fs::exists(dir / "outputs.jsonl")) {
    throw std::invalid_argument(dir.string() +
                                ": a run's outputs without a session (no session.json); give the "
                                "session folder the run recorded (heed run --record DIR) and this "
                                "folder as --run " +
                                dir.string());
  }
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("seed_", 0) == 0 &&
        fs::exists(entry.path() / "session.json")) {
      throw std::invalid_argument(dir.string() +
                                  ": holds one session per seed; export one of "
                                  "them, e.g. " +
                                  entry.path().string());
    }
  }
}

ExportSummary Export(const ExportOptions& options) {
  const fs::path dir(options.session_dir);
  CheckIsSession(dir);
  io::SessionReader reader(options.session_dir);  // checks every line and image first
  ExportSummary summary;

  // The tracker's decisions, one line per session frame.
  fs::path outputs_path;
  if (!options.run_dir.empty()) {
    outputs_path = fs::path(options.run_dir) / "outputs.jsonl";
    if (!fs::exists(outputs_path)) {
      throw std::invalid_argument("--run " + options.run_dir +
                                  ": no outputs.jsonl there (the --out folder of heed run or "
                                  "heed replay)");
    }
  } else if (fs::exists(dir / "outputs.jsonl")) {
    outputs_path = dir / "outputs.jsonl";
  }
  std::vector<TrackerOutput> outputs;
  if (!outputs_path.empty()) {
    outputs = io::ReadTrackerOutputs(outputs_path.string());
    if (outputs.size() != reader.frame_count()) {
      throw std::invalid_argument(outputs_path.string() + ": " + std::to_string(outputs.size()) +
                                  " lines, but the session " + options.session_dir + " has " +
                                  std::to_string(reader.frame_count()) +
                                  " frames: not a run of this session");
    }
    summary.outputs = outputs_path.string();
  }

  RunInfo info;
  info.camera = reader.info().camera;
  info.rig = reader.info().rig;
  info.X_WP = heed::X_WP(0.0, 0.0, info.rig.base_height_mm, 0.0);
  info.metadata["source"] = reader.info().source;
  info.metadata["session"] = options.session_dir;
  if (!summary.outputs.empty()) info.metadata["outputs"] = summary.outputs;
  if (options.run) {
    const SessionRun& run = *options.run;
    info.params = run.params;
    info.X_WP = heed::X_WP(run.rig_x_mm, run.rig_y_mm, info.rig.base_height_mm, run.rig_yaw_rad);
    for (const auto& [key, value] : run.metadata) info.metadata[key] = value;
  }

  const std::vector<StoredImages> images = StoredImageFiles(dir);
  if (images.size() != reader.frame_count()) {
    throw std::runtime_error((dir / "frames.jsonl").string() + ": changed while being read");
  }

  RunWriter writer;
  writer.Open(options.file, info);
  // Depth for sessions without a stored disparity: the tracker's matcher at the tracker's offset.
  StereoMatcher matcher{StereoMatcherConfig{}};
  StereoFrame frame;
  cv::Mat left_grey, right_grey;
  for (std::size_t i = 0; reader.Grab(&frame); ++i) {
    RunFrame f;
    f.frame = &frame;
    f.left_png = ReadBytes(images[i].left);
    if (!images[i].right.empty()) f.right_png = ReadBytes(images[i].right);
    if (!outputs.empty()) {
      const TrackerOutput& o = outputs[i];
      if (std::abs(o.timestamp_s - frame.timestamp_s) > 1e-6) {
        throw std::invalid_argument(summary.outputs + ":" + std::to_string(i + 1) +
                                    ".t_s: " + std::to_string(o.timestamp_s) +
                                    " s, but the session's frame " + std::to_string(i) + " is at " +
                                    std::to_string(frame.timestamp_s) + " s");
      }
      f.output = &o;
    }
    if (frame.disparity_px16.empty() && !frame.right_bgr.empty()) {
      cv::cvtColor(frame.left_bgr, left_grey, cv::COLOR_BGR2GRAY);
      cv::cvtColor(frame.right_bgr, right_grey, cv::COLOR_BGR2GRAY);
      matcher.Compute(left_grey, right_grey, f.output ? f.output->horopter_offset_px : 0,
                      &frame.disparity_px16);
    }
    f.ground_truth = reader.LastGroundTruth();
    if (f.ground_truth) {
      summary.ground_truth = true;
      f.ground_truth_where = (dir / "ground_truth.jsonl").string() + ":" + std::to_string(i + 1);
    }
    writer.WriteFrame(f);
    frame.disparity_px16.release();  // the next Grab sets it only when the session has one
  }
  writer.Close();
  summary.frames = writer.frames_written();
  summary.messages = writer.statistics().message_count;
  summary.channels = writer.statistics().channel_count;
  summary.chunks = writer.statistics().chunk_count;
  return summary;
}

}  // namespace

ExportSummary ExportSession(const ExportOptions& options) {
  try {
    return Export(options);
  } catch (...) {
    std::error_code ec;  // leave no half-written file behind
    if (fs::exists(options.file, ec)) fs::remove(options.file, ec);
    throw;
  }
}

}  // namespace heed::mcap
