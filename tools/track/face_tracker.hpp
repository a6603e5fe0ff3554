// The dlib part of netsketch-track: the HOG face detector and the 68-point shape predictor, behind
// an interface without dlib types. It is its own translation unit so that a sanitizer build can
// leave dlib's header-only detector uninstrumented (see CMakeLists.txt).
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>

namespace track {

constexpr int landmark_count = 68;
/// x0 y0 x1 y1 ... x67 y67: dlib's points are integer pixels.
using Landmarks = std::array<long, 2 * landmark_count>;

class FaceTracker {
 public:
  /// Loads dlib's frontal face detector and the shape predictor in `predictor` (an existing
  /// file). Throws std::runtime_error naming the file when it is not a dlib shape predictor of 68
  /// points. `upsample`: see detect() in face_tracker.cpp.
  FaceTracker(const std::filesystem::path& predictor, unsigned upsample);
  ~FaceTracker();
  FaceTracker(const FaceTracker&) = delete;
  FaceTracker& operator=(const FaceTracker&) = delete;

  /// The number of faces found in `frame` (8-bit BGR, CV_8UC3); when there is at least one, the
  /// landmarks of the largest in `out` (untouched otherwise).
  std::size_t track(const cv::Mat& frame, Landmarks& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace track
