/// @file
/// Structure curves (the paper's level 1): single and double parabola models of a layout's curves,
/// fitted by least squares in each curve's end-point frame, evaluated, sampled at fixed curve
/// parameters (the U and V point sets of Eq. 9-10) and re-synthesised into landmarks.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/detail/report.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

// The curve model.
//
// Every curve has a LOCAL FRAME fixed by its two end points: origin at ends[0], x axis towards
// ends[1], unit length = the end-point distance L, y axis the x axis turned a quarter turn towards
// the image's top (with image y pointing down, (a_x, a_y) -> (a_y, -a_x)). So a local point
// (u, v) is the image point  P0 + u (P1 - P0) + v perp(P1 - P0),  perp(a) = (a_y, -a_x).
// For a frontal face v > 0 is "up": upper lids and brows have positive heights, the jaw and the
// lower lips negative ones.
//
// An arc is the parabola through both end points
//   B(t) = (t, 0) + 4 t (1 - t) c,   c = (d, h),
// a quadratic Bezier curve with its control point at (1/2 + 2d, 2h), so every parabola through
// the two end points is one of these. B(0) and B(1) are the end points; B(1/2) = (1/2 + d, h) is
// the point farthest from the chord: h is the apex HEIGHT (in units of L, signed), d the apex
// POSITION's offset from the chord's middle (d = 0: symmetric, y = 4 h t (1 - t)). The model is
// linear in c, which makes the expression difference (W_exp - W_neu) a plain vector difference.
//
// A single parabola has one arc; a double parabola an upper (arc 0) and a lower arc (arc 1) that
// share both end points, each with its own c.
//
// Fit: the end points are the end landmarks themselves (the curve passes through them); each arc's
// c and each interior landmark's curve parameter t_j minimise the orthogonal-distance least squares
//   sum_j |q_j - B(t_j)|^2 + rho d^2       (q_j the landmark in the local frame),
// solved by Levenberg-Marquardt with t eliminated by its Schur complement (a 2 x 2 solve per
// iteration), started from the chord-length parameterisation. t_j is free: it may leave [0, 1]
// (the jaw bulges outwards below the ears) and two landmarks may share it (a closed mouth puts
// the upper and lower inner-lip points on top of each other: the two arcs then coincide, which is
// a legitimate fit, not an error). rho (ParabolaSettings::apex_regularization) pulls an
// ill-determined apex position (an almost straight arc, where d barely moves any point) towards
// the symmetric one; 0 gives the pure least squares.
//
// THE PARAMETER VECTOR W^S (what level 1 blends and differences), curve by curve in the layout's
// order, curve k starting at curve_offset(k):
//   [ P0.x, P0.y, P1.x, P1.y,  d_0, h_0,  (d_1, h_1 for a double parabola) ]
// End points in image coordinates (they carry the face's location and scale); (d, h) per arc in
// the curve's local frame (scale-free). iBUG 68: 4 single (6 each) + 4 double (8 each) = 56.
//
// A DIFFERENCE of two parameter vectors (difference(), add_difference()) has the same layout but
// is expressed in the first vector's local frames: [du0 (2), du1 (2), dc_0 (2), (dc_1 (2))], where
// du0 and du1 are the end points' displacements in units of the curve's own end-point distance.
//
// CURVE COORDINATES of a landmark (fit's optional output, 3 x point_count): row 0 its curve
// parameter t, rows 1-2 its residual q_j - B(t_j) in the local frame. End points have t = 0 and 1
// and zero residual; landmarks on no curve get zeros (landmark_curve(j) < 0 tells them apart).
// synthesize(W, coordinates) rebuilds every curve landmark from W, so a landmark keeps its
// off-curve detail when the curve's parameters change.

/// Settings of the structure-curve fit.
struct ParabolaSettings {
  /// Levenberg-Marquardt iterations per arc at most (a safeguard: typical fits need 5-15).
  int max_iterations = 200;
  /// rho, the weight of d^2 (apex offset, in the curve's local units); 0 gives the pure least
  /// squares. The default steadies arcs the data barely determine: an iBUG eye arc has two
  /// interior points, so (c, t_0, t_1) interpolate them exactly, and unregularised a lid can fold
  /// back past its own corner; the default holds the apex near the middle of the chord for a
  /// residual of a small fraction of the arc's length, and barely moves curves with more points
  /// (docs/results.md section 4, "Level 1", has the measured figures).
  double apex_regularization = 1e-3;
};

namespace detail {

template <typename Scalar>
using Vec2 = Eigen::Matrix<Scalar, 2, 1>;

/// The largest number of interior points per arc: the fit keeps its per-point state on the stack.
inline constexpr int max_arc_points = 256;

template <typename Scalar>
Vec2<Scalar> perp(const Vec2<Scalar>& a) noexcept {
  return Vec2<Scalar>(a.y(), -a.x());
}

/// A curve's end-point frame: origin P0, axis P1 - P0 (length = the unit).
template <typename Scalar>
struct CurveFrame {
  Vec2<Scalar> origin;
  Vec2<Scalar> axis;

  Vec2<Scalar> to_image(const Vec2<Scalar>& l) const noexcept {
    return origin + l.x() * axis + l.y() * perp(axis);
  }
  /// The linear part only (a local displacement in image units).
  Vec2<Scalar> direction(const Vec2<Scalar>& l) const noexcept {
    return l.x() * axis + l.y() * perp(axis);
  }
  /// The inverse of direction().
  /// (Normalises by the length, taken with hypot, before the dot products: |axis|^2 overflows
  /// for coordinates beyond the square root of the largest Scalar, the length does not.)
  Vec2<Scalar> local_direction(const Vec2<Scalar>& d) const noexcept {
    const Scalar l = std::hypot(axis.x(), axis.y());
    const Vec2<Scalar> u = axis / l;
    return Vec2<Scalar>(d.dot(u) / l, d.dot(perp(u)) / l);
  }
  Vec2<Scalar> to_local(const Vec2<Scalar>& p) const noexcept { return local_direction(p - origin); }
};

template <typename Scalar>
constexpr Scalar bump(Scalar t) noexcept {
  return Scalar(4) * t * (Scalar(1) - t);
}

/// B(t) of the arc with parameter c, in the local frame.
template <typename Scalar>
Vec2<Scalar> arc_point(const Vec2<Scalar>& c, Scalar t) noexcept {
  const Scalar w = bump(t);
  return Vec2<Scalar>(t + w * c.x(), w * c.y());
}

/// dB/dt.
template <typename Scalar>
Vec2<Scalar> arc_tangent(const Vec2<Scalar>& c, Scalar t) noexcept {
  const Scalar dw = Scalar(4) - Scalar(8) * t;
  return Vec2<Scalar>(Scalar(1) + dw * c.x(), dw * c.y());
}

/// Fits one arc to the local points q[0..n) (n >= 1): c and t[0..n). Returns the number of
/// Levenberg-Marquardt iterations. Never fails for finite input, never allocates, never throws.
template <typename Scalar>
int fit_arc(const Vec2<Scalar>* q, int n, Scalar rho, int max_iterations, Vec2<Scalar>& c,
            Scalar* t) noexcept {
  using V = Vec2<Scalar>;
  // Chord-length parameterisation of the polyline P0, q_0, ..., q_{n-1}, P1: the usual start
  // of a parametric curve fit (the total is at least the chord, 1).
  Scalar total = Scalar(0);
  V prev = V::Zero();
  for (int j = 0; j < n; ++j) {
    total += (q[j] - prev).norm();
    t[j] = total;
    prev = q[j];
  }
  total += (V(Scalar(1), Scalar(0)) - prev).norm();
  for (int j = 0; j < n; ++j) t[j] /= total;

  // c for those t: the linear least squares (x and y decouple).
  Scalar sww = Scalar(0);
  V swr = V::Zero();
  for (int j = 0; j < n; ++j) {
    const Scalar w = bump(t[j]);
    sww += w * w;
    swr += w * (q[j] - V(t[j], Scalar(0)));
  }
  const Scalar tiny = std::numeric_limits<Scalar>::min() / std::numeric_limits<Scalar>::epsilon();
  c = sww > tiny ? V(swr.x() / (sww + rho), swr.y() / sww) : V::Zero();

  const auto cost_of = [&](const V& cc, const Scalar* tt) {
    Scalar s = rho * cc.x() * cc.x();
    for (int j = 0; j < n; ++j) s += (q[j] - arc_point(cc, tt[j])).squaredNorm();
    return s;
  };
  Scalar cost = cost_of(c, t);
  std::array<Scalar, max_arc_points> t_new;
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  // Near the minimum the Newton steps converge quadratically: a step of 1e-2 sqrt(eps) (1.5e-10
  // of the end-point distance in double) leaves an error far below it.
  const Scalar step_tol = Scalar(0.01) * std::sqrt(eps);
  Scalar mu = Scalar(1e-3);
  int it = 0;
  for (; it < max_iterations; ++it) {
    if (!(cost > tiny)) break;  // an exact fit
    // Newton step with Levenberg damping mu on the unknowns (dc, dt_j):
    //   [ (sum w_j^2 + mu) I + diag(rho, 0)   b_j      ] [dc ]   [ sum w_j r_j - (rho d, 0) ]
    //   [ b_j^T                              D_j + mu ] [dt_j] = [ B'_j . r_j               ]
    // with the exact second derivatives b_j = w_j B'_j - w'_j r_j, D_j = |B'_j|^2 + 8 r_j . c
    // (B is linear in c and quadratic in t): the Gauss-Newton terms alone converge only linearly
    // when the residuals are large, as the jaw's are. Where the exact D_j is not clearly positive
    // (far from a minimum) that point falls back to its Gauss-Newton terms. The t block is
    // diagonal: eliminate it.
    const auto newton_terms = [&](int j, V& b, Scalar& dj, Scalar& gt) {
      const Scalar w = bump(t[j]);
      const V tangent = arc_tangent(c, t[j]);
      const V r = q[j] - arc_point(c, t[j]);
      const Scalar gn = tangent.squaredNorm();
      const Scalar exact = gn + Scalar(8) * r.dot(c);
      if (exact > Scalar(0.1) * gn) {
        b = w * tangent - (Scalar(4) - Scalar(8) * t[j]) * r;
        dj = exact + mu;
      } else {
        b = w * tangent;
        dj = gn + mu;
      }
      gt = tangent.dot(r);
      return w;
    };
    Eigen::Matrix<Scalar, 2, 2> S = Eigen::Matrix<Scalar, 2, 2>::Zero();
    V rhs(-rho * c.x(), Scalar(0));
    Scalar sw2 = Scalar(0);
    for (int j = 0; j < n; ++j) {
      V b;
      Scalar dj, gt;
      const Scalar w = newton_terms(j, b, dj, gt);
      sw2 += w * w;
      S.noalias() -= (b / dj) * b.transpose();
      rhs += w * (q[j] - arc_point(c, t[j])) - b * (gt / dj);
    }
    S(0, 0) += sw2 + mu + rho;
    S(1, 1) += sw2 + mu;
    const Scalar det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
    if (!(det > tiny) || !(S(0, 0) > Scalar(0))) {
      mu *= Scalar(10);
      if (mu > Scalar(1e10)) break;
      continue;
    }
    const V dc((S(1, 1) * rhs.x() - S(0, 1) * rhs.y()) / det,
               (S(0, 0) * rhs.y() - S(1, 0) * rhs.x()) / det);
    Scalar max_step = dc.cwiseAbs().maxCoeff();
    for (int j = 0; j < n; ++j) {
      V b;
      Scalar dj, gt;
      (void)newton_terms(j, b, dj, gt);
      const Scalar dt = (gt - b.dot(dc)) / dj;
      t_new[static_cast<std::size_t>(j)] = t[j] + dt;
      max_step = std::max(max_step, std::abs(dt));
    }
    const V c_new = c + dc;
    const Scalar cost_new = cost_of(c_new, t_new.data());
    if (cost_new < cost) {
      const Scalar decrease = cost - cost_new;
      c = c_new;
      for (int j = 0; j < n; ++j) t[j] = t_new[static_cast<std::size_t>(j)];
      cost = cost_new;
      mu = std::max(mu * Scalar(0.1), Scalar(1e-12));
      if (max_step <= step_tol * (Scalar(1) + c.cwiseAbs().maxCoeff()) ||
          decrease <= eps * cost)
        break;
    } else {
      if (max_step <= step_tol) break;  // no representable progress is left
      mu *= Scalar(4);
      if (mu > Scalar(1e10)) break;
    }
  }
  return it;
}

}  // namespace detail

/// The structure curves of a layout: the parameter layout of W^S and the per-frame fit, evaluation,
/// sampling and re-synthesis on it. Immutable after construction (shareable across threads); every
/// per-frame call is noexcept, allocates nothing and leaves its outputs untouched on error.
template <typename Scalar_>
class StructureCurves {
  static_assert(std::is_floating_point_v<Scalar_>,
                "StructureCurves: Scalar must be a floating-point type");

 public:
  using Scalar = Scalar_;
  using Point = Eigen::Matrix<Scalar, 2, 1>;
  using Parameters = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Coordinates = Eigen::Matrix<Scalar, 3, Eigen::Dynamic>;
  static constexpr int max_arc_points = detail::max_arc_points;

  /// Offline. Throws netsketch::invalid_argument when the layout is invalid (check_layout), has
  /// no curves, puts one landmark on two curves, an arc has more than max_arc_points points, or a
  /// setting is out of range (max_iterations < 1, apex_regularization negative or not finite).
  /// Allocates.
  explicit StructureCurves(const Layout& layout, const ParabolaSettings& settings = {})
      : layout_(layout), settings_(settings) {
    check_layout(layout_);
    const auto prefix = [&] { return "layout " + detail::quoted(layout_.name) + ": "; };
    if (layout_.curves.empty())
      detail::raise_invalid_argument(prefix() + "has no structure curves",
                                     Status::invalid_parameter);
    if (settings_.max_iterations < 1)
      detail::raise_invalid_argument("settings.max_iterations: expected at least 1, got " +
                                         std::to_string(settings_.max_iterations),
                                     Status::invalid_parameter);
    if (!netsketch::is_finite(settings_.apex_regularization) || settings_.apex_regularization < 0.0)
      detail::raise_invalid_argument(
          "settings.apex_regularization: expected a finite number >= 0, got " +
              std::to_string(settings_.apex_regularization),
          Status::invalid_parameter);
    const std::size_t n = static_cast<std::size_t>(layout_.point_count);
    curve_of_.assign(n, -1);
    arc_of_.assign(n, -1);
    Eigen::Index offset = 0, arcs = 0;
    for (std::size_t k = 0; k < layout_.curves.size(); ++k) {
      const StructureCurve& curve = layout_.curves[k];
      const auto claim = [&](int j, int arc) {
        const std::size_t u = static_cast<std::size_t>(j);
        if (curve_of_[u] >= 0)
          detail::raise_invalid_argument(
              prefix() + "landmark " + std::to_string(j) + " is on curves " +
                  detail::quoted(layout_.curves[static_cast<std::size_t>(curve_of_[u])].name) +
                  " and " + detail::quoted(curve.name) +
                  " (structure curves need each landmark on one curve at most)",
              Status::invalid_parameter);
        curve_of_[u] = static_cast<int>(k);
        arc_of_[u] = arc;
      };
      claim(curve.ends[0], -1);
      claim(curve.ends[1], -1);
      for (int j : curve.upper) claim(j, 0);
      for (int j : curve.lower) claim(j, 1);
      for (const auto* list : {&curve.upper, &curve.lower})
        if (list->size() > static_cast<std::size_t>(max_arc_points))
          detail::raise_invalid_argument(
              prefix() + "curve " + detail::quoted(curve.name) + ": an arc has " +
                  std::to_string(list->size()) + " points, at most " +
                  std::to_string(max_arc_points) + " are supported",
              Status::invalid_parameter);
      offsets_.push_back(offset);
      arc_numbers_.push_back(arcs);
      const int a = curve.kind == CurveKind::double_parabola ? 2 : 1;
      offset += 4 + 2 * a;
      arcs += a;
    }
    parameter_count_ = offset;
    arc_total_ = arcs;
  }

  const Layout& layout() const noexcept { return layout_; }
  const ParabolaSettings& settings() const noexcept { return settings_; }
  Eigen::Index point_count() const noexcept { return layout_.point_count; }
  Eigen::Index curve_count() const noexcept {
    return static_cast<Eigen::Index>(layout_.curves.size());
  }
  /// Length of W^S (56 for iBUG 68).
  Eigen::Index parameter_count() const noexcept { return parameter_count_; }
  /// Where curve k's parameters start in W^S: [P0 (2), P1 (2), c_0 (2), c_1 (2)].
  Eigen::Index curve_offset(Eigen::Index k) const noexcept {
    return offsets_[static_cast<std::size_t>(k)];
  }
  /// 1 for a single parabola, 2 for a double one.
  int arc_count(Eigen::Index k) const noexcept {
    return curve(k).kind == CurveKind::double_parabola ? 2 : 1;
  }
  /// Arcs over all curves (12 for iBUG 68).
  Eigen::Index arc_total() const noexcept { return arc_total_; }
  /// The running number of curve k's arc `arc` over all arcs (the block order of sample()).
  Eigen::Index arc_number(Eigen::Index k, int arc) const noexcept {
    return arc_numbers_[static_cast<std::size_t>(k)] + arc;
  }
  const StructureCurve& curve(Eigen::Index k) const noexcept {
    return layout_.curves[static_cast<std::size_t>(k)];
  }
  /// The curve landmark j lies on, or -1.
  int landmark_curve(Eigen::Index j) const noexcept {
    return curve_of_[static_cast<std::size_t>(j)];
  }
  /// 0 (upper arc or single parabola) or 1 (lower arc) for an interior landmark, -1 for an end
  /// point or a landmark on no curve.
  int landmark_arc(Eigen::Index j) const noexcept { return arc_of_[static_cast<std::size_t>(j)]; }

  /// A zero W^S of the right length. Allocates.
  Parameters make_parameters() const { return Parameters::Zero(parameter_count_); }
  /// Zero curve coordinates (3 x point_count). Allocates.
  Coordinates make_coordinates() const { return Coordinates::Zero(3, layout_.point_count); }
  /// M curve parameters evenly inside (0, 1): t_m = (m + 1) / (M + 1). Leaving out 0 and 1 keeps
  /// a double parabola's shared end points from appearing twice in a sample (two coincident
  /// thin-plate-spline sources). Allocates.
  static Parameters interior_parameters(Eigen::Index m) {
    Parameters t(m);
    for (Eigen::Index i = 0; i < m; ++i)
      t(i) = static_cast<Scalar>(i + 1) / static_cast<Scalar>(m + 1);
    return t;
  }
  /// Columns written by sample() for M curve parameters: M per arc.
  Eigen::Index sample_count(Eigen::Index m) const noexcept { return m * arc_total_; }

  /// Validator for a face to fit: `size_mismatch` (not 2 x point_count), `non_finite_input`,
  /// `degenerate_input` (a curve's end points coincide). Never allocates, never throws.
  template <typename D>
  [[nodiscard]] Status validate(const Eigen::MatrixBase<D>& shape) const noexcept {
    return check_shape_impl("shape", shape, detail::IgnoreIssue{});
  }
  /// Throwing form, naming `name` ("shape: expected 68 landmarks, got 67", "shape: landmark 12
  /// is not finite", "shape: curve 'jaw': end points 0 and 16 coincide").
  template <typename D>
  void check(const Eigen::MatrixBase<D>& shape, const char* name = "shape") const {
    (void)check_shape_impl(name, shape, detail::RaiseIssue{});
  }

  /// Per frame: W^S of `shape` (2 x point_count) into `params` (parameter_count), and, in the
  /// second form, each landmark's curve coordinates (3 x point_count, see the top of this file).
  /// Status as validate(), plus `size_mismatch` for a wrongly sized output; outputs untouched on
  /// error. Never allocates, never throws.
  template <typename D, typename P>
  [[nodiscard]] Status fit(const Eigen::MatrixBase<D>& shape,
                           const Eigen::MatrixBase<P>& params) const noexcept {
    return fit_impl(shape, params, static_cast<Coordinates*>(nullptr));
  }
  template <typename D, typename P, typename C>
  [[nodiscard]] Status fit(const Eigen::MatrixBase<D>& shape, const Eigen::MatrixBase<P>& params,
                           const Eigen::MatrixBase<C>& coordinates) const noexcept {
    Eigen::MatrixBase<C>& coords = const_cast<Eigen::MatrixBase<C>&>(coordinates);
    if (coords.rows() != 3 || coords.cols() != layout_.point_count) return Status::size_mismatch;
    return fit_impl(shape, params, &coords);
  }
  /// Offline convenience: W^S of `shape`. Throws netsketch::invalid_argument as check().
  /// Allocates the result.
  template <typename D>
  Parameters fit(const Eigen::MatrixBase<D>& shape) const {
    check(shape);
    Parameters p = make_parameters();
    (void)fit(shape, p);
    return p;
  }

  /// Per frame: the point of curve k's arc `arc` at curve parameter t, in image coordinates, or
  /// NaNs for an index out of range or a wrongly sized `params`. No finiteness check. Never
  /// allocates, never throws.
  template <typename P>
  Point evaluate(const Eigen::MatrixBase<P>& params, Eigen::Index k, int arc,
                 Scalar t) const noexcept {
    Point out = Point::Constant(std::numeric_limits<Scalar>::quiet_NaN());
    (void)evaluate(params, k, arc, t, out);
    return out;
  }
  /// The same with a Status: `size_mismatch` (params), `invalid_parameter` (k or arc out of
  /// range), `non_finite_input` (t or the curve's parameters), `degenerate_input` (coincident end
  /// points); `out` untouched on error.
  template <typename P>
  [[nodiscard]] Status evaluate(const Eigen::MatrixBase<P>& params, Eigen::Index k, int arc,
                                Scalar t, Point& out) const noexcept {
    if (params.size() != parameter_count_) return Status::size_mismatch;
    if (k < 0 || k >= curve_count() || arc < 0 || arc >= arc_count(k))
      return Status::invalid_parameter;
    if (const Status s = check_curve_params(params, k); s != Status::ok) return s;
    if (!netsketch::is_finite(t)) return Status::non_finite_input;
    out = frame(params, k).to_image(detail::arc_point(arc_param(params, k, arc), t));
    return Status::ok;
  }

  /// Per frame: every arc of every curve at the M fixed curve parameters `t` into `out`
  /// (2 x sample_count(M)): arc a of curve k fills columns arc_number(k, a) * M + m. The same `t`
  /// on a source and a target face gives the corresponding point sets U and V of Eq. 9-10.
  /// `size_mismatch`, `non_finite_input`, `degenerate_input`; `out` untouched on error. Never
  /// allocates, never throws.
  template <typename P, typename T, typename O>
  [[nodiscard]] Status sample(const Eigen::MatrixBase<P>& params, const Eigen::MatrixBase<T>& t,
                              const Eigen::MatrixBase<O>& out_) const noexcept {
    Eigen::MatrixBase<O>& out = const_cast<Eigen::MatrixBase<O>&>(out_);
    const Eigen::Index m = t.size();
    if (params.size() != parameter_count_ || out.rows() != 2 || out.cols() != m * arc_total_)
      return Status::size_mismatch;
    if (!all_finite(t)) return Status::non_finite_input;
    if (const Status s = check_params(params); s != Status::ok) return s;
    for (Eigen::Index k = 0; k < curve_count(); ++k) {
      const detail::CurveFrame<Scalar> f = frame(params, k);
      for (int a = 0; a < arc_count(k); ++a) {
        const Point c = arc_param(params, k, a);
        const Eigen::Index base = arc_number(k, a) * m;
        for (Eigen::Index i = 0; i < m; ++i)
          out.col(base + i) = f.to_image(detail::arc_point(c, static_cast<Scalar>(t(i))));
      }
    }
    return Status::ok;
  }

  /// Per frame: rebuilds every curve landmark from W^S and its curve coordinates (fit's output):
  /// out_j = frame(B(t_j) + residual_j). Landmarks on no curve are left as they are in `out`.
  /// synthesize(fit(S), coordinates(S)) == S up to rounding. `size_mismatch`,
  /// `non_finite_input`, `degenerate_input`; `out` untouched on error. Never allocates, never
  /// throws.
  template <typename P, typename C, typename O>
  [[nodiscard]] Status synthesize(const Eigen::MatrixBase<P>& params,
                                  const Eigen::MatrixBase<C>& coordinates,
                                  const Eigen::MatrixBase<O>& out_) const noexcept {
    Eigen::MatrixBase<O>& out = const_cast<Eigen::MatrixBase<O>&>(out_);
    if (params.size() != parameter_count_ || coordinates.rows() != 3 ||
        coordinates.cols() != layout_.point_count || out.rows() != 2 ||
        out.cols() != layout_.point_count)
      return Status::size_mismatch;
    if (!all_finite(coordinates)) return Status::non_finite_input;
    if (const Status s = check_params(params); s != Status::ok) return s;
    for (Eigen::Index k = 0; k < curve_count(); ++k) {
      const StructureCurve& cv = curve(k);
      const detail::CurveFrame<Scalar> f = frame(params, k);
      const Eigen::Index o = curve_offset(k);
      out.col(cv.ends[0]) = Point(params(o), params(o + 1));
      out.col(cv.ends[1]) = Point(params(o + 2), params(o + 3));
      for (int a = 0; a < arc_count(k); ++a) {
        const Point c = arc_param(params, k, a);
        for (int j : (a == 0 ? cv.upper : cv.lower)) {
          const Point r(coordinates(1, j), coordinates(2, j));
          out.col(j) = f.to_image(detail::arc_point(c, static_cast<Scalar>(coordinates(0, j))) + r);
        }
      }
    }
    return Status::ok;
  }

  /// Per frame: the local-frame difference `to - from` (the expression change of Sec. level 1,
  /// W_exp - W_neu) into `delta` (parameter_count, the difference layout at the top of this file):
  /// the end points' displacements in `from`'s end-point frame in units of its end-point
  /// distance, and the arcs' c differences. `delta` may alias an input (each curve reads before
  /// it writes). `size_mismatch`, `non_finite_input`,
  /// `degenerate_input` (coincident end points in `from`); `delta` untouched on error. Never
  /// allocates, never throws.
  template <typename A, typename B, typename O>
  [[nodiscard]] Status difference(const Eigen::MatrixBase<A>& from, const Eigen::MatrixBase<B>& to,
                                  const Eigen::MatrixBase<O>& delta_) const noexcept {
    Eigen::MatrixBase<O>& delta = const_cast<Eigen::MatrixBase<O>&>(delta_);
    if (from.size() != parameter_count_ || to.size() != parameter_count_ ||
        delta.size() != parameter_count_)
      return Status::size_mismatch;
    if (!all_finite(to)) return Status::non_finite_input;
    if (const Status s = check_params(from); s != Status::ok) return s;
    for (Eigen::Index k = 0; k < curve_count(); ++k) {
      const Eigen::Index o = curve_offset(k);
      const detail::CurveFrame<Scalar> f = frame(from, k);
      const Point p0(static_cast<Scalar>(to(o)), static_cast<Scalar>(to(o + 1)));
      const Point p1(static_cast<Scalar>(to(o + 2)), static_cast<Scalar>(to(o + 3)));
      const Point old_p1(static_cast<Scalar>(from(o + 2)), static_cast<Scalar>(from(o + 3)));
      const Point from_p0(static_cast<Scalar>(from(o)), static_cast<Scalar>(from(o + 1)));
      // Displacements in the frame's linear part, so that no change is exactly zero.
      const Point d0 = f.local_direction(p0 - from_p0);
      const Point d1 = f.local_direction(p1 - old_p1);
      const Eigen::Index na = 2 * arc_count(k);
      Eigen::Matrix<Scalar, 4, 1> dc;
      for (Eigen::Index i = 0; i < na; ++i)
        dc(i) = static_cast<Scalar>(to(o + 4 + i)) - static_cast<Scalar>(from(o + 4 + i));
      delta(o) = d0.x();
      delta(o + 1) = d0.y();
      delta(o + 2) = d1.x();
      delta(o + 3) = d1.y();
      for (Eigen::Index i = 0; i < na; ++i) delta(o + 4 + i) = dc(i);
    }
    return Status::ok;
  }

  /// Per frame: `base` moved by a difference (difference()'s layout) expressed in `base`'s OWN
  /// end-point frames: out's end points are P + du (P1 - P0) + dv perp(P1 - P0) for P = P0, P1 of
  /// `base`, out's arcs c + dc. So an end-point motion scales with the curve it is applied to (a
  /// mouth 20% wider in the example gets 20% wider on any face) and turns with it. `out` may
  /// alias `base`. `size_mismatch`, `non_finite_input`, `degenerate_input`; `out` untouched on
  /// error. Never allocates, never throws.
  template <typename A, typename B, typename O>
  [[nodiscard]] Status add_difference(const Eigen::MatrixBase<A>& base,
                                      const Eigen::MatrixBase<B>& delta,
                                      const Eigen::MatrixBase<O>& out_) const noexcept {
    Eigen::MatrixBase<O>& out = const_cast<Eigen::MatrixBase<O>&>(out_);
    if (base.size() != parameter_count_ || delta.size() != parameter_count_ ||
        out.size() != parameter_count_)
      return Status::size_mismatch;
    if (!all_finite(delta)) return Status::non_finite_input;
    if (const Status s = check_params(base); s != Status::ok) return s;
    for (Eigen::Index k = 0; k < curve_count(); ++k) {
      const Eigen::Index o = curve_offset(k);
      const detail::CurveFrame<Scalar> f = frame(base, k);
      const Point p0 = f.origin + f.direction(Point(static_cast<Scalar>(delta(o)),
                                                    static_cast<Scalar>(delta(o + 1))));
      const Point q1 = Point(static_cast<Scalar>(base(o + 2)), static_cast<Scalar>(base(o + 3))) +
                       f.direction(Point(static_cast<Scalar>(delta(o + 2)),
                                         static_cast<Scalar>(delta(o + 3))));
      const Eigen::Index na = 2 * arc_count(k);
      Eigen::Matrix<Scalar, 4, 1> c;
      for (Eigen::Index i = 0; i < na; ++i)
        c(i) = static_cast<Scalar>(base(o + 4 + i)) + static_cast<Scalar>(delta(o + 4 + i));
      out(o) = p0.x();
      out(o + 1) = p0.y();
      out(o + 2) = q1.x();
      out(o + 3) = q1.y();
      for (Eigen::Index i = 0; i < na; ++i) out(o + 4 + i) = c(i);
    }
    return Status::ok;
  }

  /// Curve k's end-point frame read from W^S (no checks).
  template <typename P>
  detail::CurveFrame<Scalar> frame(const Eigen::MatrixBase<P>& params,
                                   Eigen::Index k) const noexcept {
    const Eigen::Index o = curve_offset(k);
    detail::CurveFrame<Scalar> f;
    f.origin = Point(static_cast<Scalar>(params(o)), static_cast<Scalar>(params(o + 1)));
    f.axis = Point(static_cast<Scalar>(params(o + 2)), static_cast<Scalar>(params(o + 3))) -
             f.origin;
    return f;
  }
  /// Curve k's arc parameter c = (d, h) read from W^S (no checks).
  template <typename P>
  Point arc_param(const Eigen::MatrixBase<P>& params, Eigen::Index k, int arc) const noexcept {
    const Eigen::Index o = curve_offset(k) + 4 + 2 * arc;
    return Point(static_cast<Scalar>(params(o)), static_cast<Scalar>(params(o + 1)));
  }

  /// Fits curve k of `shape` (already validated): writes its frame, its arcs' c and the local
  /// points and curve parameters of its interior landmarks (arc a's points at
  /// q[a * max_arc_points ...]). The building block of fit() and ParabolaOffset::apply. Never
  /// allocates, never throws.
  template <typename D>
  void fit_curve(const Eigen::MatrixBase<D>& shape, Eigen::Index k, detail::CurveFrame<Scalar>& f,
                 Point* c, Point* q, Scalar* t) const noexcept {
    const StructureCurve& cv = curve(k);
    f.origin = shape.col(cv.ends[0]).template cast<Scalar>();
    f.axis = Point(shape.col(cv.ends[1]).template cast<Scalar>()) - f.origin;
    for (int a = 0; a < arc_count(k); ++a) {
      const std::vector<int>& list = a == 0 ? cv.upper : cv.lower;
      Point* qa = q + a * max_arc_points;
      Scalar* ta = t + a * max_arc_points;
      const int n = static_cast<int>(list.size());
      for (int i = 0; i < n; ++i)
        qa[i] = f.to_local(shape.col(list[static_cast<std::size_t>(i)]).template cast<Scalar>());
      (void)detail::fit_arc(qa, n, static_cast<Scalar>(settings_.apex_regularization),
                            settings_.max_iterations, c[a], ta);
    }
  }

 private:
  template <typename D, typename Report>
  Status check_shape_impl(const char* name, const Eigen::MatrixBase<D>& shape,
                          Report report) const {
    if (shape.rows() != 2 || shape.cols() != layout_.point_count) {
      report(Status::size_mismatch, [&] {
        return std::string(name) + ": expected 2 x " + std::to_string(layout_.point_count) +
               " (" + std::to_string(layout_.point_count) + " landmarks), got " +
               std::to_string(shape.rows()) + " x " + std::to_string(shape.cols());
      });
      return Status::size_mismatch;
    }
    for (Eigen::Index j = 0; j < shape.cols(); ++j)
      if (!all_finite(shape.col(j))) {
        report(Status::non_finite_input, [&] {
          return std::string(name) + ": landmark " + std::to_string(j) + " is not finite";
        });
        return Status::non_finite_input;
      }
    for (Eigen::Index k = 0; k < curve_count(); ++k) {
      const StructureCurve& cv = curve(k);
      const Point a = shape.col(cv.ends[0]).template cast<Scalar>();
      const Point b = shape.col(cv.ends[1]).template cast<Scalar>();
      if (ends_coincide(a, b)) {
        report(Status::degenerate_input, [&] {
          return std::string(name) + ": curve " + detail::quoted(cv.name) + ": end points " +
                 std::to_string(cv.ends[0]) + " and " + std::to_string(cv.ends[1]) +
                 " coincide";
        });
        return Status::degenerate_input;
      }
    }
    return Status::ok;
  }

  static bool ends_coincide(const Point& a, const Point& b) noexcept {
    const Scalar ref = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
    // Relative only (no absolute floor on |b - a|^2, which underflows for tiny coordinates);
    // an infinite distance (overflow of b - a) is rejected too.
    const Scalar dist = std::hypot(b.x() - a.x(), b.y() - a.y());
    return !(dist > Scalar(64) * std::numeric_limits<Scalar>::epsilon() * ref) ||
           !(dist > Scalar(0)) || !netsketch::is_finite(dist);
  }

  template <typename P>
  Status check_curve_params(const Eigen::MatrixBase<P>& params, Eigen::Index k) const noexcept {
    const Eigen::Index o = curve_offset(k);
    const Eigen::Index len = 4 + 2 * arc_count(k);
    if (!all_finite(params.derived().segment(o, len))) return Status::non_finite_input;
    const detail::CurveFrame<Scalar> f = frame(params, k);
    if (ends_coincide(f.origin, Point(f.origin + f.axis))) return Status::degenerate_input;
    return Status::ok;
  }

  template <typename P>
  Status check_params(const Eigen::MatrixBase<P>& params) const noexcept {
    for (Eigen::Index k = 0; k < curve_count(); ++k)
      if (const Status s = check_curve_params(params, k); s != Status::ok) return s;
    return Status::ok;
  }

  template <typename D, typename P, typename C>
  Status fit_impl(const Eigen::MatrixBase<D>& shape, const Eigen::MatrixBase<P>& params_,
                  C* coords) const noexcept {
    Eigen::MatrixBase<P>& params = const_cast<Eigen::MatrixBase<P>&>(params_);
    if (params.size() != parameter_count_) return Status::size_mismatch;
    if (const Status s = validate(shape); s != Status::ok) return s;
    std::array<Point, 2 * max_arc_points> q;
    std::array<Scalar, 2 * max_arc_points> t;
    if (coords) coords->setZero();
    for (Eigen::Index k = 0; k < curve_count(); ++k) {
      const StructureCurve& cv = curve(k);
      detail::CurveFrame<Scalar> f;
      Point c[2];
      fit_curve(shape, k, f, c, q.data(), t.data());
      const Eigen::Index o = curve_offset(k);
      params(o) = f.origin.x();
      params(o + 1) = f.origin.y();
      params(o + 2) = static_cast<Scalar>(shape(0, cv.ends[1]));
      params(o + 3) = static_cast<Scalar>(shape(1, cv.ends[1]));
      for (int a = 0; a < arc_count(k); ++a) {
        params(o + 4 + 2 * a) = c[a].x();
        params(o + 5 + 2 * a) = c[a].y();
      }
      if (!coords) continue;
      (*coords)(0, cv.ends[1]) = Scalar(1);
      for (int a = 0; a < arc_count(k); ++a) {
        const std::vector<int>& list = a == 0 ? cv.upper : cv.lower;
        for (std::size_t i = 0; i < list.size(); ++i) {
          const std::size_t at = static_cast<std::size_t>(a * max_arc_points) + i;
          const Point r = q[at] - detail::arc_point(c[a], t[at]);
          (*coords)(0, list[i]) = t[at];
          (*coords)(1, list[i]) = r.x();
          (*coords)(2, list[i]) = r.y();
        }
      }
    }
    return Status::ok;
  }

  Layout layout_;
  ParabolaSettings settings_;
  std::vector<int> curve_of_;
  std::vector<int> arc_of_;
  std::vector<Eigen::Index> offsets_;
  std::vector<Eigen::Index> arc_numbers_;
  Eigen::Index parameter_count_ = 0;
  Eigen::Index arc_total_ = 0;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
