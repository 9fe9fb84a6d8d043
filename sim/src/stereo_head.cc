#include "heed/sim/stereo_head.h"

#include "worker.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace heed::sim {

namespace {

[[noreturn]] void Fail(const std::string& field, double value, const std::string& expected) {
  std::ostringstream os;
  os << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}

std::uint32_t TimeBits(double t, int word) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &t, sizeof(bits));
  return static_cast<std::uint32_t>(word == 0 ? bits : bits >> 32);
}

// Bounding box of an ellipsoid's silhouette, from the image dual conic C* = K Q*_3x3 K^T where
// Q* = A A^T - c c^T (camera-frame centre c, axes A): tangent lines u = a solve
// C00 - 2 a C02 + a^2 C22 = 0 (and likewise for v).
bool EllipsoidBox(const CameraModel& cam, const Eigen::Vector3d& c, const Eigen::Matrix3d& A,
                  cv::Rect2d* box) {
  Eigen::Matrix4d Qs = Eigen::Matrix4d::Zero();
  Qs.topLeftCorner<3, 3>() = A * A.transpose() - c * c.transpose();
  Qs.topRightCorner<3, 1>() = -c;
  Qs.bottomLeftCorner<1, 3>() = -c.transpose();
  Qs(3, 3) = -1.0;
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
  P << cam.fx_px, 0, cam.cx_px, 0, 0, cam.fy_px, cam.cy_px, 0, 0, 0, 1, 0;
  const Eigen::Matrix3d C = P * Qs * P.transpose();
  double lo[2], hi[2];
  for (int k = 0; k < 2; ++k) {
    const double a = C(2, 2), b = C(k, 2), d = b * b - C(k, k) * a;
    if (!(d >= 0) || a == 0) return false;
    const double r1 = (b - std::sqrt(d)) / a, r2 = (b + std::sqrt(d)) / a;
    lo[k] = std::min(r1, r2);
    hi[k] = std::max(r1, r2);
  }
  *box = cv::Rect2d(lo[0], lo[1], hi[0] - lo[0], hi[1] - lo[1]);
  return true;
}

// A pixel coordinate as int, clamped to +-2^20 px first: a head far to the side projects beyond
// int's range (undefined behaviour to cast); that far out of any image it has no visible pixels
// either way, so the clamp changes no visible fraction (a head in front of the near plane, 50 mm
// by default, projects to a few thousand pixels at most).
int PixelIndex(double v) {
  constexpr double kFar = 1 << 20;
  return std::isnan(v) ? 0 : static_cast<int>(std::clamp(v, -kFar, kFar));
}

// The pixels whose centres lie in a continuous box, clipped to the image (in double before any
// cast: a box projected from far away may lie far outside int's range).
cv::Rect PixelsInside(const cv::Rect2d& b, int w, int h) {
  if (!(b.width > 0) || !(b.height > 0) || !std::isfinite(b.x) || !std::isfinite(b.y)) return {};
  const double x0 = std::max(0.0, std::ceil(b.x)), y0 = std::max(0.0, std::ceil(b.y));
  const double x1 = std::min(w - 1.0, std::floor(b.x + b.width)),
               y1 = std::min(h - 1.0, std::floor(b.y + b.height));
  if (!(x1 >= x0) || !(y1 >= y0)) return {};
  return {static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0) + 1,
          static_cast<int>(y1 - y0) + 1};
}

double InImageFraction(const cv::Rect2d& b, int w, int h) {
  const double area = b.width * b.height;
  if (!(area > 0)) return 0.0;
  const cv::Rect2d img(-0.5, -0.5, w, h);
  return (b & img).area() / area;
}

}  // namespace

void GroundTruthConfig::Validate() const {
  if (!(face_min_visible_fraction >= 0 && face_min_visible_fraction <= 1))
    Fail("GroundTruthConfig.face_min_visible_fraction", face_min_visible_fraction, "0..1");
  if (!(face_max_abs_yaw_deg >= 0 && face_max_abs_yaw_deg <= 180))
    Fail("GroundTruthConfig.face_max_abs_yaw_deg", face_max_abs_yaw_deg, "0..180");
  if (!(face_max_abs_pitch_deg >= 0 && face_max_abs_pitch_deg <= 90))
    Fail("GroundTruthConfig.face_max_abs_pitch_deg", face_max_abs_pitch_deg, "0..90");
  if (!(face_min_in_image_fraction >= 0 && face_min_in_image_fraction <= 1))
    Fail("GroundTruthConfig.face_min_in_image_fraction", face_min_in_image_fraction, "0..1");
}

void StereoHeadConfig::Validate() const {
  camera.Validate();
  if (camera.width_px > 1280 || camera.height_px > 1024)
    Fail("StereoHeadConfig.camera.width_px x height_px",
         camera.width_px * 10000.0 + camera.height_px, "at most 1280x1024 (the MEGA-DCS imager)");
  if (camera.fx_px != camera.fy_px && std::fabs(camera.fx_px - camera.fy_px) > 0.2 * camera.fx_px)
    Fail("StereoHeadConfig.camera.fy_px", camera.fy_px, "within 20% of fx_px (square-ish pixels)");
  renderer.Validate();
  sensor.Validate();
  ground_truth.Validate();
  if (threads != 1 && threads != 2) Fail("StereoHeadConfig.threads", threads, "1 or 2");
}

cv::Mat DisparityFromDepth(const cv::Mat& depth_mm, const CameraModel& camera) {
  if (depth_mm.type() != CV_32F)
    throw std::invalid_argument("DisparityFromDepth: depth_mm: expected CV_32F");
  cv::Mat d(depth_mm.size(), CV_16S);
  const double k = 16.0 * camera.fx_px * camera.baseline_mm;
  for (int v = 0; v < depth_mm.rows; ++v) {
    const float* z = depth_mm.ptr<float>(v);
    std::int16_t* out = d.ptr<std::int16_t>(v);
    // round(q) as floor(q + 0.5) for q > 0, without a libm call per pixel (half the time), and
    // without a branch (the compiler vectorises it; z = 0 gives inf, then 32767, then 0).
    for (int u = 0; u < depth_mm.cols; ++u) {
      const double q = std::min(32767.0, k / z[u] + 0.5);
      out[u] = z[u] > 0 ? static_cast<std::int16_t>(q) : std::int16_t{0};
    }
  }
  return d;
}

StereoHead::StereoHead(const StereoHeadConfig& config) : config_(config) {
  config_.Validate();
  renderer_ = std::make_unique<Renderer>(config_.renderer);
  if (config_.sensor.auto_exposure.enabled) auto_exposure_.emplace(config_.sensor.auto_exposure);
  if (config_.threads == 2) {
    // The worker's context is made on the worker, so that only that thread ever uses it.
    worker_ = std::make_unique<Worker>();
    worker_->Start([this] { worker_renderer_ = std::make_unique<Renderer>(config_.renderer); });
    worker_->Wait();
  }
}

StereoHead::~StereoHead() {
  if (!worker_) return;
  worker_->WaitQuietly();
  worker_->Start([this] { worker_renderer_.reset(); });
  worker_->WaitQuietly();
}

void StereoHead::SettleGroundTruth() {
  WaitForWorker();
  if (!gt_on_worker_) return;
  gt_on_worker_ = false;
  try {
    gt_done_.get();
  } catch (...) {
    gt_started_ = false;
    throw;
  }
}

void StereoHead::WaitForWorker() {
  if (!worker_ || !worker_job_) return;
  worker_->WaitQuietly();  // StartGroundTruth's job keeps its errors (gt_done_, ahead_.ready)
  worker_job_ = false;
}

void StereoHead::DiscardAhead() {
  WaitForWorker();
  if (ahead_.ready) ++ahead_misses_;
  ahead_.ready = false;
  ahead_.images = StereoImages{};
}

void StereoHead::PoseWorld(const World& world, double t_s) {
  SettleGroundTruth();  // it reads the posed people
  DiscardAhead();
  PoseWorldHere(world, t_s);
}

void StereoHead::PoseWorldHere(const World& world, double t_s) {
  if (!std::isfinite(t_s))
    throw std::invalid_argument("StereoHead::PoseWorld: t_s: expected a finite time");
  if (world_ != &world) posed_.clear();
  world_ = &world;
  t_s_ = t_s;
  lighting_ = world.LightingAt(t_s);
  const auto& people = world.People();
  posed_.resize(people.size());
  for (size_t k = 0; k < people.size(); ++k) {
    const World::Person& p = people[k];
    if (!p.state.present) continue;
    PosedPerson& pp = posed_[k];
    if (p.model->StaticMeshes() && !pp.static_meshes.empty()) {
      p.model->Pose(p.state.pose, nullptr, &pp.head);
      continue;
    }
    p.model->Pose(p.state.pose, &pp.meshes_M, &pp.head);
    if (pp.meshes_M.size() != p.model->MeshParts().size())
      throw std::runtime_error("StereoHead: person " + std::to_string(p.id) + " (" +
                               p.model->Describe() + "): Pose returned " +
                               std::to_string(pp.meshes_M.size()) + " meshes for " +
                               std::to_string(p.model->MeshParts().size()) + " mesh parts");
    if (p.model->StaticMeshes()) {
      for (Mesh& m : pp.meshes_M)
        pp.static_meshes.push_back(std::make_shared<const Mesh>(std::move(m)));
      pp.meshes_M.clear();
    }
  }
  if (config_.head_shadows) {
    // The heads shadow the people (neck, chest, the other people), not the room: its
    // full-screen surfaces would pay for the test on every pixel.
    lighting_.shadow_receivers_from_id = kPersonInstanceBase;
    for (size_t k = 0; k < people.size(); ++k) {
      if (!people[k].state.present || posed_[k].head.head_width_mm <= 0) continue;
      if (lighting_.shadow_spheres.size() >= static_cast<size_t>(Renderer::kMaxShadowSpheres))
        break;
      lighting_.shadow_spheres.push_back({people[k].state.X_WM * posed_[k].head.head_centre_M_mm,
                                          0.5 * posed_[k].head.head_width_mm,
                                          people[k].head_instance_id});
    }
  }
}

namespace {
template <typename T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
}  // namespace

StereoImages StereoHead::Render(const World& world, double t_s, const Eigen::Isometry3d& X_WL,
                                const RenderRequest& request, FrameGroundTruth* gt) {
  SettleGroundTruth();
  if (ahead_.ready && ahead_.world == &world && SameBits(ahead_.t_s, t_s) &&
      SameBits(ahead_.X_WL.matrix(), X_WL.matrix()) && ahead_.right == request.right) {
    // The worker posed this world at t_s and rendered it from X_WL: the frame in order would
    // be the same bytes.
    ahead_.ready = false;
    ++ahead_hits_;
    gt_started_ = false;
    StereoImages out = std::move(ahead_.images);
    ahead_.images = StereoImages{};
    auto_exposure_ = ahead_.auto_exposure;
    if (request.ground_truth && gt != nullptr) {
      // The worker's context holds this frame's draws.
      worker_->Start([this, &out, gt] { *gt = ComputeGroundTruth(out, *worker_renderer_); });
      worker_->Wait();
    }
    return out;
  }
  PoseWorld(world, t_s);
  return RenderPosed(X_WL, request, gt);
}

void StereoHead::QueueDraws(Renderer& r) const {
  const World& world = *world_;
  r.BeginFrame(lighting_);
  for (const World::Object& o : world.Objects()) {
    if (!o.visible) continue;
    for (const auto& m : o.meshes_O) r.DrawStatic(m, o.X_WO, static_cast<std::uint32_t>(o.id));
  }
  const auto& people = world.People();
  for (size_t k = 0; k < people.size(); ++k) {
    const World::Person& p = people[k];
    if (!p.state.present) continue;
    const auto& parts = p.model->MeshParts();
    const PosedPerson& pp = posed_[k];
    for (size_t i = 0; i < parts.size(); ++i) {
      const std::uint32_t id =
          parts[i] == MeshPart::kHead ? p.head_instance_id : p.body_instance_id;
      if (!pp.static_meshes.empty())
        r.DrawStatic(pp.static_meshes[i], p.state.X_WM, id);
      else
        r.DrawDynamic(pp.meshes_M[i], p.state.X_WM, id);
    }
  }
}

void StereoHead::ApplyEffects(const SensorConfig& sensor, int index, cv::Mat* image) const {
  std::seed_seq seq{static_cast<std::uint32_t>(config_.seed),
                    static_cast<std::uint32_t>(config_.seed >> 32), TimeBits(t_s_, 0),
                    TimeBits(t_s_, 1), static_cast<std::uint32_t>(index)};
  std::mt19937 rng(seq);
  ApplySensorEffects(sensor, config_.camera, &rng, image);
}

cv::Mat StereoHead::RenderRight(Renderer& r, const Eigen::Isometry3d& X_WL,
                                const SensorConfig* sensor) const {
  const CameraModel& cam = config_.camera;
  Eigen::Isometry3d X_LR = Eigen::Isometry3d::Identity();
  X_LR.translation() = Eigen::Vector3d(cam.baseline_mm, 0.0, 0.0);  // R = L + B along +x_L
  cv::Mat right = r.Render(cam, X_WL * X_LR, ViewOutputs{true, false, false}).bgr;
  if (sensor != nullptr) ApplyEffects(*sensor, 1, &right);
  return right;
}

StereoImages StereoHead::RenderAll(Renderer& r, const Eigen::Isometry3d& X_WL, bool right,
                                   std::optional<AutoExposure>* ae) const {
  SensorConfig sensor;
  StereoImages out = RenderLeft(r, X_WL, ae, &sensor, nullptr);
  if (right) out.right_bgr = RenderRight(r, X_WL, config_.sensor.Active() ? &sensor : nullptr);
  return out;
}

StereoImages StereoHead::RenderLeft(
    Renderer& r, const Eigen::Isometry3d& X_WL, std::optional<AutoExposure>* ae,
    SensorConfig* sensor, const std::function<void(const SensorConfig* effects)>& start) const {
  // The sensor settings of this frame (auto exposure's come from the frames before).
  const bool active = config_.sensor.Active();
  *sensor = config_.sensor;
  if (active && *ae) *sensor = (*ae)->Settings(config_.sensor);
  if (start) start(active ? sensor : nullptr);
  QueueDraws(r);
  StereoImages out;
  out.time_s = t_s_;
  out.X_WL = X_WL;
  const CameraModel& cam = config_.camera;
  RenderedView left = r.Render(cam, X_WL);
  out.left_bgr = left.bgr;
  out.depth_mm = left.depth_mm;
  out.ids = left.ids;
  out.disparity_px16 = DisparityFromDepth(out.depth_mm, cam);
  out.exposure = sensor->exposure;
  out.gain_db = sensor->gain_db;
  if (active) {
    if (*ae) {
      // The next frame's settings from this one's image as rendered (scale 1): its mean grey.
      const cv::Scalar m = cv::mean(out.left_bgr);
      (*ae)->Update((m[0] + m[1] + m[2]) / 3.0);
    }
    ApplyEffects(*sensor, 0, &out.left_bgr);
  }
  return out;
}

StereoImages StereoHead::RenderPosed(const Eigen::Isometry3d& X_WL, const RenderRequest& request,
                                     FrameGroundTruth* gt) {
  if (world_ == nullptr) throw std::logic_error("StereoHead::RenderPosed: call PoseWorld first");
  SettleGroundTruth();  // the worker's context is about to get the new draws
  DiscardAhead();
  gt_started_ = false;
  Renderer& r = *renderer_;
  if (!worker_) {
    StereoImages out = RenderAll(r, X_WL, request.right, &auto_exposure_);
    if (request.ground_truth && gt != nullptr) *gt = ComputeGroundTruth(out, r);
    return out;
  }
  struct Join {  // the job uses this frame's locals: never leave before it ends
    Worker* w;
    ~Join() {
      if (w != nullptr) w->WaitQuietly();
    }
  } join{nullptr};
  SensorConfig sensor;
  cv::Mat right;
  // The worker always takes the draws (its context computes the ground truth), and renders
  // the right view when asked, beside the left one.
  StereoImages out =
      RenderLeft(r, X_WL, &auto_exposure_, &sensor,
                 [this, &X_WL, &request, &right, &join](const SensorConfig* effects) {
                   worker_->Start([this, &X_WL, &request, effects, &right] {
                     QueueDraws(*worker_renderer_);
                     if (request.right) right = RenderRight(*worker_renderer_, X_WL, effects);
                   });
                   join.w = worker_.get();
                 });
  join.w = nullptr;
  worker_->Wait();
  out.right_bgr = right;
  if (request.ground_truth && gt != nullptr) *gt = ComputeGroundTruth(out, r);
  return out;
}

void StereoHead::StartGroundTruth(const StereoImages& images, std::optional<AheadFrame> ahead) {
  if (world_ == nullptr)
    throw std::logic_error("StereoHead::StartGroundTruth: call PoseWorld and RenderPosed first");
  SettleGroundTruth();
  DiscardAhead();
  gt_started_ = true;
  if (!worker_) {
    gt_ = ComputeGroundTruth(images, *renderer_);
    return;
  }
  auto done = std::make_shared<std::promise<void>>();
  gt_done_ = done->get_future();
  gt_on_worker_ = true;
  worker_job_ = true;
  if (ahead) {
    ahead_.world = world_;
    ahead_.t_s = ahead->t_s;
    ahead_.X_WL = ahead->X_WL;
    ahead_.right = ahead->right;
    ahead_.auto_exposure = auto_exposure_;  // continued on the worker from this frame's state
  }
  worker_->Start([this, images, done, ahead = std::move(ahead)] {
    try {
      gt_ = ComputeGroundTruth(images, *worker_renderer_);
      done->set_value();
    } catch (...) {
      done->set_exception(std::current_exception());
      return;
    }
    if (!ahead) return;
    try {
      ahead->pose_world();
      PoseWorldHere(*world_, ahead->t_s);
      ahead_.images =
          RenderAll(*worker_renderer_, ahead->X_WL, ahead->right, &ahead_.auto_exposure);
      ahead_.ready = true;
    } catch (...) {
      // Not used: the frame is posed and rendered again in order, where the error shows.
    }
  });
}

void StereoHead::StartAhead(const World& world, AheadFrame ahead) {
  if (!worker_) return;
  SettleGroundTruth();
  DiscardAhead();
  try {
    if (ahead.pose_world) ahead.pose_world();
    PoseWorldHere(world, ahead.t_s);
  } catch (...) {
    return;  // the frame is posed and rendered again in order, where the error shows
  }
  ahead_.world = &world;
  ahead_.t_s = ahead.t_s;
  ahead_.X_WL = ahead.X_WL;
  ahead_.right = ahead.right;
  ahead_.auto_exposure = auto_exposure_;  // the state the first frame in order would start from
  worker_job_ = true;
  worker_->Start([this, X_WL = ahead.X_WL, right = ahead.right] {
    try {
      ahead_.images = RenderAll(*worker_renderer_, X_WL, right, &ahead_.auto_exposure);
      ahead_.ready = true;
      // The ground truth's renders once too (dropped: the frame's own is computed after its
      // Grab), so that the first frame's finds their shaders compiled.
      ComputeGroundTruth(ahead_.images, *worker_renderer_);
    } catch (...) {
      // Not used: the frame is posed and rendered again in order, where the error shows.
    }
  });
  // This thread's context renders the same frame beside it, its images dropped (auto exposure
  // from a copy), so that the first frame it renders in order (a frame ahead in vain) finds its
  // shaders compiled too. Reading the posed world on both threads is what RenderPosed does.
  std::optional<AutoExposure> ae = auto_exposure_;
  try {
    RenderAll(*renderer_, ahead.X_WL, ahead.right, &ae);
  } catch (...) {
    // Shows again when this context renders a frame in order.
  }
}

FrameGroundTruth StereoHead::FinishGroundTruth() {
  if (gt_on_worker_) {
    gt_on_worker_ = false;
    try {
      gt_done_.get();  // the frame ahead, if any, goes on
    } catch (...) {
      gt_started_ = false;
      throw;
    }
  }
  if (!gt_started_)
    throw std::logic_error("StereoHead::FinishGroundTruth: no StartGroundTruth since the render");
  return gt_;
}

namespace {

// One pass over the id image: pixel counts and boxes per object (by id, from 1) and head pixel
// counts per person. A row is taken in runs of one id (the image is mostly long runs), and the
// boxes are kept as column and row extremes (a cv::Rect union per pixel took most of the time).
struct IdCounts {
  std::vector<int> obj_count, head_count;
  std::vector<cv::Rect> obj_box;
};
IdCounts CountIds(const cv::Mat& id_image, int W, int H, std::size_t objects, std::size_t people) {
  IdCounts c;
  c.obj_count.assign(objects + 1, 0);
  c.head_count.assign(people, 0);
  c.obj_box.resize(objects + 1);
  std::vector<int> u0(objects + 1, W), v0(objects + 1, H), u1(objects + 1, -1), v1(objects + 1, -1);
  for (int v = 0; v < H; ++v) {
    const std::int32_t* ids = id_image.ptr<std::int32_t>(v);
    for (int u = 0; u < W;) {
      const std::int32_t raw = ids[u];
      int end = u + 1;
      while (end < W && ids[end] == raw) ++end;
      const auto id = static_cast<std::uint32_t>(raw);
      if (id != 0 && id < kPersonInstanceBase) {
        if (id <= objects) {
          c.obj_count[id] += end - u;
          u0[id] = std::min(u0[id], u);
          u1[id] = std::max(u1[id], end - 1);
          v0[id] = std::min(v0[id], v);
          v1[id] = std::max(v1[id], v);
        }
      } else if (id != 0 && (id - kPersonInstanceBase) % 2 == 1) {
        const std::uint32_t k = (id - kPersonInstanceBase) / 2;
        if (k < people) c.head_count[k] += end - u;
      }
      u = end;
    }
  }
  for (std::size_t id = 1; id <= objects; ++id)
    if (c.obj_count[id] > 0)
      c.obj_box[id] = cv::Rect(u0[id], v0[id], u1[id] - u0[id] + 1, v1[id] - v0[id] + 1);
  return c;
}

// Every object but the props, where it is and how much of it the left camera sees.
void AddObjects(const std::vector<World::Object>& objects, const IdCounts& counts,
                const Eigen::Isometry3d& X_LW, int W, int H, FrameGroundTruth* gt) {
  for (const World::Object& o : objects) {
    if (o.kind == ObjectKind::kProp) continue;
    ObjectGroundTruth og;
    og.id = o.id;
    og.name = o.name;
    og.kind = o.kind;
    og.p_WoO_W_mm = o.X_WO.translation();
    og.p_LoO_L_mm = X_LW * og.p_WoO_W_mm;
    og.pixels_visible = o.visible ? counts.obj_count[o.id] : 0;
    if (og.pixels_visible > 0) {
      const cv::Rect& b = counts.obj_box[o.id];
      og.visible_box_pixels = b;
      og.wholly_in_view = b.x > 0 && b.y > 0 && b.x + b.width < W && b.y + b.height < H;
    }
    gt->objects.push_back(og);
  }
}

// The head as an ellipsoid in L: forward, across (to the character's left), up, and the axes.
struct HeadAxes {
  Eigen::Vector3d f, up, left;
  Eigen::Matrix3d A;
};
HeadAxes HeadAxesInL(const HeadKeypoints& hk, const Eigen::Isometry3d& X_LM) {
  HeadAxes h;
  h.f = X_LM.linear() * hk.face_forward_M;
  h.up = X_LM.linear() * hk.face_up_M;
  h.f.normalize();
  h.up = (h.up - h.up.dot(h.f) * h.f).normalized();
  h.left = h.up.cross(h.f);
  h.A.col(0) = h.f * (hk.head_depth_mm / 2);
  h.A.col(1) = h.left * (hk.head_width_mm / 2);
  h.A.col(2) = h.up * (hk.head_height_mm / 2);
  return h;
}

// Face orientation relative to the line of sight (head -> camera).
void SetFaceAngles(const HeadAxes& h, PersonGroundTruth* pg) {
  const Eigen::Vector3d& f = h.f;
  const Eigen::Vector3d d = (-pg->p_LoH_L_mm).normalized();
  Eigen::Vector3d right = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(d) * d;
  right.normalize();
  const Eigen::Vector3d img_up = d.cross(right);
  pg->face_yaw_deg = std::atan2(f.dot(right), f.dot(d)) * 180.0 / M_PI;
  pg->face_pitch_deg = std::atan2(f.dot(img_up), std::hypot(f.dot(right), f.dot(d))) * 180.0 / M_PI;
}

// Face square in the face plane from the eyes (fallback: from the head's size). False when a
// corner is not in front of the near plane.
bool FaceBox(const CameraModel& cam, const HeadKeypoints& hk, const Eigen::Isometry3d& X_LM,
             const HeadAxes& h, const Eigen::Vector3d& p_LoH_L_mm, double near_mm,
             cv::Rect2d* box) {
  Eigen::Vector3d eyes_L = X_LM * (0.5 * (hk.left_eye_M_mm + hk.right_eye_M_mm));
  double iod = (hk.left_eye_M_mm - hk.right_eye_M_mm).norm();
  if (iod < 1.0) {
    iod = 0.42 * hk.head_width_mm;
    eyes_L = p_LoH_L_mm + h.f * (hk.head_depth_mm / 2) + h.up * (0.05 * hk.head_height_mm);
  }
  const double s = 2.2 * iod;
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  bool ok = true;
  for (double a : {-0.5, 0.5})
    for (double b : {0.4, -0.6}) {
      const Eigen::Vector3d q = eyes_L + h.left * (a * s) + h.up * (b * s);
      if (q.z() <= near_mm) ok = false;
      const Eigen::Vector2d px = cam.Project(q);
      u0 = std::min(u0, px.x()), u1 = std::max(u1, px.x());
      v0 = std::min(v0, px.y()), v1 = std::max(v1, px.y());
    }
  if (ok) *box = cv::Rect2d(u0, v0, u1 - u0, v1 - v0);
  return ok;
}

// A camera covering the head box (scaled down by *scale if the box is large), for counting the
// head's unoccluded pixels.
CameraModel HeadBoxCamera(const CameraModel& cam, const cv::Rect2d& hb, double* scale) {
  const int i0 = PixelIndex(std::floor(hb.x)) - 1, j0 = PixelIndex(std::floor(hb.y)) - 1;
  const int i1 = PixelIndex(std::ceil(hb.x + hb.width)) + 1,
            j1 = PixelIndex(std::ceil(hb.y + hb.height)) + 1;
  *scale = std::min(1.0, 1024.0 / std::max(i1 - i0 + 1, j1 - j0 + 1));
  CameraModel sub = cam;
  sub.width_px = std::max(1, static_cast<int>(std::ceil((i1 - i0 + 1) * *scale)));
  sub.height_px = std::max(1, static_cast<int>(std::ceil((j1 - j0 + 1) * *scale)));
  sub.fx_px = cam.fx_px * *scale;
  sub.fy_px = cam.fy_px * *scale;
  sub.cx_px = (cam.cx_px - i0 + 0.5) * *scale - 0.5;
  sub.cy_px = (cam.cy_px - j0 + 0.5) * *scale - 0.5;
  return sub;
}

}  // namespace

// Ground truth of a rendered frame: pixel counts from the id image, then per person the head's
// ellipsoid, face angles and boxes, and its visible fraction (the head rendered alone).
FrameGroundTruth StereoHead::ComputeGroundTruth(const StereoImages& images, Renderer& renderer) {
  const World& world = *world_;
  const CameraModel& cam = config_.camera;
  const GroundTruthConfig& gc = config_.ground_truth;
  const int W = cam.width_px, H = cam.height_px;
  FrameGroundTruth gt;
  gt.time_s = images.time_s;
  gt.X_WL = images.X_WL;
  const Eigen::Isometry3d X_LW = images.X_WL.inverse();

  const auto& objects = world.Objects();
  const auto& people = world.People();
  const IdCounts counts = CountIds(images.ids, W, H, objects.size(), people.size());
  AddObjects(objects, counts, X_LW, W, H, &gt);

  const double near_mm = config_.renderer.near_mm;
  for (size_t k = 0; k < people.size(); ++k) {
    const World::Person& p = people[k];
    if (!p.state.present) continue;
    const HeadKeypoints& hk = posed_[k].head;
    const Eigen::Isometry3d X_LM = X_LW * p.state.X_WM;
    PersonGroundTruth pg;
    pg.id = p.id;
    pg.body_instance_id = p.body_instance_id;
    pg.head_instance_id = p.head_instance_id;
    pg.intent = p.state.intent;
    pg.p_WoH_W_mm = p.state.X_WM * hk.head_centre_M_mm;
    pg.p_LoH_L_mm = X_LM * hk.head_centre_M_mm;
    pg.head_pixels_visible = counts.head_count[k];

    const HeadAxes axes = HeadAxesInL(hk, X_LM);
    const double r_max = std::max({hk.head_depth_mm, hk.head_width_mm, hk.head_height_mm}) / 2;
    pg.in_front = pg.p_LoH_L_mm.z() - r_max > near_mm && r_max > 0;
    SetFaceAngles(axes, &pg);

    if (pg.in_front && EllipsoidBox(cam, pg.p_LoH_L_mm, axes.A, &pg.head_box_px)) {
      pg.head_box_pixels = PixelsInside(pg.head_box_px, W, H);
      const bool ok = FaceBox(cam, hk, X_LM, axes, pg.p_LoH_L_mm, near_mm, &pg.face_box_px);
      if (ok) pg.face_box_pixels = PixelsInside(pg.face_box_px, W, H);

      // Unoccluded head pixels: the head meshes alone (the count is scaled back).
      double scale = 1.0;
      const CameraModel sub = HeadBoxCamera(cam, pg.head_box_px, &scale);
      const int n = renderer.CountUnoccludedPixels(sub, images.X_WL, p.head_instance_id);
      pg.head_pixels_unoccluded = n / (scale * scale);
      pg.visible_fraction = pg.head_pixels_unoccluded > 0
                                ? std::min(1.0, pg.head_pixels_visible / pg.head_pixels_unoccluded)
                                : 0.0;
      pg.face_visible = ok && pg.visible_fraction >= gc.face_min_visible_fraction &&
                        std::fabs(pg.face_yaw_deg) <= gc.face_max_abs_yaw_deg &&
                        std::fabs(pg.face_pitch_deg) <= gc.face_max_abs_pitch_deg &&
                        InImageFraction(pg.face_box_px, W, H) >= gc.face_min_in_image_fraction &&
                        !pg.face_box_pixels.empty();
    }
    gt.people.push_back(pg);
  }
  return gt;
}

}  // namespace heed::sim
