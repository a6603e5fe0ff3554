// Tests for model/net.hpp and model/neighbour_examples.hpp: the special
// cases' closed forms, reproduction inside the hull, optimality of Eq. 3 against an independently
// formed QP, the lambda limit, fixed == dynamic sizes, invalid input, and the models' per-frame
// contract (reconstruct_contract.hpp). core/knn.hpp has its own file.
#include "model/london_database.hpp"
#include "model/reconstruct_contract.hpp"
#include "test_errors.hpp"

#include <netsketch/core/knn.hpp>
#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/parabola_offset.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/net.hpp>

#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <random>

using Eigen::Index;
using netsketch::ExampleSet;
using netsketch::NET;
using netsketch::NETParameters;
using netsketch::Offset;
using netsketch::Status;
using netsketch_test::london_database;
using netsketch_test::message_of;
using Face = Eigen::Matrix2Xd;

namespace {

// London target `id` with every pair of that identity removed from its examples.
struct LeaveOneOut {
  ExampleSet<double> rest;
  Face neutral, smile;
};
LeaveOneOut leave_out(Index i) {
  const ExampleSet<double>& all = london_database().examples();
  return {all.without_identity(all.identity(i)), all.neutral(i), all.expression(i)};
}

// Duality gap of Eq. 3 at `a`, with H and f formed the way METHOD.md writes them (uncentred),
// in long double: a'g - min_i g_i, g = H a + f. Zero exactly at the optimum of a convex QP on
// the simplex; it bounds the objective's distance from the optimum.
long double duality_gap(const Eigen::MatrixXd& E, const Eigen::MatrixXd& N, const Eigen::VectorXd& s,
                        const Eigen::VectorXd& t, double lambda, const Eigen::VectorXd& a) {
  using LM = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using LV = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const LM El = E.cast<long double>(), Nl = N.cast<long double>();
  const long double l = lambda;
  const LV g = 2 * (El.transpose() * (El * a.cast<long double>() - s.cast<long double>())) +
               2 * l * (Nl.transpose() * (Nl * a.cast<long double>() - t.cast<long double>()));
  return a.cast<long double>().dot(g) - g.minCoeff();
}

}  // namespace

TEST_CASE("model/net: the neighbours are the k nearest example neutrals (brute force)") {
  const LeaveOneOut loo = leave_out(0);
  const NET<Offset<double>> net(loo.rest, loo.neutral, NETParameters{12, 0.5});
  std::vector<std::pair<double, Index>> all;
  for (Index i = 0; i < loo.rest.size(); ++i)
    all.emplace_back((loo.rest.neutral(i) - loo.neutral).squaredNorm(), i);
  std::sort(all.begin(), all.end());
  for (Index j = 0; j < 12; ++j) {
    CHECK(net.neighbours().index[static_cast<std::size_t>(j)] == all[static_cast<std::size_t>(j)].second);
    // F_j is the Offset learned from that neighbour, applied to the target.
    const Index i = all[static_cast<std::size_t>(j)].second;
    const Face expected = loo.neutral + (loo.rest.expression(i) - loo.rest.neutral(i));
    CHECK((net.synthesized(j) - expected).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("model/net: special case 2 with k = 1 is the nearest neighbour's F applied to the target") {
  for (Index i : {Index(0), Index(17), Index(60)}) {
    const LeaveOneOut loo = leave_out(i);
    const NET<netsketch::ThinPlateSpline<double>> net(loo.rest, loo.neutral, NETParameters{1, 1.0});
    const Index nn = net.neighbours().index[0];
    const netsketch::ThinPlateSpline<double> tps(loo.rest.neutral(nn));
    auto ws = tps.make_workspace();
    REQUIRE(tps.fit(loo.rest.expression(nn), ws) == Status::ok);
    Face expected(2, 68);
    REQUIRE(tps.apply(ws, loo.neutral, expected) == Status::ok);
    Eigen::VectorXd a;
    const Face synthesized = net.synthesize(&a);
    CHECK(a.size() == 1);
    CHECK(a(0) == doctest::Approx(1.0));
    CHECK((synthesized - expected).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("model/net: special case 2 weights minimise the neutral distance on the simplex") {
  const LeaveOneOut loo = leave_out(3);
  const NET<Offset<double>> net(loo.rest, loo.neutral, NETParameters{10, 1.0});
  Eigen::VectorXd a;
  const Face synthesized = net.synthesize(&a);
  const Eigen::MatrixXd& N = net.examples().neutral;
  const Eigen::VectorXd t = netsketch::as_flat(loo.neutral);
  // Eq. 8 is Eq. 3 with the expression term removed: E = 0.
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(N.rows(), N.cols());
  CHECK(double(duality_gap(zero, N, Eigen::VectorXd::Zero(N.rows()), t, 1.0, a)) <
        1e-9 * t.squaredNorm());
  CHECK(a.minCoeff() >= 0);
  CHECK(a.sum() == doctest::Approx(1.0));
  // S = sum a_i F_i(t).
  CHECK((netsketch::as_flat(synthesized) - net.examples().synthesized * a).norm() < 1e-9);
}

TEST_CASE("model/net: with lambda = 0 and no noise, an expression inside the synthesised hull is reproduced") {
  const LeaveOneOut loo = leave_out(9);
  NET<Offset<double>> net(loo.rest, loo.neutral, NETParameters{8, 0.0});
  Eigen::VectorXd w(8);
  w << 0.3, 0.0, 0.25, 0.05, 0.1, 0.0, 0.2, 0.1;
  const Eigen::VectorXd inside = net.examples().synthesized * w;
  const Face s = Eigen::Map<const Face>(inside.data(), 2, 68);
  Face out(2, 68);
  REQUIRE(net.reconstruct(s, out) == Status::ok);
  CHECK((out - s).cwiseAbs().maxCoeff() < 1e-8);
  CHECK(net.residual() < 1e-12);
  CHECK(net.weights().sum() == doctest::Approx(1.0));
}

TEST_CASE("model/net: reconstruct solves Eq. 3 as METHOD.md writes it (real London noise)") {
  std::mt19937_64 rng(4);
  for (double lambda : {0.0, 0.1, 1.0, 10.0})
    for (Index i : {Index(1), Index(40)}) {
      const LeaveOneOut loo = leave_out(i);
      NET<Offset<double>> net(loo.rest, loo.neutral, NETParameters{20, lambda});
      Face noisy = loo.smile;
      netsketch::add_gaussian_noise(noisy, 16.0, rng);
      Face out(2, 68);
      REQUIRE(net.reconstruct(noisy, out) == Status::ok);
      const Eigen::VectorXd a = net.weights();
      CHECK(a.minCoeff() >= 0);
      CHECK(a.sum() == doctest::Approx(1.0).epsilon(1e-12));
      const Eigen::VectorXd s = netsketch::as_flat(noisy), t = netsketch::as_flat(loo.neutral);
      const long double scale = 2 * (s.squaredNorm() + lambda * t.squaredNorm());
      CHECK(double(duality_gap(net.examples().synthesized, net.examples().neutral, s, t, lambda, a) /
                   scale) < 1e-12);
      // Eq. 4 and the residual agree with the weights.
      const Eigen::VectorXd rebuilt = net.examples().synthesized * a;
      CHECK((netsketch::as_flat(out) - rebuilt).norm() < 1e-9);
      CHECK(double(net.residual()) == doctest::Approx((rebuilt - s).squaredNorm()).epsilon(1e-9));
    }
}

TEST_CASE("model/net: a large lambda gives special case 2 whatever the signal") {
  const LeaveOneOut loo = leave_out(22);
  NET<Offset<double>> net(loo.rest, loo.neutral, NETParameters{10, 1e8});
  const Face known = net.synthesize();
  Face out(2, 68);
  Face wild = loo.smile;
  wild.row(1).array() += 40.0;  // far from every example
  REQUIRE(net.reconstruct(wild, out) == Status::ok);
  CHECK((out - known).cwiseAbs().maxCoeff() < 1e-3);
}

TEST_CASE("model/net: fixed sizes give the dynamic result; float follows double") {
  const LeaveOneOut loo = leave_out(30);
  NET<Offset<double>> dynamic(loo.rest, loo.neutral, NETParameters{10, 0.3});
  NET<Offset<double, 68>, 10, 68> fixed(loo.rest, loo.neutral, NETParameters{10, 0.3});
  std::mt19937_64 rng(8);
  Face noisy = loo.smile;
  netsketch::add_gaussian_noise(noisy, 9.0, rng);
  Face a(2, 68), b(2, 68);
  REQUIRE(dynamic.reconstruct(noisy, a) == Status::ok);
  REQUIRE(fixed.reconstruct(noisy, b) == Status::ok);
  CHECK((a - b).cwiseAbs().maxCoeff() < 1e-9);

  ExampleSet<float> rest_f;
  for (Index i = 0; i < loo.rest.size(); ++i)
    rest_f.add(loo.rest.identity(i), loo.rest.label(i), loo.rest.neutral(i).cast<float>(),
               loo.rest.expression(i).cast<float>());
  NET<Offset<float>> single(rest_f, loo.neutral.cast<float>(), NETParameters{10, 0.3});
  Eigen::Matrix2Xf c(2, 68);
  REQUIRE(single.reconstruct(noisy.cast<float>(), c) == Status::ok);
  CHECK((c.cast<double>() - a).cwiseAbs().maxCoeff() < 1e-2);
}

TEST_CASE("model/net: the deformation policy is a template parameter (TPS with eta, parabola offset)") {
  const LeaveOneOut loo = leave_out(11);
  const auto smooth = [](const Face& source) { return netsketch::ThinPlateSpline<double>(source, 5.0); };
  NET<netsketch::ThinPlateSpline<double>> tps(loo.rest, loo.neutral, NETParameters{10, 0.1}, smooth);
  NET<netsketch::ParabolaOffset<double>> parabola(loo.rest, loo.neutral, NETParameters{10, 0.1});
  // Each synthesised example changes the target's mouth width the way its neighbour's own smile
  // changed the neighbour's (most smiles widen the mouth; a few real ones narrow it).
  const auto width = [](const auto& face) { return (face.col(54) - face.col(48)).norm(); };
  for (const auto* net_examples : {&tps.examples(), &parabola.examples()}) {
    int agree = 0;
    for (Index j = 0; j < 10; ++j) {
      const auto face = Eigen::Map<const Face>(net_examples->synthesized.col(j).data(), 2, 68);
      const Index i = net_examples->neighbours.index[static_cast<std::size_t>(j)];
      const double own = width(loo.rest.expression(i)) - width(loo.rest.neutral(i));
      const double transferred = width(face) - width(loo.neutral);
      agree += (own > 0) == (transferred > 0);
    }
    CHECK(agree >= 9);
  }
  Face out(2, 68);
  CHECK(tps.reconstruct(loo.smile, out) == Status::ok);
  CHECK(parabola.reconstruct(loo.smile, out) == Status::ok);
}

TEST_CASE("model/net: NET on one component") {
  const auto& db = london_database();
  const int eye = db.component_index("right_eye");
  const ExampleSet<double> set = db.component(eye);
  const ExampleSet<double> rest = set.without_identity(set.identity(0));
  NET<netsketch::ThinPlateSpline<double>> net(rest, set.neutral(0), NETParameters{10, 0.1});
  Face out(2, set.points());
  REQUIRE(net.reconstruct(set.expression(0), out) == Status::ok);
  CHECK(netsketch::mean_squared_error(out, set.expression(0)) < 4.0);
}

TEST_CASE("model/net: invalid input") {
  const LeaveOneOut loo = leave_out(2);
  CHECK(message_of([&] { NET<Offset<double>>(loo.rest, loo.neutral, NETParameters{0, 1.0}); },
                   Status::invalid_parameter)
            .find("k: expected a value in [1, 81]") != std::string::npos);
  CHECK(message_of([&] { NET<Offset<double>>(loo.rest, loo.neutral, NETParameters{82, 1.0}); },
                   Status::invalid_parameter)
            .find("got 82") != std::string::npos);
  CHECK(message_of([&] { NET<Offset<double>>(loo.rest, loo.neutral, NETParameters{5, -1.0}); },
                   Status::invalid_parameter)
            .find("lambda") != std::string::npos);
  CHECK(message_of([&] { NET<Offset<double>>(loo.rest, loo.neutral, NETParameters{5, std::nan("")}); },
                   Status::invalid_parameter)
            .find("lambda") != std::string::npos);
  CHECK(message_of([&] { NET<Offset<double>>(loo.rest, loo.neutral.leftCols(60), NETParameters{5, 1.0}); },
                   Status::size_mismatch)
            .find("target neutral: expected 68 landmarks, got 60") != std::string::npos);
  Face nan = loo.neutral;
  nan(1, 30) = std::nan("");
  CHECK(message_of([&] { NET<Offset<double>>(loo.rest, nan, NETParameters{5, 1.0}); },
                   Status::non_finite_input)
            .find("landmark 30") != std::string::npos);
  CHECK(message_of([&] { NET<Offset<double>, 10>(loo.rest, loo.neutral, NETParameters{5, 1.0}); },
                   Status::size_mismatch)
            .find("compile-time K") != std::string::npos);
  CHECK(message_of([&] { NET<Offset<double>>(ExampleSet<double>{}, loo.neutral, NETParameters{5, 1.0}); },
                   Status::degenerate_input)
            .find("got 0") != std::string::npos);

  // Per frame: the models' contract (tests/model/reconstruct_contract.hpp); a bad frame changes
  // neither the output nor the weights.
  NET<Offset<double>> net(loo.rest, loo.neutral, NETParameters{10, 1.0});
  Face out = Face::Constant(2, 68, 7.0);
  REQUIRE(net.reconstruct(loo.smile, out) == Status::ok);
  netsketch_test::check_bad_frames_change_nothing(net, loo.smile, [&] { return Eigen::VectorXd(net.weights()); });
  // Warm-started from the frame before, the QP may differ in the last bits between calls.
  netsketch_test::check_output_forms(net, loo.smile, 1e-9);
}

TEST_CASE("model/net: a target with the wrong row count throws before it is copied") {
  // target_ has 2 rows at compile time: a Dynamic 3 x 68 or transposed 68 x 2 target used to be
  // copied into it before any check, tripping Eigen's resize assertion (abort) instead of the
  // documented netsketch::invalid_argument.
  const LeaveOneOut loo = leave_out(2);
  Eigen::MatrixXd three = Eigen::MatrixXd::Zero(3, 68);
  three.topRows(2) = loo.neutral;
  CHECK(message_of([&] { NET<Offset<double>>(loo.rest, three, NETParameters{5, 1.0}); },
                   Status::size_mismatch)
            .find("NET: target neutral: expected 2 rows, got 3") != std::string::npos);
  const Eigen::MatrixXd transposed = loo.neutral.transpose();
  CHECK(message_of([&] { NET<Offset<double>>(loo.rest, transposed, NETParameters{5, 1.0}); },
                   Status::size_mismatch)
            .find("expected 2 rows, got 68") != std::string::npos);
  // A Dynamic-row matrix of the right shape still works.
  const Eigen::MatrixXd dynamic = loo.neutral;
  NET<Offset<double>> net(loo.rest, dynamic, NETParameters{5, 1.0});
  CHECK(net.target_neutral() == loo.neutral);
}

TEST_CASE("model/net: synthesized(j) checks j") {
  const LeaveOneOut loo = leave_out(2);
  const NET<Offset<double>> net(loo.rest, loo.neutral, NETParameters{4, 1.0});
  CHECK(net.synthesized(3).cols() == 68);
  CHECK(message_of([&] { (void)net.synthesized(4); }, Status::invalid_parameter)
            .find("j: expected a value in [0, 4), got 4") != std::string::npos);
  CHECK(message_of([&] { (void)net.synthesized(-1); }, Status::invalid_parameter)
            .find("got -1") != std::string::npos);
}

TEST_CASE("model/net: a lambda beyond the Scalar and an empty set with a fixed N are named") {
  const LeaveOneOut loo = leave_out(2);
  ExampleSet<float> rest_f;
  for (Index i = 0; i < loo.rest.size(); ++i)
    rest_f.add(loo.rest.identity(i), loo.rest.label(i), loo.rest.neutral(i).cast<float>(),
               loo.rest.expression(i).cast<float>());
  const Eigen::Matrix2Xf neutral_f = loo.neutral.cast<float>();
  // 1e39 is finite as a double but beyond float: it used to pass the check and fail in the QP
  // as "no valid QP: invalid_parameter", which does not name lambda.
  CHECK(message_of([&] { NET<Offset<float>>(rest_f, neutral_f, NETParameters{5, 1e39}); },
                   Status::invalid_parameter)
            .find("NET: lambda: expected a finite value >= 0") != std::string::npos);
  NET<Offset<float>> big(rest_f, neutral_f, NETParameters{5, 1e30});  // representable: fine
  Eigen::Matrix2Xf out(2, 68);
  CHECK(big.reconstruct(loo.smile.cast<float>(), out) == Status::ok);
  // No example at all, with N fixed: the empty set is the problem, not "0 landmarks".
  CHECK(message_of([&] {
          NET<Offset<double>, Eigen::Dynamic, 68>(ExampleSet<double>{}, loo.neutral,
                                                  NETParameters{5, 1.0});
        },
                   Status::degenerate_input)
            .find("expected at least 1 example pair, got 0") != std::string::npos);
}

TEST_CASE("model/net: identical examples or one example or duplicated neighbours give valid faces") {
  const ExampleSet<double>& all = london_database().examples();
  const auto on_simplex = [](const Eigen::VectorXd& a) {
    return a.minCoeff() >= 0 && std::abs(a.sum() - 1) < 1e-12;
  };
  // Every example the same pair: E and N are rank 0 after centring (H = 0, for lambda 0 too);
  // any weights are optimal and the face is that one synthesised example.
  ExampleSet<double> same;
  for (int i = 0; i < 5; ++i) same.add(std::to_string(i), "s", all.neutral(0), all.expression(0));
  const Face expected = all.neutral(1) + (all.expression(0) - all.neutral(0));  // its Offset
  for (const double lambda : {0.0, 1.0, 1e8}) {
    NET<Offset<double>> net(same, all.neutral(1), NETParameters{5, lambda});
    Face out(2, 68);
    REQUIRE(net.reconstruct(all.expression(1), out) == Status::ok);
    CHECK((out - expected).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(on_simplex(net.weights()));
    CHECK((net.synthesize() - expected).cwiseAbs().maxCoeff() < 1e-9);
  }
  // One example, k = 1: the weight is 1 and the face is its F applied to the target.
  NET<Offset<double>, 1> one(same.subset({0}), all.neutral(1), NETParameters{1, 1.0});
  Face out(2, 68);
  REQUIRE(one.reconstruct(all.expression(1), out) == Status::ok);
  CHECK(one.weights()(0) == doctest::Approx(1.0));
  CHECK((out - expected).cwiseAbs().maxCoeff() < 1e-9);
  // Each pair three times: the nearest neighbours come in tied triples (lower index first) and
  // the reconstruction equals the one without duplicates (same hull).
  ExampleSet<double> triple, single;
  for (int r = 0; r < 3; ++r)
    for (Index i = 1; i < 6; ++i) triple.add(all.identity(i), "s", all.neutral(i), all.expression(i));
  for (Index i = 1; i < 6; ++i) single.add(all.identity(i), "s", all.neutral(i), all.expression(i));
  NET<Offset<double>> dup(triple, all.neutral(0), NETParameters{15, 0.5});
  NET<Offset<double>> plain(single, all.neutral(0), NETParameters{5, 0.5});
  for (std::size_t j = 0; j < 15; j += 3) {
    const Index first = dup.neighbours().index[j];
    CHECK(dup.neighbours().index[j + 1] == first + 5);
    CHECK(dup.neighbours().index[j + 2] == first + 10);
  }
  Face a(2, 68), b(2, 68);
  REQUIRE(dup.reconstruct(all.expression(0), a) == Status::ok);
  REQUIRE(plain.reconstruct(all.expression(0), b) == Status::ok);
  CHECK(on_simplex(dup.weights()));
  CHECK((a - b).cwiseAbs().maxCoeff() < 1e-6);
}

