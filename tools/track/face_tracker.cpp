#include "face_tracker.hpp"

#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/image_processing/shape_predictor.h>
#include <dlib/opencv/cv_image.h>
#include <dlib/serialize.h>
#include <opencv2/imgproc.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace track {

struct FaceTracker::Impl {
  dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
  dlib::shape_predictor predictor;
  unsigned upsample = 1;
  cv::Mat big;  // the enlarged frame, reused

  /// The faces in `frame` (boxes in its pixels). With upsample = N > 0 the frame is first
  /// enlarged 2^N times with OpenCV's bilinear resize, the HOG detector (threshold 0) runs on the
  /// enlarged frame, and each box corner is divided by 2^N in integers (C++ division, towards
  /// zero). This is how the shipped tracks were made: with N = 1 it reproduces
  /// ../shared/data/tracks/pyfeat_man and pexels_woman exactly, every frame and every point.
  /// dlib's own pyramid_up and rect_down (what its Python binding does for detector(image, 1))
  /// find boxes about a pixel away and, on some frames, other boxes, which moves the points by up
  /// to 7 px; so they are not used.
  std::vector<dlib::rectangle> detect(const cv::Mat& frame) {
    if (upsample == 0) return detector(dlib::cv_image<dlib::bgr_pixel>(frame));
    const long factor = 1L << upsample;
    cv::resize(frame, big, cv::Size(), static_cast<double>(factor), static_cast<double>(factor),
               cv::INTER_LINEAR);
    std::vector<dlib::rectangle> faces = detector(dlib::cv_image<dlib::bgr_pixel>(big));
    for (auto& f : faces)
      f = dlib::rectangle(f.left() / factor, f.top() / factor, f.right() / factor,
                          f.bottom() / factor);
    return faces;
  }
};

FaceTracker::FaceTracker(const std::filesystem::path& predictor, unsigned upsample)
    : impl_(std::make_unique<Impl>()) {
  impl_->upsample = upsample;
  try {
    dlib::deserialize(predictor.string()) >> impl_->predictor;
  } catch (const std::exception& e) {
    throw std::runtime_error(predictor.string() + ": not a dlib shape predictor (" + e.what() +
                             ")");
  }
  if (impl_->predictor.num_parts() != landmark_count)
    throw std::runtime_error(predictor.string() + ": a shape predictor of " +
                             std::to_string(impl_->predictor.num_parts()) + " points, expected " +
                             std::to_string(landmark_count) +
                             " (shape_predictor_68_face_landmarks.dat)");
}

FaceTracker::~FaceTracker() = default;

std::size_t FaceTracker::track(const cv::Mat& frame, Landmarks& out) {
  const std::vector<dlib::rectangle> faces = impl_->detect(frame);
  if (faces.empty()) return 0;
  // Several faces: keep the largest box (the performer is the face nearest the camera); on a tie
  // the first, which is the detector's most confident.
  std::size_t best = 0;
  for (std::size_t i = 1; i < faces.size(); ++i)
    if (faces[i].area() > faces[best].area()) best = i;
  // The predictor reads the frame itself (a view, no copy), in colour: dlib takes a pixel's
  // intensity as the mean of its channels.
  const dlib::full_object_detection shape =
      impl_->predictor(dlib::cv_image<dlib::bgr_pixel>(frame), faces[best]);
  for (int k = 0; k < landmark_count; ++k) {
    const auto i = static_cast<unsigned long>(k);
    out[static_cast<std::size_t>(2 * k)] = shape.part(i).x();
    out[static_cast<std::size_t>(2 * k + 1)] = shape.part(i).y();
  }
  return faces.size();
}

}  // namespace track
