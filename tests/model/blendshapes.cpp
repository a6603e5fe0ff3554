// Tests for model/blendshapes.hpp (NET's special case 1, Eq. 5-6): a blend of a face's own
// examples recovered exactly, the nearest blend outside their hull (an optimality certificate),
// fixed sizes equal to Dynamic, the errors that name the example, and the models' per-frame
// contract (reconstruct_contract.hpp).
#include "model/london_database.hpp"
#include "model/reconstruct_contract.hpp"
#include "test_errors.hpp"

#include <netsketch/model/blendshapes.hpp>

#include <doctest/doctest.h>

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace {

using BlendFace = Eigen::Matrix2Xd;

// One London face's neutral and smile plus two synthetic variants: a target's own examples,
// affinely independent, so a blend of them has one set of weights.
std::vector<BlendFace> own_examples() {
  const netsketch::ExampleSet<double>& set = netsketch_test::london_database().examples();
  std::vector<BlendFace> own{set.neutral(4), set.expression(4), set.expression(4), set.neutral(4)};
  own[2].row(1).array() += 3.0 * Eigen::RowVectorXd::LinSpaced(68, 0, 1).array();  // jaw drop-like
  own[3].row(0) *= 1.02;
  return own;
}

// The duality gap of Eq. 5 at `a`: a'g - min_i g_i with g = 2 E'(E a - s), in long double. Zero
// exactly at the optimum of a convex QP on the simplex; it bounds the distance from it.
long double blend_duality_gap(const std::vector<BlendFace>& examples, const BlendFace& signal,
                              const Eigen::VectorXd& a) {
  using LM = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using LV = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  LM E(2 * signal.cols(), Eigen::Index(examples.size()));
  for (std::size_t j = 0; j < examples.size(); ++j)
    E.col(Eigen::Index(j)) = netsketch::as_flat(examples[j]).cast<long double>();
  const LV s = netsketch::as_flat(signal).cast<long double>();
  const LV g = 2 * (E.transpose() * (E * a.cast<long double>() - s));
  return a.cast<long double>().dot(g) - g.minCoeff();
}

}  // namespace

TEST_CASE("model/blendshapes: special case 1 recovers a blend of the face's own examples exactly") {
  const std::vector<BlendFace> own = own_examples();
  netsketch::Blendshapes<double> blend(own);
  CHECK(blend.examples() == 4);
  const Eigen::Vector4d w(0.1, 0.5, 0.3, 0.1);
  const BlendFace s = w(0) * own[0] + w(1) * own[1] + w(2) * own[2] + w(3) * own[3];
  BlendFace out(2, 68);
  REQUIRE(blend.reconstruct(s, out) == netsketch::Status::ok);
  CHECK((out - s).cwiseAbs().maxCoeff() < 1e-8);
  CHECK((blend.weights() - w).cwiseAbs().maxCoeff() < 1e-7);  // affinely independent: unique
  CHECK(blend.residual() < 1e-6);
  // Each example alone is a vertex of the simplex.
  for (std::size_t j = 0; j < own.size(); ++j) {
    REQUIRE(blend.reconstruct(own[j], out) == netsketch::Status::ok);
    CHECK(blend.weights()(Eigen::Index(j)) == doctest::Approx(1.0).epsilon(1e-7));
  }
}

TEST_CASE("model/blendshapes: outside the hull, the nearest blend (duality gap zero)") {
  const std::vector<BlendFace> own = own_examples();
  netsketch::Blendshapes<double> blend(own);
  BlendFace far = 0.25 * (own[0] + own[1] + own[2] + own[3]);
  far.row(0).array() += 5.0;
  far(1, 57) += 40.0;  // the lower lip far below anything the examples reach
  BlendFace out(2, 68);
  REQUIRE(blend.reconstruct(far, out) == netsketch::Status::ok);
  const Eigen::VectorXd a = blend.weights();
  CHECK(a.minCoeff() >= 0);
  CHECK(a.sum() == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(double(blend_duality_gap(own, far, a)) < 1e-9 * netsketch::as_flat(far).squaredNorm());
  // Eq. 6: the output is the blend of the examples with those weights.
  BlendFace blended = BlendFace::Zero(2, 68);
  for (std::size_t j = 0; j < own.size(); ++j) blended += a(Eigen::Index(j)) * own[j];
  CHECK((out - blended).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("model/blendshapes: compile-time sizes give the Dynamic result") {
  const std::vector<BlendFace> own = own_examples();
  netsketch::Blendshapes<double> dynamic(own);
  netsketch::Blendshapes<double, 4, 68> fixed(own);
  const BlendFace signal = 0.6 * own[1] + 0.4 * own[2] + BlendFace::Constant(2, 68, 0.3);
  BlendFace a(2, 68), b(2, 68);
  REQUIRE(dynamic.reconstruct(signal, a) == netsketch::Status::ok);
  REQUIRE(fixed.reconstruct(signal, b) == netsketch::Status::ok);
  CHECK((a - b).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((dynamic.weights() - fixed.weights()).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(fixed.examples() == 4);
  netsketch::Blendshapes<double, 3, 68> three({own[0], own[1], own[2]});
  CHECK(three.examples() == 3);
}

TEST_CASE("model/blendshapes: errors name the example and the count") {
  using netsketch::Status;
  using netsketch_test::message_of;
  const std::vector<BlendFace> own = own_examples();
  CHECK(message_of([&] { netsketch::Blendshapes<double>(std::vector<BlendFace>{}); }, Status::degenerate_input)
            .find("Blendshapes: examples: expected at least 1 face, got 0") != std::string::npos);
  const std::vector<BlendFace> mixed{own[0], own[1].leftCols(60)};
  CHECK(message_of([&] { netsketch::Blendshapes<double>{mixed}; }, Status::size_mismatch)
            .find("example 1: expected 68 landmarks, got 60") != std::string::npos);
  std::vector<BlendFace> nan = own;
  nan[2](0, 10) = std::numeric_limits<double>::quiet_NaN();
  CHECK(message_of([&] { netsketch::Blendshapes<double>{nan}; }, Status::non_finite_input)
            .find("Blendshapes: example 2") != std::string::npos);
  // These used to surface the solver's messages, naming neither Blendshapes nor the examples and
  // counting N in flat coordinates ("SimplexLeastSquares: d: expected 120, got 136").
  const std::vector<BlendFace> three{own[0], own[1], own[2]};
  CHECK(message_of([&] { netsketch::Blendshapes<double, 4>{three}; }, Status::size_mismatch)
            .find("Blendshapes: examples: expected 4 faces (the compile-time K), got 3") != std::string::npos);
  CHECK(message_of([&] { netsketch::Blendshapes<double, 3, 60>{three}; }, Status::size_mismatch)
            .find("Blendshapes: example 0: expected 60 landmarks (the compile-time N), got 68") !=
        std::string::npos);
}

TEST_CASE("model/blendshapes: the per-frame contract (output forms, bad frames change nothing)") {
  const std::vector<BlendFace> own = own_examples();
  netsketch::Blendshapes<double> blend(own);
  const BlendFace signal = 0.2 * own[0] + 0.8 * own[3];
  netsketch_test::check_bad_frames_change_nothing(blend, signal, [&] { return Eigen::VectorXd(blend.weights()); });
  // Warm-started from the frame before, the QP may differ in the last bits between calls.
  netsketch_test::check_output_forms(blend, signal, 1e-9);
}
