#include "heed/cli/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "heed/cli/overlay.h"
#include "heed/cli/stats.h"
#include "heed/cli/tracker_params_io.h"
#include "heed/io/json.h"
#include "heed/scenes/scenario.h"
#include "heed/scoring/centring.h"
#include "heed/scoring/interest.h"
#include "heed/scoring/json.h"
#include "heed/scoring/mot_io.h"
#include "heed/scoring/report.h"
#include "heed/scoring/tracking.h"
#include "heed/sim/humans/character.h"
#include "heed/sim/humans/humanoid.h"
#include "heed/sim/room.h"
#include "heed/sim/shapes.h"
#include "heed/sim/sim_stereo_camera.h"
#include "heed/sim/textures.h"
#include "heed/sim/world.h"
#include "heed/tracker/tracker.h"

namespace heed::cli {

namespace fs = std::filesystem;
using scenes::Scenario;

namespace {

constexpr double kPi = 3.14159265358979323846;
/// A ground-truth head counts as present for the tracking metrics when at least this fraction
/// of it is visible in the left image.
constexpr double kMinVisibleFraction = 0.25;

Eigen::Isometry3d PoseOnFloor(const Eigen::Vector3d& p_W_mm, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p_W_mm;
  return X;
}

sim::SurfaceTexture Surface(const std::string& name) {
  if (name == "wood") return sim::SurfaceTexture::kWood;
  if (name == "tiles") return sim::SurfaceTexture::kTiles;
  if (name == "plaster") return sim::SurfaceTexture::kPlaster;
  if (name == "skin") return sim::SurfaceTexture::kSkin;
  return sim::SurfaceTexture::kCarpet;
}

sim::Texture PictureTexture(const scenes::PropSpec& prop) {
  if (prop.image == "cartoon") return sim::MakeCartoonFaceTexture();
  if (prop.image == "photo") return sim::LoadGraceHopperTexture();
  return sim::LoadImageTexture(prop.image);
}

// One generated humanoid per person, written beside the outputs so a user can inspect it.
std::shared_ptr<const sim::Character> MakeCharacter(const scenes::PersonSpec& person,
                                                    const fs::path& dir) {
  const scenes::CharacterSpec& c = person.character;
  if (!c.file.empty()) return sim::Character::Load(c.file);
  sim::HumanoidParams p;
  p.height_mm = c.height_mm;
  p.girth = c.build;
  p.skin_rgb = c.skin_rgb.cast<float>();
  p.hair_rgb = c.hair_rgb.cast<float>();
  p.hair = c.hair == "none"   ? sim::HairStyle::kNone
           : c.hair == "long" ? sim::HairStyle::kLong
                              : sim::HairStyle::kShort;
  p.shirt_rgb = c.shirt_rgb.cast<float>();
  p.trousers_rgb = c.trousers_rgb.cast<float>();
  if (c.face == "photo") {
    p.face = sim::FaceParams::GraceHopper();
  } else {
    p.face.source = sim::FaceSource::kProcedural;
    p.face.seed = c.face_seed;
    p.face.skin_rgb = p.skin_rgb;
  }
  fs::create_directories(dir);
  const fs::path path = dir / ("person_" + std::to_string(person.id) + ".glb");
  sim::WriteHumanoidGltf(p, path.string());
  return sim::Character::Load(path.string());
}

// Everything the scenario put into the world that changes over time.
struct Scene {
  std::shared_ptr<sim::World> world = std::make_shared<sim::World>();
  std::map<int, int> distractor_object;  // distractor index -> object id
};

Scene BuildScene(const Scenario& s, const fs::path& out_dir) {
  Scene scene;
  sim::World& world = *scene.world;
  sim::RoomConfig room;
  room.size_x_mm = s.room.size_mm.x();
  room.size_y_mm = s.room.size_mm.y();
  room.height_mm = s.room.size_mm.z();
  room.centre_W_mm = {s.room.size_mm.x() / 2.0 - 1000.0, 0.0};
  room.floor = Surface(s.room.floor_material);
  room.walls = Surface(s.room.wall_material);
  room.seed = s.seed;
  room.lights = s.lights.empty();
  sim::AddRoom(room, &world);

  int index = 0;
  for (const scenes::PropSpec& prop : s.props) {
    const std::string name = prop.type + "_" + std::to_string(index++);
    if (prop.type == "box") {
      sim::Material m;
      m.texture_rgb = sim::MakeSurfaceTexture(Surface(prop.material), s.seed + index);
      world.AddBox(name, sim::ObjectKind::kProp, prop.size_mm, m,
                   PoseOnFloor(prop.position_W_mm, prop.yaw_rad), 500.0);
    } else if (prop.type == "picture") {
      const Eigen::Vector3d normal(std::cos(prop.yaw_rad), std::sin(prop.yaw_rad), 0.0);
      world.AddPicture(name, PictureTexture(prop), prop.size_mm.y(), prop.size_mm.z(),
                       sim::PictureFacing(prop.position_W_mm, normal));
    } else {
      sim::ModelLoadOptions options;
      options.scale_to_mm = 1000.0 * prop.scale;
      world.AddModel(name, prop.file, PoseOnFloor(prop.position_W_mm, prop.yaw_rad), options);
    }
  }
  for (const scenes::LightSpec& spec : s.lights) {
    world.AddLight([spec](double t_s) {
      sim::Light light;
      light.kind =
          spec.type == "directional" ? sim::Light::Kind::kDirectional : sim::Light::Kind::kPoint;
      light.position_W_mm = spec.position_W_mm;
      light.direction_W = spec.position_W_mm.normalized();
      light.colour_rgb = spec.colour_rgb.cast<float>();
      light.intensity = static_cast<float>(std::max(0.0, spec.intensity.At(t_s)));
      return light;
    });
  }
  for (std::size_t i = 0; i < s.distractors.size(); ++i) {
    const scenes::DistractorSpec& d = s.distractors[i];
    sim::Material m;
    m.base_colour_rgb = d.colour_rgb.cast<float>();
    std::vector<sim::Mesh> meshes;
    if (d.type == "ball") {
      meshes.push_back(sim::MakeEllipsoid(Eigen::Vector3d::Constant(d.size_mm.x() / 2), 24, m));
    } else if (d.type == "door") {
      // The door's frame O sits on its hinge; the leaf extends along +y_O.
      sim::Mesh leaf = sim::MakeBox(d.size_mm, m);
      for (auto& p : leaf.positions_M_mm) {
        p += Eigen::Vector3f(0, static_cast<float>(d.size_mm.y() / 2),
                             static_cast<float>(d.size_mm.z() / 2));
      }
      meshes.push_back(std::move(leaf));
    } else {
      meshes.push_back(sim::MakeBox(d.size_mm, m));
    }
    scene.distractor_object[static_cast<int>(i)] =
        world.AddObject(d.type + "_" + std::to_string(i), sim::ObjectKind::kDistractor,
                        std::move(meshes), PoseOnFloor(d.position_W_mm.At(0), d.yaw_rad.At(0)));
  }
  for (const scenes::PersonSpec& person : s.people) {
    world.AddPerson(person.id, MakeCharacter(person, out_dir / "characters"));
  }
  return scene;
}

// Sets every person and distractor for time t (the scripts are pure functions of time).
void PoseScene(const Scenario& s, double t_s, const Eigen::Vector3d& p_WoL_W_mm, Scene* scene) {
  for (const scenes::PersonSpec& person : s.people) {
    const scenes::PersonPoseAt at = scenes::EvaluatePerson(person, t_s);
    sim::PersonState state;
    state.present = at.present;
    state.intent = at.intends;
    state.X_WM = PoseOnFloor({at.position_W_mm.x(), at.position_W_mm.y(), 0.0}, at.yaw_rad);
    state.pose.clips = {{at.clip, at.clip_time_s, 1.0, at.clip != "drink"}};
    state.pose.show_glass = at.show_glass;
    if (at.look_at_robot) {
      // Head turned to the camera, in the body's axes (yaw > 0 to the left, pitch > 0 down).
      const double eye_height_mm = 0.93 * person.character.height_mm;
      const Eigen::Vector3d to_cam_W =
          p_WoL_W_mm - Eigen::Vector3d(at.position_W_mm.x(), at.position_W_mm.y(), eye_height_mm);
      const Eigen::Vector3d to_cam_M = state.X_WM.linear().transpose() * to_cam_W;
      state.pose.look.yaw_rad = std::atan2(to_cam_M.y(), to_cam_M.x());
      state.pose.look.pitch_rad = -std::atan2(to_cam_M.z(), to_cam_M.head<2>().norm());
      state.pose.look.weight = 1.0;
    } else if (at.head_yaw_rad != 0.0) {
      state.pose.look.yaw_rad = at.head_yaw_rad;
      state.pose.look.weight = 1.0;
    }
    scene->world->SetPersonState(person.id, state);
  }
  for (const auto& [index, object_id] : scene->distractor_object) {
    const scenes::DistractorSpec& d = s.distractors[index];
    scene->world->SetObjectPose(object_id, PoseOnFloor(d.position_W_mm.At(t_s), d.yaw_rad.At(t_s)));
  }
}

scoring::Box2d ToBox(const cv::Rect2d& r) { return {r.x, r.y, r.width, r.height}; }
scoring::Box2d ToBox(const cv::Rect& r) {
  return {double(r.x), double(r.y), double(r.width), double(r.height)};
}

std::vector<std::uint8_t> EncodePng(const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", image, bytes);
  return bytes;
}

// What the run keeps of each frame for scoring and the report.
struct FrameRecord {
  double t_s = 0.0;
  TrackerOutput output;
  std::vector<int> intent_gt_ids;
  std::vector<scoring::FaceCentre> faces;
  PanTiltState pantilt;
};

}  // namespace

std::optional<double> MetricAt(const nlohmann::json& metrics, const std::string& dotted_path) {
  const nlohmann::json* node = &metrics;
  std::stringstream path(dotted_path);
  for (std::string key; std::getline(path, key, '.');) {
    if (!node->is_object() || !node->contains(key)) return std::nullopt;
    node = &(*node)[key];
  }
  if (node->is_boolean()) return node->get<bool>() ? 1.0 : 0.0;
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

RunResult RunScenario(const RunOptions& options) {
  Scenario s = scenes::LoadScenario(options.scenario_path);
  if (options.seed) s.seed = *options.seed;
  if (options.mode) s.mode = *options.mode;
  TrackerParams params;
  ApplyTrackerOverrides(s.tracker_params, s.path, &params);
  RigGeometry rig = s.rig.geometry;
  // Unknown mode strings are named here, before anything is rendered.
  const sim::PerceptionMode mode = sim::ParsePerceptionMode(s.mode);

  const fs::path out(options.out_dir);
  fs::create_directories(out);
  Scene scene = BuildScene(s, out);

  sim::SimulatedPanTiltConfig pt;
  pt.limits = s.rig.pantilt.limits;
  pt.max_accel_rad_s2 = s.rig.pantilt.max_accel_rad_s2;
  pt.latency_s = s.rig.pantilt.latency_s;
  pt.step_rad = s.rig.pantilt.step_rad;
  pt.initial_pan_rad = s.rig.initial_pan_rad;
  pt.initial_tilt_rad = s.rig.initial_tilt_rad;
  auto pantilt = std::make_shared<sim::SimulatedPanTilt>(pt);

  sim::SimStereoCameraConfig cam;
  cam.head.camera = s.rig.camera;
  cam.head.sensor.noise_sigma = s.rig.noise_sigma;
  cam.head.sensor.exposure = s.rig.exposure;
  cam.head.seed = s.seed;
  cam.rig = rig;
  cam.base_x_mm = s.rig.position_W_mm.x();
  cam.base_y_mm = s.rig.position_W_mm.y();
  cam.base_yaw_rad = s.rig.yaw_rad;
  cam.mode = mode;
  sim::SimStereoCamera camera(cam, scene.world, pantilt);
  Tracker tracker(params, rig);

  const double dt_s = 1.0 / s.frame_rate_hz;
  const auto frames = static_cast<std::int64_t>(std::floor(s.duration_s * s.frame_rate_hz));
  const Eigen::Isometry3d X_WP = camera.X_WP();

  scoring::HeadSequence gt_seq, tracker_seq;
  std::vector<FrameRecord> records;
  std::vector<double> sim_ms, tracker_ms;
  std::set<std::int64_t> key_frame_set;
  for (int k = 0; k < options.key_frames; ++k) {
    key_frame_set.insert((frames - 1) * (k + 1) / (options.key_frames + 1));
  }
  std::vector<scoring::KeyFrame> key_frames;
  cv::VideoWriter video;
  const auto wall_start = std::chrono::steady_clock::now();

  for (std::int64_t i = 0; i < frames; ++i) {
    const double t_s = static_cast<double>(i) * dt_s;
    const auto t0 = std::chrono::steady_clock::now();
    PoseScene(s, t_s, camera.X_WL().translation(), &scene);
    pantilt->AdvanceTo(t_s);
    StereoFrame frame;
    camera.Grab(&frame);  // fills frame.pantilt from the simulated unit's reading too
    const auto t1 = std::chrono::steady_clock::now();
    const TrackerOutput output = tracker.Step(frame);
    const auto t2 = std::chrono::steady_clock::now();
    if (output.command.move) pantilt->MoveTo(output.command.pan_rad, output.command.tilt_rad);
    sim_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    tracker_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());

    const sim::FrameGroundTruth& gt = camera.LastGroundTruth();
    FrameRecord rec;
    rec.t_s = t_s;
    rec.output = output;
    rec.pantilt = gt.pantilt_true;
    std::vector<scoring::HeadObservation> gt_heads, tracker_heads;
    for (const sim::PersonGroundTruth& p : gt.people) {
      if (p.intent) rec.intent_gt_ids.push_back(p.id);
      if (!p.in_front || p.visible_fraction < kMinVisibleFraction) continue;
      gt_heads.push_back({p.id, ToBox(p.head_box_px), p.p_WoH_W_mm, 1.0});
      if (p.face_box_px.area() > 0) {
        rec.faces.push_back({p.id, p.face_box_px.x + p.face_box_px.width / 2,
                             p.face_box_px.y + p.face_box_px.height / 2});
      }
    }
    // Scored heads: those the controlling process counts as persons, i.e. with a face seen
    // within gamma_face (seed 2.2.4's first criterion). Head states on skin-coloured furniture
    // that never showed a face stay out of tracks.txt (they are in outputs of `heed track`).
    for (const HeadReport& h : output.heads) {
      if (!(h.since_face_s < params.gamma_face_s)) continue;
      tracker_heads.push_back({h.id, ToBox(h.face_rect_px), X_WP * h.p_PoH_P_mm, 1.0});
    }
    gt_seq.frames.push_back(std::move(gt_heads));
    tracker_seq.frames.push_back(std::move(tracker_heads));
    records.push_back(std::move(rec));

    if (key_frame_set.count(i) || options.video) {
      const cv::Mat view = DrawTrackerOverlay(frame.left_bgr, output);
      if (key_frame_set.count(i)) {
        std::ostringstream caption;
        caption << "frame " << i + 1 << ", t = " << scoring::FormatFixed(t_s, 2) << " s";
        key_frames.push_back({caption.str(), t_s, EncodePng(view)});
      }
      if (options.video) {
        if (!video.isOpened()) {
          const fs::path mp4 = out / "run.mp4";
          video.open(mp4.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), s.frame_rate_hz,
                     view.size());
          if (!video.isOpened()) throw std::runtime_error(mp4.string() + ": cannot write video");
        }
        video.write(view);
      }
    }
    if (options.progress) options.progress(i + 1, frames);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  // --- Scoring (scoring/ knows neither the simulator nor the tracker) ---
  // Interest and attention name a person through the 3D matches (head centres within 300 mm):
  // they judge whom the tracker attends, not how well its box fits the head's silhouette.
  std::vector<scoring::FrameMatches> matches;
  const scoring::TrackingMetrics tracking = scoring::EvaluateBoxTracking(gt_seq, tracker_seq, {});
  const scoring::TrackingMetrics tracking_3d =
      scoring::EvaluateCentreTracking(gt_seq, tracker_seq, {}, &matches);
  std::vector<scoring::AttentionFrame> attention;
  std::vector<scoring::ReportSample> samples;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const FrameRecord& r = records[i];
    scoring::AttentionFrame a;
    a.time_s = r.t_s;
    a.intent_gt_ids = r.intent_gt_ids;
    a.attending = r.output.interested_id.has_value();
    if (a.attending) a.attended_gt_id = scoring::GtIdOfTracker(matches[i], *r.output.interested_id);
    a.face_centres_px = r.faces;
    attention.push_back(a);

    scoring::ReportSample sample;
    sample.time_s = r.t_s;
    sample.intent_gt_ids = r.intent_gt_ids;
    sample.interested_gt_id = a.attended_gt_id;
    sample.interest_unmatched = a.attending && !a.attended_gt_id;
    if (r.output.tracked_id) {
      sample.attended_gt_id = scoring::GtIdOfTracker(matches[i], *r.output.tracked_id);
      sample.attending_unmatched = !sample.attended_gt_id;
    }
    for (const scoring::Match& m : matches[i]) sample.tracked_gt_ids.push_back(m.gt_id);
    sample.pan_deg = r.pantilt.pan_rad * 180.0 / kPi;
    sample.tilt_deg = r.pantilt.tilt_rad * 180.0 / kPi;
    samples.push_back(sample);
  }
  const scoring::InterestMetrics interest = scoring::ComputeInterestMetrics(attention);
  scoring::CentringParams centring_params;
  centring_params.image_width_px = s.rig.camera.width_px;
  centring_params.image_height_px = s.rig.camera.height_px;
  centring_params.cx_px = s.rig.camera.cx_px;
  centring_params.cy_px = s.rig.camera.cy_px;
  centring_params.band_fraction = params.centre_band_fraction;
  const scoring::CentringMetrics centring =
      scoring::ComputeCentringMetrics(attention, centring_params);

  nlohmann::json metrics;
  metrics["scenario"] = s.name;
  metrics["file"] = s.path;
  metrics["seed"] = s.seed;
  metrics["mode"] = s.mode;
  metrics["frames"] = frames;
  metrics["duration_s"] = static_cast<double>(frames) * dt_s;
  metrics["tracking"] = tracking;
  metrics["tracking_3d"] = tracking_3d;
  metrics["interest"] = interest;
  metrics["centring"] = centring;
  metrics["timing"] = {{"sim_ms_per_frame", Median(sim_ms)},
                       {"tracker_ms_per_frame", Median(tracker_ms)},
                       {"wall_s", wall_s},
                       {"realtime_factor", wall_s > 0 ? frames * dt_s / wall_s : 0.0}};

  RunResult result;
  result.frames = frames;
  std::vector<scoring::Expectation> checked;
  nlohmann::json expectations = nlohmann::json::array();
  for (const scenes::Expectation& e : s.expectations) {
    const std::optional<double> value = MetricAt(metrics, e.metric);
    const std::string where = s.path + ":" + std::to_string(e.source_line);
    scoring::Expectation x = scoring::MakeExpectation(
        e.known_failure.empty() ? where : where + " (known failure: " + e.known_failure + ")",
        e.metric, e.op, e.value, value);
    if (!x.pass && e.known_failure.empty()) ++result.expectations_failed;
    checked.push_back(x);
    nlohmann::json j = x;
    j["known_failure"] = e.known_failure;
    expectations.push_back(j);
  }
  metrics["expectations"] = expectations;
  metrics["pass"] = result.expectations_failed == 0;
  result.expectations_hold = result.expectations_failed == 0;

  // --- Outputs ---
  {
    std::ofstream f(out / "metrics.json");
    f << metrics.dump(2) << "\n";
    if (!f) throw std::runtime_error((out / "metrics.json").string() + ": cannot write");
  }
  scoring::WriteMotFile(out / "gt.txt", scoring::ToMotRecords(gt_seq));
  scoring::WriteMotFile(out / "tracks.txt", scoring::ToMotRecords(tracker_seq));
  {
    std::ofstream f(out / "timeline.jsonl");
    for (std::size_t i = 0; i < records.size(); ++i) {
      const FrameRecord& r = records[i];
      nlohmann::json intent = nlohmann::json::object();
      for (const scenes::PersonSpec& p : s.people) {
        intent[std::to_string(p.id)] = p.IntendsAt(r.t_s);
      }
      nlohmann::json tracked = nlohmann::json::array();
      for (const HeadReport& h : r.output.heads) tracked.push_back(h.id);
      f << nlohmann::json{{"frame", i + 1},
                          {"t_s", r.t_s},
                          {"intent", intent},
                          {"interested_id", r.output.interested_id
                                                ? nlohmann::json(*r.output.interested_id)
                                                : nlohmann::json()},
                          {"interested_gt_id", samples[i].interested_gt_id
                                                   ? nlohmann::json(*samples[i].interested_gt_id)
                                                   : nlohmann::json()},
                          {"tracked_id", r.output.tracked_id ? nlohmann::json(*r.output.tracked_id)
                                                             : nlohmann::json()},
                          {"tracked_reason", ToString(r.output.tracked_reason)},
                          {"head_ids", tracked},
                          {"pan_rad", r.pantilt.pan_rad},
                          {"tilt_rad", r.pantilt.tilt_rad}}
               .dump()
        << "\n";
    }
  }
  scoring::ReportInput report;
  report.title = s.name;
  report.summary = {
      {"file", s.path},
      {"seed", std::to_string(s.seed)},
      {"mode", s.mode},
      {"frames", std::to_string(frames)},
      {"result", result.expectations_hold ? "PASS" : "FAIL"},
      {"realtime factor", scoring::FormatFixed(metrics["timing"]["realtime_factor"], 2)}};
  if (!s.description.empty())
    report.summary.insert(report.summary.begin() + 1, {"about", s.description});
  report.expectations = checked;
  report.tables = {scoring::TrackingSummaryTable("Tracking (head boxes, IoU 0.5)", tracking),
                   scoring::TrackingPerPersonTable("Tracking per person", tracking),
                   scoring::TrackingSummaryTable("Tracking (head centres, 300 mm)", tracking_3d),
                   scoring::InterestSummaryTable("Interest", interest),
                   scoring::InterestPerPersonTable("Interest per person", interest),
                   scoring::IntentIntervalTable("Intent intervals", interest),
                   scoring::CentringSummaryTable("Pan/tilt centring", centring)};
  for (const scenes::PersonSpec& p : s.people) {
    report.persons.push_back({p.id, "person " + std::to_string(p.id)});
  }
  report.samples = std::move(samples);
  report.key_frames = std::move(key_frames);
  scoring::WriteHtmlReport(report, out / "report.html");
  result.metrics = std::move(metrics);
  return result;
}

}  // namespace heed::cli
