/// @file
/// ExampleSet: the example pairs {neutral, expression} the models learn from, all in one frame.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Example pairs in one common frame (the canonical face frame, or one component's frame), each
/// with its identity and expression label. NET, the morphable model and the ASM learn from an
/// ExampleSet; ExampleDatabase (example_database.hpp) builds them from pixel faces. A value type:
/// the leave-one-out filters return copies, so a held-out identity can never leak back in.
/// Offline only: everything here allocates, and add() throws.
template <typename Scalar_ = double>
class ExampleSet {
 public:
  using Scalar = Scalar_;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;

  ExampleSet() = default;

  /// Appends one pair. Throws netsketch::invalid_argument naming the identity when a face is not
  /// finite, the two faces differ in point count, or the count differs from earlier pairs.
  template <typename DN, typename DE>
  void add(std::string identity, std::string label, const Eigen::MatrixBase<DN>& neutral,
           const Eigen::MatrixBase<DE>& expression) {
    const std::string who = "example '" + identity + "' (" + label + ")";
    const Eigen::Index expected = empty() ? neutral.cols() : points();
    if (neutral.rows() != 2 || expression.rows() != 2)
      detail::raise_invalid_argument(who + ": expected 2 x n faces, got " +
                                         std::to_string(neutral.rows()) + " and " +
                                         std::to_string(expression.rows()) + " rows",
                                     Status::size_mismatch);
    check_shape((who + ": neutral").c_str(), neutral, expected);
    check_shape((who + ": expression").c_str(), expression, expected);
    if (neutral.cols() == 0)
      detail::raise_invalid_argument(who + ": expected at least 1 landmark, got 0",
                                     Status::degenerate_input);
    identity_.push_back(std::move(identity));
    label_.push_back(std::move(label));
    neutral_.push_back(neutral.template cast<Scalar>());
    expression_.push_back(expression.template cast<Scalar>());
  }

  Eigen::Index size() const noexcept { return static_cast<Eigen::Index>(neutral_.size()); }
  bool empty() const noexcept { return neutral_.empty(); }
  /// Landmarks per face (0 when empty).
  Eigen::Index points() const noexcept { return empty() ? 0 : neutral_.front().cols(); }

  const std::string& identity(Eigen::Index i) const { return identity_.at(index(i)); }
  const std::string& label(Eigen::Index i) const { return label_.at(index(i)); }
  const Face& neutral(Eigen::Index i) const { return neutral_.at(index(i)); }
  const Face& expression(Eigen::Index i) const { return expression_.at(index(i)); }

  /// Distinct identities / labels, in first-seen order.
  std::vector<std::string> identities() const { return distinct(identity_); }
  std::vector<std::string> labels() const { return distinct(label_); }

  /// The pairs at these indices, in this order. Throws std::out_of_range for a bad index.
  ExampleSet subset(const std::vector<Eigen::Index>& indices) const {
    ExampleSet out;
    for (Eigen::Index i : indices) out.push_(*this, i);
    return out;
  }
  /// Every pair except those of `identity` (leave-one-out: the target's own pairs never help).
  ExampleSet without_identity(const std::string& identity) const {
    return filtered([&](Eigen::Index i) { return identity_[index(i)] != identity; });
  }
  /// Only the pairs of `identity`.
  ExampleSet of_identity(const std::string& identity) const {
    return filtered([&](Eigen::Index i) { return identity_[index(i)] == identity; });
  }
  /// Only the pairs showing `label`; an empty label keeps every pair.
  ExampleSet with_label(const std::string& label) const {
    if (label.empty()) return *this;
    return filtered([&](Eigen::Index i) { return label_[index(i)] == label; });
  }
  /// The pairs' landmarks at `points` (a component), in that order. Throws for a bad index.
  ExampleSet select_points(const std::vector<int>& points) const {
    ExampleSet out;
    for (Eigen::Index i = 0; i < size(); ++i)
      out.add(identity_[index(i)], label_[index(i)], gather(neutral_[index(i)], points),
              gather(expression_[index(i)], points));
    return out;
  }

  /// The faces as columns of a (2 * points) x size() matrix, each column a face flattened
  /// x0 y0 x1 y1 ... (the layout of as_flat).
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> neutral_matrix() const {
    return stacked(neutral_);
  }
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> expression_matrix() const {
    return stacked(expression_);
  }

 private:
  static std::size_t index(Eigen::Index i) { return static_cast<std::size_t>(i); }

  template <typename Keep>
  ExampleSet filtered(Keep keep) const {
    ExampleSet out;
    for (Eigen::Index i = 0; i < size(); ++i)
      if (keep(i)) out.push_(*this, i);
    return out;
  }

  void push_(const ExampleSet& from, Eigen::Index i) {
    identity_.push_back(from.identity_.at(index(i)));
    label_.push_back(from.label_.at(index(i)));
    neutral_.push_back(from.neutral_.at(index(i)));
    expression_.push_back(from.expression_.at(index(i)));
  }

  static Face gather(const Face& face, const std::vector<int>& points) {
    Face out(2, static_cast<Eigen::Index>(points.size()));
    for (std::size_t j = 0; j < points.size(); ++j) {
      if (points[j] < 0 || points[j] >= face.cols())
        detail::raise_invalid_argument(
            "select_points: point index " + std::to_string(points[j]) + " outside [0, " +
                std::to_string(face.cols()) + ")",
            Status::invalid_parameter);
      out.col(static_cast<Eigen::Index>(j)) = face.col(points[j]);
    }
    return out;
  }

  static std::vector<std::string> distinct(const std::vector<std::string>& all) {
    std::vector<std::string> out;
    for (const std::string& s : all)
      if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    return out;
  }

  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> stacked(const std::vector<Face>& faces) const {
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> out(2 * points(), size());
    for (Eigen::Index j = 0; j < size(); ++j) out.col(j) = as_flat(faces[index(j)]);
    return out;
  }

  std::vector<std::string> identity_, label_;
  std::vector<Face> neutral_, expression_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
