#include "heed/io/session.h"

#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "heed/io/json.h"

namespace heed::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "heed-session";
constexpr int kVersion = 1;

std::string FrameName(const char* folder, std::int64_t index) {
  std::ostringstream os;
  os << folder << "/" << std::setw(6) << std::setfill('0') << index << ".png";
  return os.str();
}

void WritePng(const fs::path& path, const cv::Mat& image) {
  if (!cv::imwrite(path.string(), image)) {
    throw std::runtime_error(path.string() + ": cannot write image");
  }
}

nlohmann::json ReadJsonFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path.string() + ": not valid JSON: " + e.what());
  }
}

}  // namespace

SessionWriter::SessionWriter(const std::string& dir, const SessionInfo& info) : dir_(dir) {
  const fs::path root(dir);
  if (fs::exists(root / "session.json")) {
    throw std::runtime_error(dir + ": already holds a session; choose an empty folder");
  }
  std::error_code ec;
  for (const char* sub : {"left", "right", "disparity"}) fs::create_directories(root / sub, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create folder: " + ec.message());
  const nlohmann::json header = {{"format", kFormat},
                                 {"version", kVersion},
                                 {"camera", ToJson(info.camera)},
                                 {"rig", ToJson(info.rig)},
                                 {"source", info.source}};
  std::ofstream out(root / "session.json");
  out << header.dump(2) << "\n";
  if (!out) throw std::runtime_error(dir + "/session.json: cannot write");
  index_.open(root / "frames.jsonl");
  if (!index_) throw std::runtime_error(dir + "/frames.jsonl: cannot write");
}

void SessionWriter::Append(const StereoFrame& frame, const nlohmann::json* ground_truth) {
  const fs::path root(dir_);
  const std::int64_t i = frames_written_;
  nlohmann::json line = {{"index", i},
                         {"t_s", frame.timestamp_s},
                         {"pan_rad", frame.pantilt.pan_rad},
                         {"tilt_rad", frame.pantilt.tilt_rad},
                         {"moving", frame.pantilt.moving}};
  line["left"] = FrameName("left", i);
  WritePng(root / line["left"].get<std::string>(), frame.left_bgr);
  if (!frame.right_bgr.empty()) {
    line["right"] = FrameName("right", i);
    WritePng(root / line["right"].get<std::string>(), frame.right_bgr);
  }
  if (!frame.disparity_px16.empty()) {
    // 16-bit PNG holds unsigned values; invalid (<= 0) disparities are stored as 0.
    cv::Mat stored;
    cv::max(frame.disparity_px16, 0, stored);
    stored.convertTo(stored, CV_16U);
    line["disparity"] = FrameName("disparity", i);
    WritePng(root / line["disparity"].get<std::string>(), stored);
  }
  if (frame.known_faces) {
    nlohmann::json faces = nlohmann::json::array();
    for (const KnownFace& f : *frame.known_faces) {
      faces.push_back({f.box_px.x, f.box_px.y, f.box_px.width, f.box_px.height});
    }
    line["known_faces"] = faces;
  }
  index_ << line.dump() << "\n" << std::flush;
  if (!index_) throw std::runtime_error(dir_ + "/frames.jsonl: cannot write");
  if (ground_truth != nullptr) {
    if (!ground_truth_.is_open()) ground_truth_.open(root / "ground_truth.jsonl");
    ground_truth_ << ground_truth->dump() << "\n" << std::flush;
  }
  ++frames_written_;
}

SessionReader::SessionReader(const std::string& dir) : dir_(dir) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw std::runtime_error(dir + ": no such session folder");
  const fs::path header_path = root / "session.json";
  if (!fs::exists(header_path)) {
    throw std::runtime_error(dir + ": not a session folder (no session.json)");
  }
  const nlohmann::json header = ReadJsonFile(header_path);
  const std::string where = header_path.string();
  if (Optional<std::string>(header, "format", "", where) != kFormat) {
    throw std::runtime_error(where + ": format is not \"" + std::string(kFormat) + "\"");
  }
  if (Require<int>(header, "version", where) != kVersion) {
    throw std::runtime_error(where + ": unsupported version " + header["version"].dump() +
                             " (this heed reads version " + std::to_string(kVersion) + ")");
  }
  if (!header.contains("camera")) throw std::runtime_error(where + ": missing key 'camera'");
  info_.camera = CameraModelFromJson(header["camera"], where + ": camera");
  if (header.contains("rig")) info_.rig = RigGeometryFromJson(header["rig"], where + ": rig");
  info_.source = Optional<std::string>(header, "source", "", where);

  const fs::path index_path = root / "frames.jsonl";
  std::ifstream index(index_path);
  if (!index) throw std::runtime_error(index_path.string() + ": cannot open");
  std::string text;
  int line_no = 0;
  double last_t = -std::numeric_limits<double>::infinity();
  while (std::getline(index, text)) {
    ++line_no;
    if (text.empty()) continue;
    const std::string at = index_path.string() + ":" + std::to_string(line_no);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      throw std::runtime_error(at + ": not valid JSON: " + e.what());
    }
    Entry e;
    e.t_s = Require<double>(j, "t_s", at);
    if (!(e.t_s > last_t)) {
      throw std::runtime_error(at + ": t_s " + std::to_string(e.t_s) +
                               " is not after the previous frame's " + std::to_string(last_t));
    }
    last_t = e.t_s;
    e.left = Require<std::string>(j, "left", at);
    e.right = Optional<std::string>(j, "right", "", at);
    e.disparity = Optional<std::string>(j, "disparity", "", at);
    if (e.right.empty() && e.disparity.empty()) {
      throw std::runtime_error(at + ": a frame needs 'right' or 'disparity'");
    }
    for (const std::string* file : {&e.left, &e.right, &e.disparity}) {
      if (!file->empty() && !fs::exists(root / *file)) {
        throw std::runtime_error(at + ": missing frame file " + (root / *file).string());
      }
    }
    e.pantilt.pan_rad = Optional<double>(j, "pan_rad", 0.0, at);
    e.pantilt.tilt_rad = Optional<double>(j, "tilt_rad", 0.0, at);
    e.pantilt.moving = Optional<bool>(j, "moving", false, at);
    if (j.contains("known_faces")) {
      std::vector<KnownFace> faces;
      for (const auto& f : j["known_faces"]) {
        if (!f.is_array() || f.size() != 4) {
          throw std::runtime_error(at + ": known_faces: expected [x, y, w, h] boxes");
        }
        faces.push_back(
            {cv::Rect(f[0].get<int>(), f[1].get<int>(), f[2].get<int>(), f[3].get<int>())});
      }
      e.known_faces = std::move(faces);
    }
    entries_.push_back(std::move(e));
  }
  if (entries_.empty()) throw std::runtime_error(index_path.string() + ": holds no frames");

  const fs::path gt_path = root / "ground_truth.jsonl";
  if (fs::exists(gt_path)) {
    std::ifstream gt(gt_path);
    int gt_line = 0;
    while (std::getline(gt, text)) {
      ++gt_line;
      if (text.empty()) continue;
      try {
        ground_truth_.push_back(nlohmann::json::parse(text));
      } catch (const nlohmann::json::parse_error& e) {
        throw std::runtime_error(gt_path.string() + ":" + std::to_string(gt_line) +
                                 ": not valid JSON: " + e.what());
      }
    }
    if (ground_truth_.size() != entries_.size()) {
      throw std::runtime_error(gt_path.string() + ": has " + std::to_string(ground_truth_.size()) +
                               " lines for " + std::to_string(entries_.size()) + " frames");
    }
  }
}

bool SessionReader::Grab(StereoFrame* frame) {
  if (next_ >= entries_.size()) return false;
  const Entry& e = entries_[next_];
  const fs::path root(dir_);
  auto load = [&](const std::string& name, int flags) {
    cv::Mat m = cv::imread((root / name).string(), flags);
    if (m.empty()) throw std::runtime_error((root / name).string() + ": cannot read image");
    return m;
  };
  *frame = StereoFrame{};
  frame->timestamp_s = e.t_s;
  frame->camera = info_.camera;
  frame->pantilt = e.pantilt;
  frame->known_faces = e.known_faces;
  frame->left_bgr = load(e.left, cv::IMREAD_COLOR);
  if (!e.right.empty()) frame->right_bgr = load(e.right, cv::IMREAD_COLOR);
  if (!e.disparity.empty()) {
    cv::Mat stored = load(e.disparity, cv::IMREAD_UNCHANGED);
    if (stored.type() != CV_16U) {
      throw std::runtime_error((root / e.disparity).string() + ": expected a 16-bit PNG");
    }
    stored.convertTo(frame->disparity_px16, CV_16S);
  }
  ++next_;
  return true;
}

const nlohmann::json* SessionReader::LastGroundTruth() const {
  if (ground_truth_.empty() || next_ == 0) return nullptr;
  return &ground_truth_[next_ - 1];
}

}  // namespace heed::io
