// Engagement levels from interest and its hysteresis (engagement.h).
#include "heed/tracker/engagement.h"

#include "heed/tracker/control.h"
#include "heed/tracker/head_state.h"

namespace heed {

namespace {
using L = EngagementLevel;
using E = InterestEvidence;
}  // namespace

const char* ToString(EngagementLevel level) {
  switch (level) {
    case L::kUnknown:
      return "UNKNOWN";
    case L::kDisengaged:
      return "DISENGAGED";
    case L::kEngaging:
      return "ENGAGING";
    case L::kEngaged:
      return "ENGAGED";
    case L::kDisengaging:
      return "DISENGAGING";
  }
  return "UNKNOWN";
}

const char* ToString(InterestEvidence evidence) {
  switch (evidence) {
    case E::kAbsent:
      return "absent";
    case E::kNone:
      return "none";
    case E::kNear:
      return "near";
    case E::kHeldByHysteresis:
      return "held_by_hysteresis";
    case E::kHeld:
      return "held";
    case E::kBusy:
      return "busy";
  }
  return "absent";
}

bool IsLegalTransition(EngagementLevel from, EngagementLevel to) {
  if (from == to || to == L::kUnknown) return true;
  switch (from) {
    case L::kUnknown:
      return to == L::kDisengaged;
    case L::kDisengaged:
      return to == L::kEngaging;
    case L::kEngaging:
      return to == L::kEngaged || to == L::kDisengaged;
    case L::kEngaged:
      return to == L::kDisengaging;
    case L::kDisengaging:
      return to == L::kEngaged || to == L::kDisengaged;
  }
  return false;
}

EngagementLevel NextEngagement(EngagementLevel current, InterestEvidence evidence) {
  if (evidence == E::kAbsent) return L::kUnknown;
  if (evidence == E::kBusy) evidence = E::kNone;  // occupied: the level falls as without interest
  const bool held = evidence == E::kHeld || evidence == E::kHeldByHysteresis;
  switch (current) {
    case L::kUnknown:
      return L::kDisengaged;
    case L::kDisengaged:
      return evidence == E::kNone ? L::kDisengaged : L::kEngaging;
    case L::kEngaging:
      if (held) return L::kEngaged;
      return evidence == E::kNone ? L::kDisengaged : L::kEngaging;
    case L::kEngaged:
      return evidence == E::kHeld ? L::kEngaged : L::kDisengaging;
    case L::kDisengaging:
      if (evidence == E::kHeld) return L::kEngaged;
      return evidence == E::kHeldByHysteresis ? L::kDisengaging : L::kDisengaged;
  }
  return L::kUnknown;
}

InterestEvidence EvidenceFor(const HeadReport& head, std::optional<int> interested_id,
                             const TrackerParams& params) {
  // The criterion reads V-hat (and its fit), f-hat and the age (interest_evidence); a report
  // carries them.
  HeadState state;
  state.id = head.id;
  state.age_s = head.age_s;
  state.V_hat_mm_s.value = head.v_hat_L_mm_s;
  state.V_hat_mm_s.initialised = true;
  state.V_fit_mm_s = head.v_fit_L_mm_s;
  state.V_fit_front_mm_s = head.v_fit_front_L_mm_s;
  state.f_hat.value = head.f_hat;
  state.f_hat.initialised = true;
  const bool strict = MeetsInterest(state, params, /*relaxed=*/false);
  const bool relaxed = MeetsInterest(state, params, /*relaxed=*/true);
  if (interested_id && *interested_id == head.id) return strict ? E::kHeld : E::kHeldByHysteresis;
  if (head.busy) return E::kBusy;
  return relaxed ? E::kNear : E::kNone;
}

std::vector<PersonEngagement> EngagementTracker::Update(const TrackerOutput& output) {
  std::map<int, InterestEvidence> evidence;
  for (const HeadReport& h : output.heads) {
    evidence[h.id] = EvidenceFor(h, output.interested_id, params_);
  }
  for (const auto& [id, level] : levels_) evidence.emplace(id, E::kAbsent);

  std::vector<PersonEngagement> result;
  for (const auto& [id, e] : evidence) {  // std::map: sorted by id
    const auto known = levels_.find(id);
    const L before = known == levels_.end() ? L::kUnknown : known->second;
    const L after = NextEngagement(before, e);
    result.push_back({id, after, after != before, e == E::kBusy});
    if (e == E::kAbsent) {
      levels_.erase(id);
    } else {
      levels_[id] = after;
    }
  }
  return result;
}

}  // namespace heed
