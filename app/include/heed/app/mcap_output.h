#pragma once
// `--mcap FILE` on run, replay and live: the run written as an MCAP file while it happens
// (mcap/README.md), through the loop's MCAP sink.

#include <map>
#include <memory>
#include <string>

#include "heed/mcap/mcap_sink.h"

namespace heed::app {

/// The sink for `path`, or null when `path` is empty (no --mcap). `metadata` goes into the
/// file's "heed" metadata record beside the camera and rig.
std::unique_ptr<mcap::McapSink> MaybeMcapSink(const std::string& path, const CameraModel& camera,
                                              const RigGeometry& rig, const Eigen::Isometry3d& X_WP,
                                              const TrackerParams& params,
                                              std::map<std::string, std::string> metadata);

/// With several seeds, one file per seed: "run.mcap" becomes "run_seed_3.mcap".
std::string McapPathForSeed(const std::string& path, std::uint64_t seed);

}  // namespace heed::app
