// heed's content in an MCAP file (run_writer.h, mcap/README.md).
#include "heed/mcap/run_writer.h"

#include <openssl/evp.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "heed/io/json.h"

namespace heed::mcap {

namespace {

using nlohmann::json;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

json Stamp(std::uint64_t t_ns) {
  return {{"sec", t_ns / 1000000000u}, {"nsec", t_ns % 1000000000u}};
}
json RosHeader(std::uint64_t t_ns, const std::string& frame_id) {
  return {{"stamp", Stamp(t_ns)}, {"frame_id", frame_id}};
}

std::string Base64(const void* data, std::size_t size) {
  if (size > static_cast<std::size_t>(INT_MAX / 4 * 3)) {
    throw std::invalid_argument("MCAP: message larger than 1.5 GB");
  }
  std::string out(4 * ((size + 2) / 3) + 1, '\0');
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                static_cast<const unsigned char*>(data), static_cast<int>(size));
  out.resize(static_cast<std::size_t>(n));
  return out;
}
std::string Base64(const std::string& s) { return Base64(s.data(), s.size()); }

std::string EncodePng(const cv::Mat& image, const char* which) {
  std::vector<unsigned char> buffer;
  if (!cv::imencode(".png", image, buffer)) {
    throw std::runtime_error(std::string("MCAP: cannot encode the ") + which + " image as PNG");
  }
  return std::string(buffer.begin(), buffer.end());
}

json Color(double r, double g, double b, double a = 1.0) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}
json Point(double x, double y) { return {{"x", x}, {"y", y}}; }

// A rectangle as a closed outline. (x, y, w, h) in pixel-corner coordinates (Foxglove's: the
// top-left corner of the top-left pixel is (0, 0)).
json Box(std::uint64_t t_ns, double x, double y, double w, double h, const json& color,
         double thickness) {
  return {
      {"timestamp", Stamp(t_ns)},
      {"type", 2},  // LINE_LOOP
      {"points", json::array({Point(x, y), Point(x + w, y), Point(x + w, y + h), Point(x, y + h)})},
      {"outline_color", color},
      {"thickness", thickness}};
}

// A label whose baseline is kept inside the image.
json Label(std::uint64_t t_ns, double x, double baseline, const std::string& text,
           const json& color, const CameraModel& camera) {
  constexpr double kFont = 10.0;
  x = std::clamp(x, 0.0, std::max(0.0, camera.width_px - 6.0 * static_cast<double>(text.size())));
  baseline = std::clamp(baseline, kFont, static_cast<double>(camera.height_px));
  return {{"timestamp", Stamp(t_ns)},
          {"position", Point(x, baseline)},
          {"text", text},
          {"font_size", kFont},
          {"text_color", color},
          {"background_color", Color(0, 0, 0, 0.6)}};
}

json Transform(std::uint64_t t_ns, const std::string& parent, const std::string& child,
               const Eigen::Isometry3d& X_mm) {
  const Eigen::Quaterniond q(X_mm.linear());
  const Eigen::Vector3d p_m = X_mm.translation() / 1000.0;
  return {{"timestamp", Stamp(t_ns)},
          {"parent_frame_id", parent},
          {"child_frame_id", child},
          {"translation", {{"x", p_m.x()}, {"y", p_m.y()}, {"z", p_m.z()}}},
          {"rotation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

json Calibration(std::uint64_t t_ns, const CameraModel& c, const std::string& frame_id, double tx) {
  return {{"timestamp", Stamp(t_ns)},
          {"frame_id", frame_id},
          {"width", c.width_px},
          {"height", c.height_px},
          {"distortion_model", "plumb_bob"},
          {"D", json::array({0.0, 0.0, 0.0, 0.0, 0.0})},  // rectified images
          {"K", json::array({c.fx_px, 0.0, c.cx_px, 0.0, c.fy_px, c.cy_px, 0.0, 0.0, 1.0})},
          {"R", json::array({1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0})},
          {"P", json::array(
                    {c.fx_px, 0.0, c.cx_px, tx, 0.0, c.fy_px, c.cy_px, 0.0, 0.0, 0.0, 1.0, 0.0})}};
}

// Depth in whole millimetres (0 invalid) from a depth image or a 1/16 px disparity image.
cv::Mat DepthMm16(const RunFrame& f, const CameraModel& camera) {
  cv::Mat depth;
  if (!f.depth_mm.empty()) {
    f.depth_mm.convertTo(depth, CV_32F);
  } else if (f.frame && !f.frame->disparity_px16.empty()) {
    cv::Mat d;
    f.frame->disparity_px16.convertTo(d, CV_32F, 1.0 / 16.0);
    depth = cv::Mat(d.size(), CV_32F, cv::Scalar(0));
    const double fb = camera.fx_px * camera.baseline_mm;
    for (int r = 0; r < d.rows; ++r) {
      const float* in = d.ptr<float>(r);
      float* out = depth.ptr<float>(r);
      for (int c = 0; c < d.cols; ++c) out[c] = in[c] > 0.0f ? static_cast<float>(fb / in[c]) : 0.f;
    }
  } else {
    return {};
  }
  cv::patchNaNs(depth, 0.0);
  cv::Mat mm16;
  depth.convertTo(mm16, CV_16U);  // rounds, saturates at 0 and 65535
  return mm16;
}

// The ROS4HRI ids: topic name tokens may not start with a digit.
// (Appended rather than "p" + to_string: GCC 12 warns falsely on the latter, -Wrestrict.)
std::string Prefixed(char prefix, int id) {
  std::string s(1, prefix);
  s += std::to_string(id);
  return s;
}
std::string PersonId(int id) { return Prefixed('p', id); }
std::string FaceId(int id) { return Prefixed('f', id); }

}  // namespace

std::uint64_t ToNanoseconds(double t_s) {
  if (!std::isfinite(t_s) || t_s < 0.0 || t_s > 1.8e10) {
    throw std::invalid_argument("MCAP: time " + std::to_string(t_s) +
                                " s is not a finite time >= 0");
  }
  return static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

RunWriter::RunWriter() = default;
RunWriter::~RunWriter() = default;

void RunWriter::Open(const std::string& path, const RunInfo& info, const WriterOptions& options) {
  info_ = info;
  engagement_ = std::make_unique<EngagementTracker>(info.params);
  writer_.Open(path, options);
  std::map<std::string, std::string> metadata = info.metadata;
  metadata["camera"] = io::ToJson(info.camera).dump();
  metadata["rig"] = io::ToJson(info.rig).dump();
  writer_.AddMetadata("heed", std::move(metadata));
}

std::uint16_t RunWriter::Channel(const std::string& topic, const std::string& schema) {
  const auto known = channels_.find(topic);
  if (known != channels_.end()) return known->second;
  auto s = schemas_.find(schema);
  if (s == schemas_.end()) {
    s = schemas_.emplace(schema, writer_.AddSchema(schema, "jsonschema", JsonSchemaFor(schema)))
            .first;
  }
  const std::uint16_t id = writer_.AddChannel(s->second, topic, "json");
  channels_.emplace(topic, id);
  return id;
}

void RunWriter::Publish(const std::string& topic, const std::string& schema, std::uint64_t t_ns,
                        const json& message) {
  const std::uint16_t channel = Channel(topic, schema);
  writer_.Write(channel, t_ns, t_ns, message.dump());
}

void RunWriter::PublishBytes(const std::string& topic, const std::string& schema,
                             std::uint64_t t_ns, const json& fields, const std::string& base64) {
  // {"data":"<base64>", <fields>}: base64 needs no JSON escaping, so the long string is spliced
  // in rather than scanned by the serialiser (the bulk of an export's time otherwise).
  const std::string rest = fields.dump();  // "{...}", never empty: fields has a timestamp
  std::string text;
  text.reserve(base64.size() + rest.size() + 12);
  text += "{\"data\":\"";
  text += base64;
  text += "\",";
  text.append(rest, 1, std::string::npos);
  writer_.Write(Channel(topic, schema), t_ns, t_ns, text);
}

void RunWriter::WriteFrame(const RunFrame& f) {
  if (!f.frame) throw std::invalid_argument("MCAP: RunFrame without a frame");
  const std::uint64_t t_ns = ToNanoseconds(f.frame->timestamp_s);
  if (frames_ > 0 && t_ns < last_t_ns_) {
    throw std::invalid_argument("MCAP: frame time " + std::to_string(f.frame->timestamp_s) +
                                " s goes back");
  }
  last_t_ns_ = t_ns;
  WriteImages(f, t_ns);
  WriteTransforms(f, t_ns);
  const PanTiltState& pt = f.frame->pantilt;
  Publish("/pantilt/state", "heed.PanTiltState", t_ns,
          {{"timestamp", Stamp(t_ns)},
           {"pan_rad", pt.pan_rad},
           {"tilt_rad", pt.tilt_rad},
           {"pan_deg", pt.pan_rad * kRadToDeg},
           {"tilt_deg", pt.tilt_rad * kRadToDeg},
           {"moving", pt.moving}});
  if (f.output) WriteTracker(f, t_ns);
  if (f.ground_truth) WriteGroundTruth(f, t_ns);
  ++frames_;
}

void RunWriter::WriteImages(const RunFrame& f, std::uint64_t t_ns) {
  const StereoFrame& s = *f.frame;
  const std::string left = !f.left_png.empty() ? f.left_png : EncodePng(s.left_bgr, "left");
  PublishBytes("/stereo/left/image/compressed", "foxglove.CompressedImage", t_ns,
               {{"timestamp", Stamp(t_ns)}, {"frame_id", "L"}, {"format", "png"}}, Base64(left));
  std::string right = f.right_png;
  if (right.empty() && !s.right_bgr.empty()) right = EncodePng(s.right_bgr, "right");
  if (!right.empty()) {
    PublishBytes("/stereo/right/image/compressed", "foxglove.CompressedImage", t_ns,
                 {{"timestamp", Stamp(t_ns)}, {"frame_id", "R"}, {"format", "png"}}, Base64(right));
  }
  const CameraModel& c = info_.camera;
  Publish("/stereo/left/camera_info", "foxglove.CameraCalibration", t_ns,
          Calibration(t_ns, c, "L", 0.0));
  Publish("/stereo/right/camera_info", "foxglove.CameraCalibration", t_ns,
          Calibration(t_ns, c, "R", -c.fx_px * c.baseline_mm / 1000.0));  // Tx = -fx B (m)
  const cv::Mat depth = DepthMm16(f, c);
  if (!depth.empty()) {
    static_assert(std::endian::native == std::endian::little, "16UC1 data is little-endian");
    const cv::Mat packed = depth.isContinuous() ? depth : depth.clone();
    PublishBytes("/stereo/depth/image", "foxglove.RawImage", t_ns,
                 {{"timestamp", Stamp(t_ns)},
                  {"frame_id", "L"},
                  {"width", packed.cols},
                  {"height", packed.rows},
                  {"encoding", "16UC1"},
                  {"step", packed.cols * 2}},
                 Base64(packed.data, packed.total() * 2));
  }
}

void RunWriter::WriteTransforms(const RunFrame& f, std::uint64_t t_ns) {
  const PanTiltState& pt = f.frame->pantilt;
  Eigen::Isometry3d X_LR = Eigen::Isometry3d::Identity();
  X_LR.translation() = Eigen::Vector3d(info_.camera.baseline_mm, 0.0, 0.0);
  Publish("/tf", "foxglove.FrameTransforms", t_ns,
          {{"transforms", json::array({Transform(t_ns, "W", "P", info_.X_WP),
                                       Transform(t_ns, "P", "N", X_PN(pt.pan_rad, pt.tilt_rad)),
                                       Transform(t_ns, "N", "L", X_NL(info_.rig)),
                                       Transform(t_ns, "L", "R", X_LR)})}});
}

void RunWriter::WriteTracker(const RunFrame& f, std::uint64_t t_ns) {
  const TrackerOutput& o = *f.output;
  const json output = io::ToJson(o);
  Publish("/heed/tracker/heads", "heed.HeadStates", t_ns,
          {{"timestamp", Stamp(t_ns)},
           {"heads", output["heads"]},
           {"interested_id", output["interested_id"]},
           {"tracked_id", output["tracked_id"]}});
  Publish("/heed/tracker/interest", "heed.Interest", t_ns,
          {{"timestamp", Stamp(t_ns)},
           {"someone_interested", o.interested_id.has_value()},
           {"interested_id", output["interested_id"]},
           {"tracked_id", output["tracked_id"]},
           {"tracked_reason", ToString(o.tracked_reason)}});
  Publish("/pantilt/command", "heed.PanTiltCommand", t_ns,
          {{"timestamp", Stamp(t_ns)},
           {"move", o.command.move},
           {"pan_rad", o.command.pan_rad},
           {"tilt_rad", o.command.tilt_rad},
           {"pan_deg", o.command.pan_rad * kRadToDeg},
           {"tilt_deg", o.command.tilt_rad * kRadToDeg}});

  // ROS4HRI: every head state is a person; its engagement on its own topic.
  const std::vector<PersonEngagement> engagement = engagement_->Update(o);
  std::map<int, EngagementLevel> level_of;
  json persons = json::array();
  for (const PersonEngagement& e : engagement) {
    level_of[e.id] = e.level;
    if (e.level != EngagementLevel::kUnknown) persons.push_back(PersonId(e.id));
    Publish("/humans/persons/" + PersonId(e.id) + "/engagement_status", "hri_msgs/EngagementLevel",
            t_ns,
            {{"header", RosHeader(t_ns, "L")},
             {"level", static_cast<int>(e.level)},
             {"level_name", ToString(e.level)}});
  }
  Publish("/humans/persons/tracked", "hri_msgs/IdsList", t_ns,
          {{"header", RosHeader(t_ns, "L")}, {"ids", persons}});

  // Faces: the heads whose face was found this step, their faceRect normalised.
  const CameraModel& c = info_.camera;
  json faces = json::array();
  for (const HeadReport& h : o.heads) {
    if (!h.face_found) continue;
    faces.push_back(FaceId(h.id));
    const cv::Rect& r = h.face_rect_px;
    Publish("/humans/faces/" + FaceId(h.id) + "/roi", "hri_msgs/NormalizedRegionOfInterest2D", t_ns,
            {{"header", RosHeader(t_ns, "L")},
             {"xmin", std::clamp(r.x / double(c.width_px), 0.0, 1.0)},
             {"ymin", std::clamp(r.y / double(c.height_px), 0.0, 1.0)},
             {"xmax", std::clamp((r.x + r.width) / double(c.width_px), 0.0, 1.0)},
             {"ymax", std::clamp((r.y + r.height) / double(c.height_px), 0.0, 1.0)},
             {"c", h.f_hat}});
  }
  Publish("/humans/faces/tracked", "hri_msgs/IdsList", t_ns,
          {{"header", RosHeader(t_ns, "L")}, {"ids", faces}});

  // The tracker's boxes over the left image: head box (faceRect(T)), search rectangle, label.
  json points = json::array(), texts = json::array();
  for (const HeadReport& h : o.heads) {
    const bool interested = o.interested_id && *o.interested_id == h.id;
    const bool tracked = o.tracked_id && *o.tracked_id == h.id;
    const json color = interested ? Color(0.1, 0.9, 0.2)
                       : tracked  ? Color(1.0, 0.85, 0.1)
                                  : Color(0.2, 0.7, 1.0);
    const cv::Rect& b = h.face_rect_px;
    const cv::Rect& s = h.search_rect_px;
    points.push_back(Box(t_ns, s.x, s.y, s.width, s.height,
                         Color(color["r"], color["g"], color["b"], 0.5), 1.0));
    points.push_back(Box(t_ns, b.x, b.y, b.width, b.height, color, 2.0));
    std::string text = std::to_string(h.id);
    if (interested)
      text += " interested";
    else if (tracked)
      text += " tracked";
    const auto level = level_of.find(h.id);
    if (level != level_of.end()) text += std::string(" ") + ToString(level->second);
    texts.push_back(Label(t_ns, b.x, b.y - 2.0, text, color, c));
  }
  Publish("/heed/tracker/annotations", "foxglove.ImageAnnotations", t_ns,
          {{"circles", json::array()}, {"points", points}, {"texts", texts}});
}

void RunWriter::WriteGroundTruth(const RunFrame& f, std::uint64_t t_ns) {
  const json& g = *f.ground_truth;
  const std::string& where = f.ground_truth_where;
  if (!g.is_object()) throw std::invalid_argument(where + ": expected a JSON object");
  const auto people_it = g.find("people");
  if (people_it == g.end() || !people_it->is_array()) {
    throw std::invalid_argument(where + ".people: expected an array");
  }
  const CameraModel& c = info_.camera;
  json points = json::array(), texts = json::array();
  for (std::size_t i = 0; i < people_it->size(); ++i) {
    const json& p = (*people_it)[i];
    const std::string at = where + ".people[" + std::to_string(i) + "]";
    const int id = io::Require<int>(p, "id", at);
    const bool intent = io::Require<bool>(p, "intent", at);
    // heed make-sequence's simpler truth has a head box only (no in_front, no face box).
    if (!io::Optional<bool>(p, "in_front", true, at)) continue;
    // Continuous coordinates put pixel centres on integers; Foxglove puts pixel corners there.
    const auto head = io::RequireNumbers(p, "head_box_px", 4, at);
    const auto face = p.contains("face_box_px") ? io::RequireNumbers(p, "face_box_px", 4, at)
                                                : std::vector<double>{0, 0, 0, 0};
    const json head_color = Color(1.0, 0.2, 0.8), face_color = Color(1.0, 0.6, 0.1);
    if (head[2] > 0 && head[3] > 0) {
      points.push_back(Box(t_ns, head[0] + 0.5, head[1] + 0.5, head[2], head[3], head_color, 2.0));
      texts.push_back(Label(t_ns, head[0] + 0.5, head[1] + head[3] + 11.0,
                            "person " + std::to_string(id) + (intent ? " intent" : ""), head_color,
                            c));
    }
    if (face[2] > 0 && face[3] > 0) {
      points.push_back(Box(t_ns, face[0] + 0.5, face[1] + 0.5, face[2], face[3], face_color, 1.0));
    }
  }
  Publish("/heed/ground_truth/annotations", "foxglove.ImageAnnotations", t_ns,
          {{"circles", json::array()}, {"points", points}, {"texts", texts}});
  json truth = {{"timestamp", Stamp(t_ns)}, {"people", *people_it}};
  if (g.contains("pan_true_rad")) {
    truth["pan_true_deg"] = io::Require<double>(g, "pan_true_rad", where) * kRadToDeg;
  }
  if (g.contains("tilt_true_rad")) {
    truth["tilt_true_deg"] = io::Require<double>(g, "tilt_true_rad", where) * kRadToDeg;
  }
  Publish("/heed/ground_truth/people", "heed.GroundTruth", t_ns, truth);
}

void RunWriter::Close() { writer_.Close(); }

}  // namespace heed::mcap
