/// @file
/// ExampleDatabase: example pairs in pixels, aligned into the canonical frame and per component.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_set.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// A face in a model frame and the similarity that took it there from pixels.
template <typename Scalar>
struct FramedFace {
  Shape<Scalar, Eigen::Dynamic, 2> face;
  Similarity<Scalar, 2> transform;  ///< pixels (or the face frame, for a component) -> this frame
};

/// How an expression face enters the canonical frame.
enum class ExpressionAlignment {
  /// With its neutral face's transform (the paper): everything the face did between the two
  /// shots stays, including any head or camera motion.
  neutral_transform,
  /// Then also moved by the similarity that best fits its stable points (ExampleDatabase's
  /// `stable_points`) onto the neutral's: head motion between two separate photos is removed,
  /// the components' motion relative to those points stays. The pipeline aligns every tracked
  /// frame to the source neutral the same way, so its database should match.
  stable_points,
};

/// The example pairs of the models, from faces in their photos' pixel frames.
///
/// add() normalises each pair into the canonical 300 x 300 frame with its NEUTRAL face's
/// similarity (core/alignment.hpp): the rigid motion of a component during an expression (a jaw
/// dropping, brows rising) is kept. component() gives the same pairs restricted to one component
/// of the layout, each pair moved by the translation that centres ITS neutral component: the
/// models compare component shapes, not where a component sits on the face, and the expression
/// component keeps its motion relative to its neutral. Rotation and scale are not re-estimated per
/// component: the face frame has already fixed them, and a per-component rotation or scale would
/// erase identity (slanted eyes, a wide mouth) that NET's neutral-similarity term relies on.
/// Offline only: allocates, throws netsketch::invalid_argument naming the example.
template <typename Scalar_ = double>
class ExampleDatabase {
 public:
  using Scalar = Scalar_;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;

  /// With the layout's own stable points (Layout::stable_points).
  explicit ExampleDatabase(Layout layout = ibug68(), CanonicalFrame frame = {},
                           ExpressionAlignment alignment = ExpressionAlignment::neutral_transform)
      : ExampleDatabase(layout, std::move(frame), alignment, layout.stable_points) {}

  ExampleDatabase(Layout layout, CanonicalFrame frame, ExpressionAlignment alignment,
                  std::vector<int> stable_points)
      : layout_(std::move(layout)), frame_(std::move(frame)), alignment_(alignment),
        stable_(std::move(stable_points)) {
    check_layout(layout_);
    if (alignment_ == ExpressionAlignment::stable_points) {
      // Distinct points: {36, 36} is one point, which fixes no rotation or scale, and every
      // add() would then fail.
      std::vector<int> distinct = stable_;
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      if (distinct.size() < 2)
        detail::raise_invalid_argument("stable_points: expected at least 2 distinct points, got " +
                                           std::to_string(distinct.size()),
                                       Status::invalid_parameter);
      for (int p : stable_)
        if (p < 0 || p >= layout_.point_count)
          detail::raise_invalid_argument("stable_points: point " + std::to_string(p) +
                                             " outside [0, " + std::to_string(layout_.point_count) +
                                             ")",
                                         Status::invalid_parameter);
    }
  }

  ExpressionAlignment alignment() const noexcept { return alignment_; }

  /// Appends one pair given in pixels. Throws netsketch::invalid_argument naming the identity and
  /// the label for a wrong landmark count, a non-finite landmark or coincident eye corners.
  template <typename DN, typename DE>
  void add(const std::string& identity, const std::string& label,
           const Eigen::MatrixBase<DN>& neutral_pixels,
           const Eigen::MatrixBase<DE>& expression_pixels) {
    const std::string who = "example '" + identity + "' (" + label + ")";
    check_shape((who + ": neutral").c_str(), neutral_pixels, layout_.point_count);
    check_shape((who + ": expression").c_str(), expression_pixels, layout_.point_count);
    NormalizedPair<Scalar> pair;
    const Status status =
        normalize_pair(neutral_pixels.template cast<Scalar>(),
                       expression_pixels.template cast<Scalar>(), layout_, frame_, pair);
    if (status != Status::ok)
      detail::raise_invalid_argument(who + ": cannot align to the canonical frame (" +
                                         std::string(to_string(status)) +
                                         ": are the eye corners distinct?)",
                                     status);
    if (alignment_ == ExpressionAlignment::stable_points) {
      Eigen::Matrix<Scalar, Eigen::Dynamic, 1> weights =
          Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(layout_.point_count);
      for (int p : stable_) weights(p) = Scalar(1);
      Similarity<Scalar, 2> head;
      const Status fitted = similarity_procrustes(pair.expression, pair.neutral, weights, head);
      if (fitted != Status::ok)
        detail::raise_invalid_argument(who + ": cannot fit the stable points (" +
                                           std::string(to_string(fitted)) + ")",
                                       fitted);
      (void)head.apply(pair.expression, pair.expression);
    }
    examples_.add(identity, label, pair.neutral, pair.expression);
    transforms_.push_back(pair.transform);
  }

  /// Appends one pair already in the canonical frame (as examples() and transform() give it
  /// back, e.g. from a baked rig, io/rig_file.hpp): no alignment is redone, so a database built
  /// from another's pairs is that database bit for bit. `size_mismatch` unless both faces are
  /// 2 x the layout's points, `non_finite_input` for a coordinate that is not finite, or the
  /// transform's own refusal (Similarity::assign); nothing is added then. Never throws
  /// (std::bad_alloc aside).
  template <typename DN, typename DE>
  [[nodiscard]] Status add_normalized(const std::string& identity, const std::string& label,
                                      const Eigen::MatrixBase<DN>& neutral,
                                      const Eigen::MatrixBase<DE>& expression,
                                      const Similarity<Scalar, 2>& transform) {
    if (neutral.rows() != 2 || expression.rows() != 2) return Status::size_mismatch;
    for (const Status s : {validate_shape(neutral, layout_.point_count),
                           validate_shape(expression, layout_.point_count)})
      if (s != Status::ok) return s;
    Similarity<Scalar, 2> checked;
    const Status s = checked.assign(transform.scale(), transform.rotation(), transform.translation());
    if (s != Status::ok) return s;
    examples_.add(identity, label, neutral, expression);  // validated above: cannot throw
    transforms_.push_back(checked);
    return Status::ok;
  }

  /// This database without `identity`'s pairs: a leave-one-out fold with everything the pipeline
  /// reads (layout, frame, alignment, stable points, components). The other pairs are kept bit
  /// for bit, with their transforms (add_normalized: nothing is aligned again). An identity with
  /// no pair gives a copy. Offline: allocates.
  ExampleDatabase without_identity(const std::string& identity) const {
    ExampleDatabase out(layout_, frame_, alignment_, stable_);
    for (Eigen::Index i = 0; i < examples_.size(); ++i) {
      if (examples_.identity(i) == identity) continue;
      // Cannot fail: every pair here passed the same checks when it was added.
      const Status s =
          out.add_normalized(examples_.identity(i), examples_.label(i), examples_.neutral(i),
                             examples_.expression(i), transforms_[static_cast<std::size_t>(i)]);
      (void)s;
    }
    return out;
  }

  /// The points the stable_points alignment fits (ExpressionAlignment::stable_points).
  const std::vector<int>& stable_points() const noexcept { return stable_; }
  const Layout& layout() const noexcept { return layout_; }
  const CanonicalFrame& frame() const noexcept { return frame_; }
  Eigen::Index size() const noexcept { return examples_.size(); }

  /// The pairs in the canonical frame (whole faces).
  const ExampleSet<Scalar>& examples() const noexcept { return examples_; }
  /// The similarity that took pair i's neutral pixels to the canonical frame.
  const Similarity<Scalar, 2>& transform(Eigen::Index i) const {
    return transforms_.at(static_cast<std::size_t>(i));
  }

  /// Any neutral face (pixels) in the canonical frame with its own transform: how a target
  /// enters the models. Throws like add().
  template <typename D>
  FramedFace<Scalar> normalize(const Eigen::MatrixBase<D>& neutral_pixels,
                               const std::string& name = "target neutral") const {
    check_rows(name, neutral_pixels);
    check_shape(name.c_str(), neutral_pixels, layout_.point_count);
    FramedFace<Scalar> out;
    const Face pixels = neutral_pixels.template cast<Scalar>();
    const Status status = canonical_transform(pixels, layout_, frame_, out.transform);
    if (status != Status::ok)
      detail::raise_invalid_argument(name + ": cannot align to the canonical frame (" +
                                         std::string(to_string(status)) + ")",
                                     status);
    out.face.resize(2, pixels.cols());
    (void)out.transform.apply(pixels, out.face);
    return out;
  }

  /// The index of the component named `name` in the layout; throws naming it when absent.
  int component_index(const std::string& name) const {
    for (std::size_t c = 0; c < layout_.components.size(); ++c)
      if (layout_.components[c].name == name) return static_cast<int>(c);
    std::string known;
    for (const Component& c : layout_.components) known += (known.empty() ? "" : ", ") + c.name;
    detail::raise_invalid_argument("component: expected one of " + known + ", got '" + name + "'",
                                   Status::invalid_parameter);
    return -1;
  }

  /// Component c's points of a canonical face in the component frame (its centroid at the
  /// origin), and that translation. For the TARGET's neutral component; the expression
  /// component then uses the same transform (component_of).
  template <typename D>
  FramedFace<Scalar> component_frame(const Eigen::MatrixBase<D>& canonical_neutral, int c) const {
    const Face points = gather(canonical_neutral, c);
    FramedFace<Scalar> out;
    out.transform = Similarity<Scalar, 2>(Scalar(1), Similarity<Scalar, 2>::Rotation::Identity(),
                                          -points.rowwise().mean());
    out.face.resize(2, points.cols());
    (void)out.transform.apply(points, out.face);
    return out;
  }

  /// Component c's points of any canonical face moved by `transform` (a neutral's
  /// component_frame transform). Throws for a bad component or face size.
  template <typename D>
  Face component_of(const Eigen::MatrixBase<D>& canonical_face, int c,
                    const Similarity<Scalar, 2>& transform) const {
    const Face points = gather(canonical_face, c);
    Face out(2, points.cols());
    (void)transform.apply(points, out);
    return out;
  }

  /// Every pair restricted to component c, each in its neutral component's frame.
  ExampleSet<Scalar> component(int c) const {
    ExampleSet<Scalar> out;
    for (Eigen::Index i = 0; i < examples_.size(); ++i) {
      const FramedFace<Scalar> neutral = component_frame(examples_.neutral(i), c);
      out.add(examples_.identity(i), examples_.label(i), neutral.face,
              component_of(examples_.expression(i), c, neutral.transform));
    }
    return out;
  }

 private:
  template <typename D>
  Face gather(const Eigen::MatrixBase<D>& face, int c) const {
    if (c < 0 || c >= static_cast<int>(layout_.components.size()))
      detail::raise_invalid_argument("component: expected an index in [0, " +
                                         std::to_string(layout_.components.size()) + "), got " +
                                         std::to_string(c),
                                     Status::invalid_parameter);
    check_rows("face", face);
    check_shape("face", face, layout_.point_count);
    const std::vector<int>& points = layout_.components[static_cast<std::size_t>(c)].points;
    Face out(2, static_cast<Eigen::Index>(points.size()));
    for (std::size_t j = 0; j < points.size(); ++j)
      out.col(static_cast<Eigen::Index>(j)) = face.col(points[j]).template cast<Scalar>();
    return out;
  }

  // check_shape counts landmarks only; a Dynamic-row face of 3 rows would then trip Eigen's
  // size assertion when copied into a 2-row Face, instead of throwing.
  template <typename D>
  static void check_rows(const std::string& name, const Eigen::MatrixBase<D>& face) {
    if (face.rows() != 2)
      detail::raise_invalid_argument(name + ": expected 2 rows (x, y), got " +
                                         std::to_string(face.rows()),
                                     Status::size_mismatch);
  }

  Layout layout_;
  CanonicalFrame frame_;
  ExpressionAlignment alignment_;
  std::vector<int> stable_;
  ExampleSet<Scalar> examples_;
  std::vector<Similarity<Scalar, 2>> transforms_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
