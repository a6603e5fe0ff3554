/// @file
/// DisplacementTransfer: Blanz's baseline, the source's displacement from its neutral face added
/// to the target's neutral face.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/detail/report.hpp>
#include <netsketch/detail/shape_model.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <cmath>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Blanz's displacement transfer, the paper's simplest baseline: per landmark,
///   out = target_neutral + (source_expression - source_neutral).
/// No database and no model of plausible faces: the source's motion (and its tracking noise, and
/// the shape difference between source and target faces) reaches the target unfiltered. It is the
/// Offset expression function (deformation/offset.hpp) learned on the source and applied to the
/// target, with the per-frame interface of the other models.
///
/// Offline: the constructor validates and copies both neutral faces, allocates and may throw.
/// Per frame: reconstruct() is noexcept, allocates nothing and leaves `out` untouched unless ok.
template <typename Scalar_>
class DisplacementTransfer {
 public:
  using Scalar = Scalar_;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;

  /// An empty transfer: reconstruct() returns not_initialized. Never allocates, never throws.
  DisplacementTransfer() = default;

  /// Offline, from the target's and the source's neutral faces (2 x n each, one layout, one
  /// frame). Allocates; throws netsketch::invalid_argument naming the argument for a wrong row
  /// count, no landmark, a non-finite landmark, or differing landmark counts.
  template <typename DT, typename DS>
  DisplacementTransfer(const Eigen::MatrixBase<DT>& target_neutral,
                       const Eigen::MatrixBase<DS>& source_neutral) {
    (void)check_(target_neutral, source_neutral, detail::RaiseIssue{});
    target_neutral_ = target_neutral.template cast<Scalar>();
    source_neutral_ = source_neutral.template cast<Scalar>();
  }

  /// The constructor's checks without throwing or allocating: `ok`, `size_mismatch`,
  /// `degenerate_input` (no landmark), `non_finite_input`.
  template <typename DT, typename DS>
  [[nodiscard]] static Status validate(const Eigen::MatrixBase<DT>& target_neutral,
                                       const Eigen::MatrixBase<DS>& source_neutral) noexcept {
    return check_(target_neutral, source_neutral, detail::IgnoreIssue{});
  }

  /// Per frame: out = target_neutral + (source_expression - source_neutral), 2 x n each. `out`
  /// may be a Map or a block and may alias `source_expression`. Returns `not_initialized`,
  /// `size_mismatch`, `non_finite_input` or `overflow`; `out` is untouched unless ok. Never
  /// allocates (for `source_expression` a matrix, Map, block or coefficient-wise expression;
  /// Eigen evaluates a matrix-product expression into a heap temporary at every coefficient
  /// read), never throws.
  template <typename DS, typename DO>
  [[nodiscard]] Status reconstruct(const Eigen::MatrixBase<DS>& source_expression,
                                   const Eigen::MatrixBase<DO>& out_) const noexcept {
    if (points() == 0) return Status::not_initialized;
    if (const Status s = detail::check_frame(source_expression, out_, points()); s != Status::ok)
      return s;
    // Checked before writing, so an overflow leaves out untouched without a staging buffer.
    for (Eigen::Index j = 0; j < points(); ++j)
      for (Eigen::Index i = 0; i < 2; ++i)
        if (!netsketch::is_finite(value_(source_expression, i, j)))
          return Status::overflow;
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);  // Maps, blocks
    for (Eigen::Index j = 0; j < points(); ++j)
      for (Eigen::Index i = 0; i < 2; ++i) out(i, j) = value_(source_expression, i, j);
    return Status::ok;
  }

  /// Landmarks n per face (0 when default-constructed).
  Eigen::Index points() const noexcept { return target_neutral_.cols(); }
  const Face& target_neutral() const noexcept { return target_neutral_; }
  const Face& source_neutral() const noexcept { return source_neutral_; }

 private:
  template <typename DS>
  Scalar value_(const Eigen::MatrixBase<DS>& source_expression, Eigen::Index i,
                Eigen::Index j) const noexcept {
    return target_neutral_(i, j) + (static_cast<Scalar>(source_expression(i, j)) -
                                    source_neutral_(i, j));
  }

  template <typename DT, typename DS, typename Report>
  static Status check_(const Eigen::MatrixBase<DT>& target_neutral,
                       const Eigen::MatrixBase<DS>& source_neutral, Report report) {
    if (const Status s = detail::check_model_face("target_neutral", target_neutral, -1, report);
        s != Status::ok)
      return s;
    return detail::check_model_face("source_neutral", source_neutral, target_neutral.cols(), report);
  }

  Face target_neutral_;
  Face source_neutral_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
