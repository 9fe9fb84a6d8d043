#pragma once
// Every TrackerParams field by name, in one list (params_fields.cc): Validate checks each field's
// range from it, scenario files and the command line set fields through it (ApplyTrackerOverrides),
// and the parameters written beside a run's outputs come from it (TrackerParamsToStrings).

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "heed/tracker/params.h"

namespace heed {

/// How a numeric field is checked by TrackerParams::Validate.
enum class FieldCheck {
  kNone,         ///< checked in code (odd sizes, fields that depend on others)
  kPositive,     ///< finite and > 0
  kNonNegative,  ///< finite and >= 0
  kRate,         ///< 0 < v <= 1
  kRange,        ///< lo <= v <= hi
};

struct TrackerParamField {
  const char* name;
  std::variant<double TrackerParams::*, int TrackerParams::*, bool TrackerParams::*,
               std::string TrackerParams::*, TrackerProfile TrackerParams::*>
      member;
  FieldCheck check = FieldCheck::kNone;
  double lo = 0.0, hi = 0.0;
  /// "double", "int", "bool", "string" or "enum".
  const char* Kind() const;
};

/// The field list: every member of TrackerParams, in declaration order.
const std::vector<TrackerParamField>& TrackerParamFields();

const char* ToString(TrackerProfile profile);
/// "seed" or "heed"; nullopt otherwise.
std::optional<TrackerProfile> ParseTrackerProfile(const std::string& text);

/// One `key: value` of a scenario's `tracker:` mapping (or the command line), as text.
struct TrackerParamOverride {
  std::string name;
  std::string value;
  std::string where;  ///< "file:line:column" for messages
};

/// Sets one field from text ("true"/"false" for booleans, "seed"/"heed" for the profile).
/// Throws std::invalid_argument "WHERE: tracker.NAME: ..." naming what was expected.
void SetTrackerParam(const TrackerParamOverride& o, TrackerParams* params);

/// The parameters a run uses: the profile (`profile`, else the overrides' `profile` key, else
/// heed) applied first, then every other override in order, then Validate. Errors name the
/// override's file, line and key.
TrackerParams MakeTrackerParams(const std::vector<TrackerParamOverride>& overrides,
                                std::optional<TrackerProfile> profile = std::nullopt);

/// Every field as (name, value text), in the field list's order.
std::vector<std::pair<std::string, std::string>> TrackerParamsToStrings(const TrackerParams& p);

}  // namespace heed
