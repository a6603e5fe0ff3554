/// @file
/// NET's offline half: the K nearest neighbours of a target neutral face and their expression
/// functions F_i applied to it (the synthesised examples F_i(S_tar^neu) of Eq. 3-4).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/knn.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/deformation/concepts.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_set.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The default way NET builds a neighbour's expression function: `Deformation(source_neutral)`
/// (Offset, ParabolaOffset with iBUG 68, a ThinPlateSpline with eta 0). Pass any callable
/// `Deformation(const Face& source_neutral)` instead to set parameters (a TPS's eta, an RBF
/// kernel's shape, a layout).
template <typename Deformation>
struct ConstructFrom {
  template <typename D>
  Deformation operator()(const Eigen::MatrixBase<D>& source_neutral) const {
    return Deformation(source_neutral);
  }
};

/// The synthesised examples of one target: columns are flattened faces (x0 y0 x1 y1 ...), one
/// per neighbour, nearest first.
template <typename Scalar>
struct NeighbourExamples {
  Neighbours neighbours;                                           ///< indices into the set
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> synthesized;  ///< F_i(S_tar^neu), d x k
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> neutral;      ///< S_i^neu, d x k
};

/// Offline (METHOD.md, "Offline"): the k nearest neighbours of `target_neutral` among the set's
/// neutral faces, each neighbour's F_i learned from its neutral -> expression pair (fit), and
/// F_i applied to the target's neutral face. All faces must be in the set's frame. Allocates;
/// throws netsketch::invalid_argument naming the problem (k outside [1, size], a target of the
/// wrong count or not finite, a neighbour whose F_i cannot be built or fitted).
template <typename Deformation, typename DT, typename Factory = ConstructFrom<Deformation>>
NeighbourExamples<typename Deformation::Scalar> synthesize_neighbour_examples(
    const ExampleSet<typename Deformation::Scalar>& examples,
    const Eigen::MatrixBase<DT>& target_neutral, Eigen::Index k, const Factory& make = Factory{}) {
  static_assert(assert_deformation<Deformation>());
  static_assert(Deformation::dimension == 2, "NET works on 2D faces");
  using Scalar = typename Deformation::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  if (examples.empty())
    detail::raise_invalid_argument("NET: examples: expected at least 1 example pair, got 0",
                                   Status::degenerate_input);
  check_shape("NET: target neutral", target_neutral, examples.points());
  if (target_neutral.rows() != 2)
    detail::raise_invalid_argument("NET: target neutral: expected 2 rows, got " +
                                       std::to_string(target_neutral.rows()),
                                   Status::size_mismatch);
  if (k < 1 || k > examples.size())
    detail::raise_invalid_argument("NET: k: expected a value in [1, " +
                                       std::to_string(examples.size()) +
                                       "] (the number of example pairs), got " + std::to_string(k),
                                   Status::invalid_parameter);
  const Face target = target_neutral.template cast<Scalar>();
  const Eigen::Index n = examples.points();
  NeighbourExamples<Scalar> out;
  out.neighbours = nearest_neighbours(examples.neutral_matrix(), as_flat(target), k);
  out.synthesized.resize(2 * n, k);
  out.neutral.resize(2 * n, k);
  for (Eigen::Index j = 0; j < k; ++j) {
    const Eigen::Index i = out.neighbours.index[static_cast<std::size_t>(j)];
    const std::string who = "NET: neighbour '" + examples.identity(i) + "' (" +
                            examples.label(i) + ")";
    const Deformation policy = make(examples.neutral(i));
    typename Deformation::Workspace ws = policy.make_workspace();
    Status status = policy.fit(examples.expression(i), ws);
    if (status != Status::ok)
      detail::raise_invalid_argument(who + ": fitting F_i failed: " +
                                         std::string(to_string(status)),
                                     status);
    Face synthesized(2, n);
    status = policy.apply(ws, target, synthesized);
    if (status != Status::ok)
      detail::raise_invalid_argument(who + ": applying F_i to the target failed: " +
                                         std::string(to_string(status)),
                                     status);
    out.synthesized.col(j) = as_flat(synthesized);
    out.neutral.col(j) = as_flat(examples.neutral(i));
  }
  return out;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
