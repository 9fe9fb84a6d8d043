// MEGA-DCS over libdc1394. UNTESTED WITHOUT A CAMERA: the calls below are kept thin; the
// processing they feed (deinterlace, Bayer, SVS, rectification) is tested on synthetic data.
#include "heed/hardware/megadcs_camera.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <dc1394/dc1394.h>
#include <poll.h>
#include <opencv2/imgproc.hpp>

#include "heed/hardware/stereo_calibration.h"
#include "heed/hardware/stereo_raw.h"
#include "heed/hardware/svs_params.h"

namespace heed::hw {

namespace {

constexpr uint64_t kSvsParamsOffset = 0xF0800;  // Videre local base 0xF0000 + calib 0x800
constexpr int kSvsParamsBytes = 4096;
constexpr uint64_t kVidereColorRegister = 0x50C;  // bit 31: colour head (as OpenCV reads it)

struct Dc1394Context {
  dc1394_t* d = nullptr;
  Dc1394Context() {
    d = dc1394_new();
    if (d == nullptr)
      throw std::runtime_error(
          "megadcs: libdc1394 cannot start (no IEEE 1394 support: is the firewire-ohci module "
          "loaded and /dev/fw* readable?)");
  }
  ~Dc1394Context() {
    if (d != nullptr) dc1394_free(d);
  }
  Dc1394Context(const Dc1394Context&) = delete;
  Dc1394Context& operator=(const Dc1394Context&) = delete;
};

std::string Guid(uint64_t guid) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, guid);
  return buf;
}

void Check(dc1394error_t err, const std::string& device, const char* what) {
  if (err != DC1394_SUCCESS)
    throw std::runtime_error(device + ": " + what + " failed: " + dc1394_error_get_string(err));
}

}  // namespace

std::string MegaDcsDeviceString(uint64_t guid) { return "megadcs:" + Guid(guid); }

std::vector<Dc1394CameraInfo> EnumerateDc1394Cameras() {
  Dc1394Context ctx;
  dc1394camera_list_t* list = nullptr;
  if (dc1394_camera_enumerate(ctx.d, &list) != DC1394_SUCCESS || list == nullptr)
    throw std::runtime_error("megadcs: IEEE 1394 bus enumeration failed");
  std::vector<Dc1394CameraInfo> out;
  for (uint32_t i = 0; i < list->num; ++i) {
    Dc1394CameraInfo info;
    info.guid = list->ids[i].guid;
    info.unit = list->ids[i].unit;
    if (dc1394camera_t* cam = dc1394_camera_new_unit(ctx.d, info.guid, info.unit)) {
      info.vendor = cam->vendor ? cam->vendor : "";
      info.model = cam->model ? cam->model : "";
      dc1394_camera_free(cam);
    }
    out.push_back(info);
  }
  dc1394_camera_free_list(list);
  return out;
}

int PickStereoVideoMode(const std::vector<VideoModeInfo>& modes, int width_px, int height_px,
                        const std::string& device) {
  std::string offered;
  for (const VideoModeInfo& m : modes) {
    if (!m.yuv422) continue;
    if (m.width_px == width_px && m.height_px == height_px) return m.id;
    offered += (offered.empty() ? "" : ", ") + std::to_string(m.width_px) + "x" +
               std::to_string(m.height_px);
  }
  throw std::runtime_error(device + ": no YUV422 (stereo) video mode of " +
                           std::to_string(width_px) + "x" + std::to_string(height_px) +
                           "; the camera offers " + (offered.empty() ? "none" : offered));
}

int PickFramerate(const std::vector<std::pair<int, double>>& rates, double hz,
                  const std::string& device) {
  if (rates.empty()) throw std::runtime_error(device + ": the mode offers no frame rate");
  int best = rates.front().first;
  double best_diff = std::abs(rates.front().second - hz);
  for (const auto& [id, rate] : rates) {
    if (std::abs(rate - hz) < best_diff) {
      best = id;
      best_diff = std::abs(rate - hz);
    }
  }
  return best;
}

struct MegaDcsCamera::Impl {
  std::unique_ptr<Dc1394Context> ctx;
  dc1394camera_t* camera = nullptr;
  bool capturing = false;
  std::string name;
  StereoCameraOptions options;
  bool color = true;
  std::unique_ptr<StereoRectifier> rectifier;  ///< null when options.rectify is false
  CameraModel raw_model;                       ///< placeholder for raw pairs
  double last_timestamp_s = -1.0;

  ~Impl() {
    if (camera != nullptr) {
      if (capturing) {
        dc1394_video_set_transmission(camera, DC1394_OFF);
        dc1394_capture_stop(camera);
      }
      dc1394_camera_free(camera);
    }
  }

  std::string ReadSvsText() {
    std::vector<uint32_t> quadlets;
    for (int pos = 0; pos < kSvsParamsBytes; pos += 4) {
      uint32_t q = 0;
      Check(dc1394_get_control_register(camera, kSvsParamsOffset + pos, &q), name,
            "reading the SVS parameters (register 0xF0800)");
      if (q == 0 || q == 0xFFFFFFFFu) break;
      quadlets.push_back(q);
    }
    return SvsTextFromQuadlets(quadlets);
  }

  void SetFeature(dc1394feature_t feature, int value, const char* what) {
    uint32_t lo = 0, hi = 0;
    Check(dc1394_feature_get_boundaries(camera, feature, &lo, &hi), name, what);
    if (value < static_cast<int>(lo) || value > static_cast<int>(hi))
      throw std::invalid_argument(name + ": " + what + " " + std::to_string(value) +
                                  " is outside the camera's range " + std::to_string(lo) + ".." +
                                  std::to_string(hi));
    Check(dc1394_feature_set_mode(camera, feature, DC1394_FEATURE_MODE_MANUAL), name, what);
    Check(dc1394_feature_set_value(camera, feature, static_cast<uint32_t>(value)), name, what);
  }
};

namespace {

// Video mode and frame rate: the stereo pair travels as YUV422 of the per-image size.
void SetVideoModeAndRate(dc1394camera_t* cam, const StereoCameraOptions& options,
                         const std::string& name) {
  dc1394video_modes_t modes;
  Check(dc1394_video_get_supported_modes(cam, &modes), name, "listing video modes");
  std::vector<VideoModeInfo> infos;
  for (uint32_t i = 0; i < modes.num; ++i) {
    const dc1394video_mode_t m = modes.modes[i];
    if (dc1394_is_video_mode_scalable(m)) continue;
    VideoModeInfo info;
    info.id = static_cast<int>(m);
    uint32_t w = 0, h = 0;
    dc1394color_coding_t coding{};
    if (dc1394_get_image_size_from_video_mode(cam, m, &w, &h) != DC1394_SUCCESS) continue;
    if (dc1394_get_color_coding_from_video_mode(cam, m, &coding) != DC1394_SUCCESS) continue;
    info.width_px = static_cast<int>(w);
    info.height_px = static_cast<int>(h);
    info.yuv422 = coding == DC1394_COLOR_CODING_YUV422;
    infos.push_back(info);
  }
  const auto mode = static_cast<dc1394video_mode_t>(
      PickStereoVideoMode(infos, options.width_px, options.height_px, name));
  Check(dc1394_video_set_iso_speed(cam, DC1394_ISO_SPEED_400), name, "setting ISO speed 400");
  Check(dc1394_video_set_mode(cam, mode), name, "setting the video mode");
  dc1394framerates_t rates;
  Check(dc1394_video_get_supported_framerates(cam, mode, &rates), name, "listing frame rates");
  std::vector<std::pair<int, double>> rate_list;
  for (uint32_t i = 0; i < rates.num; ++i) {
    float hz = 0;
    if (dc1394_framerate_as_float(rates.framerates[i], &hz) == DC1394_SUCCESS)
      rate_list.emplace_back(static_cast<int>(rates.framerates[i]), hz);
  }
  Check(dc1394_video_set_framerate(cam, static_cast<dc1394framerate_t>(
                                            PickFramerate(rate_list, options.framerate_hz, name))),
        name, "setting the frame rate");
}

}  // namespace

MegaDcsCamera::MegaDcsCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MegaDcsCamera::~MegaDcsCamera() = default;

std::unique_ptr<MegaDcsCamera> MegaDcsCamera::Open(uint64_t guid,
                                                   const StereoCameraOptions& options) {
  options.Validate();
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->ctx = std::make_unique<Dc1394Context>();

  // Find the camera.
  dc1394camera_list_t* list = nullptr;
  if (dc1394_camera_enumerate(impl->ctx->d, &list) != DC1394_SUCCESS || list == nullptr)
    throw std::runtime_error("megadcs: IEEE 1394 bus enumeration failed");
  const uint32_t count = list->num;
  int unit = -1;
  uint64_t chosen = 0;
  for (uint32_t i = 0; i < count && unit < 0; ++i) {
    if (guid == 0 || list->ids[i].guid == guid) {
      chosen = list->ids[i].guid;
      unit = list->ids[i].unit;
    }
  }
  dc1394_camera_free_list(list);
  if (count == 0)
    throw std::runtime_error(
        "megadcs: no IEEE 1394 camera found (libdc1394 sees 0 cameras; is the MEGA-DCS plugged "
        "in and powered? `heed devices` lists what is connected)");
  if (unit < 0)
    throw std::runtime_error("megadcs: no camera with GUID " + Guid(guid) + " (" +
                             std::to_string(count) +
                             " other camera(s) connected; `heed devices` lists them)");
  impl->name = MegaDcsDeviceString(chosen);
  impl->camera = dc1394_camera_new_unit(impl->ctx->d, chosen, unit);
  if (impl->camera == nullptr) throw std::runtime_error(impl->name + ": cannot open the camera");
  dc1394camera_t* cam = impl->camera;
  const std::string& name = impl->name;

  SetVideoModeAndRate(cam, options, name);

  // Colour or monochrome head.
  switch (options.megadcs.color) {
    case ColorMode::kColor:
      impl->color = true;
      break;
    case ColorMode::kMono:
      impl->color = false;
      break;
    case ColorMode::kAuto: {
      uint32_t v = 0;
      Check(dc1394_get_control_register(cam, kVidereColorRegister, &v), name,
            "reading the colour flag (register 0x50C)");
      impl->color = (v & 0x80000000u) != 0;
      break;
    }
  }

  // Exposure and gain: one value drives both imagers.
  if (options.megadcs.exposure >= 0)
    impl->SetFeature(DC1394_FEATURE_EXPOSURE, options.megadcs.exposure, "exposure");
  if (options.megadcs.gain >= 0)
    impl->SetFeature(DC1394_FEATURE_GAIN, options.megadcs.gain, "gain");

  // Calibration: a file, or the SVS text stored in the camera (none for raw pairs).
  StereoCalibration cal;
  if (!options.rectify) {
    impl->raw_model.width_px = options.width_px;
    impl->raw_model.height_px = options.height_px;
    impl->raw_model.cx_px = (options.width_px - 1) / 2.0;
    impl->raw_model.cy_px = (options.height_px - 1) / 2.0;
    impl->raw_model.rectified = false;
  } else if (!options.calibration_path.empty()) {
    cal = CalibrationFromSvs(LoadSvsParamsFile(options.calibration_path), options.calibration_path);
  } else {
    const std::string source = "camera " + name + " (SVS parameters at register 0xF0800)";
    const std::string text = impl->ReadSvsText();
    if (text.empty())
      throw std::runtime_error(source +
                               ": empty; give an SVS .ini file with the calibration option");
    cal = CalibrationFromSvs(ParseSvsParams(text, source), source);
  }
  if (options.rectify)
    impl->rectifier =
        std::make_unique<StereoRectifier>(cal, cv::Size(options.width_px, options.height_px));

  // Capture ring.
  Check(dc1394_capture_setup(cam, static_cast<uint32_t>(options.megadcs.dma_buffers),
                             DC1394_CAPTURE_FLAGS_DEFAULT),
        name, "setting up capture (DMA ring)");
  impl->capturing = true;
  Check(dc1394_video_set_transmission(cam, DC1394_ON), name, "starting transmission");
  return std::unique_ptr<MegaDcsCamera>(new MegaDcsCamera(std::move(impl)));
}

bool MegaDcsCamera::Grab(StereoFrame* frame) {
  Impl& m = *impl_;
  const int fd = dc1394_capture_get_fileno(m.camera);
  pollfd p{fd, POLLIN, 0};
  const int r = poll(&p, 1, m.options.megadcs.grab_timeout_ms);
  if (r == 0)
    throw std::runtime_error(m.name + ": no frame within " +
                             std::to_string(m.options.megadcs.grab_timeout_ms) +
                             " ms (camera unplugged or stopped?)");
  if (r < 0 || (p.revents & (POLLERR | POLLHUP | POLLNVAL)))
    throw std::runtime_error(m.name + ": capture failed (camera disconnected?)");
  dc1394video_frame_t* f = nullptr;
  if (dc1394_capture_dequeue(m.camera, DC1394_CAPTURE_POLICY_POLL, &f) != DC1394_SUCCESS ||
      f == nullptr)
    throw std::runtime_error(m.name + ": capture failed (camera disconnected?)");
  // Newest frame of the ring.
  while (m.options.megadcs.drop_stale_frames && f->frames_behind > 0) {
    dc1394_capture_enqueue(m.camera, f);
    f = nullptr;
    if (dc1394_capture_dequeue(m.camera, DC1394_CAPTURE_POLICY_POLL, &f) != DC1394_SUCCESS ||
        f == nullptr)
      throw std::runtime_error(m.name + ": capture failed (camera disconnected?)");
  }
  const int w = m.options.width_px, h = m.options.height_px;
  cv::Mat left_raw, right_raw;
  try {
    if (static_cast<int>(f->size[0]) != w || static_cast<int>(f->size[1]) != h)
      throw std::runtime_error(m.name + ": frame is " + std::to_string(f->size[0]) + "x" +
                               std::to_string(f->size[1]) + ", expected " + std::to_string(w) +
                               "x" + std::to_string(h));
    const int stride = f->stride > 0 ? static_cast<int>(f->stride) : 2 * w;
    DeinterlaceStereo(f->image, w, h, stride, m.options.megadcs.byte_order, &left_raw, &right_raw);
  } catch (...) {
    dc1394_capture_enqueue(m.camera, f);
    throw;
  }
  const double stamp_s = static_cast<double>(f->timestamp) * 1e-6;
  dc1394_capture_enqueue(m.camera, f);

  cv::Mat left_bgr, right_bgr;
  if (m.color) {
    left_bgr =
        DecodeBayerToBgr(left_raw, m.options.megadcs.bayer_tile, m.options.megadcs.bayer_method);
    right_bgr =
        DecodeBayerToBgr(right_raw, m.options.megadcs.bayer_tile, m.options.megadcs.bayer_method);
  } else {
    cv::cvtColor(left_raw, left_bgr, cv::COLOR_GRAY2BGR);
    cv::cvtColor(right_raw, right_bgr, cv::COLOR_GRAY2BGR);
  }
  *frame = StereoFrame{};
  if (m.rectifier) {
    m.rectifier->Rectify(left_bgr, right_bgr, &frame->left_bgr, &frame->right_bgr);
  } else {
    frame->left_bgr = left_bgr;
    frame->right_bgr = right_bgr;
  }
  // Strictly increasing along the stream, as StereoFrame requires.
  frame->timestamp_s = stamp_s > m.last_timestamp_s ? stamp_s : m.last_timestamp_s + 1e-6;
  m.last_timestamp_s = frame->timestamp_s;
  frame->camera = m.rectifier ? m.rectifier->Model() : m.raw_model;
  // disparity_px16 stays empty: the tracker's own matcher runs, as on the simulator path.
  return true;
}

CameraModel MegaDcsCamera::Model() const {
  return impl_->rectifier ? impl_->rectifier->Model() : impl_->raw_model;
}
std::string MegaDcsCamera::Describe() const { return impl_->name; }

void MegaDcsCamera::SetExposure(int value) {
  impl_->SetFeature(DC1394_FEATURE_EXPOSURE, value, "exposure");
}
void MegaDcsCamera::SetGain(int value) { impl_->SetFeature(DC1394_FEATURE_GAIN, value, "gain"); }

}  // namespace heed::hw
