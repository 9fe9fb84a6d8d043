// JSON schemas (jsonschema encoding) of the messages heed writes. The foxglove.* ones carry the
// names and fields of Foxglove's message schemas, which is how Foxglove picks a panel for a
// channel; "contentEncoding": "base64" tells it to decode image bytes. The hri_msgs/* ones mirror
// the ROS4HRI messages' fields (plus readable names); heed.* are heed's own.
#include <map>
#include <stdexcept>
#include <string>

#include "heed/mcap/run_writer.h"

namespace heed::mcap {

namespace {

using nlohmann::json;

json Object(const std::string& title, const std::string& description, json properties) {
  return {{"title", title},
          {"description", description},
          {"type", "object"},
          {"properties", std::move(properties)}};
}
json Type(const char* type, const std::string& description = "") {
  json j = {{"type", type}};
  if (!description.empty()) j["description"] = description;
  return j;
}
json Time() {
  return {{"type", "object"},
          {"title", "time"},
          {"properties",
           {{"sec", {{"type", "integer"}, {"minimum", 0}}},
            {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
}
json Bytes(const std::string& description) {
  return {{"type", "string"}, {"contentEncoding", "base64"}, {"description", description}};
}
json Array(json items, const std::string& description = "") {
  json j = {{"type", "array"}, {"items", std::move(items)}};
  if (!description.empty()) j["description"] = description;
  return j;
}
json Numbers(int n, const std::string& description) {
  json j = Array(Type("number"), description);
  if (n > 0) j["minItems"] = j["maxItems"] = n;
  return j;
}
json Color() {
  return Object(
      "foxglove.Color", "RGBA, each in [0, 1]",
      {{"r", Type("number")}, {"g", Type("number")}, {"b", Type("number")}, {"a", Type("number")}});
}
json Point2() {
  return Object("foxglove.Point2", "pixels from the top-left corner of the top-left pixel",
                {{"x", Type("number")}, {"y", Type("number")}});
}
json RosHeader() {
  return Object("std_msgs/Header", "ROS header", {{"stamp", Time()}, {"frame_id", Type("string")}});
}
json IdOrNull(const std::string& description) {
  return {{"type", json::array({"integer", "null"})}, {"description", description}};
}

const char* const kCameraFrame =
    "Frame of the camera (x right, y down, z forward from the optical centre)";

// One function per schema; `name` is the schema's name (its title).
json CompressedImage(const std::string& name) {
  return Object(name, "A compressed image",
                {{"timestamp", Time()},
                 {"frame_id", Type("string", kCameraFrame)},
                 {"data", Bytes("Compressed image data")},
                 {"format", Type("string", "Image format: png")}});
}
json RawImage(const std::string& name) {
  return Object(name, "A raw image",
                {{"timestamp", Time()},
                 {"frame_id", Type("string", kCameraFrame)},
                 {"width", Type("integer")},
                 {"height", Type("integer")},
                 {"encoding", Type("string", "16UC1: depth in mm, little-endian, 0 invalid")},
                 {"step", Type("integer", "Byte length of a row")},
                 {"data", Bytes("Raw image data")}});
}
json CameraCalibration(const std::string& name) {
  return Object(name, "Camera calibration parameters",
                {{"timestamp", Time()},
                 {"frame_id", Type("string", kCameraFrame)},
                 {"width", Type("integer")},
                 {"height", Type("integer")},
                 {"distortion_model", Type("string")},
                 {"D", Numbers(0, "Distortion parameters")},
                 {"K", Numbers(9, "Intrinsic matrix, 3x3 row-major")},
                 {"R", Numbers(9, "Rectification matrix, 3x3 row-major")},
                 {"P", Numbers(12, "Projection matrix, 3x4 row-major")}});
}
json FrameTransforms(const std::string& name) {
  const json transform =
      Object("foxglove.FrameTransform", "A transform between two reference frames in 3D space",
             {{"timestamp", Time()},
              {"parent_frame_id", Type("string")},
              {"child_frame_id", Type("string")},
              {"translation",
               Object("foxglove.Vector3", "metres",
                      {{"x", Type("number")}, {"y", Type("number")}, {"z", Type("number")}})},
              {"rotation", Object("foxglove.Quaternion", "unit quaternion",
                                  {{"x", Type("number")},
                                   {"y", Type("number")},
                                   {"z", Type("number")},
                                   {"w", Type("number")}})}});
  return Object(name, "An array of FrameTransform messages",
                {{"transforms", Array(transform, "Array of transforms")}});
}
json ImageAnnotations(const std::string& name) {
  const json points =
      Object("foxglove.PointsAnnotation", "An array of points on a 2D image",
             {{"timestamp", Time()},
              {"type",
               {{"title", "foxglove.PointsAnnotationType"},
                {"description", "0 UNKNOWN, 1 POINTS, 2 LINE_LOOP, 3 LINE_STRIP, 4 LINE_LIST"},
                {"type", "integer"}}},
              {"points", Array(Point2())},
              {"outline_color", Color()},
              {"outline_colors", Array(Color())},
              {"fill_color", Color()},
              {"thickness", Type("number", "Stroke thickness in pixels")}});
  const json circle = Object("foxglove.CircleAnnotation", "A circle on a 2D image",
                             {{"timestamp", Time()},
                              {"position", Point2()},
                              {"diameter", Type("number")},
                              {"thickness", Type("number")},
                              {"fill_color", Color()},
                              {"outline_color", Color()}});
  const json text = Object("foxglove.TextAnnotation", "A text label on a 2D image",
                           {{"timestamp", Time()},
                            {"position", Point2()},
                            {"text", Type("string")},
                            {"font_size", Type("number")},
                            {"text_color", Color()},
                            {"background_color", Color()}});
  return Object(name, "Array of annotations for a 2D image",
                {{"circles", Array(circle)}, {"points", Array(points)}, {"texts", Array(text)}});
}
json EngagementLevel(const std::string& name) {
  return Object(
      name,
      "ROS4HRI engagement of a person with the robot (heed: derived from the "
      "tracker's interest and its hysteresis)",
      {{"header", RosHeader()},
       {"level", Type("integer", "0 UNKNOWN, 1 DISENGAGED, 2 ENGAGING, 3 ENGAGED, 4 DISENGAGING")},
       {"level_name", Type("string", "the level's name")}});
}
json IdsList(const std::string& name) {
  return Object(name, "ROS4HRI list of the ids currently tracked",
                {{"header", RosHeader()}, {"ids", Array(Type("string"))}});
}
json NormalizedRegionOfInterest2D(const std::string& name) {
  return Object(name, "ROS4HRI face region, normalised to [0, 1] of the image",
                {{"header", RosHeader()},
                 {"xmin", Type("number")},
                 {"ymin", Type("number")},
                 {"xmax", Type("number")},
                 {"ymax", Type("number")},
                 {"c", Type("number", "confidence")}});
}
json HeadStates(const std::string& name) {
  return Object(name,
                "Every head state the tracker keeps, in the controlling order (fields as in "
                "outputs.jsonl, io/README.md)",
                {{"timestamp", Time()},
                 {"heads", Array({{"type", "object"}})},
                 {"interested_id", IdOrNull("the head holding the interest status")},
                 {"tracked_id", IdOrNull("the head the pan/tilt follows")}});
}
json Interest(const std::string& name) {
  return Object(name, "The tracker's interest decision (seed 2.2.4)",
                {{"timestamp", Time()},
                 {"someone_interested", Type("boolean")},
                 {"interested_id", IdOrNull("the head holding the interest status")},
                 {"tracked_id", IdOrNull("the head the pan/tilt follows")},
                 {"tracked_reason", Type("string", "none, interested, fallback or group")}});
}
json PanTiltCommand(const std::string& name) {
  return Object(name, "The absolute pan/tilt target the tracker asked for",
                {{"timestamp", Time()},
                 {"move", Type("boolean", "false: stay")},
                 {"pan_rad", Type("number")},
                 {"tilt_rad", Type("number")},
                 {"pan_deg", Type("number")},
                 {"tilt_deg", Type("number")}});
}
json PanTiltState(const std::string& name) {
  return Object(name, "The pan/tilt reading at capture (pan > 0 right, tilt > 0 up)",
                {{"timestamp", Time()},
                 {"pan_rad", Type("number")},
                 {"tilt_rad", Type("number")},
                 {"pan_deg", Type("number")},
                 {"tilt_deg", Type("number")},
                 {"moving", Type("boolean")}});
}
json GroundTruth(const std::string& name) {
  return Object(name, "The simulator's ground truth of a frame (ground_truth.jsonl)",
                {{"timestamp", Time()},
                 {"people", Array({{"type", "object"}})},
                 {"pan_true_deg", Type("number")},
                 {"tilt_true_deg", Type("number")}});
}

json Build(const std::string& name) {
  static const std::map<std::string, json (*)(const std::string&)> kSchemas = {
      {"foxglove.CompressedImage", CompressedImage},
      {"foxglove.RawImage", RawImage},
      {"foxglove.CameraCalibration", CameraCalibration},
      {"foxglove.FrameTransforms", FrameTransforms},
      {"foxglove.ImageAnnotations", ImageAnnotations},
      {"hri_msgs/EngagementLevel", EngagementLevel},
      {"hri_msgs/IdsList", IdsList},
      {"hri_msgs/NormalizedRegionOfInterest2D", NormalizedRegionOfInterest2D},
      {"heed.HeadStates", HeadStates},
      {"heed.Interest", Interest},
      {"heed.PanTiltCommand", PanTiltCommand},
      {"heed.PanTiltState", PanTiltState},
      {"heed.GroundTruth", GroundTruth},
  };
  const auto it = kSchemas.find(name);
  if (it == kSchemas.end()) throw std::invalid_argument("no JSON schema for " + name);
  return it->second(name);
}

}  // namespace

std::string JsonSchemaFor(const std::string& name) { return Build(name).dump(); }

}  // namespace heed::mcap
