/// @file
/// The bad frames a tracker delivers, made from real ones: eye corners collapsed, a mirrored fit,
/// a teleported or rescaled face, points thrown about. For the plausibility and choice tests.
#pragma once

#include <netsketch/core/layout.hpp>

#include <Eigen/Core>

#include <random>

namespace netsketch_test {

using BadFace = Eigen::Matrix2Xd;

inline const netsketch::Layout& ibug68_layout() {
  static const netsketch::Layout l = netsketch::ibug68();
  return l;
}

inline Eigen::Vector2d eye_centre(const BadFace& f) {
  const auto& corners = ibug68_layout().eye_corners;
  return (f.col(corners[0]) + f.col(corners[1])) / 2;
}

inline double eye_distance(const BadFace& f) {
  const auto& corners = ibug68_layout().eye_corners;
  return (f.col(corners[1]) - f.col(corners[0])).norm();
}

/// Both outer eye corners at their midpoint.
inline BadFace collapsed_eyes(BadFace f) {
  const auto& corners = ibug68_layout().eye_corners;
  const Eigen::Vector2d c = eye_centre(f);
  f.col(corners[0]) = c;
  f.col(corners[1]) = c;
  return f;
}

/// Reflected about the vertical line through the eyes, the labels kept (a mirrored fit).
inline BadFace mirrored(BadFace f) {
  const double x = eye_centre(f)(0);
  f.row(0) = (2 * x - f.row(0).array()).matrix();
  return f;
}

/// Moved right by `eye_distances` of its own eye distance.
inline BadFace teleported(BadFace f, double eye_distances) {
  f.row(0).array() += eye_distances * eye_distance(f);
  return f;
}

/// Scaled about its centroid.
inline BadFace scaled(const BadFace& f, double factor) {
  const Eigen::Vector2d c = f.rowwise().mean();
  return ((f.colwise() - c) * factor).colwise() + c;
}

/// Every point thrown up to two eye distances away in x and y.
inline BadFace garbage(const BadFace& f, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2, 2);
  BadFace g = f;
  for (Eigen::Index j = 0; j < g.cols(); ++j) g.col(j) += eye_distance(f) * Eigen::Vector2d(u(rng), u(rng));
  return g;
}

}  // namespace netsketch_test
