// outputs.jsonl lines back into TrackerOutput (tracker_output_json.h).
#include "heed/io/tracker_output_json.h"

#include <fstream>
#include <limits>
#include <stdexcept>

#include "heed/io/json.h"

namespace heed::io {

namespace {

Eigen::Vector3d Vec(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto v = RequireNumbers(j, key, 3, where);
  return {v[0], v[1], v[2]};
}

cv::Rect Rect(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto v = RequireNumbers(j, key, 4, where);
  return {static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
          static_cast<int>(v[3])};
}

// A clock: a number, or null for "never" (JSON has no infinity).
double Clock(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it != j.end() && it->is_null()) return std::numeric_limits<double>::infinity();
  return Require<double>(j, key, where);
}

std::optional<int> OptionalId(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  return Require<int>(j, key, where);
}

TrackReason Reason(const std::string& s, const std::string& where) {
  for (TrackReason r : {TrackReason::kNone, TrackReason::kInterested, TrackReason::kFallback,
                        TrackReason::kGroup}) {
    if (s == ToString(r)) return r;
  }
  throw std::invalid_argument(
      where + ".tracked_reason: expected none, interested, fallback or group, got " + s);
}

}  // namespace

TrackerOutput TrackerOutputFromJson(const nlohmann::json& j, const std::string& where) {
  TrackerOutput o;
  o.timestamp_s = Require<double>(j, "t_s", where);
  const auto heads = j.find("heads");
  if (heads == j.end() || !heads->is_array()) {
    throw std::invalid_argument(where + ".heads: expected an array");
  }
  for (std::size_t i = 0; i < heads->size(); ++i) {
    const nlohmann::json& h = (*heads)[i];
    const std::string at = where + ".heads[" + std::to_string(i) + "]";
    HeadReport r;
    r.id = Require<int>(h, "id", at);
    r.p_LoH_L_mm = Vec(h, "p_LoH_L_mm", at);
    r.p_PoH_P_mm = Vec(h, "p_PoH_P_mm", at);
    r.height_above_floor_mm = Require<double>(h, "height_above_floor_mm", at);
    r.v_L_mm_s = Vec(h, "v_L_mm_s", at);
    r.v_hat_L_mm_s = Vec(h, "v_hat_L_mm_s", at);
    r.f_hat = Require<double>(h, "f_hat", at);
    r.m_hat = Require<double>(h, "m_hat", at);
    r.age_s = Require<double>(h, "age_s", at);
    r.since_face_s = Clock(h, "since_face_s", at);
    r.since_motion_s = Clock(h, "since_motion_s", at);
    r.since_face_try_s = Clock(h, "since_face_try_s", at);
    r.invisible_s = Require<double>(h, "invisible_s", at);
    r.face_rect_px = Rect(h, "face_rect_px", at);
    r.search_rect_px = Rect(h, "search_rect_px", at);
    r.updated = Require<bool>(h, "updated", at);
    r.face_tried = Require<bool>(h, "face_tried", at);
    r.face_found = Require<bool>(h, "face_found", at);
    // Optional (older recordings lack it): absent, the tracker did not tell; null, never.
    if (h.contains("since_person_s")) {
      r.person_told = true;
      r.since_person_s = Clock(h, "since_person_s", at);
    }
    if (const auto busy = h.find("busy"); busy != h.end()) {
      if (!busy->is_boolean()) throw std::invalid_argument(at + ".busy: expected a boolean");
      r.busy = busy->get<bool>();
    }
    o.heads.push_back(r);
  }
  o.interested_id = OptionalId(j, "interested_id", where);
  o.tracked_id = OptionalId(j, "tracked_id", where);
  o.tracked_reason = Reason(Require<std::string>(j, "tracked_reason", where), where);
  const auto command = j.find("command");
  if (command == j.end()) throw std::invalid_argument(where + ": missing key 'command'");
  o.command.move = Require<bool>(*command, "move", where + ".command");
  o.command.pan_rad = Require<double>(*command, "pan_rad", where + ".command");
  o.command.tilt_rad = Require<double>(*command, "tilt_rad", where + ".command");
  o.horopter_offset_px = Require<int>(j, "horopter_offset_px", where);
  o.explored_depth_mm = Require<double>(j, "explored_depth_mm", where);
  o.new_heads = Require<int>(j, "new_heads", where);
  o.removed_heads = Require<int>(j, "removed_heads", where);
  return o;
}

std::vector<TrackerOutput> ReadTrackerOutputs(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<TrackerOutput> outputs;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(n);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error& e) {
      throw std::invalid_argument(where + ": not JSON (" + e.what() + ")");
    }
    if (n == 1 && j.is_object() && j.contains("header")) continue;  // the tracker's parameters
    outputs.push_back(TrackerOutputFromJson(j, where));
  }
  return outputs;
}

}  // namespace heed::io
