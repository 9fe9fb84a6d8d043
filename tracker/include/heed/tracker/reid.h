#pragma once
// heed (reidentify_heads): re-identification of a person whose head state was lost. A removed
// head state that counted as a person (a face within gamma_face_s) is kept as a dormant record
// for reid_memory_s: its id, where and when it was last measured (base frame P, so the pan/tilt
// may turn meanwhile), its bounded velocity, its height above the floor, the time of its last
// face, its skin model and the colour of its chest (a hue-saturation histogram of the region
// below the head). A new head state, from its creation until its first face or reid_decide_s,
// takes the id of the dormant record it matches: born after that record was last measured (so
// the two were never measured at once: never two people in view), where the lost head could have
// got to at max_head_speed_mm_s, at its height, and with the same chest colour (or, without a
// colour on either side, within reid_radius_mm of where it was lost, within reid_blind_s). The
// record is consumed: an id is never given to two head states.

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "heed/tracker/camera_model.h"
#include "heed/tracker/channels.h"
#include "heed/tracker/params.h"

namespace heed {

/// A colour histogram, normalised to sum 1: 12 hue x 2 saturation bins for coloured pixels, 4
/// brightness bins for the grey ones (S or V under 40), so a grey shirt has a colour too.
inline constexpr int kChestHueBins = 12;
inline constexpr int kChestSatBins = 2;
inline constexpr int kChestGreyBins = 4;
inline constexpr int kChestBins = kChestHueBins * kChestSatBins + kChestGreyBins;
using ChestHistogram = std::array<float, kChestBins>;

/// The chest below a head at T (left camera frame): 1.2 head widths wide, from 120 mm below the
/// head box (chin and neck) 300 mm down, at the head's depth; clipped to the image.
cv::Rect ChestRect(const CameraModel& cam, const Eigen::Vector3d& T_mm, const TrackerParams& p);

/// The histogram of the chest's pixels in the CV_8UC3 BGR image; nullopt when fewer than
/// min_pixels of it lie in the image.
std::optional<ChestHistogram> MeasureChest(const cv::Mat& bgr, const CameraModel& cam,
                                           const Eigen::Vector3d& T_mm, const TrackerParams& p,
                                           int min_pixels = 80);

/// The Bhattacharyya coefficient sum_i sqrt(a_i b_i): 1 for equal histograms, 0 for disjoint.
double Similarity(const ChestHistogram& a, const ChestHistogram& b);

/// A head's chest colour, averaged over its measurements (the first ten equally, then with
/// weight 0.1, so it follows a slow change of light).
struct ChestAppearance {
  ChestHistogram hist{};
  int samples = 0;
  void Add(const ChestHistogram& h);
  bool Known() const { return samples > 0; }
};

/// A lost person (the header's comment).
struct DormantHead {
  int id = 0;
  double lost_t_s = 0.0;  ///< its last successful update
  Eigen::Vector3d p_P_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_P_mm_s = Eigen::Vector3d::Zero();
  double height_mm = 0.0;
  double face_t_s = 0.0;  ///< its last face
  ChestAppearance chest;
  std::optional<FaceSkinModel> skin_model;
};

/// What a new head state looks like, to match against the dormant records.
struct ReidQuery {
  double born_t_s = 0.0;
  Eigen::Vector3d p_P_mm = Eigen::Vector3d::Zero();
  double height_mm = 0.0;
  const ChestAppearance* chest = nullptr;
};

class Reidentifier {
 public:
  explicit Reidentifier(const TrackerParams& p) : p_(p) {}
  /// Keeps a lost person (kept at most 16; the oldest go first).
  void Lose(const DormantHead& d);
  /// Drops the records older than reid_memory_s at t.
  void Expire(double t_s);
  /// The best record q matches (the highest chest similarity, then the nearest): moved to
  /// *claimed and removed from the records. false when none matches.
  bool Claim(const ReidQuery& q, double t_s, DormantHead* claimed);
  const std::vector<DormantHead>& dormant() const { return dormant_; }

 private:
  TrackerParams p_;
  std::vector<DormantHead> dormant_;
};

}  // namespace heed
