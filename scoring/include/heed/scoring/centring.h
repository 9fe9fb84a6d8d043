#pragma once
// Pan/tilt metrics: is the attended person's face kept near the image centre, and how long
// after the first intent does the pan/tilt hold an intending person there.

#include <optional>
#include <vector>

#include "heed/scoring/interest.h"

namespace heed::scoring {

struct CentringParams {
  double image_width_px = 320.0;   ///< W, > 0
  double image_height_px = 240.0;  ///< H, > 0
  double cx_px = 160.0;            ///< image centre (principal point), in [0, W]
  double cy_px = 120.0;            ///< in [0, H]
  /// Centred: |u - cx| <= band_fraction * W and |v - cy| <= band_fraction * H. (0, 1].
  double band_fraction = 0.1;
  /// A framed group: every tracked person's face centre at least group_margin_fraction * W
  /// from the left and right edges and * H from the top and bottom. [0, 0.5).
  double group_margin_fraction = 0.1;
  void Validate() const;
};

struct CentringPerPerson {
  int gt_id = 0;
  int attended_frames = 0;
  int centred_frames = 0;
  double centred_fraction = 0.0;  ///< centred / max(1, attended)
};

struct CentringMetrics {
  /// Frames attending a person (attended_gt_id set); frames attending no person are excluded.
  int attended_frames = 0;
  int centred_frames = 0;
  int no_face_frames = 0;  ///< attended frames without that person's face centre: not centred
  double centred_fraction = 0.0;         ///< centred / max(1, attended)
  double mean_abs_du_fraction = 0.0;     ///< mean |u - cx| / W over attended frames with a face
  double mean_abs_dv_fraction = 0.0;     ///< mean |v - cy| / H, same frames
  std::optional<double> first_intent_s;  ///< time of the first frame with any intent
  /// First frame at or after first_intent_s attending a person who intends (in that frame) with
  /// the face centred; time_to_acquire_s = acquired_s - first_intent_s.
  std::optional<double> acquired_s;
  std::optional<double> time_to_acquire_s;
  std::optional<int> acquired_gt_id;
  std::vector<CentringPerPerson> per_person;  ///< attended persons, by id
  /// The same over every frame in which the pan/tilt follows a person (followed_gt_id), whether
  /// or not the tracker deems that person interested.
  int followed_frames = 0;
  int followed_centred_frames = 0;
  int followed_no_face_frames = 0;
  double followed_centred_fraction = 0.0;  ///< followed centred / max(1, followed)
  /// Frames in which the pan/tilt frames a group (framing_group), and of them those in which
  /// the group is framed: at least one person tracked, and every tracked person's face centre
  /// inside the image by group_margin_fraction. The fraction is empty without such frames.
  int group_frames = 0;
  int group_framed_frames = 0;
  std::optional<double> group_framed_fraction;
};

/// Throws std::invalid_argument on bad params, or bad frames as ComputeInterestMetrics does,
/// or a face centre that is not finite or repeats a gt_id within a frame.
CentringMetrics ComputeCentringMetrics(const std::vector<AttentionFrame>& frames,
                                       const CentringParams& params = {});

}  // namespace heed::scoring
