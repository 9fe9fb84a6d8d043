#pragma once
// Interest metrics, frame by frame: does the tracker attend a person who intends to interact,
// how soon after the intent starts, and how often does it attend someone else.

#include <optional>
#include <vector>

#include "heed/scoring/sequence.h"

namespace heed::scoring {

/// A person's face centre projected into the left image (ground truth).
struct FaceCentre {
  int gt_id = 0;
  double u_px = 0.0;  ///< right from the image's left edge
  double v_px = 0.0;  ///< down from the image's top edge
};

/// A person's head as a bearing from the pan/tilt base P (ground truth): the pan and tilt that
/// point the axes' origin at the head centre (pan > 0 right, tilt > 0 up; geometry.h).
struct Bearing {
  int gt_id = 0;
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
};

/// What one frame says about intent and attention. The runner builds it from the ground truth
/// and the tracker output of the frame (see GtIdOfTracker). The fields after face_centres_px
/// serve the attention, following and engagement metrics (attention.h) and may stay empty.
struct AttentionFrame {
  double time_s = 0.0;             ///< strictly increasing over the sequence
  std::vector<int> intent_gt_ids;  ///< ground truth: persons who intend to interact (unique)
  bool attending = false;          ///< the tracker attends (or deems interested) some head
  /// The ground-truth person that head matched this frame; empty if it matched nobody (then the
  /// attention is on no person at all) or if attending is false.
  std::optional<int> attended_gt_id;
  std::vector<FaceCentre> face_centres_px;  ///< ground truth, for the centring metrics
  /// The tracker id of the attended head (set with attending): identity switches on attention.
  std::optional<int> attended_tracker_id = std::nullopt;
  /// The person whose head the pan/tilt follows (the tracker's tracked head, matched).
  std::optional<int> followed_gt_id = std::nullopt;
  std::vector<int> visible_gt_ids = {};  ///< persons whose head counts (is expected to be tracked)
  std::vector<int> tracked_gt_ids = {};  ///< persons a tracker head matched
  std::optional<double> pan_rad = std::nullopt,
                        tilt_rad = std::nullopt;  ///< the measured pan/tilt angles
  std::vector<Bearing> bearings = {};             ///< of each person's head
  std::vector<int> engaged_gt_ids = {};           ///< persons whose matched head is ENGAGED
  int engaged_unmatched = 0;                      ///< ENGAGED heads that match nobody
  int pictures = 0;          ///< pictures in the scene's ground truth this frame
  int pictures_in_view = 0;  ///< of them, those wholly in view
  /// The pan/tilt frames a group rather than one person (the tracker's `tracked_reason`
  /// "group"; followed_gt_id is then empty).
  bool framing_group = false;
};

/// The ground-truth id a tracker id was matched to in a frame (the CLEAR matches), if any.
std::optional<int> GtIdOfTracker(const FrameMatches& matches, int tracker_id);

/// A maximal run of consecutive frames in which one person intends to interact.
struct IntentInterval {
  int gt_id = 0;
  int first_frame = 0;   ///< index into the frames
  int last_frame = 0;    ///< inclusive
  double start_s = 0.0;  ///< time of first_frame
  double end_s = 0.0;    ///< time of last_frame plus that frame's duration
  /// From start_s to the first frame in the interval in which the person is attended; empty if
  /// the person is never attended during the interval.
  std::optional<double> latency_s;
};

struct InterestPerPerson {
  int gt_id = 0;
  int intent_frames = 0;
  double intent_s = 0.0;
  int attended_frames = 0;
  double attended_s = 0.0;
  int attended_with_intent_frames = 0;
  double attended_without_intent_s = 0.0;
  int intervals = 0;
  int intervals_attended = 0;
  std::optional<double> mean_latency_s;
};

/// Frame classes (each frame with intent or attention counts in at least one):
///   TP: attending, and the attended person intends to interact.
///   FP: attending, and the attended head is no person or a person without intent.
///   FN: somebody intends to interact and the frame is not a TP (nobody attended, or the wrong
///       one; a frame attending the wrong person while someone intends is both FP and FN).
///   TN: nobody attended and nobody intends.
/// precision = TP / max(1, TP + FP), recall = TP / max(1, TP + FN), F1 = 2 TP / max(1, 2 TP + FP
/// + FN) (TrackEval's convention for empty denominators: the score is 0).
/// A frame lasts until the next frame's time; the last frame as long as the one before it.
struct InterestMetrics {
  int frames = 0;
  int tp = 0;
  int fp = 0;
  int fn = 0;
  int tn = 0;
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  std::vector<IntentInterval> intervals;  ///< sorted by first_frame, then gt_id
  int intervals_attended = 0;
  int intervals_never_attended = 0;
  std::optional<double> mean_latency_s;    ///< over attended intervals
  std::optional<double> median_latency_s;  ///< mean of the two middle values for an even count
  std::optional<double> max_latency_s;
  double attention_without_intent_s = 0.0;  ///< attending a person who does not intend
  double attention_unmatched_s = 0.0;       ///< attending a head that matches no person
  /// Changes of attended_gt_id between consecutive frames that have one (frames attending no
  /// person are skipped, they neither switch nor reset).
  int attention_switches = 0;
  std::vector<InterestPerPerson> per_person;  ///< every person with intent or attention, by id
};

/// Throws std::invalid_argument naming the frame (0-based index) if times are not finite and
/// strictly increasing, intent ids repeat, or attended_gt_id is set while attending is false.
InterestMetrics ComputeInterestMetrics(const std::vector<AttentionFrame>& frames);

}  // namespace heed::scoring
