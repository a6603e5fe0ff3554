/// @file
/// Offset: the displacement transfer F(S) = S + (S_exp - S_neu), the simplest expression function.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/deformation/concepts.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Learns the per-point displacement from the source points (a neighbour's neutral face) to the
/// target points (its expression face) and adds it to query points in the same layout: Blanz's
/// displacement transfer and the simplest F_i of the NET model. The query must have the source's
/// point count (the displacement is per landmark).
template <typename Scalar_, int N = Eigen::Dynamic, int Dim = 2>
class Offset {
 public:
  using Scalar = Scalar_;
  static constexpr int dimension = Dim;
  using Points = Shape<Scalar, N, Dim>;

  struct Workspace {
    Points displacement;
  };

  /// Offline. Throws netsketch::invalid_argument for a non-finite source or a wrong count.
  explicit Offset(const Eigen::Ref<const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>>& source)
      : source_(checked(source)) {}

  Eigen::Index size() const noexcept { return source_.cols(); }
  const Points& source() const noexcept { return source_; }

  /// The only allocation besides the constructor (Dynamic sizes).
  Workspace make_workspace() const { return Workspace{Points::Zero(Dim, source_.cols())}; }

  /// Learns target - source. Never allocates (workspace from make_workspace); `ws` is untouched
  /// unless ok.
  template <typename D>
  [[nodiscard]] Status fit(const Eigen::MatrixBase<D>& target, Workspace& ws) const noexcept {
    if (target.rows() != Dim || target.cols() != source_.cols() ||
        ws.displacement.cols() != source_.cols())
      return Status::size_mismatch;
    if (!all_finite(target)) return Status::non_finite_input;
    ws.displacement = target.template cast<Scalar>() - source_;
    return Status::ok;
  }

  /// out = query + displacement. `out` may alias `query`. Never allocates.
  template <typename DQ, typename DO>
  [[nodiscard]] Status apply(const Workspace& ws, const Eigen::MatrixBase<DQ>& query,
                             const Eigen::MatrixBase<DO>& out_) const noexcept {
    // const_cast: Eigen's documented way to accept blocks and Maps as outputs.
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    if (query.rows() != Dim || query.cols() != ws.displacement.cols() ||
        out.rows() != Dim || out.cols() != query.cols())
      return Status::size_mismatch;
    if (!all_finite(query)) return Status::non_finite_input;
    for (Eigen::Index j = 0; j < query.cols(); ++j)
      for (Eigen::Index i = 0; i < Dim; ++i)
        out(i, j) = static_cast<Scalar>(query(i, j)) + ws.displacement(i, j);
    return Status::ok;
  }

 private:
  // Checks before the copy: a fixed-size member cannot even hold a wrong-sized source.
  static const Eigen::Ref<const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>>& checked(
      const Eigen::Ref<const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>>& source) {
    check_shape("source", source, N == Eigen::Dynamic ? -1 : N);
    if (source.cols() == 0)
      detail::raise_invalid_argument("source: expected at least 1 landmark, got 0",
                                     Status::degenerate_input);
    return source;
  }

  Points source_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
