// Tests for core/knn.hpp: nearest_neighbours against a brute-force oracle (every distance, a
// full sort) on random data, its tie rule (equal distances, lower index first), mixed scalar
// types, and the errors it names.
#include "test_errors.hpp"

#include <netsketch/core/knn.hpp>

#include <doctest/doctest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace {

// Every column's squared distance to the query, and the columns sorted by it (ties: lower
// index first), written without the library's code.
struct KnnOracle {
  std::vector<double> distance;
  std::vector<Eigen::Index> order;
};

KnnOracle knn_oracle(const Eigen::MatrixXd& columns, const Eigen::VectorXd& query) {
  KnnOracle o;
  for (Eigen::Index j = 0; j < columns.cols(); ++j) o.distance.push_back((columns.col(j) - query).squaredNorm());
  o.order.resize(o.distance.size());
  std::iota(o.order.begin(), o.order.end(), Eigen::Index(0));
  std::sort(o.order.begin(), o.order.end(), [&](Eigen::Index a, Eigen::Index b) {
    const double da = o.distance[std::size_t(a)], db = o.distance[std::size_t(b)];
    return da < db || (da == db && a < b);
  });
  return o;
}

}  // namespace

TEST_CASE("knn: the k nearest columns, nearest first, as a brute-force sort finds them") {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> size(1, 40), dim(1, 12);
  std::normal_distribution<double> value(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Index n = size(rng), d = dim(rng);
    Eigen::MatrixXd columns(d, n);
    Eigen::VectorXd query(d);
    for (Eigen::Index i = 0; i < columns.size(); ++i) columns.data()[i] = value(rng);
    for (Eigen::Index i = 0; i < d; ++i) query(i) = value(rng);
    // Some repeated columns: equal distances, where only the tie rule decides.
    if (n > 3) columns.col(n - 1) = columns.col(1);
    const KnnOracle oracle = knn_oracle(columns, query);
    const Eigen::Index k = std::uniform_int_distribution<Eigen::Index>(1, n)(rng);
    const netsketch::Neighbours got = netsketch::nearest_neighbours(columns, query, k);
    REQUIRE(got.index.size() == std::size_t(k));
    REQUIRE(got.squared_distance.size() == std::size_t(k));
    for (std::size_t i = 0; i < std::size_t(k); ++i) {
      CHECK(got.index[i] == oracle.order[i]);
      CHECK(got.squared_distance[i] == doctest::Approx(oracle.distance[std::size_t(oracle.order[i])]).epsilon(1e-12));
    }
  }
}

TEST_CASE("knn: equal distances keep the lower index first; float columns, double query") {
  // Four points on a circle around the query, and one at its centre.
  Eigen::Matrix2Xf columns(2, 5);
  columns << 1, 0, -1, 0, 0,
             0, 1, 0, -1, 0;
  const Eigen::Vector2d query(0, 0);
  const netsketch::Neighbours got = netsketch::nearest_neighbours(columns, query, 5);
  CHECK(got.index == std::vector<Eigen::Index>{4, 0, 1, 2, 3});
  CHECK(got.squared_distance == std::vector<double>{0, 1, 1, 1, 1});
}

TEST_CASE("knn: k out of range, a wrong size or a non-finite value is refused, named") {
  using netsketch::Status;
  using netsketch_test::message_of;
  const Eigen::Matrix<double, 3, 4> columns = Eigen::Matrix<double, 3, 4>::Ones();
  const Eigen::Vector3d query = Eigen::Vector3d::Zero();
  CHECK(message_of([&] { (void)netsketch::nearest_neighbours(columns, query, 0); }, Status::invalid_parameter) ==
        "nearest_neighbours: k: expected a value in [1, 4], got 0");
  CHECK(message_of([&] { (void)netsketch::nearest_neighbours(columns, query, 5); }, Status::invalid_parameter) ==
        "nearest_neighbours: k: expected a value in [1, 4], got 5");
  CHECK(message_of([&] { (void)netsketch::nearest_neighbours(columns, Eigen::Vector2d::Zero(), 1); },
                   Status::size_mismatch) == "nearest_neighbours: query: expected 3 values, got 2");
  Eigen::Matrix<double, 3, 4> poisoned = columns;
  poisoned(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(message_of([&] { (void)netsketch::nearest_neighbours(poisoned, query, 1); }, Status::non_finite_input) ==
        "nearest_neighbours: column 2 or the query is not finite");
}
