#pragma once
// TrackerParams fields by name, for overrides in scenario files (`tracker:`) and `--set`.

#include <map>
#include <string>
#include <vector>

#include "heed/tracker/params.h"

namespace heed::cli {

/// The names of the numeric TrackerParams fields that can be overridden.
std::vector<std::string> TrackerParamNames();

/// Sets each named field; throws std::invalid_argument naming `where`, the field and what was
/// expected for an unknown name or a value that TrackerParams::Validate rejects.
void ApplyTrackerOverrides(const std::map<std::string, double>& overrides, const std::string& where,
                           TrackerParams* params);

}  // namespace heed::cli
