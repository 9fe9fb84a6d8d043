#pragma once
// Reading `outputs.jsonl` back (the inverse of ToJson(const TrackerOutput&), json.h), for tools
// that work on a finished run, such as `heed export-mcap`. Clocks that were +infinity ("never",
// written as null by JSON) read back as +infinity.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "heed/tracker/output.h"

namespace heed::io {

/// One line; `where` names the file and line in errors ("DIR/outputs.jsonl:12").
TrackerOutput TrackerOutputFromJson(const nlohmann::json& j, const std::string& where);

/// Every line of an outputs.jsonl file. Throws std::runtime_error naming the file when it cannot
/// be read, std::invalid_argument naming the file, line and key for a malformed line.
std::vector<TrackerOutput> ReadTrackerOutputs(const std::string& path);

}  // namespace heed::io
