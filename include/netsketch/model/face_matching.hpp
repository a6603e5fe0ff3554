/// @file
/// Expression-invariant face identification, the paper's recognition test (Table 1): a probe face
/// is matched against a gallery of neutral faces by the Procrustes distance on the landmarks that
/// move least with expression.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/alignment.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_set.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The `count` landmarks whose mean squared displacement between neutral and expression faces,
/// over every pair of `examples`, is smallest, in increasing index order. The pairs must share a
/// frame (an ExampleDatabase's examples()). Throws netsketch::invalid_argument for an empty set
/// or a count outside [2, points].
template <typename Scalar>
std::vector<int> least_moving_points(const ExampleSet<Scalar>& examples, Eigen::Index count) {
  if (examples.empty())
    detail::raise_invalid_argument("least_moving_points: examples: expected pairs, got none",
                                   Status::degenerate_input);
  const Eigen::Index n = examples.points();
  if (count < 2 || count > n)
    detail::raise_invalid_argument("least_moving_points: count: expected 2 to " +
                                       std::to_string(n) + ", got " + std::to_string(count),
                                   Status::invalid_parameter);
  Eigen::ArrayXd motion = Eigen::ArrayXd::Zero(n);
  for (Eigen::Index i = 0; i < examples.size(); ++i)
    motion += (examples.expression(i) - examples.neutral(i))
                  .template cast<double>()
                  .colwise()
                  .squaredNorm()
                  .transpose()
                  .array();
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return motion(a) < motion(b); });
  order.resize(static_cast<std::size_t>(count));
  std::sort(order.begin(), order.end());
  return order;
}

/// A gallery of faces (one per identity) and the landmarks compared. distance() fits a
/// similarity taking the probe's chosen landmarks onto a gallery face's (so position, size and
/// in-plane rotation do not count) and returns the RMS residual over the gallery face's RMS
/// radius about its centroid on those landmarks: a scale-free shape distance.
template <typename Scalar>
class ProcrustesMatcher {
 public:
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;

  /// Throws netsketch::invalid_argument for an empty gallery, faces of differing or non-finite
  /// sizes, fewer than 2 points, an index out of range, or a face whose chosen points coincide.
  ProcrustesMatcher(const std::vector<Face>& gallery, std::vector<int> points)
      : points_(std::move(points)), landmarks_(gallery.empty() ? 0 : gallery.front().cols()) {
    if (gallery.empty())
      detail::raise_invalid_argument("ProcrustesMatcher: gallery: expected faces, got none",
                                     Status::degenerate_input);
    if (points_.size() < 2)
      detail::raise_invalid_argument("ProcrustesMatcher: points: expected at least 2, got " +
                                         std::to_string(points_.size()),
                                     Status::degenerate_input);
    for (std::size_t g = 0; g < gallery.size(); ++g) {
      const std::string name = "ProcrustesMatcher: gallery face " + std::to_string(g);
      check_shape(name.c_str(), gallery[g], gallery.front().cols());
      gallery_.push_back(gather(gallery[g], name));
      const Face& f = gallery_.back();
      const double radius =
          std::sqrt((f.colwise() - f.rowwise().mean()).squaredNorm() / static_cast<double>(f.cols()));
      if (!(radius > 0))
        detail::raise_invalid_argument(name + ": the chosen points coincide",
                                       Status::degenerate_input);
      radius_.push_back(radius);
    }
  }

  Eigen::Index size() const noexcept { return static_cast<Eigen::Index>(gallery_.size()); }
  const std::vector<int>& points() const noexcept { return points_; }

  /// The probe's distance to gallery face g (see the class comment); +infinity when the probe's
  /// chosen points cannot be aligned (non-finite, coincident). Throws netsketch::invalid_argument
  /// for a probe with another landmark count than the gallery's, or g out of range.
  double distance(const Face& probe, Eigen::Index g) const {
    check_index(g);
    if (probe.cols() != landmarks_)
      detail::raise_invalid_argument("ProcrustesMatcher: probe: expected " + std::to_string(landmarks_) +
                                         " landmarks, got " + std::to_string(probe.cols()),
                                     Status::size_mismatch);
    const Face p = gather(probe, "ProcrustesMatcher: probe");
    const Face& target = gallery_[static_cast<std::size_t>(g)];
    Similarity<Scalar, 2> fit;
    if (similarity_procrustes(p, target, fit) != Status::ok)
      return std::numeric_limits<double>::infinity();
    Face aligned(2, p.cols());
    if (fit.apply(p, aligned) != Status::ok) return std::numeric_limits<double>::infinity();
    const double rms = std::sqrt((aligned - target).squaredNorm() / static_cast<double>(p.cols()));
    return rms / radius_[static_cast<std::size_t>(g)];
  }

  /// The rank (1 = nearest) of gallery face `truth` among all gallery faces for this probe; ties
  /// count against it. Rank 1 is a correct identification.
  Eigen::Index rank(const Face& probe, Eigen::Index truth) const {
    check_index(truth);
    const double own = distance(probe, truth);
    Eigen::Index better = 0;
    for (Eigen::Index g = 0; g < size(); ++g)
      if (g != truth && distance(probe, g) <= own) ++better;
    return better + 1;
  }

 private:
  void check_index(Eigen::Index g) const {
    if (g < 0 || g >= size())
      detail::raise_invalid_argument("ProcrustesMatcher: gallery index " + std::to_string(g) +
                                         " out of range [0, " + std::to_string(size()) + ")",
                                     Status::invalid_parameter);
  }

  Face gather(const Face& face, const std::string& name) const {
    if (face.rows() != 2)
      detail::raise_invalid_argument(name + ": expected 2 x n, got " + std::to_string(face.rows()) +
                                         " rows",
                                     Status::size_mismatch);
    Face out(2, static_cast<Eigen::Index>(points_.size()));
    for (std::size_t j = 0; j < points_.size(); ++j) {
      const int p = points_[j];
      if (p < 0 || p >= face.cols())
        detail::raise_invalid_argument(name + ": point index " + std::to_string(p) +
                                           " out of range [0, " + std::to_string(face.cols()) + ")",
                                       Status::invalid_parameter);
      out.col(static_cast<Eigen::Index>(j)) = face.col(p);
    }
    return out;
  }

  std::vector<int> points_;
  Eigen::Index landmarks_ = 0;  // of every gallery face
  std::vector<Face> gallery_;
  std::vector<double> radius_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
