/// @file
/// MediaPipe Face Landmarker's face mesh (468 points, 478 with its irises) onto iBUG 68: each
/// iBUG point is one mesh vertex, through a documented index table (docs/data.md, "MediaPipe").
///
/// The table was derived on MediaPipe's canonical face model (its 468 vertices seen from the
/// front) against the mean of the 82 London neutral dlib faces, similarity-aligned on the eye and
/// mouth corners, the chin and the nose bridge: each iBUG point takes the nearest vertex of the
/// mesh contour MediaPipe itself names for that feature (face_mesh_connections.py: the face oval
/// for the jaw, the upper arc of each eyebrow, the upper or lower arc of each eye and lip), the
/// corners of the eyes and mouth the contours' own end vertices, the nose any vertex; two pairs
/// were then made mirror-symmetric. On the model it is 0.033 eye distances (IOD) from the dlib
/// mean on average and 0.094 at most (the jaw's sides, where dlib's contour and the mesh's
/// silhouette differ); tests/io/mediapipe.cpp requires under 0.04 and 0.12, and every left-right
/// pair mirrored.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// iBUG 68 point i is MediaPipe face mesh vertex mediapipe_ibug68_source[i].
inline constexpr std::array<int, 68> mediapipe_ibug68_source{
    127, 234, 93,  132, 58,  136, 150, 176, 152, 400, 379, 365, 288, 361, 323, 454, 356,  // jaw 0-16
    70,  63,  105, 66,  107,                                                             // right brow 17-21
    336, 296, 334, 293, 300,                                                             // left brow 22-26
    168, 197, 195, 4,                                                                    // nose bridge 27-30
    240, 99,  94,  328, 460,                                                             // nose base 31-35
    33,  160, 158, 133, 153, 144,                                                        // right eye 36-41
    362, 385, 387, 263, 373, 380,                                                        // left eye 42-47
    61,  39,  37,  0,   267, 269, 291, 321, 314, 17,  84,  91,                           // outer lips 48-59
    78,  82,  13,  312, 308, 317, 14,  87};                                              // inner lips 60-67

/// The face mesh's point counts: without and with the 10 iris points (468-477).
inline constexpr std::size_t mediapipe_face_points = 468;
inline constexpr std::size_t mediapipe_face_points_with_irises = 478;

/// One face of MediaPipe's landmarker in iBUG 68 order, pixels. `landmarks` holds `count` points
/// (468 or 478), each `stride` floats from the previous (x, y, z: 3), x and y normalised to the
/// image as MediaPipe gives them (0..1 of `width` and `height`, y down); `out` is 2 x 68 (any
/// writable Eigen expression). Returns size_mismatch (another count, a stride below 2, `out` not
/// 2 x 68), invalid_parameter (a width or height not finite and positive), non_finite_input (a
/// NaN among the points used) or overflow (a point beyond netsketch::max_coordinate, 10^6 px),
/// with `out` untouched. Never allocates, never throws.
template <typename Derived>
Status mediapipe_to_ibug68(const float* landmarks, std::size_t count, std::size_t stride, float width, float height,
                           const Eigen::MatrixBase<Derived>& out_) noexcept {
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  if (landmarks == nullptr || (count != mediapipe_face_points && count != mediapipe_face_points_with_irises) ||
      stride < 2 || out.rows() != 2 || out.cols() != 68)
    return Status::size_mismatch;
  if (!(width > 0 && height > 0) || !netsketch::is_finite(width) || !netsketch::is_finite(height))
    return Status::invalid_parameter;
  for (const int v : mediapipe_ibug68_source) {
    const float* p = landmarks + std::size_t(v) * stride;
    if (!netsketch::is_finite(p[0]) || !netsketch::is_finite(p[1])) return Status::non_finite_input;
    if (!(std::abs(double(p[0]) * width) <= max_coordinate && std::abs(double(p[1]) * height) <= max_coordinate))
      return Status::overflow;  // beyond the readers' limit (10^6 px)
  }
  using T = typename Derived::Scalar;
  for (int i = 0; i < 68; ++i) {
    const float* p = landmarks + std::size_t(mediapipe_ibug68_source[std::size_t(i)]) * stride;
    out(0, i) = T(p[0]) * T(width);
    out(1, i) = T(p[1]) * T(height);
  }
  return Status::ok;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
