#include "heed/cli/track.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <vector>

#include "heed/io/json.h"
#include "heed/tracker/tracker.h"

namespace heed::cli {

TrackSummary RunTrack(StereoCamera& source, std::int64_t total_frames, const TrackerParams& params,
                      const RigGeometry& rig, const std::string& out_dir,
                      const std::function<void(std::int64_t, std::int64_t)>& progress) {
  std::filesystem::create_directories(out_dir);
  std::ofstream outputs(out_dir + "/outputs.jsonl");
  std::ofstream tracks(out_dir + "/tracks.txt");
  if (!outputs || !tracks) throw std::runtime_error(out_dir + ": cannot write outputs");

  Tracker tracker(params, rig);
  TrackSummary summary;
  std::set<int> ids;
  std::vector<double> step_ms;
  StereoFrame frame;
  while (source.Grab(&frame)) {
    const auto start = std::chrono::steady_clock::now();
    const TrackerOutput out = tracker.Step(frame);
    step_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    ++summary.frames;
    outputs << io::ToJson(out).dump() << "\n";
    for (const HeadReport& h : out.heads) {
      const cv::Rect& r = h.face_rect_px;
      tracks << summary.frames << "," << h.id << "," << r.x << "," << r.y << "," << r.width << ","
             << r.height << ",1,-1,-1,-1\n";
      ids.insert(h.id);
    }
    if (!out.heads.empty()) ++summary.frames_with_heads;
    if (out.interested_id) ++summary.frames_interested;
    if (progress) progress(summary.frames, total_frames);
  }
  summary.distinct_ids = static_cast<int>(ids.size());
  if (!step_ms.empty()) {
    std::nth_element(step_ms.begin(), step_ms.begin() + step_ms.size() / 2, step_ms.end());
    summary.median_step_ms = step_ms[step_ms.size() / 2];
  }
  return summary;
}

}  // namespace heed::cli
