#include "heed/cli/track.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <type_traits>
#include <variant>
#include <vector>

#include "heed/cli/stats.h"
#include "heed/io/json.h"
#include "heed/scoring/mot_io.h"
#include "heed/tracker/params_fields.h"
#include "heed/tracker/tracker.h"

namespace heed::cli {

nlohmann::json TrackerParamsJson(const TrackerParams& params) {
  nlohmann::json fields = nlohmann::json::object();
  for (const TrackerParamField& f : TrackerParamFields()) {
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(params.*member)>;
          if constexpr (std::is_same_v<T, TrackerProfile>)
            fields[f.name] = ToString(params.*member);
          else
            fields[f.name] = params.*member;
        },
        f.member);
  }
  return {{"profile", ToString(params.profile)}, {"params", fields}};
}

std::string OutputsHeaderLine(const TrackerParams& params) {
  return nlohmann::json{{"header", {{"tracker", TrackerParamsJson(params)}}}}.dump();
}

TrackSummary RunTrack(StereoCamera& source, std::int64_t total_frames, const TrackerParams& params,
                      const RigGeometry& rig, const std::string& out_dir,
                      const std::function<void(std::int64_t, std::int64_t)>& progress,
                      const std::function<void(const StereoFrame&, const TrackerOutput&,
                                               const TrackerDebugImages&)>& on_frame) {
  std::filesystem::create_directories(out_dir);
  std::ofstream outputs(out_dir + "/outputs.jsonl");
  std::ofstream tracks(out_dir + "/tracks.txt");
  if (!outputs || !tracks) throw std::runtime_error(out_dir + ": cannot write outputs");

  Tracker tracker(params, rig);
  outputs << OutputsHeaderLine(params) << "\n";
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
    std::vector<scoring::MotRecord> records;  // head boxes, MOTChallenge frames from 1
    for (const HeadReport& h : out.heads) {
      ids.insert(h.id);
      if (!CountsAsPerson(h, params)) continue;
      const cv::Rect& r = h.face_rect_px;
      records.push_back({static_cast<int>(summary.frames),
                         h.id,
                         {double(r.x), double(r.y), double(r.width), double(r.height)}});
    }
    scoring::WriteMot(tracks, records);
    if (!out.heads.empty()) ++summary.frames_with_heads;
    if (out.interested_id) ++summary.frames_interested;
    if (on_frame) on_frame(frame, out, tracker.LastDebugImages());
    if (progress) progress(summary.frames, total_frames);
  }
  summary.distinct_ids = static_cast<int>(ids.size());
  summary.median_step_ms = Median(std::move(step_ms));
  return summary;
}

}  // namespace heed::cli
