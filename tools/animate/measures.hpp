/// @file
/// What netsketch-animate reports about its result: does the target follow the source, and does
/// it still look like itself?
#pragma once

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/model/example_database.hpp>

#include <cmath>
#include <vector>

namespace animate {

using Face = netsketch::Shape<double>;

/// Mouth opening (inner lips 62-66 distance) relative to the outer eye-corner distance (36-45):
/// scale free, so source and target faces of different sizes compare.
inline double mouth_opening(const Face& f) {
  return (f.col(66) - f.col(62)).norm() / (f.col(45) - f.col(36)).norm();
}

inline double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

/// RMS distance, after a similarity fitted on the stable points, between a face and a reference
/// face on the points that move least with expression, relative to the reference's eye distance:
/// how far the animated target's identity drifted from its own neutral face.
inline double stable_distance(const Face& face, const Face& reference) {
  const std::vector<int> stable = netsketch::ibug68_stable_points();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(face.cols());
  for (int p : stable) w(p) = 1;
  const auto t = netsketch::similarity_procrustes(face, reference, w);
  Face aligned(2, face.cols());
  (void)t.apply(face, aligned);
  double sum = 0;
  for (int p : stable) sum += (aligned.col(p) - reference.col(p)).squaredNorm();
  return std::sqrt(sum / static_cast<double>(stable.size())) /
         (reference.col(45) - reference.col(36)).norm();
}

}  // namespace animate
