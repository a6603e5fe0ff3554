/// @file
/// ParabolaOffset: the expression function of the paper's level 1, a change of structure-curve
/// parameters (W_tar^exp = W_tar^neu + (W_i^exp - W_i^neu)) kept in each curve's own frame.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/deformation/concepts.hpp>
#include <netsketch/deformation/parabola.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The deformation on structure-curve parameters. Learned from a neighbour's neutral face (the
/// source) and its expression face (the target of fit); applied to any other face of the layout.
///
/// The change is read in the NEIGHBOUR's curve frames and replayed in the QUERY's own frames
/// (StructureCurves::difference / add_difference): each end point moves by its displacement
/// measured in units of its curve's end-point distance and turned with the curve, so a mouth that
/// widens by 12% in the example widens by 12% on a face of any size, position or roll; each arc's
/// (d, h) changes by the example's local difference. An image-space difference would instead move
/// a small face's mouth corners by a large face's pixels.
///
/// Landmarks are re-synthesised, not replaced: a query landmark keeps its curve parameter t_j and
/// its off-curve residual, so with ell_j its local position under its curve and w_j = 4 t_j (1 -
/// t_j) (0 at the end points),
///   out_j = F'(ell_j + w_j dc),
/// F' the curve's moved end-point frame and dc its arc's change. A zero change reproduces the
/// query exactly (bit for bit), however poorly the parabolas fit it.
///
/// Landmarks on no curve (iBUG's nose bridge 27-30) follow an ANCHOR curve: out_j =
/// F'(F^-1(q_j)), the similarity that takes the curve's end points to their moved positions. The
/// anchor is the curve with the most landmarks in the first component that contains j (the nose
/// bridge follows nose_base), else the curve whose chord is nearest to j in the source face.
template <typename Scalar_, int N = Eigen::Dynamic>
class ParabolaOffset {
 public:
  using Scalar = Scalar_;
  static constexpr int dimension = 2;
  using Points = Shape<Scalar, N, 2>;
  using Curves = StructureCurves<Scalar>;
  using Parameters = typename Curves::Parameters;
  using Point = typename Curves::Point;

  struct Workspace {
    Parameters expression;  ///< W_i^exp, the parameters of the last fitted target
    Parameters delta;       ///< W_i^exp - W_i^neu in the source's frames (difference layout)
  };

  /// Offline. `source` is the neighbour's neutral face (2 x layout.point_count). Throws
  /// netsketch::invalid_argument for an invalid layout (see StructureCurves), a layout whose
  /// point count is not N (fixed N), or a source with the wrong count, a non-finite landmark or
  /// coincident curve end points ("source: expected 2 x 68 (68 landmarks), got 2 x 67").
  /// Allocates.
  explicit ParabolaOffset(const Eigen::Ref<const Eigen::Matrix<Scalar, 2, Eigen::Dynamic>>& source,
                          const Layout& layout = ibug68(), const ParabolaSettings& settings = {})
      : curves_(checked_layout(layout), settings), source_(checked_source(curves_, source)) {
    source_params_ = curves_.fit(source_);
    const Eigen::Index n = curves_.point_count();
    anchor_.assign(static_cast<std::size_t>(n), -1);
    anchored_.resize(static_cast<std::size_t>(curves_.curve_count()));
    for (Eigen::Index j = 0; j < n; ++j) {
      int k = curves_.landmark_curve(j);
      if (k < 0) {
        k = component_anchor(j);
        if (k < 0) k = nearest_chord(j);
        anchored_[static_cast<std::size_t>(k)].push_back(static_cast<int>(j));
      }
      anchor_[static_cast<std::size_t>(j)] = k;
    }
  }

  const Curves& curves() const noexcept { return curves_; }
  const Points& source() const noexcept { return source_; }
  /// W_i^neu, the source's structure-curve parameters.
  const Parameters& source_parameters() const noexcept { return source_params_; }
  /// The curve whose frame moves landmark j (its own curve, or its anchor).
  int anchor_curve(Eigen::Index j) const noexcept { return anchor_[static_cast<std::size_t>(j)]; }

  /// A workspace holding the zero change (apply is the identity until a fit). Allocates.
  Workspace make_workspace() const {
    return Workspace{source_params_, Parameters::Zero(curves_.parameter_count())};
  }

  /// Per frame: learns the change from the source to `target` (the neighbour's expression face,
  /// normalised with its NEUTRAL face's transform). `size_mismatch`, `non_finite_input`,
  /// `degenerate_input` (coincident end points); `ws` untouched unless ok. Never allocates.
  template <typename D>
  [[nodiscard]] Status fit(const Eigen::MatrixBase<D>& target, Workspace& ws) const noexcept {
    if (ws.expression.size() != curves_.parameter_count() ||
        ws.delta.size() != curves_.parameter_count())
      return Status::size_mismatch;
    if (const Status s = curves_.validate(target); s != Status::ok) return s;
    if (const Status s = curves_.fit(target, ws.expression); s != Status::ok) return s;
    return curves_.difference(source_params_, ws.expression, ws.delta);
  }

  /// Per frame: `query` (2 x point_count, another face's neutral landmarks) with the learned
  /// change applied in its own curve frames (see the class comment) into `out`, which may be
  /// `query` itself. `size_mismatch`, `non_finite_input`, `degenerate_input`; `out` untouched on
  /// error. Never allocates (the per-curve fit state lives on the stack), never throws.
  template <typename DQ, typename DO>
  [[nodiscard]] Status apply(const Workspace& ws, const Eigen::MatrixBase<DQ>& query,
                             const Eigen::MatrixBase<DO>& out_) const noexcept {
    // const_cast: Eigen's documented way to accept blocks and Maps as outputs.
    Eigen::MatrixBase<DO>& out = const_cast<Eigen::MatrixBase<DO>&>(out_);
    const Eigen::Index n = curves_.point_count();
    if (ws.delta.size() != curves_.parameter_count() || out.rows() != 2 || out.cols() != n)
      return Status::size_mismatch;
    if (const Status s = curves_.validate(query); s != Status::ok) return s;
    if (!all_finite(ws.delta)) return Status::non_finite_input;
    constexpr int cap = Curves::max_arc_points;
    std::array<Point, 2 * cap> local;
    std::array<Scalar, 2 * cap> t;
    for (Eigen::Index k = 0; k < curves_.curve_count(); ++k) {
      const StructureCurve& cv = curves_.curve(k);
      const Eigen::Index o = curves_.curve_offset(k);
      // Everything curve k reads from the query is read here, before any of its columns is
      // written: that is what lets `out` alias `query`.
      detail::CurveFrame<Scalar> fq;
      Point c[2];
      curves_.fit_curve(query, k, fq, c, local.data(), t.data());
      detail::CurveFrame<Scalar> fo;
      fo.origin = fq.origin + fq.direction(Point(ws.delta(o), ws.delta(o + 1)));
      const Point p1o = Point(query.col(cv.ends[1]).template cast<Scalar>()) +
                        fq.direction(Point(ws.delta(o + 2), ws.delta(o + 3)));
      fo.axis = p1o - fo.origin;
      const Point shift = fo.origin - fq.origin;
      for (int a = 0; a < curves_.arc_count(k); ++a) {
        const Point dc(ws.delta(o + 4 + 2 * a), ws.delta(o + 5 + 2 * a));
        const std::vector<int>& list = a == 0 ? cv.upper : cv.lower;
        for (std::size_t i = 0; i < list.size(); ++i) {
          const std::size_t at = static_cast<std::size_t>(a * cap) + i;
          const Point ell = local[at];
          const Point moved = ell + detail::bump(t[at]) * dc;
          // q + (F'(moved) - F(ell)), written so that a zero change is exactly the query.
          const Point q = query.col(list[i]).template cast<Scalar>();
          out.col(list[i]) = q + shift + (fo.direction(moved) - fq.direction(ell));
        }
      }
      for (int j : anchored_[static_cast<std::size_t>(k)]) {
        const Point q = query.col(j).template cast<Scalar>();
        const Point ell = fq.to_local(q);
        out.col(j) = q + shift + (fo.direction(ell) - fq.direction(ell));
      }
      out.col(cv.ends[0]) = fo.origin;
      out.col(cv.ends[1]) = p1o;
    }
    return Status::ok;
  }

  /// Per frame, in parameter space (level 1's special case 2): `params` (a face's W^S) with the
  /// learned change added in its own frames, W' = W (+) (W_i^exp - W_i^neu), into `out`
  /// (parameter_count; may alias `params`). StructureCurves::add_difference's Status; never
  /// allocates, never throws.
  template <typename DP, typename DO>
  [[nodiscard]] Status apply_parameters(const Workspace& ws, const Eigen::MatrixBase<DP>& params,
                                        const Eigen::MatrixBase<DO>& out) const noexcept {
    if (ws.delta.size() != curves_.parameter_count()) return Status::size_mismatch;
    return curves_.add_difference(params, ws.delta, out);
  }

 private:
  static const Layout& checked_layout(const Layout& layout) {
    if (N != Eigen::Dynamic && layout.point_count != N)
      detail::raise_invalid_argument("layout " + detail::quoted(layout.name) + ": has " +
                                         std::to_string(layout.point_count) +
                                         " points, the policy was instantiated for N = " +
                                         std::to_string(N),
                                     Status::size_mismatch);
    return layout;
  }

  static Points checked_source(
      const Curves& curves,
      const Eigen::Ref<const Eigen::Matrix<Scalar, 2, Eigen::Dynamic>>& source) {
    curves.check(source, "source");
    return Points(source);
  }

  int component_anchor(Eigen::Index j) const {
    for (const Component& comp : curves_.layout().components) {
      bool contains = false;
      for (int p : comp.points) contains = contains || p == j;
      if (!contains) continue;
      int best = -1;
      int best_count = 0;
      for (Eigen::Index k = 0; k < curves_.curve_count(); ++k) {
        int count = 0;
        for (int p : comp.points) count += curves_.landmark_curve(p) == k;
        if (count > best_count) {
          best = static_cast<int>(k);
          best_count = count;
        }
      }
      return best;  // the first component containing j decides
    }
    return -1;
  }

  int nearest_chord(Eigen::Index j) const {
    const Point p = source_.col(j);
    int best = 0;
    Scalar best_d = std::numeric_limits<Scalar>::infinity();
    for (Eigen::Index k = 0; k < curves_.curve_count(); ++k) {
      const detail::CurveFrame<Scalar> f = curves_.frame(source_params_, k);
      Scalar u = f.to_local(p).x();
      u = u < Scalar(0) ? Scalar(0) : (u > Scalar(1) ? Scalar(1) : u);
      const Scalar d = (p - (f.origin + u * f.axis)).norm();
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(k);
      }
    }
    return best;
  }

  Curves curves_;
  Points source_;
  Parameters source_params_;
  std::vector<int> anchor_;
  std::vector<std::vector<int>> anchored_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
