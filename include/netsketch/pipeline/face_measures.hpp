/// @file
/// FaceMeasures: the few numbers that say what a face's expression is doing (mouth opening and
/// width, brow height, eye opening), scale free, on the iBUG 68 layout. The rest-frame choice
/// (rest_pose.hpp) and the tools' following measures (docs/results.md) use these definitions.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>

#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Each measure is over the face's own IOD, |p36 - p45| (outer eye corners), 0-based iBUG 68:
/// - mouth_opening = |p62 - p66| (inner lips' middles);
/// - mouth_width = |p48 - p54| (outer mouth corners);
/// - brow_height = ((p19.y + p24.y) - (p37.y + p44.y)) / 2 (brows' middles over the upper lids'
///   outer points; with image y down it grows more negative as the brows rise, and a roll of
///   the head changes it: measure faces with the head motion taken out);
/// - eye_opening = the mean of |p37 - p41|, |p38 - p40|, |p43 - p47|, |p44 - p46|.
struct FaceMeasures {
  double mouth_opening = std::numeric_limits<double>::quiet_NaN();
  double mouth_width = std::numeric_limits<double>::quiet_NaN();
  double brow_height = std::numeric_limits<double>::quiet_NaN();
  double eye_opening = std::numeric_limits<double>::quiet_NaN();

  bool finite() const noexcept {
    return netsketch::is_finite(mouth_opening) && netsketch::is_finite(mouth_width) &&
           netsketch::is_finite(brow_height) && netsketch::is_finite(eye_opening);
  }
};

/// The measures of one iBUG 68 face (2 x 68, any units). All NaN for another point count or
/// coincident eye corners. Never allocates, never throws.
template <typename D>
FaceMeasures measure_face(const Eigen::MatrixBase<D>& f) noexcept {
  FaceMeasures m;
  if (f.rows() != 2 || f.cols() != 68) return m;
  const auto p = [&](int i) { return f.col(i).template cast<double>().eval(); };
  const double iod = (p(45) - p(36)).norm();
  if (!(iod > 0) || !netsketch::is_finite(iod)) return m;
  m.mouth_opening = (p(62) - p(66)).norm() / iod;
  m.mouth_width = (p(48) - p(54)).norm() / iod;
  m.brow_height = ((p(19)(1) + p(24)(1)) - (p(37)(1) + p(44)(1))) / 2 / iod;
  m.eye_opening = ((p(37) - p(41)).norm() + (p(38) - p(40)).norm() + (p(43) - p(47)).norm() +
                   (p(44) - p(46)).norm()) / 4 / iod;
  return m;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
