/// @file
/// Where a 2D warp folds: each point replaced by a four-point stencil (fold_stencil), the
/// stencil's image under the warp read back as the Jacobian determinant's sign by central
/// differences (count_folds). How level 3's sketch warp is checked for strokes turned inside out
/// (tools/animate's measures, tests/pipeline/hierarchical_transfer.cpp).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The stencil of 2 x m `points`: 2 x 4m, point j becoming p + (h, 0), p - (h, 0), p + (0, h),
/// p - (0, h) in columns 4j..4j+3. Warp it as any points (a RenderLevel's stroke points, an
/// Evaluator's queries), then count_folds. h is in the points' units, small against the warp's
/// features (half a pixel for a sketch in pixels). Offline: allocates; throws
/// netsketch::invalid_argument for h not finite or <= 0, or points not 2 x m and finite.
template <typename DP>
Eigen::Matrix<typename DP::Scalar, 2, Eigen::Dynamic> fold_stencil(const Eigen::MatrixBase<DP>& points,
                                                                   typename DP::Scalar h) {
  using Scalar = typename DP::Scalar;
  using Offset = Eigen::Matrix<Scalar, 2, 1>;
  static_assert(DP::RowsAtCompileTime == 2 || DP::RowsAtCompileTime == Eigen::Dynamic,
                "fold_stencil: expected 2 x m points");
  if (!(h > 0) || !netsketch::is_finite(h))
    detail::raise_invalid_argument("fold_stencil: h: expected a finite value > 0, got " +
                                       std::to_string(static_cast<double>(h)),
                                   Status::invalid_parameter);
  if (points.rows() != 2)
    detail::raise_invalid_argument("fold_stencil: points: expected 2 rows, got " +
                                       std::to_string(points.rows()),
                                   Status::size_mismatch);
  check_shape("fold_stencil: points", points);
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> out(2, 4 * points.cols());
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    out.col(4 * j) = points.col(j) + Offset(h, 0);
    out.col(4 * j + 1) = points.col(j) - Offset(h, 0);
    out.col(4 * j + 2) = points.col(j) + Offset(0, h);
    out.col(4 * j + 3) = points.col(j) - Offset(0, h);
  }
  return out;
}

/// Of a stencil's image under a warp (2 x 4m, fold_stencil's order): into `folded`, the number of
/// the m points where the warp's Jacobian determinant, by central differences, is <= 0 (the warp
/// turns the neighbourhood inside out there, or flattens it). A non-finite image counts as folded.
/// `size_mismatch` (folded unchanged) unless 2 rows and a multiple of 4 columns. Per frame:
/// never allocates, never throws.
template <typename DW>
[[nodiscard]] Status count_folds(const Eigen::MatrixBase<DW>& warped_stencil,
                                 Eigen::Index& folded) noexcept {
  if (warped_stencil.rows() != 2 || warped_stencil.cols() % 4 != 0) return Status::size_mismatch;
  Eigen::Index count = 0;
  for (Eigen::Index j = 0; j < warped_stencil.cols() / 4; ++j) {
    const auto dx = warped_stencil.col(4 * j) - warped_stencil.col(4 * j + 1);
    const auto dy = warped_stencil.col(4 * j + 2) - warped_stencil.col(4 * j + 3);
    const auto det = dx(0) * dy(1) - dx(1) * dy(0);
    // is_finite by its bits, so a lost (NaN) image counts as folded under -ffast-math too.
    if (!(det > 0 && netsketch::is_finite(det))) ++count;
  }
  folded = count;
  return Status::ok;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
