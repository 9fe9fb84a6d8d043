#pragma once
// detectFace(I, r) (seed 2.1.4, 2.2.2): frontal face detection with OpenCV's Haar cascade
// (Viola-Jones, Lienhart-Maydt), restricted to the search rectangle r of one head state. The face
// expected there is the head's predicted box width(B_rect); a region whose expected face is
// smaller than face_min_size_px is upscaled (factor face_min_size_px * 1.5 / expected, at most
// face_max_upscale) so the cascade's 20 px window can find it. A detection counts only when its
// width lies in [face_min_relative_size, face_max_relative_size] x expected; of several, the one
// whose centre is nearest to the expected centre wins.
//
// heed (blazeface_faces): the frontal detection is MediaPipe's BlazeFace instead of the cascade,
// an ONNX model run by OpenCV's DNN module on the colour image: the region is cut into squares
// about blazeface_crop_faces expected faces wide, each scaled to the model's 128x128 input, its
// 896 anchors decoded and thresholded, overlapping boxes suppressed; the same size check and
// choice follow. Without the shipped model file the cascade is used (said once).
//
// Known faces (frame.known_faces, the simulator's oracle mode) replace the cascade: the known box
// whose centre lies inside r, passing the same size check, nearest to the expected centre.

#include <memory>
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
  /// With blazeface_faces, loads the model too: a blazeface_model_path that cannot be loaded
  /// throws naming it; an empty one means `shipped_model`, and the cascade when it is absent.
  explicit FaceDetector(const TrackerParams& params,
                        const std::string& shipped_model = ShippedBlazeFaceModel());
  ~FaceDetector();
  FaceDetector(FaceDetector&&) noexcept;
  FaceDetector& operator=(FaceDetector&&) noexcept;

  /// detectFace(I, region) on the CV_8U grey image. `expected_px` is the predicted face box
  /// (B_rect): its width sets the size check and the upscaling, its centre breaks ties. BlazeFace
  /// (UsesBlazeFace) looks at `bgr`, the CV_8UC3 colour image of `grey` (grey when empty).
  std::optional<cv::Rect> Detect(const cv::Mat& grey, const cv::Rect& region,
                                 const cv::Rect& expected_px, const cv::Mat& bgr = cv::Mat());

  /// BlazeFace's boxes (image coordinates, scaled by 1 / blazeface_box_ratio) in the squares
  /// that cover `region`, before the size check and the choice; empty without BlazeFace.
  std::vector<cv::Rect> BlazeFaceBoxes(const cv::Mat& bgr, const cv::Rect& region,
                                       const cv::Rect& expected_px);

  /// One BlazeFace detection: its box (as BlazeFaceBoxes), its score, and how far it is turned:
  /// the nose tip's offset from the eyes' middle over half the eyes' distance (key points), about
  /// tan(yaw), signed.
  struct BlazeFaceDetection {
    cv::Rect box;
    float score = 0;
    float turn = 0;
  };
  std::vector<BlazeFaceDetection> BlazeFaceDetections(const cv::Mat& bgr, const cv::Rect& region,
                                                      const cv::Rect& expected_px);

  /// Whether frontal faces are found by BlazeFace (blazeface_faces with a model loaded).
  bool UsesBlazeFace() const { return blaze_ != nullptr; }

  /// The shipped model file (tracker/models/blazeface), used when blazeface_model_path is empty.
  static std::string ShippedBlazeFaceModel();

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

  /// heed (face_resolution_limit): the expected face is narrower than
  /// params.face_min_expected_px, where Detect and DetectProfile look for no face.
  bool BelowResolution(const cv::Rect& expected_px) const;

 private:
  std::optional<cv::Rect> Best(const std::vector<cv::Rect>& boxes, const cv::Rect& region,
                               const cv::Rect& expected_px) const;
  // The cascade's detections in region (image coordinates), mirrored first when `mirror`.
  std::vector<cv::Rect> Run(cv::CascadeClassifier* cascade, const cv::Mat& grey,
                            const cv::Rect& region, const cv::Rect& expected_px, bool mirror,
                            int min_size_px);
  struct BlazeFace;
  TrackerParams params_;
  std::unique_ptr<BlazeFace> blaze_;  // with blazeface_faces and a model
  cv::CascadeClassifier cascade_;
  cv::CascadeClassifier profile_cascade_;  // loaded only with params.profile_faces
  cv::Mat roi_, scaled_, mirrored_, colour_;
};

}  // namespace heed
