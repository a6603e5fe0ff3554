/// @file
/// Similarity transforms, their estimators (two points, weighted Procrustes) and the paper's
/// canonical eye-corner frame that every example face is normalised into.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/detail/report.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>
#include <string>
#include <type_traits>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// x -> s R x + t with s > 0 and R a proper rotation (det +1): the transform the paper aligns faces
/// with. Dim is 2 (faces in the image) or 3 (the ICT model). The members are private so that every
/// Similarity in existence satisfies s > 0 and R^T R = I; the checked constructors and `assign`
/// are the only ways in.
template <typename Scalar, int Dim = 2>
class Similarity {
  static_assert(std::is_floating_point_v<Scalar>,
                "Similarity: Scalar must be a floating-point type");
  static_assert(Dim == 2 || Dim == 3, "Similarity: Dim must be 2 or 3");

 public:
  using Rotation = Eigen::Matrix<Scalar, Dim, Dim>;
  using Vector = Eigen::Matrix<Scalar, Dim, 1>;
  using Homogeneous = Eigen::Matrix<Scalar, Dim + 1, Dim + 1>;

  /// The identity. Never allocates, never throws.
  Similarity() noexcept
      : scale_(Scalar(1)), rotation_(Rotation::Identity()), translation_(Vector::Zero()) {}

  /// From its parts. Throws netsketch::invalid_argument when the scale is not finite and positive,
  /// the rotation is not orthonormal with det +1 (to about sqrt(epsilon)), or a part is not
  /// finite. Never allocates except to build that message.
  Similarity(Scalar scale, const Rotation& rotation, const Vector& translation) {
    (void)assign_impl(scale, rotation, translation, detail::RaiseIssue{});
  }

  /// 2D only: from a scale, a counter-clockwise angle in radians and a translation. Throws like
  /// the constructor above.
  template <int D = Dim, std::enable_if_t<D == 2, int> = 0>
  Similarity(Scalar scale, Scalar angle, const Vector& translation) {
    Rotation r;
    r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    (void)assign_impl(scale, r, translation, detail::RaiseIssue{});
  }

  /// The identity. Never allocates, never throws.
  static Similarity identity() noexcept { return Similarity(); }

  /// Replaces the parts after the same checks as the constructor: `ok`, `non_finite_input`, or
  /// `invalid_parameter` (scale <= 0, R not a rotation); *this is unchanged on error. Never
  /// allocates, never throws.
  [[nodiscard]] Status assign(Scalar scale, const Rotation& rotation,
                              const Vector& translation) noexcept {
    return assign_impl(scale, rotation, translation, detail::IgnoreIssue{});
  }

  Scalar scale() const noexcept { return scale_; }
  const Rotation& rotation() const noexcept { return rotation_; }
  const Vector& translation() const noexcept { return translation_; }

  /// The (Dim+1) x (Dim+1) homogeneous matrix [s R, t; 0, 1]. Never allocates, never throws.
  Homogeneous matrix() const noexcept {
    Homogeneous h = Homogeneous::Identity();
    h.template topLeftCorner<Dim, Dim>() = scale_ * rotation_;
    h.template topRightCorner<Dim, 1>() = translation_;
    return h;
  }

  /// The inverse, x -> (1/s) R^T (x - t). Never allocates, never throws.
  Similarity inverse() const noexcept {
    Similarity inv;
    inv.scale_ = Scalar(1) / scale_;
    inv.rotation_ = rotation_.transpose();
    inv.translation_ = -(inv.scale_ * (inv.rotation_ * translation_));
    return inv;
  }

  /// Composition: (a * b)(x) = a(b(x)), so b is applied first. Never allocates, never throws.
  friend Similarity operator*(const Similarity& a, const Similarity& b) noexcept {
    Similarity c;
    c.scale_ = a.scale_ * b.scale_;
    c.rotation_ = a.rotation_ * b.rotation_;
    c.translation_ = a.scale_ * (a.rotation_ * b.translation_) + a.translation_;
    return c;
  }

  /// Per frame: out = s R points + t, column by column (Dim x N, any N). `out` may be `points`
  /// itself (each column is read before it is written). Returns `size_mismatch` when out is not
  /// Dim x points.cols(), `non_finite_input` for a NaN or infinity in points; `out` is unchanged
  /// on error. Never allocates, never throws.
  template <typename In, typename Out>
  [[nodiscard]] Status apply(const Eigen::MatrixBase<In>& points,
                             Eigen::MatrixBase<Out>& out) const noexcept {
    static_assert(
        std::is_same_v<typename In::Scalar, Scalar> && std::is_same_v<typename Out::Scalar, Scalar>,
        "Similarity::apply: points and out must have the transform's Scalar");
    if (points.rows() != Dim || out.rows() != Dim || out.cols() != points.cols())
      return Status::size_mismatch;
    if (!all_finite(points)) return Status::non_finite_input;
    const Rotation sr = scale_ * rotation_;
    for (Eigen::Index j = 0; j < points.cols(); ++j) {
      const Vector p = points.col(j);
      out.col(j).noalias() = sr * p + translation_;
    }
    return Status::ok;
  }
  /// The same, for an output that is a temporary view (`m.leftCols(68)`, an Eigen::Map).
  template <typename In, typename Out>
  [[nodiscard]] Status apply(const Eigen::MatrixBase<In>& points,
                             Eigen::MatrixBase<Out>&& out) const noexcept {
    return apply(points, out);
  }

  /// Convenience: the expression s R points + t, evaluated when assigned. It refers to *this and
  /// to `points`, so assign it before either goes away. No checks; evaluating it into dynamic
  /// storage allocates (use the two-argument apply in per-frame code). Never throws.
  template <typename In>
  auto apply(const Eigen::MatrixBase<In>& points) const noexcept {
    return ((scale_ * rotation_) * points.derived()).colwise() + translation_;
  }

  /// The same transform in another Scalar. Never allocates, never throws.
  template <typename NewScalar>
  Similarity<NewScalar, Dim> cast() const noexcept {
    Similarity<NewScalar, Dim> c;
    c.scale_ = static_cast<NewScalar>(scale_);
    c.rotation_ = rotation_.template cast<NewScalar>();
    c.translation_ = translation_.template cast<NewScalar>();
    return c;
  }

  /// True when the homogeneous matrices agree to `precision` (Eigen's isApprox, relative).
  bool is_approx(const Similarity& other,
                 Scalar precision = Eigen::NumTraits<Scalar>::dummy_precision()) const noexcept {
    return matrix().isApprox(other.matrix(), precision);
  }

 private:
  template <typename, int>
  friend class Similarity;

  template <typename Report>
  Status assign_impl(Scalar scale, const Rotation& rotation, const Vector& translation,
                     Report report) {
    if (!netsketch::is_finite(scale) || !all_finite(rotation) || !all_finite(translation)) {
      report(Status::non_finite_input,
             [] { return std::string("similarity: a part is not finite"); });
      return Status::non_finite_input;
    }
    if (!(scale > Scalar(0))) {
      report(Status::invalid_parameter,
             [&] { return "scale: expected a positive number, got " + std::to_string(scale); });
      return Status::invalid_parameter;
    }
    // sqrt(epsilon): loose enough for a rotation assembled from rounded cos/sin or an SVD, tight
    // enough to reject a shear or a scale folded into R.
    const Scalar tol = std::sqrt(std::numeric_limits<Scalar>::epsilon());
    const Scalar orth =
        (rotation.transpose() * rotation - Rotation::Identity()).cwiseAbs().maxCoeff();
    const Scalar det = rotation.determinant();
    if (!(orth <= tol) || !(det > Scalar(0))) {
      report(Status::invalid_parameter, [&] {
        return "rotation: expected an orthonormal matrix with determinant +1, got "
               "max|R^T R - I| = " + std::to_string(orth) + ", det = " + std::to_string(det);
      });
      return Status::invalid_parameter;
    }
    scale_ = scale;
    rotation_ = rotation;
    translation_ = translation;
    return Status::ok;
  }

  Scalar scale_;
  Rotation rotation_;
  Vector translation_;
};

/// The paper's aligned frame: faces are scaled, rotated and moved so that the layout's outer eye
/// corners (Layout::eye_corners, 36 and 45 in iBUG 68) land on these targets of a 300 x 300 image
/// (y down, as in the photos). The subject's right eye is on the image's left.
struct CanonicalFrame {
  double width = 300.0;
  double height = 300.0;
  Eigen::Vector2d right_eye_target{90.0, 110.0};  ///< where eye_corners[0] goes
  Eigen::Vector2d left_eye_target{210.0, 110.0};  ///< where eye_corners[1] goes
};

/// A neutral and an expression face in the canonical frame, and the one transform (the
/// neutral's) that took both there.
template <typename Scalar, int N = Eigen::Dynamic>
struct NormalizedPair {
  Shape<Scalar, N> neutral;
  Shape<Scalar, N> expression;
  Similarity<Scalar, 2> transform;
};

namespace detail {

/// Relative tolerance below which two points (or a whole point set) count as coincident: a few
/// dozen roundings of the coordinates' magnitude. dlib's integer pixels coincide exactly.
template <typename Scalar>
constexpr Scalar coincidence_tolerance() noexcept {
  return Scalar(64) * std::numeric_limits<Scalar>::epsilon();
}

template <typename Scalar>
bool points_coincide(const Eigen::Matrix<Scalar, 2, 1>& a,
                     const Eigen::Matrix<Scalar, 2, 1>& b) noexcept {
  const Scalar ref = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  return (b - a).norm() <= coincidence_tolerance<Scalar>() * ref;
}

enum class TwoPointIssue {
  none,
  p0_not_finite,
  p1_not_finite,
  q0_not_finite,
  q1_not_finite,
  p_coincide,
  q_coincide
};

/// The exact similarity with p0 -> q0, p1 -> q1, read as the complex ratio (q1 - q0) / (p1 - p0).
/// Never allocates, never throws; `out` unchanged unless `none` is returned.
template <typename Scalar>
TwoPointIssue two_point_core(const Eigen::Matrix<Scalar, 2, 1>& p0,
                             const Eigen::Matrix<Scalar, 2, 1>& p1,
                             const Eigen::Matrix<Scalar, 2, 1>& q0,
                             const Eigen::Matrix<Scalar, 2, 1>& q1,
                             Similarity<Scalar, 2>& out) noexcept {
  if (!all_finite(p0)) return TwoPointIssue::p0_not_finite;
  if (!all_finite(p1)) return TwoPointIssue::p1_not_finite;
  if (!all_finite(q0)) return TwoPointIssue::q0_not_finite;
  if (!all_finite(q1)) return TwoPointIssue::q1_not_finite;
  if (points_coincide(p0, p1)) return TwoPointIssue::p_coincide;
  if (points_coincide(q0, q1)) return TwoPointIssue::q_coincide;
  const Eigen::Matrix<Scalar, 2, 1> dp = p1 - p0;
  const Eigen::Matrix<Scalar, 2, 1> dq = q1 - q0;
  const Scalar den = dp.squaredNorm();
  const Scalar re = (dp.x() * dq.x() + dp.y() * dq.y()) / den;
  const Scalar im = (dp.x() * dq.y() - dp.y() * dq.x()) / den;
  const Scalar s = std::hypot(re, im);
  typename Similarity<Scalar, 2>::Rotation r;
  r << re / s, -im / s, im / s, re / s;
  // Anchored at the midpoints, so the rounding error is shared by both points instead of piling
  // up on p1.
  const Eigen::Matrix<Scalar, 2, 1> t =
      Scalar(0.5) * (q0 + q1) - s * (r * (Scalar(0.5) * (p0 + p1)));
  // The inputs are finite and distinct, so s > 0 and r is a rotation up to rounding.
  return out.assign(s, r, t) == Status::ok ? TwoPointIssue::none : TwoPointIssue::q_coincide;
}

inline Status to_status(TwoPointIssue issue) noexcept {
  switch (issue) {
    case TwoPointIssue::none:
      return Status::ok;
    case TwoPointIssue::p0_not_finite:
    case TwoPointIssue::p1_not_finite:
    case TwoPointIssue::q0_not_finite:
    case TwoPointIssue::q1_not_finite:
      return Status::non_finite_input;
    case TwoPointIssue::p_coincide:
    case TwoPointIssue::q_coincide:
      return Status::degenerate_input;
  }
  return Status::degenerate_input;
}

inline std::string two_point_message(TwoPointIssue issue) {
  switch (issue) {
    case TwoPointIssue::none:
      return "ok";
    case TwoPointIssue::p0_not_finite:
      return "p0: not finite";
    case TwoPointIssue::p1_not_finite:
      return "p1: not finite";
    case TwoPointIssue::q0_not_finite:
      return "q0: not finite";
    case TwoPointIssue::q1_not_finite:
      return "q1: not finite";
    case TwoPointIssue::p_coincide:
      return "p0, p1: the points coincide";
    case TwoPointIssue::q_coincide:
      return "q0, q1: the points coincide";
  }
  return "unknown";
}

template <typename D>
constexpr int points_dim() noexcept {
  static_assert(D::RowsAtCompileTime == 2 || D::RowsAtCompileTime == 3,
                "alignment: points must be a Dim x N matrix with Dim = 2 or 3 fixed at compile "
                "time (netsketch::Shape<Scalar, N, Dim>)");
  return D::RowsAtCompileTime;
}

/// The null weights pointer of the unweighted Procrustes (a vector type, so the weighted code
/// path's checks compile for it).
template <typename Scalar>
constexpr const Eigen::MatrixBase<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>* no_weights() noexcept {
  return nullptr;
}

/// Weighted least squares: argmin over s > 0, R in SO(Dim), t of sum_j w_j |s R x_j + t - y_j|^2
/// (Umeyama 1991, with the reflection excluded). `weights` is null for unit weights. The one
/// implementation behind the noexcept and the throwing forms.
template <typename S, typename T, typename W, typename Report>
Status procrustes_impl(const Eigen::MatrixBase<S>& source, const Eigen::MatrixBase<T>& target,
                       const Eigen::MatrixBase<W>* weights,
                       Similarity<typename S::Scalar, points_dim<S>()>& out, Report report) {
  using Scalar = typename S::Scalar;
  constexpr int Dim = points_dim<S>();
  using Vec = Eigen::Matrix<Scalar, Dim, 1>;
  using Mat = Eigen::Matrix<Scalar, Dim, Dim>;
  static_assert(points_dim<T>() == Dim,
                "similarity_procrustes: source and target dimensions differ");
  static_assert(std::is_same_v<typename T::Scalar, Scalar>,
                "similarity_procrustes: source and target must have the same Scalar");
  static_assert(W::IsVectorAtCompileTime, "similarity_procrustes: weights must be a vector");
  const Eigen::Index n = source.cols();

  if (target.cols() != n) {
    report(Status::size_mismatch, [&] {
      return "target: expected " + std::to_string(n) + " landmarks, got " +
             std::to_string(target.cols());
    });
    return Status::size_mismatch;
  }
  if (weights && weights->size() != n) {
    report(Status::size_mismatch, [&] {
      return "weights: expected " + std::to_string(n) + " weights, got " +
             std::to_string(weights->size());
    });
    return Status::size_mismatch;
  }
  if (n == 0) {
    report(Status::degenerate_input, [] { return std::string("source: no landmarks"); });
    return Status::degenerate_input;
  }
  const auto check_finite = [&](const char* name, const auto& m) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      if (!all_finite(m.col(j))) {
        report(Status::non_finite_input, [&] {
          return std::string(name) + ": landmark " + std::to_string(j) + " is not finite";
        });
        return false;
      }
    return true;
  };
  if (!check_finite("source", source) || !check_finite("target", target))
    return Status::non_finite_input;
  const auto w = [&](Eigen::Index j) -> Scalar {
    return weights ? static_cast<Scalar>(weights->coeff(j)) : Scalar(1);
  };
  Scalar total = Scalar(0);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Scalar wj = w(j);
    if (!netsketch::is_finite(wj)) {
      report(Status::non_finite_input,
             [&] { return "weights: weight " + std::to_string(j) + " is not finite"; });
      return Status::non_finite_input;
    }
    if (wj < Scalar(0)) {
      report(Status::invalid_parameter, [&] {
        return "weights: weight " + std::to_string(j) + " is negative (" + std::to_string(wj) + ")";
      });
      return Status::invalid_parameter;
    }
    total += wj;
  }
  if (!(total > Scalar(0))) {
    report(Status::degenerate_input, [] { return std::string("weights: all weights are zero"); });
    return Status::degenerate_input;
  }

  Vec mu_s = Vec::Zero(), mu_t = Vec::Zero();
  Scalar ref_s = Scalar(0), ref_t = Scalar(0);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Scalar wj = w(j);
    if (wj == Scalar(0)) continue;
    mu_s += wj * source.col(j);
    mu_t += wj * target.col(j);
    ref_s = std::max(ref_s, source.col(j).cwiseAbs().maxCoeff());
    ref_t = std::max(ref_t, target.col(j).cwiseAbs().maxCoeff());
  }
  mu_s /= total;
  mu_t /= total;
  // Centred second moments: var_s, var_t and the cross-covariance sigma = E[(y - mu_t)(x -
  // mu_s)^T].
  Scalar var_s = Scalar(0), var_t = Scalar(0);
  Mat sigma = Mat::Zero();
  for (Eigen::Index j = 0; j < n; ++j) {
    const Scalar wj = w(j);
    if (wj == Scalar(0)) continue;
    const Vec a = source.col(j) - mu_s;
    const Vec b = target.col(j) - mu_t;
    var_s += wj * a.squaredNorm();
    var_t += wj * b.squaredNorm();
    sigma.noalias() += (wj * b) * a.transpose();
  }
  var_s /= total;
  var_t /= total;
  sigma /= total;

  const Scalar tol = coincidence_tolerance<Scalar>();
  const auto coincide = [&](const char* name, Scalar var, Scalar ref) {
    if (std::sqrt(var) <= tol * ref) {
      report(Status::degenerate_input, [&] {
        return std::string(name) + ": all " + std::to_string(n) +
               (weights ? " landmarks with a positive weight" : " landmarks") + " coincide";
      });
      return true;
    }
    return false;
  };
  if (coincide("source", var_s, ref_s) || coincide("target", var_t, ref_t))
    return Status::degenerate_input;

  Mat rotation;
  Scalar trace_ds;
  if constexpr (Dim == 2) {
    // In the plane the optimum has a closed form: s R is the complex number
    // sum w conj(a) b / sum w |a|^2, so no SVD and no reflection case.
    const Scalar re = sigma(0, 0) + sigma(1, 1);
    const Scalar im = sigma(1, 0) - sigma(0, 1);
    const Scalar mag = std::hypot(re, im);
    trace_ds = mag;
    if (mag > Scalar(0))
      rotation << re / mag, -im / mag, im / mag, re / mag;
    else
      rotation.setIdentity();
  } else {
    Eigen::JacobiSVD<Mat> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vec d = svd.singularValues();
    // With the cross-covariance of rank < Dim - 1 (collinear points in 3D) a rotation about the
    // line is free: the problem has no unique answer.
    if (d(Dim - 2) <= tol * d(0)) {
      report(Status::degenerate_input, [] {
        return std::string(
            "source, target: landmarks are collinear, the rotation about their "
            "line is undetermined");
      });
      return Status::degenerate_input;
    }
    Vec sdiag = Vec::Ones();
    if (svd.matrixU().determinant() * svd.matrixV().determinant() < Scalar(0))
      sdiag(Dim - 1) = Scalar(-1);
    rotation = svd.matrixU() * sdiag.asDiagonal() * svd.matrixV().transpose();
    trace_ds = d.dot(sdiag);
  }
  const Scalar scale = trace_ds / var_s;
  // A zero scale means the target carries no trace of the source's configuration (e.g. a mirror
  // image of a symmetric source): no similarity explains it.
  if (!(scale > tol * std::sqrt(var_t / var_s))) {
    report(Status::degenerate_input, [] {
      return std::string(
          "source, target: the least-squares similarity has zero scale (the "
          "target does not follow the source)");
    });
    return Status::degenerate_input;
  }
  const Vec translation = mu_t - scale * (rotation * mu_s);
  if (out.assign(scale, rotation, translation) != Status::ok) {
    report(Status::degenerate_input, [] {
      return std::string("source, target: no valid similarity (numerically degenerate)");
    });
    return Status::degenerate_input;
  }
  return Status::ok;
}

template <typename D, typename Report>
Status check_face(const char* name, const Eigen::MatrixBase<D>& shape, Eigen::Index expected,
                  Report& report) {
  if (shape.cols() != expected) {
    report(Status::size_mismatch, [&] {
      return std::string(name) + ": expected " + std::to_string(expected) + " landmarks, got " +
             std::to_string(shape.cols());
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
  return Status::ok;
}

template <typename D, typename Report>
Status canonical_impl(const Eigen::MatrixBase<D>& neutral, const Layout& layout,
                      const CanonicalFrame& frame, Similarity<typename D::Scalar, 2>& out,
                      Report report) {
  using Scalar = typename D::Scalar;
  using Vec = Eigen::Matrix<Scalar, 2, 1>;
  static_assert(D::RowsAtCompileTime == 2, "canonical_transform: the face must be 2 x N");
  if (const Status s = check_face("neutral", neutral, layout.point_count, report); s != Status::ok)
    return s;
  const int i0 = layout.eye_corners[0];
  const int i1 = layout.eye_corners[1];
  for (int e : layout.eye_corners)
    if (e < 0 || e >= layout.point_count) {
      report(Status::invalid_parameter, [&] {
        return "layout " + quoted(layout.name) + ": eye_corners: index " + std::to_string(e) +
               " out of range " + range_text(layout.point_count);
      });
      return Status::invalid_parameter;
    }
  const Vec q0 = frame.right_eye_target.cast<Scalar>();
  const Vec q1 = frame.left_eye_target.cast<Scalar>();
  Similarity<Scalar, 2> t;
  const TwoPointIssue issue = two_point_core<Scalar>(neutral.col(i0), neutral.col(i1), q0, q1, t);
  switch (issue) {
    case TwoPointIssue::none:
      break;
    case TwoPointIssue::p_coincide:
      report(Status::degenerate_input, [&] {
        return "neutral: points " + std::to_string(i0) + " and " + std::to_string(i1) + " coincide";
      });
      return Status::degenerate_input;
    default:  // the face was checked above, so this is the frame
      report(Status::invalid_parameter,
             [] { return std::string("frame: the eye targets must be finite and distinct"); });
      return Status::invalid_parameter;
  }
  out = t;
  return Status::ok;
}

template <typename A, typename B, int N, typename Report>
Status normalize_pair_impl(const Eigen::MatrixBase<A>& neutral,
                           const Eigen::MatrixBase<B>& expression, const Layout& layout,
                           const CanonicalFrame& frame, NormalizedPair<typename A::Scalar, N>& out,
                           Report report) {
  static_assert(std::is_same_v<typename A::Scalar, typename B::Scalar>,
                "normalize_pair: neutral and expression must have the same Scalar");
  Similarity<typename A::Scalar, 2> t;
  if (const Status s = canonical_impl(neutral, layout, frame, t, report); s != Status::ok) return s;
  if (const Status s = check_face("expression", expression, neutral.cols(), report);
      s != Status::ok)
    return s;
  out.neutral.resize(2, neutral.cols());
  out.expression.resize(2, expression.cols());
  // Both are checked, so apply cannot fail here.
  (void)t.apply(neutral, out.neutral);
  (void)t.apply(expression, out.expression);
  out.transform = t;
  return Status::ok;
}

}  // namespace detail

/// The similarity taking p0 to q0 and p1 to q1 exactly (2D). `degenerate_input` when p0, p1
/// coincide (no transform) or q0, q1 coincide (zero scale), `non_finite_input` for NaN or
/// infinity; `out` unchanged on error. Never allocates, never throws.
template <typename Scalar>
[[nodiscard]] Status similarity_from_two_points(const Eigen::Matrix<Scalar, 2, 1>& p0,
                                                const Eigen::Matrix<Scalar, 2, 1>& p1,
                                                const Eigen::Matrix<Scalar, 2, 1>& q0,
                                                const Eigen::Matrix<Scalar, 2, 1>& q1,
                                                Similarity<Scalar, 2>& out) noexcept {
  return detail::to_status(detail::two_point_core(p0, p1, q0, q1, out));
}

/// Throwing form of similarity_from_two_points: raises netsketch::invalid_argument naming the
/// argument ("p0, p1: the points coincide"). Allocates only to build that message.
template <typename Scalar>
Similarity<Scalar, 2> similarity_from_two_points(const Eigen::Matrix<Scalar, 2, 1>& p0,
                                                 const Eigen::Matrix<Scalar, 2, 1>& p1,
                                                 const Eigen::Matrix<Scalar, 2, 1>& q0,
                                                 const Eigen::Matrix<Scalar, 2, 1>& q1) {
  Similarity<Scalar, 2> out;
  const detail::TwoPointIssue issue = detail::two_point_core(p0, p1, q0, q1, out);
  if (issue != detail::TwoPointIssue::none)
    detail::raise_invalid_argument(detail::two_point_message(issue), detail::to_status(issue));
  return out;
}

/// The least-squares similarity from `source` to `target` (Dim x N each, Dim = 2 or 3): argmin
/// sum_j |s R source_j + t - target_j|^2 over s > 0 and proper rotations R (Umeyama's method; a
/// reflection is never returned, even when it would fit better). Status: `size_mismatch` (column
/// counts differ), `non_finite_input`, `degenerate_input` (no points, all source or all target
/// points coincide, collinear points in 3D, zero best scale); `out` unchanged on error. Never
/// allocates (fixed-size Dim x Dim work), never throws.
template <typename S, typename T>
[[nodiscard]] Status similarity_procrustes(
    const Eigen::MatrixBase<S>& source, const Eigen::MatrixBase<T>& target,
    Similarity<typename S::Scalar, detail::points_dim<S>()>& out) noexcept {
  return detail::procrustes_impl(source, target, detail::no_weights<typename S::Scalar>(), out,
                                 detail::IgnoreIssue{});
}

/// Weighted form: minimises sum_j w_j |s R source_j + t - target_j|^2 with w_j >= 0 (a zero
/// weight ignores that landmark). Adds `size_mismatch` (weights.size() != N), `non_finite_input`
/// and `invalid_parameter` (negative weight), `degenerate_input` (all weights zero). Never
/// allocates, never throws.
template <typename S, typename T, typename W>
[[nodiscard]] Status similarity_procrustes(
    const Eigen::MatrixBase<S>& source, const Eigen::MatrixBase<T>& target,
    const Eigen::MatrixBase<W>& weights,
    Similarity<typename S::Scalar, detail::points_dim<S>()>& out) noexcept {
  return detail::procrustes_impl(source, target, &weights, out, detail::IgnoreIssue{});
}

/// Throwing form: raises netsketch::invalid_argument naming the argument ("target: expected 68
/// landmarks, got 67", "source: all 68 landmarks coincide"). Allocates only for that message.
template <typename S, typename T>
Similarity<typename S::Scalar, detail::points_dim<S>()> similarity_procrustes(
    const Eigen::MatrixBase<S>& source, const Eigen::MatrixBase<T>& target) {
  Similarity<typename S::Scalar, detail::points_dim<S>()> out;
  (void)detail::procrustes_impl(source, target, detail::no_weights<typename S::Scalar>(), out,
                                detail::RaiseIssue{});
  return out;
}

/// Throwing weighted form ("weights: weight 3 is negative (-1.000000)").
template <typename S, typename T, typename W>
Similarity<typename S::Scalar, detail::points_dim<S>()> similarity_procrustes(
    const Eigen::MatrixBase<S>& source, const Eigen::MatrixBase<T>& target,
    const Eigen::MatrixBase<W>& weights) {
  Similarity<typename S::Scalar, detail::points_dim<S>()> out;
  (void)detail::procrustes_impl(source, target, &weights, out, detail::RaiseIssue{});
  return out;
}

/// The similarity taking a face's outer eye corners (layout.eye_corners) to the frame's eye
/// targets: the paper's alignment to the 300 x 300 frame. Meant for a NEUTRAL face (see
/// normalize_pair). Status: `size_mismatch` (face not layout.point_count landmarks),
/// `non_finite_input`, `degenerate_input` (the two corners coincide), `invalid_parameter` (eye
/// corner index out of range, frame targets not distinct); `out` unchanged on error. Never
/// allocates, never throws.
template <typename D>
[[nodiscard]] Status canonical_transform(const Eigen::MatrixBase<D>& neutral, const Layout& layout,
                                         const CanonicalFrame& frame,
                                         Similarity<typename D::Scalar, 2>& out) noexcept {
  return detail::canonical_impl(neutral, layout, frame, out, detail::IgnoreIssue{});
}
/// The same with the default frame. Never allocates, never throws.
template <typename D>
[[nodiscard]] Status canonical_transform(const Eigen::MatrixBase<D>& neutral, const Layout& layout,
                                         Similarity<typename D::Scalar, 2>& out) noexcept {
  return detail::canonical_impl(neutral, layout, CanonicalFrame{}, out, detail::IgnoreIssue{});
}
/// Throwing form ("neutral: points 36 and 45 coincide", "neutral: expected 68 landmarks, got
/// 67"). Allocates only for that message.
template <typename D>
Similarity<typename D::Scalar, 2> canonical_transform(const Eigen::MatrixBase<D>& neutral,
                                                      const Layout& layout,
                                                      const CanonicalFrame& frame = {}) {
  Similarity<typename D::Scalar, 2> out;
  (void)detail::canonical_impl(neutral, layout, frame, out, detail::RaiseIssue{});
  return out;
}

/// Normalises an example pair into the canonical frame with the NEUTRAL face's transform, applied
/// to both faces. The expression face is never aligned by its own eye corners: during an
/// expression the eyes (and every other component) move, and that rigid motion is part of the
/// expression the models learn; re-aligning the expression face by its own corners would erase
/// it (METHOD.md, Alignment). Status as canonical_transform, plus `size_mismatch` /
/// `non_finite_input` for the expression; `out` unchanged on error. Resizes out's shapes when N is
/// Dynamic (allocates then); never throws.
template <typename A, typename B, int N>
[[nodiscard]] Status normalize_pair(const Eigen::MatrixBase<A>& neutral,
                                    const Eigen::MatrixBase<B>& expression, const Layout& layout,
                                    const CanonicalFrame& frame,
                                    NormalizedPair<typename A::Scalar, N>& out) noexcept {
  return detail::normalize_pair_impl(neutral, expression, layout, frame, out,
                                     detail::IgnoreIssue{});
}
/// Throwing form of normalize_pair, naming the argument ("expression: expected 68 landmarks, got
/// 67"). Allocates the result.
template <typename A, typename B>
NormalizedPair<typename A::Scalar, A::ColsAtCompileTime> normalize_pair(
    const Eigen::MatrixBase<A>& neutral, const Eigen::MatrixBase<B>& expression,
    const Layout& layout, const CanonicalFrame& frame = {}) {
  NormalizedPair<typename A::Scalar, A::ColsAtCompileTime> out;
  (void)detail::normalize_pair_impl(neutral, expression, layout, frame, out, detail::RaiseIssue{});
  return out;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
