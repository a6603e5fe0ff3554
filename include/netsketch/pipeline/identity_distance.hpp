/// @file
/// The identity distance: does an animated face still look like its own neutral face? The
/// measure docs/results.md ("Following the performer") reports for every transfer, on the points
/// an expression hardly moves, named by the layout.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The points an expression hardly moves, by the layout's names: its "face_contour" and "nose"
/// components, then the end points of its "right_eye" and "left_eye" curves (the eye corners).
/// iBUG 68: 0-16, 27-35, 36, 39, 42, 45. Allocates; throws netsketch::invalid_argument naming
/// what the layout lacks.
inline std::vector<int> identity_points(const Layout& layout = ibug68()) {
  std::vector<int> points;
  for (const char* name : {"face_contour", "nose"}) {
    const Component* c = find_component(layout, name);
    if (c == nullptr)
      detail::raise_invalid_argument("identity_points: the layout '" + layout.name + "' has no component '" +
                                         name + "'",
                                     Status::invalid_parameter);
    points.insert(points.end(), c->points.begin(), c->points.end());
  }
  for (const char* name : {"right_eye", "left_eye"}) {
    const StructureCurve* curve = find_curve(layout, name);
    if (curve == nullptr)
      detail::raise_invalid_argument("identity_points: the layout '" + layout.name + "' has no curve '" + name + "'",
                                     Status::invalid_parameter);
    points.push_back(curve->ends[0]);
    points.push_back(curve->ends[1]);
  }
  return points;
}

/// The identity distance of `face` from `reference` (2 x n each, one layout) on `points`: the
/// similarity fitted by least squares on those points of `face` onto `reference`'s, then the RMS
/// residual of the points over the RMS radius of the reference's points about their centroid.
/// 0 when the face is the reference up to a similarity (a head moved, turned in the image plane
/// or scaled), whatever the other points do (an expression); scale free. NaN when the fit fails
/// (a size mismatch, a non-finite point, coincident points) or a point is out of range. Offline
/// (a measure, not a frame's work): allocates.
template <typename DF, typename DR>
double identity_distance(const Eigen::MatrixBase<DF>& face, const Eigen::MatrixBase<DR>& reference,
                         const std::vector<int>& points) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (face.rows() != 2 || reference.rows() != 2 || face.cols() != reference.cols() || points.empty()) return nan;
  for (const int p : points)
    if (p < 0 || p >= face.cols()) return nan;
  const Shape<double> f = face.template cast<double>(), r = reference.template cast<double>();
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(f.cols());
  for (const int p : points) weights(p) = 1;
  Similarity<double, 2> fit;
  Shape<double> aligned(2, f.cols());
  if (similarity_procrustes(f, r, weights, fit) != Status::ok || fit.apply(f, aligned) != Status::ok) return nan;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const int p : points) centre += r.col(p);
  centre /= double(points.size());
  double residual = 0, radius = 0;
  for (const int p : points) {
    residual += (aligned.col(p) - r.col(p)).squaredNorm();
    radius += (r.col(p) - centre).squaredNorm();
  }
  return std::sqrt(residual / radius);
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
