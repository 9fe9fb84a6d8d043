#include "heed/app/mcap_output.h"

#include <filesystem>

namespace heed::app {

std::unique_ptr<mcap::McapSink> MaybeMcapSink(const std::string& path, const CameraModel& camera,
                                              const RigGeometry& rig, const Eigen::Isometry3d& X_WP,
                                              const TrackerParams& params,
                                              std::map<std::string, std::string> metadata) {
  if (path.empty()) return nullptr;
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  mcap::RunInfo info;
  info.camera = camera;
  info.rig = rig;
  info.X_WP = X_WP;
  info.params = params;
  info.metadata = std::move(metadata);
  return std::make_unique<mcap::McapSink>(path, info);
}

std::string McapPathForSeed(const std::string& path, std::uint64_t seed) {
  if (path.empty()) return path;
  std::filesystem::path p(path);
  const std::string ext = p.has_extension() ? p.extension().string() : ".mcap";
  p.replace_filename(p.stem().string() + "_seed_" + std::to_string(seed) + ext);
  return p.string();
}

}  // namespace heed::app
