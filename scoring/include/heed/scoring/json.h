#pragma once
// nlohmann::json conversions of every scoring result, for metrics.json. Found by argument-
// dependent lookup: `nlohmann::json j = result;`. Empty optionals become null.

#include <nlohmann/json_fwd.hpp>

#include "heed/scoring/centring.h"
#include "heed/scoring/clear.h"
#include "heed/scoring/hota.h"
#include "heed/scoring/identity.h"
#include "heed/scoring/interest.h"
#include "heed/scoring/report.h"
#include "heed/scoring/sequence.h"
#include "heed/scoring/tracking.h"

namespace heed::scoring {

void to_json(nlohmann::json& j, const Box2d& v);
void to_json(nlohmann::json& j, const Match& v);
void to_json(nlohmann::json& j, const ClearPerGt& v);
void to_json(nlohmann::json& j, const ClearResult& v);
void to_json(nlohmann::json& j, const IdentityPerGt& v);
void to_json(nlohmann::json& j, const IdentityResult& v);
void to_json(nlohmann::json& j, const HotaResult& v);
void to_json(nlohmann::json& j, const TrackingMetrics& v);
void to_json(nlohmann::json& j, const IntentInterval& v);
void to_json(nlohmann::json& j, const InterestPerPerson& v);
void to_json(nlohmann::json& j, const InterestMetrics& v);
void to_json(nlohmann::json& j, const CentringPerPerson& v);
void to_json(nlohmann::json& j, const CentringMetrics& v);
void to_json(nlohmann::json& j, const Expectation& v);

}  // namespace heed::scoring
