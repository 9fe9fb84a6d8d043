#pragma once
// Engagement per person in the ROS4HRI vocabulary (hri_msgs/EngagementLevel), derived from the
// tracker's interest status and its hysteresis (seed 2.2.4, control.h). A pure state machine:
// no clock, no globals; one call per person per tracker step.
//
// Evidence of one head in one step (EvidenceFor):
//   kAbsent           the head state does not exist (never created, or removed)
//   kNone             it exists and fails even the relaxed interest criterion
//   kNear             it does not hold the interest status but meets the relaxed criterion: it is
//                     inside the hysteresis band, or meets the strict one while another head holds
//   kHeldByHysteresis it holds the status, kept only by the relaxed criterion
//   kHeld             it holds the status and meets the strict criterion
//   kBusy             it does not hold the status and its person is busy (heed's busy_motion:
//                     hands at work below the head, a glass before the face): there, attending
//                     something else; the level falls as on kNone, and the person is reported busy
//
// Legal transitions (IsLegalTransition; staying is always legal):
//   any -> UNKNOWN                 the head is lost
//   UNKNOWN -> DISENGAGED          a head appears
//   DISENGAGED -> ENGAGING
//   ENGAGING -> ENGAGED | DISENGAGED
//   ENGAGED -> DISENGAGING
//   DISENGAGING -> ENGAGED | DISENGAGED
// NextEngagement moves one legal step per call toward what the evidence says:
//   DISENGAGED  -> ENGAGING     on kNear, kHeld or kHeldByHysteresis
//   ENGAGING    -> ENGAGED      on kHeld or kHeldByHysteresis; -> DISENGAGED on kNone or kBusy
//   ENGAGED     -> DISENGAGING  on anything but kHeld (the status hangs on hysteresis, or is gone)
//   DISENGAGING -> ENGAGED      on kHeld; -> DISENGAGED on kNone, kNear or kBusy; stays on
//                               kHeldByHysteresis
//   any         -> UNKNOWN      on kAbsent; UNKNOWN -> DISENGAGED on any other evidence

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "heed/tracker/output.h"
#include "heed/tracker/params.h"

namespace heed {

/// ROS4HRI's engagement levels, with hri_msgs/EngagementLevel's numeric values.
enum class EngagementLevel : std::uint8_t {
  kUnknown = 0,
  kDisengaged = 1,
  kEngaging = 2,
  kEngaged = 3,
  kDisengaging = 4,
};
inline constexpr int kEngagementLevelCount = 5;
/// "UNKNOWN", "DISENGAGED", "ENGAGING", "ENGAGED", "DISENGAGING".
const char* ToString(EngagementLevel level);

enum class InterestEvidence : std::uint8_t {
  kAbsent,
  kNone,
  kNear,
  kHeldByHysteresis,
  kHeld,
  kBusy,
};
inline constexpr int kInterestEvidenceCount = 6;
const char* ToString(InterestEvidence evidence);

/// Whether `to` may follow `from` (the table above; from == to is legal).
bool IsLegalTransition(EngagementLevel from, EngagementLevel to);

/// The level after one step with the given evidence (the table above). Always a legal transition.
EngagementLevel NextEngagement(EngagementLevel current, InterestEvidence evidence);

/// The evidence of a reported head: the interest criterion of control.h (MeetsInterest) on its
/// V-hat and f-hat, strict and relaxed, and whether it is `interested_id`; kBusy for a head
/// reported busy (HeadReport::busy) that is not `interested_id`.
InterestEvidence EvidenceFor(const HeadReport& head, std::optional<int> interested_id,
                             const TrackerParams& params);

/// One person's level after a step.
struct PersonEngagement {
  int id = 0;  ///< the head state's id
  EngagementLevel level = EngagementLevel::kUnknown;
  bool changed = false;  ///< the level differs from the previous step's
  bool busy = false;     ///< the evidence was kBusy: present, occupied with something else
};

/// Engagement of every head over a run: feed it each TrackerOutput in order.
class EngagementTracker final {
 public:
  explicit EngagementTracker(const TrackerParams& params) : params_(params) {}

  /// Advances every known and every reported head by one step. Returns, sorted by id, every head
  /// reported in `output` and every head that was known before and is now gone (level UNKNOWN,
  /// reported once, then forgotten: ids are never reused).
  std::vector<PersonEngagement> Update(const TrackerOutput& output);

 private:
  TrackerParams params_;
  std::map<int, EngagementLevel> levels_;
};

}  // namespace heed
