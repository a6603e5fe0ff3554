// Tests for model/face_matching.hpp: least_moving_points against a brute-force oracle on real
// London pairs (head motion removed); the Procrustes matcher's invariance to similarity transforms, its scale-free
// distance, its ranks on real faces (every London neutral identifies itself; a real smile is
// nearer its own neutral than most others), and every invalid input.
#include <doctest/doctest.h>

#include <netsketch/core/alignment.hpp>
#include <netsketch/model/face_matching.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "model/london_database.hpp"
#include "test_errors.hpp"

namespace {
using netsketch::ProcrustesMatcher;
using netsketch::Status;
using netsketch_test::message_of;
using MatchFace = netsketch::Shape<double>;

std::vector<MatchFace> london_gallery() {
  const netsketch::ExampleSet<double>& smiles = netsketch_test::london_stable_database().examples();
  std::vector<MatchFace> out;
  for (Eigen::Index i = 0; i < smiles.size(); ++i) out.push_back(smiles.neutral(i));
  return out;
}
}  // namespace

TEST_CASE("model/face_matching: least_moving_points agrees with a brute-force oracle") {
  const netsketch::ExampleSet<double>& smiles = netsketch_test::london_stable_database().examples();
  std::vector<std::pair<double, int>> motion;
  for (int p = 0; p < 68; ++p) {
    double sum = 0;
    for (Eigen::Index i = 0; i < smiles.size(); ++i)
      sum += (smiles.expression(i).col(p) - smiles.neutral(i).col(p)).squaredNorm();
    motion.emplace_back(sum, p);
  }
  std::sort(motion.begin(), motion.end());
  for (const Eigen::Index count : {2, 12, 68}) {
    std::vector<int> expected;
    for (Eigen::Index j = 0; j < count; ++j) expected.push_back(motion[static_cast<std::size_t>(j)].second);
    std::sort(expected.begin(), expected.end());
    CHECK(netsketch::least_moving_points(smiles, count) == expected);
  }
  // A smile moves the mouth corners most: they are never among the least-moving half.
  const std::vector<int> half = netsketch::least_moving_points(smiles, 34);
  CHECK(std::find(half.begin(), half.end(), 48) == half.end());
  CHECK(std::find(half.begin(), half.end(), 54) == half.end());
}

TEST_CASE("model/face_matching: the distance ignores similarity transforms and is scale free") {
  const std::vector<MatchFace> gallery = london_gallery();
  const std::vector<int> points = netsketch::least_moving_points(netsketch_test::london_stable_database().examples(), 20);
  const ProcrustesMatcher<double> matcher(gallery, points);
  CHECK(matcher.size() == static_cast<Eigen::Index>(gallery.size()));
  const netsketch::Similarity<double, 2> moved(2.5, 0.7, Eigen::Vector2d(-30, 12));
  for (std::size_t g = 0; g < gallery.size(); g += 16) {
    MatchFace probe(2, 68);
    REQUIRE(moved.apply(gallery[g], probe) == Status::ok);
    CHECK(matcher.distance(probe, static_cast<Eigen::Index>(g)) == doctest::Approx(0.0).epsilon(1e-9));
    CHECK(matcher.rank(probe, static_cast<Eigen::Index>(g)) == 1);
  }
  // Gallery and probe scaled together: the same distance (it is relative to the gallery's size).
  std::vector<MatchFace> doubled = gallery;
  for (MatchFace& f : doubled) f *= 2;
  const ProcrustesMatcher<double> big(doubled, points);
  CHECK(big.distance(doubled[3], 5) == doctest::Approx(matcher.distance(gallery[3], 5)));
  // A probe that cannot be aligned is infinitely far, so it never identifies anyone.
  MatchFace lost = gallery[0];
  lost.setConstant(std::numeric_limits<double>::quiet_NaN());
  CHECK(std::isinf(matcher.distance(lost, 0)));
  CHECK(matcher.rank(lost, 0) == matcher.size());
}

TEST_CASE("model/face_matching: real smiles are recognised far above chance") {
  const netsketch::ExampleSet<double>& smiles = netsketch_test::london_stable_database().examples();
  const ProcrustesMatcher<double> matcher(london_gallery(),
                                          netsketch::least_moving_points(smiles, 20));
  double top1 = 0, top5 = 0;
  for (Eigen::Index i = 0; i < smiles.size(); ++i) {
    const Eigen::Index r = matcher.rank(smiles.expression(i), i);
    top1 += r == 1;
    top5 += r <= 5;
  }
  const double n = static_cast<double>(smiles.size());
  CAPTURE(top1);
  CAPTURE(top5);
  CHECK(top1 / n > 0.3);  // chance is 1/82
  CHECK(top5 / n > 0.7);
}

TEST_CASE("model/face_matching: invalid inputs are named") {
  const std::vector<MatchFace> gallery = london_gallery();
  CHECK(message_of([] { (void)netsketch::least_moving_points(netsketch::ExampleSet<double>(), 3); },
                   Status::degenerate_input)
            .find("expected pairs") != std::string::npos);
  CHECK(message_of([] { (void)netsketch::least_moving_points(netsketch_test::london_stable_database().examples(), 69); },
                   Status::invalid_parameter)
            .find("expected 2 to 68, got 69") != std::string::npos);
  CHECK(message_of([] { ProcrustesMatcher<double>({}, {1, 2}); }, Status::degenerate_input)
            .find("gallery: expected faces") != std::string::npos);
  CHECK(message_of([&] { ProcrustesMatcher<double>(gallery, {1}); }, Status::degenerate_input)
            .find("at least 2, got 1") != std::string::npos);
  CHECK(message_of([&] { ProcrustesMatcher<double>(gallery, {1, 68}); }, Status::invalid_parameter)
            .find("gallery face 0: point index 68 out of range [0, 68)") != std::string::npos);
  std::vector<MatchFace> mixed = gallery;
  mixed[2] = MatchFace::Zero(2, 67);
  CHECK(message_of([&] { ProcrustesMatcher<double>(mixed, {1, 2}); }, Status::size_mismatch)
            .find("gallery face 2: expected 68 landmarks, got 67") != std::string::npos);
  std::vector<MatchFace> same = gallery;
  same[1].col(3) = same[1].col(4);
  CHECK(message_of([&] { ProcrustesMatcher<double>(same, {3, 4}); }, Status::degenerate_input)
            .find("gallery face 1: the chosen points coincide") != std::string::npos);
  const ProcrustesMatcher<double> matcher(gallery, {27, 30, 36, 45});
  CHECK(message_of([&] { (void)matcher.distance(MatchFace::Zero(2, 20), 0); }, Status::size_mismatch)
            .find("probe: expected 68 landmarks, got 20") != std::string::npos);
  CHECK(message_of([&] { (void)matcher.distance(gallery[0], matcher.size()); }, Status::invalid_parameter)
            .find("gallery index 82 out of range [0, 82)") != std::string::npos);
  CHECK(message_of([&] { (void)matcher.rank(gallery[0], -1); }, Status::invalid_parameter)
            .find("gallery index -1 out of range") != std::string::npos);
}
