#include "heed/cli/run.h"
#include "heed/tracker/params_fields.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "heed/cli/live.h"
#include "heed/cli/run_scoring.h"
#include "heed/io/session.h"
#include "heed/scenes/scenario.h"
#include "heed/scoring/report.h"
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

// What scoring needs of the simulator's ground truth.
FrameTruth TruthOf(const sim::FrameGroundTruth& gt) {
  FrameTruth truth;
  truth.t_s = gt.time_s;
  truth.pantilt_true = gt.pantilt_true;
  for (const sim::PersonGroundTruth& p : gt.people) {
    truth.people.push_back({p.id, p.intent, p.in_front, p.visible_fraction, p.head_box_px,
                            p.face_box_px, p.p_WoH_W_mm});
  }
  return truth;
}

// Brings a real unit to the scenario's initial angles before the clock starts (at most 10 s).
void MoveToStart(double pan_rad, double tilt_rad, const RunOptions& options) {
  options.pantilt->MoveTo(pan_rad, tilt_rad);
  const double give_up_s = options.clock_s() + 10.0;
  options.sleep_s(0.05);
  while (options.pantilt->Read().moving) {
    if (options.clock_s() > give_up_s) {
      throw std::runtime_error(options.pantilt->Describe() +
                               ": still moving 10 s after the move to the start angles");
    }
    options.sleep_s(0.05);
  }
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error(path + ": cannot read");
  return text.str();
}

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
  const TrackerParams params = MakeTrackerParams(s.tracker_params, options.tracker_profile);
  RigGeometry rig = s.rig.geometry;
  // Unknown mode strings are named here, before anything is rendered.
  const sim::PerceptionMode mode = sim::ParsePerceptionMode(s.mode);
  const bool real_pantilt = options.pantilt != nullptr;
  if (real_pantilt && (!options.clock_s || !options.sleep_s)) {
    throw std::invalid_argument("RunOptions: a real pan/tilt needs clock_s and sleep_s");
  }
  PanTiltGuard stop_on_exit(options.pantilt.get());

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
  auto sim_pantilt = std::make_shared<sim::SimulatedPanTilt>(pt);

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
  // A real unit: the head is rendered where the unit says it is, at the loop's time.
  double t_s = 0.0;
  PanTiltState reading;
  std::unique_ptr<sim::SimStereoCamera> camera;
  if (real_pantilt) {
    camera = std::make_unique<sim::SimStereoCamera>(
        cam, scene.world,
        sim::HeadPoseSource{[&t_s] { return t_s; }, [&reading] { return reading; },
                            [&reading] { return reading; }});
  } else {
    camera = std::make_unique<sim::SimStereoCamera>(cam, scene.world, sim_pantilt);
  }
  PanTiltUnit& pantilt = real_pantilt ? *options.pantilt : *sim_pantilt;
  Tracker tracker(params, rig);

  const double dt_s = 1.0 / s.frame_rate_hz;
  const auto frames = static_cast<std::int64_t>(std::floor(s.duration_s * s.frame_rate_hz));
  ScorerOptions scorer_options;
  scorer_options.out_dir = options.out_dir;
  scorer_options.frames_total = frames;
  scorer_options.key_frames = options.key_frames;
  scorer_options.video = options.video;
  RunScorer scorer(s, params, camera->X_WP(), scorer_options);

  std::unique_ptr<io::SessionWriter> recorder;
  if (!options.record_dir.empty()) {
    recorder = std::make_unique<io::SessionWriter>(
        options.record_dir, io::SessionInfo{camera->Model(), rig, "sim:" + s.path});
    WriteJsonFile((fs::path(options.record_dir) / "run.json").string(),
                  {{"scenario_path", s.path},
                   {"scenario_yaml", ReadText(options.scenario_path)},
                   {"seed", s.seed},
                   {"mode", s.mode}});
  }

  if (real_pantilt) MoveToStart(pt.initial_pan_rad, pt.initial_tilt_rad, options);

  RunTiming timing;
  timing.paced = real_pantilt;
  const auto wall_start = std::chrono::steady_clock::now();
  const double clock_start_s = real_pantilt ? options.clock_s() : 0.0;
  bool stopped = false;
  for (std::int64_t i = 0; i < frames; ++i) {
    if (options.stop != nullptr && options.stop->load()) {
      stopped = true;
      break;
    }
    t_s = static_cast<double>(i) * dt_s;
    if (real_pantilt) {
      const double wait_s = clock_start_s + t_s - options.clock_s();
      if (wait_s > 0) {
        options.sleep_s(wait_s);
      } else if (i > 0 && wait_s < -0.5 * dt_s) {
        ++timing.late_frames;
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    PoseScene(s, t_s, camera->X_WL().translation(), &scene);
    if (real_pantilt) {
      reading = pantilt.Read();
    } else {
      sim_pantilt->AdvanceTo(t_s);
    }
    StereoFrame frame;
    camera->Grab(&frame);  // fills frame.pantilt from the unit's reading too
    const auto t1 = std::chrono::steady_clock::now();
    const TrackerOutput output = tracker.Step(frame);
    const auto t2 = std::chrono::steady_clock::now();
    if (output.command.move) pantilt.MoveTo(output.command.pan_rad, output.command.tilt_rad);
    timing.source_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    timing.tracker_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());

    const FrameTruth truth = TruthOf(camera->LastGroundTruth());
    if (recorder) {
      const nlohmann::json line = ToJson(truth);
      recorder->Append(frame, &line);
    }
    scorer.Add(frame.left_bgr, output, truth);
    if (options.on_frame) options.on_frame(frame, output, tracker.LastDebugImages());
    if (options.progress) options.progress(i + 1, frames);
  }
  timing.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  RunResult result = scorer.Finish(timing);
  result.stopped = stopped;
  return result;
}

RunResult RunScenarioOverSeeds(const RunOptions& options) {
  const Scenario s = scenes::LoadScenario(options.scenario_path);
  if (options.seed || s.seeds.size() <= 1) return RunScenario(options);
  const fs::path out(options.out_dir);
  const auto frames = static_cast<std::int64_t>(std::floor(s.duration_s * s.frame_rate_hz));
  const auto n = static_cast<std::int64_t>(s.seeds.size());
  std::vector<nlohmann::json> runs;
  std::vector<std::vector<std::string>> rows;
  RunResult result;
  for (std::int64_t k = 0; k < n; ++k) {
    const std::string name = "seed_" + std::to_string(s.seeds[k]);
    RunOptions o = options;
    o.seed = s.seeds[k];
    o.out_dir = (out / name).string();
    if (!options.record_dir.empty()) o.record_dir = (fs::path(options.record_dir) / name).string();
    if (options.progress) {
      o.progress = [&options, k, frames, n](std::int64_t done, std::int64_t) {
        options.progress(k * frames + done, n * frames);
      };
    }
    const RunResult r = RunScenario(o);
    runs.push_back(r.metrics);
    result.frames += r.frames;
    rows.push_back({std::to_string(s.seeds[k]), r.expectations_hold ? "pass" : "fail"});
    for (const scenes::Expectation& e : s.expectations) {
      const std::optional<double> v = MetricAt(r.metrics, e.metric);
      rows.back().push_back(v ? scoring::FormatFixed(*v, 3) : "-");
    }
    rows.back().push_back(name + "/report.html");
    if (r.stopped) {
      result.stopped = true;
      break;
    }
  }

  nlohmann::json metrics = MedianOfRuns(runs);
  metrics.erase("seed");
  metrics["seeds"] = nlohmann::json::array();
  for (std::size_t k = 0; k < runs.size(); ++k) metrics["seeds"].push_back(s.seeds[k]);
  metrics["aggregate"] = "median over seeds";
  metrics["per_seed"] = runs;
  for (nlohmann::json& r : metrics["per_seed"]) r.erase("expectations");
  const std::vector<scoring::Expectation> checked =
      CheckExpectations(s, &metrics, &result.expectations_failed);
  result.expectations_hold = result.expectations_failed == 0;
  WriteJsonFile((out / "metrics.json").string(), metrics);
  scoring::ReportInput report;
  report.title = s.name + " (median over " + std::to_string(runs.size()) + " seeds)";
  report.summary = {{"file", s.path},
                    {"mode", s.mode},
                    {"tracker profile", metrics["tracker"].value("profile", "")},
                    {"result", result.expectations_hold ? "PASS" : "FAIL"},
                    {"expectations", "checked on the median of each metric over the seeds"}};
  report.expectations = checked;
  scoring::ReportTable table;
  table.title = "Per seed (each seed's own report has the timeline and key frames)";
  table.header = {"seed", "alone"};
  for (const scenes::Expectation& e : s.expectations) table.header.push_back(e.metric);
  table.header.push_back("report");
  table.rows = rows;
  std::vector<std::string> median_row = {"median", result.expectations_hold ? "pass" : "fail"};
  for (const scoring::Expectation& e : checked) {
    median_row.push_back(e.value ? scoring::FormatFixed(*e.value, 3) : "-");
  }
  table.rows.push_back(median_row);
  report.tables = {table};
  scoring::WriteHtmlReport(report, out / "report.html");
  result.metrics = std::move(metrics);
  return result;
}

}  // namespace heed::cli
