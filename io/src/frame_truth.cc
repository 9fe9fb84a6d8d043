#include "heed/io/frame_truth.h"

#include <stdexcept>

#include "heed/io/json.h"

namespace heed::io {

namespace {

nlohmann::json BoxJson(const cv::Rect2d& r) { return {r.x, r.y, r.width, r.height}; }

cv::Rect2d BoxFromJson(const nlohmann::json& j, const char* key, const std::string& where) {
  const std::vector<double> v = RequireNumbers(j, key, 4, where);
  return {v[0], v[1], v[2], v[3]};
}

}  // namespace

nlohmann::json ToJson(const FrameTruth& truth) {
  nlohmann::json people = nlohmann::json::array();
  for (const PersonTruth& p : truth.people) {
    people.push_back({{"id", p.id},
                      {"intent", p.intent},
                      {"in_front", p.in_front},
                      {"visible_fraction", p.visible_fraction},
                      {"head_box_px", BoxJson(p.head_box_px)},
                      {"face_box_px", BoxJson(p.face_box_px)},
                      {"p_WoH_W_mm", {p.p_WoH_W_mm.x(), p.p_WoH_W_mm.y(), p.p_WoH_W_mm.z()}}});
  }
  nlohmann::json j = {{"t_s", truth.t_s},
                      {"pan_true_rad", truth.pantilt_true.pan_rad},
                      {"tilt_true_rad", truth.pantilt_true.tilt_rad},
                      {"moving_true", truth.pantilt_true.moving},
                      {"people", people}};
  // Written only when the scene has pictures, so sessions without them read as before.
  if (!truth.pictures.empty()) {
    nlohmann::json pictures = nlohmann::json::array();
    for (const PictureTruth& p : truth.pictures) {
      pictures.push_back({{"name", p.name},
                          {"pixels_visible", p.pixels_visible},
                          {"wholly_in_view", p.wholly_in_view}});
    }
    j["pictures"] = pictures;
  }
  return j;
}

FrameTruth FrameTruthFromJson(const nlohmann::json& j, const std::string& where) {
  FrameTruth truth;
  truth.t_s = Require<double>(j, "t_s", where);
  truth.pantilt_true.pan_rad = Require<double>(j, "pan_true_rad", where);
  truth.pantilt_true.tilt_rad = Require<double>(j, "tilt_true_rad", where);
  truth.pantilt_true.moving = Require<bool>(j, "moving_true", where);
  if (!j.contains("people") || !j["people"].is_array()) {
    throw std::invalid_argument(where + ".people: expected an array of people");
  }
  for (std::size_t i = 0; i < j["people"].size(); ++i) {
    const nlohmann::json& pj = j["people"][i];
    const std::string at = where + ".people[" + std::to_string(i) + "]";
    PersonTruth p;
    p.id = Require<int>(pj, "id", at);
    p.intent = Require<bool>(pj, "intent", at);
    p.in_front = Require<bool>(pj, "in_front", at);
    p.visible_fraction = Require<double>(pj, "visible_fraction", at);
    p.head_box_px = BoxFromJson(pj, "head_box_px", at);
    p.face_box_px = BoxFromJson(pj, "face_box_px", at);
    const std::vector<double> c = RequireNumbers(pj, "p_WoH_W_mm", 3, at);
    p.p_WoH_W_mm = {c[0], c[1], c[2]};
    truth.people.push_back(p);
  }
  // Optional: sessions recorded before pictures were part of the ground truth have none.
  if (j.contains("pictures")) {
    if (!j["pictures"].is_array()) {
      throw std::invalid_argument(where + ".pictures: expected an array of pictures");
    }
    for (std::size_t i = 0; i < j["pictures"].size(); ++i) {
      const nlohmann::json& pj = j["pictures"][i];
      const std::string at = where + ".pictures[" + std::to_string(i) + "]";
      PictureTruth p;
      p.name = Require<std::string>(pj, "name", at);
      p.pixels_visible = Require<int>(pj, "pixels_visible", at);
      p.wholly_in_view = Require<bool>(pj, "wholly_in_view", at);
      truth.pictures.push_back(p);
    }
  }
  return truth;
}

}  // namespace heed::io
