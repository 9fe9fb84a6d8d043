#include "heed/io/json.h"

#include <type_traits>
#include <variant>

#include "heed/tracker/params_fields.h"

#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace heed::io {

nlohmann::json ToJson(const TrackerParams& params) {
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
  return nlohmann::json{{"header", {{"tracker", ToJson(params)}}}}.dump();
}

namespace {

template <typename T>
const char* Expected() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean";
  if constexpr (std::is_integral_v<T>) return "an integer";
  if constexpr (std::is_floating_point_v<T>) return "a number";
  if constexpr (std::is_same_v<T, std::string>) return "a string";
  return "a value";
}

// Numbers as integers of T: whole, and within T (never a wrapped or truncated cast).
template <typename T>
std::optional<T> IntegerOf(const nlohmann::json& v) {
  if (v.is_number_unsigned()) {
    const std::uint64_t u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return std::nullopt;
    return static_cast<T>(u);
  }
  if (v.is_number_integer()) {
    const std::int64_t i = v.get<std::int64_t>();
    if (i < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
        (i > 0 &&
         static_cast<std::uint64_t>(i) > static_cast<std::uint64_t>(std::numeric_limits<T>::max())))
      return std::nullopt;
    return static_cast<T>(i);
  }
  return std::nullopt;
}

template <typename T>
bool HasType(const nlohmann::json& v) {
  if constexpr (std::is_same_v<T, bool>) return v.is_boolean();
  if constexpr (std::is_integral_v<T>) return IntegerOf<T>(v).has_value();
  if constexpr (std::is_floating_point_v<T>) return v.is_number();
  if constexpr (std::is_same_v<T, std::string>) return v.is_string();
  return true;
}

// Runs a struct's Validate(), prefixing its message with where the struct came from.
template <typename T>
T Validated(T value, const std::string& where) {
  try {
    value.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  return value;
}

nlohmann::json Vec(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}
nlohmann::json Rect(const cv::Rect& r) {
  return nlohmann::json::array({r.x, r.y, r.width, r.height});
}
}  // namespace

template <typename T>
T Require(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": expected an object");
  const auto it = j.find(key);
  if (it == j.end()) throw std::invalid_argument(where + ": missing key '" + key + "'");
  if (!HasType<T>(*it)) {
    throw std::invalid_argument(where + "." + key + ": expected " + Expected<T>() + ", got " +
                                Show(*it));
  }
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    return *IntegerOf<T>(*it);
  } else {
    return it->template get<T>();
  }
}

template <typename T>
T Optional(const nlohmann::json& j, const char* key, const T& fallback, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) return fallback;
  return Require<T>(j, key, where);
}

std::vector<double> RequireNumbers(const nlohmann::json& j, const char* key, std::size_t count,
                                   const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": expected an object");
  const auto it = j.find(key);
  if (it == j.end()) throw std::invalid_argument(where + ": missing key '" + key + "'");
  bool ok = it->is_array() && it->size() == count;
  for (std::size_t i = 0; ok && i < count; ++i) ok = (*it)[i].is_number();
  if (!ok) {
    throw std::invalid_argument(where + "." + key + ": expected an array of " +
                                std::to_string(count) + " numbers, got " + Show(*it));
  }
  std::vector<double> values;
  for (const auto& v : *it) values.push_back(v.get<double>());
  return values;
}

std::string Show(const nlohmann::json& v) {
  // Never dump() a container: it recurses, and a value nested 200,000 deep overflows the stack.
  if (v.is_array()) return "an array of " + std::to_string(v.size());
  if (v.is_object()) return "an object";
  std::string text = v.dump();
  if (text.size() > 80) text = text.substr(0, 80) + "...";
  return text;
}

nlohmann::json ParseJson(std::string_view text, const std::string& where) {
  // Deeper than this is no file heed writes; the limit keeps every later walk shallow.
  constexpr int kMaxDepth = 64;
  const auto depth_guard = [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (depth > kMaxDepth) {
      throw std::runtime_error(where + ": not valid JSON here: nested deeper than " +
                               std::to_string(kMaxDepth) + " levels");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, depth_guard);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for numbers such as 1e400 that no double holds.
    throw std::runtime_error(where + ": not valid JSON: " + e.what());
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseJson(text.str(), path);
}

template double Require<double>(const nlohmann::json&, const char*, const std::string&);
template int Require<int>(const nlohmann::json&, const char*, const std::string&);
template bool Require<bool>(const nlohmann::json&, const char*, const std::string&);
template std::string Require<std::string>(const nlohmann::json&, const char*, const std::string&);
template double Optional<double>(const nlohmann::json&, const char*, const double&,
                                 const std::string&);
template std::int64_t Require<std::int64_t>(const nlohmann::json&, const char*, const std::string&);
template int Optional<int>(const nlohmann::json&, const char*, const int&, const std::string&);
template bool Optional<bool>(const nlohmann::json&, const char*, const bool&, const std::string&);
template std::string Optional<std::string>(const nlohmann::json&, const char*, const std::string&,
                                           const std::string&);

nlohmann::json ToJson(const CameraModel& c) {
  return {{"width_px", c.width_px},
          {"height_px", c.height_px},
          {"fx_px", c.fx_px},
          {"fy_px", c.fy_px},
          {"cx_px", c.cx_px},
          {"cy_px", c.cy_px},
          {"baseline_mm", c.baseline_mm},
          {"rectified", c.rectified}};
}

CameraModel CameraModelFromJson(const nlohmann::json& j, const std::string& where) {
  CameraModel c;
  c.width_px = Require<int>(j, "width_px", where);
  c.height_px = Require<int>(j, "height_px", where);
  c.fx_px = Require<double>(j, "fx_px", where);
  c.fy_px = Require<double>(j, "fy_px", where);
  c.cx_px = Require<double>(j, "cx_px", where);
  c.cy_px = Require<double>(j, "cy_px", where);
  c.baseline_mm = Require<double>(j, "baseline_mm", where);
  c.rectified = Optional<bool>(j, "rectified", true, where);
  return Validated(c, where);
}

nlohmann::json ToJson(const RigGeometry& rig) {
  return {{"base_height_mm", rig.base_height_mm}, {"p_NoL_N_mm", Vec(rig.p_NoL_N_mm)}};
}

RigGeometry RigGeometryFromJson(const nlohmann::json& j, const std::string& where) {
  RigGeometry rig;
  rig.base_height_mm = Require<double>(j, "base_height_mm", where);
  if (j.contains("p_NoL_N_mm")) {
    const std::vector<double> p = RequireNumbers(j, "p_NoL_N_mm", 3, where);
    rig.p_NoL_N_mm = {p[0], p[1], p[2]};
  }
  return Validated(rig, where);
}

nlohmann::json ToJson(const TrackerOutput& o) {
  nlohmann::json heads = nlohmann::json::array();
  for (const HeadReport& h : o.heads) {
    heads.push_back({{"id", h.id},
                     {"p_LoH_L_mm", Vec(h.p_LoH_L_mm)},
                     {"p_PoH_P_mm", Vec(h.p_PoH_P_mm)},
                     {"height_above_floor_mm", h.height_above_floor_mm},
                     {"v_L_mm_s", Vec(h.v_L_mm_s)},
                     {"v_hat_L_mm_s", Vec(h.v_hat_L_mm_s)},
                     {"f_hat", h.f_hat},
                     {"m_hat", h.m_hat},
                     {"age_s", h.age_s},
                     {"since_face_s", h.since_face_s},
                     {"since_motion_s", h.since_motion_s},
                     {"since_face_try_s", h.since_face_try_s},
                     {"invisible_s", h.invisible_s},
                     {"face_rect_px", Rect(h.face_rect_px)},
                     {"search_rect_px", Rect(h.search_rect_px)},
                     {"updated", h.updated},
                     {"face_tried", h.face_tried},
                     {"face_found", h.face_found}});
    // Written only when set (heed's busy_motion), so outputs without it are as before.
    if (h.busy) heads.back()["busy"] = true;
    // Written only when the tracker tells it (heed's body_silhouette); null: never.
    if (h.person_told) heads.back()["since_person_s"] = h.since_person_s;
  }
  nlohmann::json j = {{"t_s", o.timestamp_s},
                      {"heads", heads},
                      {"interested_id", nullptr},
                      {"tracked_id", nullptr},
                      {"tracked_reason", ToString(o.tracked_reason)},
                      {"command",
                       {{"move", o.command.move},
                        {"pan_rad", o.command.pan_rad},
                        {"tilt_rad", o.command.tilt_rad}}},
                      {"horopter_offset_px", o.horopter_offset_px},
                      {"explored_depth_mm", o.explored_depth_mm},
                      {"new_heads", o.new_heads},
                      {"removed_heads", o.removed_heads}};
  if (o.interested_id) j["interested_id"] = *o.interested_id;
  if (o.tracked_id) j["tracked_id"] = *o.tracked_id;
  return j;
}

}  // namespace heed::io
