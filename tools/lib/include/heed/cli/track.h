#pragma once
// `heed track`: the tracker over a recorded stereo sequence, open loop (the recorded pan/tilt
// states are used as they are), writing per-frame outputs.

#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "heed/tracker/geometry.h"
#include "heed/tracker/params.h"
#include "heed/tracker/ports.h"
#include "heed/tracker/tracker.h"

namespace heed::cli {

/// The heads heed scores as persons (tracks.txt, the tracking metrics): a face seen on them
/// within gamma_face, the controlling process's first criterion (seed 2.2.4). Head states on
/// skin-coloured furniture that never showed a face are left out (they are in outputs.jsonl).
inline bool CountsAsPerson(const HeadReport& head, const TrackerParams& params) {
  return head.since_face_s < params.gamma_face_s;
}

/// {"profile": "heed", "params": {every TrackerParams field by name}} (params_fields.h): what
/// metrics.json's "tracker" holds and the first line of outputs.jsonl ({"header": {"tracker":
/// ...}}).
nlohmann::json TrackerParamsJson(const TrackerParams& params);
/// The first line of outputs.jsonl.
std::string OutputsHeaderLine(const TrackerParams& params);

struct TrackSummary {
  std::int64_t frames = 0;
  std::int64_t frames_with_heads = 0;
  std::int64_t frames_interested = 0;
  int distinct_ids = 0;
  double median_step_ms = 0.0;  ///< tracker Step only, wall time
};

/// Writes OUT/outputs.jsonl (one JSON line per frame, io/json.h, every head state) and
/// OUT/tracks.txt (the boxes of the heads heed run scores as persons -- a face seen within
/// gamma_face -- in MOTChallenge text: frame,id,left,top,width,height,conf,-1,-1,-1, frames from
/// 1). `progress(done, total)` is called after each frame (total 0 when unknown).
TrackSummary RunTrack(StereoCamera& source, std::int64_t total_frames, const TrackerParams& params,
                      const RigGeometry& rig, const std::string& out_dir,
                      const std::function<void(std::int64_t, std::int64_t)>& progress,
                      const std::function<void(const StereoFrame&, const TrackerOutput&,
                                               const TrackerDebugImages&)>& on_frame = {});

}  // namespace heed::cli
