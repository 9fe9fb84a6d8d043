#include "heed/sim/scenario_world.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "heed/sim/humans/character.h"
#include "heed/sim/humans/humanoid.h"
#include "heed/sim/room.h"
#include "heed/sim/shapes.h"
#include "heed/sim/textures.h"

namespace heed::sim {

namespace fs = std::filesystem;
using scenes::Scenario;

namespace {

Eigen::Isometry3d PoseOnFloor(const Eigen::Vector3d& p_W_mm, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p_W_mm;
  return X;
}

SurfaceTexture Surface(scenes::Material material) {
  switch (material) {
    case scenes::Material::kCarpet:
      return SurfaceTexture::kCarpet;
    case scenes::Material::kWood:
      return SurfaceTexture::kWood;
    case scenes::Material::kTiles:
      return SurfaceTexture::kTiles;
    case scenes::Material::kPlaster:
      return SurfaceTexture::kPlaster;
    case scenes::Material::kSkin:
      return SurfaceTexture::kSkin;
  }
  throw std::invalid_argument("scenario: unknown material");
}

HairStyle HairOf(scenes::CharacterSpec::Hair hair) {
  switch (hair) {
    case scenes::CharacterSpec::Hair::kNone:
      return HairStyle::kNone;
    case scenes::CharacterSpec::Hair::kShort:
      return HairStyle::kShort;
    case scenes::CharacterSpec::Hair::kLong:
      return HairStyle::kLong;
    case scenes::CharacterSpec::Hair::kBun:
      return HairStyle::kBun;
    case scenes::CharacterSpec::Hair::kAfro:
      return HairStyle::kAfro;
  }
  throw std::invalid_argument("scenario: unknown hair style");
}

Texture PictureTexture(const scenes::PropSpec& prop) {
  if (prop.image == "cartoon") return MakeCartoonFaceTexture();
  if (prop.image == "photo") return LoadGraceHopperTexture();
  return LoadImageTexture(prop.image);
}

// One generated humanoid per person, written beside the outputs so a user can inspect it.
std::shared_ptr<const Character> MakeCharacter(const scenes::PersonSpec& person,
                                               const fs::path& dir) {
  const scenes::CharacterSpec& c = person.character;
  if (!c.file.empty()) return Character::Load(c.file);
  HumanoidParams p;
  p.height_mm = c.height_mm;
  p.age_years = c.age_years;
  p.girth = c.build;
  p.skin_rgb = c.skin_rgb.cast<float>();
  p.hair_rgb = c.hair_rgb.cast<float>();
  p.hair = HairOf(c.hair);
  p.shirt_rgb = c.shirt_rgb.cast<float>();
  p.trousers_rgb = c.trousers_rgb.cast<float>();
  if (c.face == scenes::CharacterSpec::Face::kPhoto) {
    p.face = FaceParams::GraceHopper();
    if (c.skin_given) p.face.skin_rgb = p.skin_rgb;  // the photo recoloured to the skin
  } else {
    p.face.source = FaceSource::kProcedural;
    p.face.seed = c.face_seed;
    p.face.skin_rgb = p.skin_rgb;
  }
  p.face.glasses = c.glasses;
  fs::create_directories(dir);
  const fs::path path = dir / ("person_" + std::to_string(person.id) + ".glb");
  WriteHumanoidGltf(p, path.string());
  return Character::Load(path.string());
}

void AddRoomOf(const Scenario& s, World* world) {
  RoomConfig room;
  room.size_x_mm = s.room.size_mm.x();
  room.size_y_mm = s.room.size_mm.y();
  room.height_mm = s.room.size_mm.z();
  room.centre_W_mm = {s.room.size_mm.x() / 2.0 - 1000.0, 0.0};
  room.floor = Surface(s.room.floor_material);
  room.walls = Surface(s.room.wall_material);
  room.seed = s.seed;
  room.lights = s.lights.empty();
  AddRoom(room, world);
}

void AddProp(const Scenario& s, const scenes::PropSpec& prop, int index, World* world);

// Each prop; a file that cannot be read (a mesh, a picture's image) is named with the prop's line.
void AddProps(const Scenario& s, World* world) {
  int index = 0;
  for (const scenes::PropSpec& prop : s.props) {
    try {
      AddProp(s, prop, index, world);
    } catch (const std::exception& e) {
      throw std::invalid_argument(s.path + ":" + std::to_string(prop.source_line) + ": props[" +
                                  std::to_string(index) + "]: " + e.what());
    }
    ++index;
  }
}

void AddProp(const Scenario& s, const scenes::PropSpec& prop, int index, World* world) {
  const std::string name = std::string(ToString(prop.kind)) + "_" + std::to_string(index);
  if (prop.kind == scenes::PropSpec::Kind::kBox) {
    Material m;
    m.texture_rgb = MakeSurfaceTexture(Surface(prop.material), s.seed + index + 1);
    world->AddBox(name, ObjectKind::kProp, prop.size_mm, m,
                  PoseOnFloor(prop.position_W_mm, prop.yaw_rad), 500.0);
  } else if (prop.kind == scenes::PropSpec::Kind::kPicture) {
    const Eigen::Vector3d normal(std::cos(prop.yaw_rad), std::sin(prop.yaw_rad), 0.0);
    world->AddPicture(name, PictureTexture(prop), prop.size_mm.y(), prop.size_mm.z(),
                      PictureFacing(prop.position_W_mm, normal));
  } else {
    ModelLoadOptions options;
    options.scale_to_mm = 1000.0 * prop.scale;
    world->AddModel(name, prop.file, PoseOnFloor(prop.position_W_mm, prop.yaw_rad), options);
  }
}

void AddLights(const Scenario& s, World* world) {
  for (const scenes::LightSpec& spec : s.lights) {
    world->AddLight([spec](double t_s) {
      Light light;
      light.kind = spec.kind == scenes::LightSpec::Kind::kDirectional ? Light::Kind::kDirectional
                                                                      : Light::Kind::kPoint;
      light.position_W_mm = spec.position_W_mm;
      light.direction_W = spec.position_W_mm.normalized();
      light.colour_rgb = spec.colour_rgb.cast<float>();
      light.intensity = static_cast<float>(std::max(0.0, spec.intensity.At(t_s)));
      return light;
    });
  }
}

// `ambient:` scales and tints the nominal ambient: the room's own (0.4 grey, with its lights) or
// the world's default (0.35) when the scenario lists lights.
void AddAmbient(const Scenario& s, World* world) {
  if (!s.ambient) return;
  const float nominal = s.lights.empty() ? 0.4f : 0.35f;
  const scenes::AmbientSpec a = *s.ambient;
  world->SetAmbientOverTime([a, nominal](double t_s) {
    const double k = std::max(0.0, a.intensity.At(t_s)) * nominal;
    return Eigen::Vector3f((k * a.colour_rgb).cast<float>());
  });
}

void AddDistractors(const Scenario& s, ScenarioWorld* scene) {
  for (std::size_t i = 0; i < s.distractors.size(); ++i) {
    const scenes::DistractorSpec& d = s.distractors[i];
    Material m;
    m.base_colour_rgb = d.colour_rgb.cast<float>();
    std::vector<Mesh> meshes;
    if (d.kind == scenes::DistractorSpec::Kind::kBall) {
      meshes.push_back(MakeEllipsoid(Eigen::Vector3d::Constant(d.size_mm.x() / 2), 24, m));
    } else if (d.kind == scenes::DistractorSpec::Kind::kDoor) {
      // The door's frame O sits on its hinge; the leaf extends along +y_O.
      Mesh leaf = MakeBox(d.size_mm, m);
      for (auto& p : leaf.positions_M_mm) {
        p += Eigen::Vector3f(0, static_cast<float>(d.size_mm.y() / 2),
                             static_cast<float>(d.size_mm.z() / 2));
      }
      meshes.push_back(std::move(leaf));
    } else {
      meshes.push_back(MakeBox(d.size_mm, m));
    }
    scene->distractor_object[static_cast<int>(i)] = scene->world->AddObject(
        std::string(ToString(d.kind)) + "_" + std::to_string(i), ObjectKind::kDistractor,
        std::move(meshes), PoseOnFloor(d.position_W_mm.At(0), d.yaw_rad.At(0)));
  }
}

// The eyes' height above the floor: 0.93 of an adult's height (as before ages); a child's eyes
// sit lower in its larger head by the same fraction of the head.
double EyeHeightMm(const scenes::CharacterSpec& c) {
  const double age = c.age_years > 0 ? c.age_years : DefaultAgeForHeight(c.height_mm);
  if (age >= 18.0 || !c.file.empty()) return 0.93 * c.height_mm;
  const double head_mm = HeadProportionsForAge(age).height_over_stature * c.height_mm;
  return c.height_mm - 0.07 / 0.13 * head_mm;
}

PersonState PersonStateAt(const scenes::PersonSpec& person, double t_s,
                          const Eigen::Vector3d& p_WoL_W_mm) {
  const scenes::PersonPoseAt at = scenes::EvaluatePerson(person, t_s);
  PersonState state;
  state.present = at.present;
  state.intent = at.intends;
  state.X_WM = PoseOnFloor({at.position_W_mm.x(), at.position_W_mm.y(), 0.0}, at.yaw_rad);
  state.pose.clips = {{at.clip, at.clip_time_s, 1.0, at.clip != "drink" && at.clip != "crouch"}};
  state.pose.show_glass = at.show_glass;
  if (at.look_at_robot) {
    // Head turned to the camera, in the body's axes (yaw > 0 to the left, pitch > 0 down).
    const double eye_height_mm = EyeHeightMm(person.character);
    const Eigen::Vector3d to_cam_W =
        p_WoL_W_mm - Eigen::Vector3d(at.position_W_mm.x(), at.position_W_mm.y(), eye_height_mm);
    const Eigen::Vector3d to_cam_M = state.X_WM.linear().transpose() * to_cam_W;
    state.pose.look.yaw_rad = std::atan2(to_cam_M.y(), to_cam_M.x());
    state.pose.look.pitch_rad = -std::atan2(to_cam_M.z(), to_cam_M.head<2>().norm());
    state.pose.look.weight = 1.0;
  } else if (at.head_yaw_rad != 0.0 || at.head_pitch_rad != 0.0) {
    state.pose.look.yaw_rad = at.head_yaw_rad;
    state.pose.look.pitch_rad = -at.head_pitch_rad;  // HeadLook: pitch > 0 tips the face down
    state.pose.look.weight = 1.0;
  }
  if (at.talk_yaw_rad != 0.0 || at.talk_pitch_rad != 0.0) {
    // Talking moves the head on top of what it does (looking at the robot or ahead).
    state.pose.look.yaw_rad += at.talk_yaw_rad;
    state.pose.look.pitch_rad -= at.talk_pitch_rad;
    state.pose.look.weight = 1.0;
  }
  return state;
}

SimStereoCameraConfig CameraConfigOf(const Scenario& s, PerceptionMode mode) {
  SimStereoCameraConfig cam;
  cam.head.camera = s.rig.camera;
  cam.head.sensor.noise_sigma = s.rig.noise_sigma;
  cam.head.sensor.exposure = s.rig.exposure;
  cam.head.sensor.gain_db = s.rig.gain_db;
  AutoExposureConfig& ae = cam.head.sensor.auto_exposure;
  ae.enabled = s.rig.auto_exposure;
  ae.target_grey = s.rig.ae_target_grey;
  ae.speed = s.rig.ae_speed;
  ae.max_exposure = s.rig.ae_max_exposure;
  ae.max_gain_db = s.rig.ae_max_gain_db;
  cam.head.seed = s.seed;
  cam.head.head_shadows = s.shadows;
  cam.rig = s.rig.geometry;
  cam.base_x_mm = s.rig.position_W_mm.x();
  cam.base_y_mm = s.rig.position_W_mm.y();
  cam.base_yaw_rad = s.rig.yaw_rad;
  cam.mode = mode;
  return cam;
}

}  // namespace

ScenarioWorld BuildWorld(const Scenario& s, const fs::path& characters_dir) {
  ScenarioWorld scene;
  AddRoomOf(s, scene.world.get());
  AddProps(s, scene.world.get());
  AddLights(s, scene.world.get());
  AddAmbient(s, scene.world.get());
  AddDistractors(s, &scene);
  for (const scenes::PersonSpec& person : s.people) {
    std::shared_ptr<const Character> character;
    try {
      character = MakeCharacter(person, characters_dir);
    } catch (const std::exception& e) {
      // A model file that cannot be read, or parameters the generator refuses: named at the
      // person's line of the scenario.
      throw std::invalid_argument(s.path + ":" + std::to_string(person.source_line) +
                                  ": people[id " + std::to_string(person.id) +
                                  "].character: " + e.what());
    }
    scene.world->AddPerson(person.id, std::move(character));
  }
  return scene;
}

void PoseWorld(const Scenario& s, double t_s, const Eigen::Vector3d& p_WoL_W_mm,
               ScenarioWorld* scene) {
  for (const scenes::PersonSpec& person : s.people) {
    scene->world->SetPersonState(person.id, PersonStateAt(person, t_s, p_WoL_W_mm));
  }
  for (const auto& [index, object_id] : scene->distractor_object) {
    const scenes::DistractorSpec& d = s.distractors[index];
    scene->world->SetObjectPose(object_id, PoseOnFloor(d.position_W_mm.At(t_s), d.yaw_rad.At(t_s)));
  }
}

io::FrameTruth TruthOf(const FrameGroundTruth& gt) {
  io::FrameTruth truth;
  truth.t_s = gt.time_s;
  truth.pantilt_true = gt.pantilt_true;
  for (const PersonGroundTruth& p : gt.people) {
    truth.people.push_back({p.id, p.intent, p.in_front, p.visible_fraction, p.head_box_px,
                            p.face_box_px, p.p_WoH_W_mm});
  }
  for (const ObjectGroundTruth& o : gt.objects) {
    if (o.kind != ObjectKind::kPicture) continue;
    truth.pictures.push_back({o.name, o.pixels_visible, o.wholly_in_view});
  }
  return truth;
}

SimulatedPanTiltConfig PanTiltConfigOf(const Scenario& s) {
  SimulatedPanTiltConfig pt;
  pt.limits = s.rig.pantilt.limits;
  pt.max_accel_rad_s2 = s.rig.pantilt.max_accel_rad_s2;
  pt.latency_s = s.rig.pantilt.latency_s;
  pt.step_rad = s.rig.pantilt.step_rad;
  pt.initial_pan_rad = s.rig.initial_pan_rad;
  pt.initial_tilt_rad = s.rig.initial_tilt_rad;
  return pt;
}

ScenarioCamera::ScenarioCamera(const Scenario& s, const fs::path& characters_dir,
                               std::shared_ptr<PanTiltUnit> real_pantilt, int render_threads)
    : scenario_(s), real_pantilt_(std::move(real_pantilt)) {
  // An unknown mode string is named here, before anything is rendered.
  const PerceptionMode mode = ParsePerceptionMode(s.mode);
  world_ = BuildWorld(s, characters_dir);
  sim_pantilt_ = std::make_shared<SimulatedPanTilt>(PanTiltConfigOf(s));
  SimStereoCameraConfig cam = CameraConfigOf(s, mode);
  cam.head.threads = render_threads;
  if (real_pantilt_) {
    // A real unit: the head is rendered where the unit says it is, at the loop's time.
    camera_ = std::make_unique<SimStereoCamera>(
        cam, world_.world,
        HeadPoseSource{[this] { return t_s_; }, [this] { return reading_; },
                       [this] { return reading_; }});
  } else {
    camera_ = std::make_unique<SimStereoCamera>(cam, world_.world, sim_pantilt_);
    if (render_threads == 2) {
      // The next frame is rendered on the worker while the tracker steps, where the head will
      // be if the tracker's command does not change its motion before that frame's exposure
      // (the unit's state now, advanced to the next frame's time). The next Grab uses it only
      // when the world and the pose turn out bit-identical (StereoHead::Render).
      camera_->SetLookahead([this]() -> std::optional<AheadFrame> {
        if (next_ + 1 >= frames_) return std::nullopt;
        return FrameAhead(next_ + 1);
      });
    }
  }
  frames_ = static_cast<std::int64_t>(std::floor(s.duration_s * s.frame_rate_hz));
  if (!real_pantilt_ && render_threads == 2 && frames_ > 0) {
    // Frame 0 is rendered ahead too, on the worker while the caller goes on with its start-up
    // (the tracker's cascades, the sinks): its first render on a context, which compiles the
    // renderer's shaders, is then out of the loop's first frame.
    camera_->StartFirstAhead(FrameAhead(0));
  }
}

AheadFrame ScenarioCamera::FrameAhead(std::int64_t index) {
  SimulatedPanTilt unit = *sim_pantilt_;
  AheadFrame a;
  a.t_s = static_cast<double>(index) * frame_period_s();  // i * dt, as Grab
  unit.AdvanceTo(a.t_s);
  a.X_WL = camera_->X_WLAt(unit.TrueState());
  ahead_t_s_ = a.t_s;
  ahead_p_WoL_ = camera_->X_WL().translation();
  ahead_posed_ = false;
  a.pose_world = [this, t = a.t_s, p = ahead_p_WoL_] {
    PoseWorld(scenario_, t, p, &world_);
    ahead_posed_ = true;
  };
  return a;
}

bool ScenarioCamera::Grab(StereoFrame* frame) {
  if (next_ >= frames_) return false;
  // The last frame's ground truth may still be computed from the world (threads 2): let it end
  // before the world moves on.
  camera_->LastGroundTruth();
  camera_->Head().WaitForWorker();                       // a frame ahead poses the world there
  t_s_ = static_cast<double>(next_) * frame_period_s();  // i * dt, as every run before
  const Eigen::Vector3d p_WoL = camera_->X_WL().translation();
  if (!(ahead_posed_ && std::memcmp(&ahead_t_s_, &t_s_, sizeof(double)) == 0 &&
        std::memcmp(ahead_p_WoL_.data(), p_WoL.data(), sizeof(double) * 3) == 0)) {
    camera_->Head().DiscardAhead();
    PoseWorld(scenario_, t_s_, p_WoL, &world_);
  }
  ahead_posed_ = false;
  if (real_pantilt_) {
    reading_ = real_pantilt_->Read();
  } else {
    sim_pantilt_->AdvanceTo(t_s_);
  }
  camera_->Grab(frame);  // fills frame.pantilt from the unit's reading too
  ++next_;
  return true;
}

}  // namespace heed::sim
