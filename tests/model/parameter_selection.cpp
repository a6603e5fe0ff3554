// Tests for model/parameter_selection.hpp: the table against NET built directly (an independent
// path: no shared neighbour prefix), the choice is the table's minimum, and invalid settings.
#include "model/london_database.hpp"
#include "test_errors.hpp"

#include <netsketch/deformation/offset.hpp>
#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/net.hpp>
#include <netsketch/model/parameter_selection.hpp>

#include <doctest/doctest.h>

using netsketch::ExampleSet;
using netsketch::Offset;
using netsketch::SelectionSettings;
using netsketch::Status;

TEST_CASE("model/parameter_selection: each table entry is the mean leave-one-out MSE of NET") {
  const ExampleSet<double>& set = netsketch_test::london_database().examples();
  SelectionSettings settings;
  settings.k = {1, 4, 30};
  settings.lambda = {0.0, 0.5, 20.0};
  settings.variance = 0.0;  // no noise: the oracle below needs no random stream
  settings.trials = 1;
  settings.folds = 5;
  const netsketch::Selection choice = netsketch::select_parameters<Offset<double>>(set, settings);
  REQUIRE(choice.folds == 5);
  REQUIRE(choice.pairs == 5);
  REQUIRE(choice.table.rows() == 3);
  REQUIRE(choice.table.cols() == 3);

  // The five held-out identities are evenly spaced over the 82.
  const std::vector<std::string> ids = set.identities();
  for (Eigen::Index r = 0; r < 3; ++r)
    for (Eigen::Index c = 0; c < 3; ++c) {
      double sum = 0;
      for (Eigen::Index f = 0; f < 5; ++f) {
        const std::string& id = ids[static_cast<std::size_t>((f * 82) / 5)];
        const ExampleSet<double> held = set.of_identity(id);
        netsketch::NET<Offset<double>> net(set.without_identity(id), held.neutral(0),
                                           {settings.k[static_cast<std::size_t>(r)],
                                            settings.lambda[static_cast<std::size_t>(c)]});
        Eigen::Matrix2Xd out(2, 68);
        REQUIRE(net.reconstruct(held.expression(0), out) == Status::ok);
        sum += netsketch::mean_squared_error(out, held.expression(0));
      }
      CHECK(choice.table(r, c) == doctest::Approx(sum / 5).epsilon(1e-9));
    }
  CHECK(choice.mse == choice.table.minCoeff());
  Eigen::Index r = 0, c = 0;
  choice.table.minCoeff(&r, &c);
  CHECK(choice.k == settings.k[static_cast<std::size_t>(r)]);
  CHECK(choice.lambda == settings.lambda[static_cast<std::size_t>(c)]);
}

TEST_CASE("model/parameter_selection: K is clipped to the smallest fold, noise is reproducible") {
  const ExampleSet<double> set = netsketch_test::london_database().examples().subset({0, 1, 2, 3, 4, 5});
  SelectionSettings settings;
  settings.k = {2, 5, 50};
  settings.lambda = {0.1};
  settings.variance = 16.0;
  const auto a = netsketch::select_parameters<Offset<double>>(set, settings);
  CHECK(a.k_grid == std::vector<Eigen::Index>{2, 5});
  const auto b = netsketch::select_parameters<Offset<double>>(set, settings);
  CHECK(a.table == b.table);
  settings.seed = 2;
  CHECK(netsketch::select_parameters<Offset<double>>(set, settings).table != a.table);
}

TEST_CASE("model/parameter_selection: invalid settings are named") {
  const ExampleSet<double>& set = netsketch_test::london_database().examples();
  using netsketch_test::message_of;
  SelectionSettings s;
  s.k = {0};
  CHECK(message_of([&] { netsketch::select_parameters<Offset<double>>(set, s); },
                   Status::invalid_parameter).find("k: expected values >= 1") != std::string::npos);
  s = {};
  s.lambda = {-1};
  CHECK(message_of([&] { netsketch::select_parameters<Offset<double>>(set, s); },
                   Status::invalid_parameter).find("lambda") != std::string::npos);
  s = {};
  s.variance = std::nan("");
  CHECK(message_of([&] { netsketch::select_parameters<Offset<double>>(set, s); },
                   Status::invalid_parameter).find("variance") != std::string::npos);
  s = {};
  CHECK(message_of([&] { netsketch::select_parameters<Offset<double>>(set.subset({3}), s); },
                   Status::degenerate_input).find("at least 2 identities") != std::string::npos);
}

TEST_CASE("model/parameter_selection: a lambda beyond the Scalar is named") {
  // 1e39 passes the double checks but is beyond float: it used to reach the QP as +inf and fail
  // as "fold '...': invalid_parameter", naming neither lambda nor its value.
  const ExampleSet<double> set = netsketch_test::london_database().examples().subset({0, 1, 2, 3});
  ExampleSet<float> set_f;
  for (Eigen::Index i = 0; i < set.size(); ++i)
    set_f.add(set.identity(i), set.label(i), set.neutral(i).cast<float>(),
              set.expression(i).cast<float>());
  SelectionSettings s;
  s.k = {1, 2};
  s.lambda = {0.1, 1e39};
  s.variance = 0.0;
  s.trials = 1;
  CHECK(netsketch_test::message_of(
            [&] { netsketch::select_parameters<Offset<float>>(set_f, s); }, Status::invalid_parameter)
            .find("lambda: expected values representable in the Scalar") !=
        std::string::npos);
  s.lambda = {0.1, 1e30};
  CHECK(netsketch::select_parameters<Offset<float>>(set_f, s).table.allFinite());
  // The same grid is fine in double.
  s.lambda = {0.1, 1e39};
  CHECK(netsketch::select_parameters<Offset<double>>(set, s).table.allFinite());
}

TEST_CASE("model/parameter_selection: several pairs per identity with labels and more folds than identities") {
  // Four identities, each with a smile and a "neutral -> neutral" pair: a fold holds out both
  // pairs of its identity, so every fold has 6 pairs left and K = 50 is clipped to 6.
  const ExampleSet<double>& all = netsketch_test::london_database().examples();
  ExampleSet<double> set;
  for (Eigen::Index i = 0; i < 4; ++i) {
    set.add(all.identity(i), "smiling", all.neutral(i), all.expression(i));
    set.add(all.identity(i), "neutral", all.neutral(i), all.neutral(i));
  }
  SelectionSettings s;
  s.k = {50, 1, 6, 3};
  s.lambda = {0.0, 1.0};
  s.variance = 0.0;
  s.trials = 1;
  s.folds = 100;  // more than the identities: every identity once
  const netsketch::Selection choice = netsketch::select_parameters<Offset<double>>(set, s);
  CHECK(choice.folds == 4);
  CHECK(choice.pairs == 8);
  CHECK(choice.k_grid == std::vector<Eigen::Index>{6, 1, 3});  // 50 -> 6, then the duplicate 6 dropped
  CHECK(choice.table.allFinite());
  // Entry (K = 1, lambda = 0) by hand: NET for every held-out pair from the other identities.
  double sum = 0;
  for (Eigen::Index p = 0; p < set.size(); ++p) {
    const ExampleSet<double> rest = set.without_identity(set.identity(p));
    REQUIRE(rest.size() == 6);
    netsketch::NET<Offset<double>> net(rest, set.neutral(p), {1, 0.0});
    Eigen::Matrix2Xd out(2, 68);
    REQUIRE(net.reconstruct(set.expression(p), out) == Status::ok);
    sum += netsketch::mean_squared_error(out, set.expression(p));
  }
  CHECK(choice.table(1, 0) == doctest::Approx(sum / 8).epsilon(1e-9));
}

TEST_CASE("model/parameter_selection: ties go to the earlier grid entry row by row") {
  // Identical pairs with integer coordinates: every mean and centring is exact, so every
  // (K, lambda) reconstructs the held-out face exactly and the whole table ties at 0. The first
  // K, then the first lambda, must win.
  const ExampleSet<double>& all = netsketch_test::london_database().examples();
  const Eigen::Matrix2Xd neutral = all.neutral(0).array().round(),
                        smile = all.expression(0).array().round();
  ExampleSet<double> set;
  for (int i = 0; i < 4; ++i) set.add(std::to_string(i), "s", neutral, smile);
  SelectionSettings s;
  s.k = {3, 1, 2};
  s.lambda = {1.0, 0.0};
  s.variance = 0.0;
  s.trials = 1;
  const netsketch::Selection choice = netsketch::select_parameters<Offset<double>>(set, s);
  REQUIRE(choice.table.rows() == 3);
  CHECK(choice.table.maxCoeff() == 0.0);
  CHECK(choice.k == 3);
  CHECK(choice.lambda == 1.0);
}
