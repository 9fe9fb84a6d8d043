#pragma once
// detectFace(I, r) (seed 2.1.4, 2.2.2): frontal face detection with OpenCV's Haar cascade
// (Viola-Jones, Lienhart-Maydt), restricted to the search rectangle r of one head state. The face
// expected there is the head's predicted box width(B_rect); a region whose expected face is
// smaller than face_min_size_px is upscaled (factor face_min_size_px * 1.5 / expected, at most
// face_max_upscale) so the cascade's 20 px window can find it. A detection counts only when its
// width lies in [face_min_relative_size, face_max_relative_size] x expected; of several, the one
// whose centre is nearest to the expected centre wins.
//
// Known faces (frame.known_faces, the simulator's oracle mode) replace the cascade: the known box
// whose centre lies inside r, passing the same size check, nearest to the expected centre.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include "heed/tracker/frame.h"
#include "heed/tracker/params.h"

namespace heed {

class FaceDetector final {
 public:
  /// Loads params.face_cascade_path; throws std::runtime_error naming the path when it fails.
  explicit FaceDetector(const TrackerParams& params);

  /// detectFace(I, region) on the CV_8U grey image. `expected_px` is the predicted face box
  /// (B_rect): its width sets the size check and the upscaling, its centre breaks ties.
  std::optional<cv::Rect> Detect(const cv::Mat& grey, const cv::Rect& region,
                                 const cv::Rect& expected_px);

  /// heed (profile_faces): a face seen from the side, with params.profile_cascade_path (which
  /// finds faces turned to one side) on the region and on its mirror image, under the same
  /// upscaling, size check and choice as Detect. nullopt when profile_faces is off.
  std::optional<cv::Rect> DetectProfile(const cv::Mat& grey, const cv::Rect& region,
                                        const cv::Rect& expected_px);

  /// The same selection among known faces (no cascade).
  std::optional<cv::Rect> SelectKnown(const std::vector<KnownFace>& faces, const cv::Rect& region,
                                      const cv::Rect& expected_px) const;

  /// The upscaling factor used for an expected face width (>= 1): until it is `min_size_px`
  /// wide (params.face_min_size_px by default), at most params.face_max_upscale.
  double UpscaleFor(int expected_width_px, int min_size_px = -1) const;

 private:
  std::optional<cv::Rect> Best(const std::vector<cv::Rect>& boxes, const cv::Rect& region,
                               const cv::Rect& expected_px) const;
  // The cascade's detections in region (image coordinates), mirrored first when `mirror`.
  std::vector<cv::Rect> Run(cv::CascadeClassifier* cascade, const cv::Mat& grey,
                            const cv::Rect& region, const cv::Rect& expected_px, bool mirror,
                            int min_size_px);
  TrackerParams params_;
  cv::CascadeClassifier cascade_;
  cv::CascadeClassifier profile_cascade_;  // loaded only with params.profile_faces
  cv::Mat roi_, scaled_, mirrored_;
};

}  // namespace heed
