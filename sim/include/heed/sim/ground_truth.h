#pragma once
// Ground truth of one simulated frame: what scoring compares the tracker's outputs with. It
// never flows into the tracker (docs/notes.md).
//
// Definitions (all from the left camera L of the frame, at the frame's time):
//   Head centre     HeadKeypoints.head_centre (the centre of the head ellipsoid), in W and in L.
//   Head ellipsoid  centred there, semi-axes head_depth/2 along face_forward, head_width/2
//                   across, head_height/2 along face_up (the character's bind-pose sizes).
//   head_box_px     the exact bounding box of the ellipsoid's silhouette in the left image
//                   (tangent lines of the projected dual quadric). Continuous pixel
//                   coordinates: pixel centres at integers, so pixel (i, j) covers
//                   [i - 0.5, i + 0.5] x [j - 0.5, j + 0.5]. Not clipped to the image.
//   face_box_px     the projection of a square in the face plane, side S = 2.2 x the distance
//                   between the eyes, centred across the face on the eyes' midpoint, from 0.4 S
//                   above the eye line to 0.6 S below it (about where OpenCV's frontal cascade
//                   puts its box: brows to below the mouth). Same coordinates as head_box_px.
//   *_box_pixels    the pixels whose centres lie inside the box, clipped to the image (cv::Rect).
//   visible_fraction  head pixels visible / head pixels if unoccluded. Numerator: pixels of the
//                   left id image showing the person's head instance id (the meshes the
//                   character tags MeshPart::kHead). Denominator: the same head meshes rendered
//                   alone with a camera extended to cover the whole head box (so a head half out
//                   of the image counts as half visible). Occluders include the person's own
//                   hands and glass.
//   face_yaw/pitch  the face's forward direction relative to the line of sight from the head to
//                   the camera: yaw about the image's vertical, > 0 when the face turns towards
//                   the image's right (+x_L); pitch > 0 when the face tips up (towards -y_L).
//                   0/0 = looking straight into the camera, wherever the head is in the image.
//   face_visible    the oracle-faces rule: in front of the camera, visible_fraction >= 0.5,
//                   |yaw| <= 30 deg, |pitch| <= 30 deg, and at least half of face_box_px inside
//                   the image (thresholds in GroundTruthConfig).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "heed/sim/object_kind.h"
#include "heed/tracker/frame.h"

namespace heed::sim {

struct GroundTruthConfig {
  double face_min_visible_fraction = 0.5;
  double face_max_abs_yaw_deg = 30.0;  ///< frontal cascades fail beyond ~30 deg (docs/notes.md)
  double face_max_abs_pitch_deg = 30.0;
  double face_min_in_image_fraction = 0.5;
  void Validate() const;  ///< throws std::invalid_argument naming the field
};

struct PersonGroundTruth {
  int id = 0;  ///< the caller's person id
  std::uint32_t body_instance_id = 0, head_instance_id = 0;
  bool intent = false;                                   ///< the caller's label
  Eigen::Vector3d p_WoH_W_mm = Eigen::Vector3d::Zero();  ///< head centre in the world
  Eigen::Vector3d p_LoH_L_mm = Eigen::Vector3d::Zero();  ///< head centre in the left camera
  bool in_front = false;                ///< the whole head ellipsoid is in front of the near plane
  cv::Rect2d head_box_px, face_box_px;  ///< empty when !in_front
  cv::Rect head_box_pixels, face_box_pixels;  ///< clipped to the image; may be empty
  int head_pixels_visible = 0;
  double head_pixels_unoccluded = 0.0;
  double visible_fraction = 0.0;
  double face_yaw_deg = 0.0, face_pitch_deg = 0.0;
  bool face_visible = false;
};

/// Distractors and pictures (props are not listed).
struct ObjectGroundTruth {
  int id = 0;  ///< = instance id
  std::string name;
  ObjectKind kind = ObjectKind::kProp;
  Eigen::Vector3d p_WoO_W_mm = Eigen::Vector3d::Zero();  ///< the object's origin
  Eigen::Vector3d p_LoO_L_mm = Eigen::Vector3d::Zero();
  int pixels_visible = 0;
  cv::Rect visible_box_pixels;  ///< bounding box of its visible pixels (empty if none)
  /// Visible, and none of its visible pixels on the image's border: the whole object is in the
  /// view (occluders aside), not cut by its edge.
  bool wholly_in_view = false;
};

struct FrameGroundTruth {
  double time_s = 0.0;
  PanTiltState pantilt_true;  ///< true (unquantised) angles; filled by SimStereoCamera
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();  ///< left camera in the world
  std::vector<PersonGroundTruth> people;                   ///< present people, in the order added
  std::vector<ObjectGroundTruth> objects;  ///< distractors and pictures, in the order added
};

}  // namespace heed::sim
