// deformation/kernels.hpp: each radial kernel against its closed form, and `normalized(s, f)`
// against the identity the RBF solver relies on: on coordinates divided by s, f times the
// normalised kernel gives the same interpolant as the original, up to terms the linear tail
// absorbs. For weights with sum w = 0 and sum w c = 0 (the side conditions of every fitted
// RBF), sum_j w_j phi(|x - c_j|) - f sum_j w_j phi_n(|x - c_j| / s) must not depend on x.
#include <doctest/doctest.h>

#include <netsketch/deformation/kernels.hpp>

#include <Eigen/Core>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <string>

namespace k = netsketch::kernels;

TEST_CASE("deformation/kernels: closed forms at r = 0.5 and r = 2, shape 1.5") {
  const double e = 1.5;
  for (const double r : {0.5, 2.0}) {
    const double er = e * r, r2 = r * r;
    CHECK(k::Gaussian{e}(r2) == doctest::Approx(std::exp(-er * er)).epsilon(1e-15));
    CHECK(k::Multiquadric{e}(r2) == doctest::Approx(-std::sqrt(1 + er * er)).epsilon(1e-15));
    CHECK(k::InverseMultiquadric{e}(r2) == doctest::Approx(1 / std::sqrt(1 + er * er)).epsilon(1e-15));
    CHECK(k::Polyharmonic3{e}(r2) == doctest::Approx(er * er * er).epsilon(1e-15));
    CHECK(k::ThinPlate{e}(r2) == doctest::Approx(er * er * std::log(er)).epsilon(1e-15));
  }
}

TEST_CASE("deformation/kernels: the thin-plate kernel is 0 at r = 0 (its limit), never NaN, in float too") {
  CHECK(k::ThinPlate{}(0.0) == 0.0);
  CHECK(k::ThinPlate{}(0.0f) == 0.0f);
  CHECK(k::ThinPlate{}(1.0) == 0.0);  // r = 1: log 1
  CHECK(k::ThinPlate{}(1e-300) == doctest::Approx(0.0).epsilon(1e-200));
  CHECK(k::ThinPlate{2}(0.25f) == doctest::Approx(0.0f));  // e r = 1
}

TEST_CASE("deformation/kernels: every kernel's name is its own") {
  CHECK(std::string(k::Gaussian::name) == "gaussian");
  CHECK(std::string(k::Multiquadric::name) == "multiquadric");
  CHECK(std::string(k::InverseMultiquadric::name) == "inverse_multiquadric");
  CHECK(std::string(k::Polyharmonic3::name) == "polyharmonic3");
  CHECK(std::string(k::ThinPlate::name) == "thin_plate");
}

namespace {

// Centres and weights in the null space of the side conditions [1; c_x; c_y]^T w = 0.
struct SideConditions {
  Eigen::Matrix2Xd centres;
  Eigen::VectorXd weights;
  SideConditions() {
    centres.resize(2, 7);
    centres << 0.3, -1.2, 2.0, 0.7, -0.4, 1.5, -2.2,  //
        1.1, 0.2, -0.8, 2.4, -1.9, 0.6, 1.7;
    Eigen::MatrixXd p(7, 3);
    p.col(0).setOnes();
    p.rightCols<2>() = centres.transpose();
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(p);
    const Eigen::MatrixXd q = qr.householderQ();
    weights = q.col(3) + 0.5 * q.col(5) - 0.25 * q.col(6);  // any mix of the null space
  }
};

template <typename Kernel>
double weighted_sum(const Kernel& phi, const SideConditions& c, const Eigen::Vector2d& x, double s) {
  double sum = 0;
  for (Eigen::Index j = 0; j < c.centres.cols(); ++j)
    sum += c.weights(j) * phi(((x - c.centres.col(j)) / s).squaredNorm());
  return sum;
}

}  // namespace

TEST_CASE_TEMPLATE("deformation/kernels: normalized(s, f) gives the same interpolant up to what the tail absorbs", Kernel,
                   k::Gaussian, k::Multiquadric, k::InverseMultiquadric, k::Polyharmonic3, k::ThinPlate) {
  const SideConditions c;
  REQUIRE(std::abs(c.weights.sum()) < 1e-12);
  REQUIRE((c.centres * c.weights).norm() < 1e-12);
  const Kernel phi{0.7};
  for (const double s : {0.01, 0.5, 3.0, 250.0}) {
    double factor = 0;
    const Kernel normal = phi.normalized(s, factor);
    CAPTURE(s);
    REQUIRE(std::isfinite(factor));
    // The original on coordinates scaled by s, against f times the normalised one on the unscaled.
    const auto gap = [&](const Eigen::Vector2d& x) {
      return weighted_sum(phi, c, s * x, 1.0) - factor * weighted_sum(normal, c, s * x, s);
    };
    const double scale = std::abs(weighted_sum(phi, c, s * Eigen::Vector2d(0.1, 0.2), 1.0)) + 1e-300;
    const double at_origin = gap(Eigen::Vector2d(0.0, 0.0));
    for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.9, -1.3), Eigen::Vector2d(-2.5, 0.4), Eigen::Vector2d(4.0, 3.0)})
      CHECK(std::abs(gap(x) - at_origin) <= 1e-9 * std::max(1.0, scale));
  }
}
