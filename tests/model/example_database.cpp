// Tests for model/example_set.hpp and model/example_database.hpp: alignment with the NEUTRAL's
// transform, component frames, leave-one-out filters and databases, and invalid input.
#include "model/london_database.hpp"
#include "test_errors.hpp"

#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/example_database.hpp>

#include <doctest/doctest.h>

using netsketch::ExampleDatabase;
using netsketch::ExampleSet;
using netsketch::Status;
using netsketch_test::london;
using netsketch_test::london_database;
using netsketch_test::message_of;

TEST_CASE("model/example_database: pairs are aligned with their neutral face's transform") {
  const auto& db = london_database();
  REQUIRE(db.size() == 82);
  for (Eigen::Index i = 0; i < db.size(); ++i) {
    const auto& set = db.examples();
    // The neutral's outer eye corners land on the frame's targets...
    CHECK((set.neutral(i).col(36) - Eigen::Vector2d(90, 110)).norm() < 1e-9);
    CHECK((set.neutral(i).col(45) - Eigen::Vector2d(210, 110)).norm() < 1e-9);
    // ...and the expression face moved with that same transform, not its own.
    const Eigen::Matrix2Xd pixels = london("smiling", set.identity(i));
    Eigen::Matrix2Xd expected(2, 68);
    REQUIRE(db.transform(i).apply(pixels, expected) == Status::ok);
    CHECK((set.expression(i) - expected).cwiseAbs().maxCoeff() < 1e-9);
  }
  // A smile moves the eye corners a little: had the expression been aligned by its own corners,
  // they would sit exactly on the targets for every face.
  double moved = 0;
  for (Eigen::Index i = 0; i < db.size(); ++i)
    moved = std::max(moved, (db.examples().expression(i).col(36) - Eigen::Vector2d(90, 110)).norm());
  CHECK(moved > 1.0);
}

TEST_CASE("model/example_database: a component set is each pair moved by its neutral component's centring") {
  const auto& db = london_database();
  const int mouth = db.component_index("mouth");
  const ExampleSet<double> set = db.component(mouth);
  const auto& points = db.layout().components[static_cast<std::size_t>(mouth)].points;
  REQUIRE(set.size() == db.size());
  REQUIRE(set.points() == static_cast<Eigen::Index>(points.size()));
  for (Eigen::Index i = 0; i < set.size(); ++i) {
    CHECK(set.neutral(i).rowwise().mean().norm() < 1e-9);
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (int p : points) centroid += db.examples().neutral(i).col(p);
    centroid /= static_cast<double>(points.size());
    for (std::size_t j = 0; j < points.size(); ++j)
      CHECK((set.expression(i).col(static_cast<Eigen::Index>(j)) -
             (db.examples().expression(i).col(points[j]) - centroid))
                .norm() < 1e-9);
  }
  CHECK(message_of([&] { (void)db.component_index("beard"); }, Status::invalid_parameter)
            .find("'beard'") != std::string::npos);
  CHECK_THROWS_AS((void)db.component(7), netsketch::invalid_argument);
}

TEST_CASE("model/example_set: leave-one-out filters never keep the held-out identity") {
  const ExampleSet<double>& set = london_database().examples();
  const std::string id = set.identity(5);
  const ExampleSet<double> rest = set.without_identity(id);
  CHECK(rest.size() == set.size() - 1);
  for (Eigen::Index i = 0; i < rest.size(); ++i) CHECK(rest.identity(i) != id);
  CHECK(set.of_identity(id).size() == 1);
  CHECK(set.with_label("smiling").size() == set.size());
  CHECK(set.with_label("anger").size() == 0);
  CHECK(set.with_label("").size() == set.size());
  const Eigen::MatrixXd E = set.expression_matrix();
  CHECK(E.rows() == 136);
  CHECK(E(2 * 48 + 1, 3) == set.expression(3)(1, 48));
  const ExampleSet<double> sub = set.subset({4, 2});
  CHECK(sub.identity(0) == set.identity(4));
  CHECK(sub.identity(1) == set.identity(2));
}

TEST_CASE("model/example_database: bad pairs are rejected naming the example") {
  ExampleDatabase<double> db;
  const Eigen::Matrix2Xd neutral = london("neutral", "001"), smile = london("smiling", "001");
  const std::string short_face =
      message_of([&] { db.add("001", "smiling", neutral, smile.leftCols(67)); }, Status::size_mismatch);
  CHECK(short_face.find("'001' (smiling): expression: expected 68 landmarks, got 67") != std::string::npos);
  Eigen::Matrix2Xd nan = neutral;
  nan(0, 12) = std::nan("");
  CHECK(message_of([&] { db.add("001", "smiling", nan, smile); }, Status::non_finite_input)
            .find("landmark 12") != std::string::npos);
  Eigen::Matrix2Xd collapsed = neutral;
  collapsed.col(45) = collapsed.col(36);
  CHECK(message_of([&] { db.add("001", "smiling", collapsed, smile); }, Status::degenerate_input)
            .find("'001'") != std::string::npos);
  CHECK(db.size() == 0);  // nothing half-added
  ExampleSet<double> set;
  set.add("a", "x", neutral, smile);
  CHECK(message_of([&] { set.add("b", "x", neutral.leftCols(60), smile.leftCols(60)); },
                   Status::size_mismatch)
            .find("'b' (x): neutral: expected 68 landmarks, got 60") != std::string::npos);
}

TEST_CASE("model/example_database: stable-point alignment removes the head motion between the photos") {
  netsketch::ExampleDatabase<double> db(netsketch::ibug68(), {},
                                        netsketch::ExpressionAlignment::stable_points);
  const auto& paper = london_database();
  for (Eigen::Index i = 0; i < 10; ++i) {
    const std::string id = paper.examples().identity(i);
    db.add(id, "smiling", london("neutral", id), london("smiling", id));
  }
  Eigen::VectorXd w = Eigen::VectorXd::Zero(68);
  for (int p : netsketch::ibug68().stable_points) w(p) = 1;
  double before = 0, after = 0;
  for (Eigen::Index i = 0; i < 10; ++i) {
    // The neutral is untouched; the expression's stable points already fit the neutral's best:
    // a second fit is the identity.
    CHECK((db.examples().neutral(i) - paper.examples().neutral(i)).cwiseAbs().maxCoeff() < 1e-12);
    const auto again = netsketch::similarity_procrustes(db.examples().expression(i),
                                                        db.examples().neutral(i), w);
    CHECK(std::abs(again.scale() - 1) < 1e-9);
    CHECK(again.translation().norm() < 1e-7);
    // It is the paper's expression face moved by one similarity (shape unchanged).
    const auto move = netsketch::similarity_procrustes(paper.examples().expression(i),
                                                       db.examples().expression(i));
    Eigen::Matrix2Xd moved(2, 68);
    REQUIRE(move.apply(paper.examples().expression(i), moved) == Status::ok);
    CHECK((moved - db.examples().expression(i)).cwiseAbs().maxCoeff() < 1e-8);
    before += netsketch::mean_squared_error(paper.examples().expression(i), paper.examples().neutral(i));
    after += netsketch::mean_squared_error(db.examples().expression(i), db.examples().neutral(i));
  }
  CHECK(after < 0.2 * before);  // London: ~636 -> ~18 px^2 over all 82 pairs
  CHECK_THROWS_AS(netsketch::ExampleDatabase<double>(netsketch::ibug68(), {},
                                                     netsketch::ExpressionAlignment::stable_points, {3}),
                  netsketch::invalid_argument);
}

TEST_CASE("model/example_database: faces with the wrong row count throw and are named") {
  // check_shape counts landmarks only: a Dynamic 3 x 68 face used to reach the copy into a
  // 2-row Face and trip Eigen's size assertion (abort) instead of throwing.
  const auto& db = london_database();
  Eigen::MatrixXd three = Eigen::MatrixXd::Zero(3, 68);
  three.topRows(2) = london("neutral", "001");
  CHECK(message_of([&] { (void)db.normalize(three, "target"); }, Status::size_mismatch)
            .find("target: expected 2 rows (x, y), got 3") != std::string::npos);
  CHECK(message_of([&] { (void)db.component_frame(three, 0); }, Status::size_mismatch)
            .find("face: expected 2 rows (x, y), got 3") != std::string::npos);
  const auto frame = db.component_frame(db.examples().neutral(0), 0);
  CHECK(message_of([&] { (void)db.component_of(three, 0, frame.transform); }, Status::size_mismatch)
            .find("expected 2 rows") != std::string::npos);
  // Dynamic-row matrices of the right shape are fine.
  const Eigen::MatrixXd two = london("neutral", "001");
  CHECK((db.normalize(two).face - db.normalize(london("neutral", "001")).face).norm() == 0);
}

TEST_CASE("model/example_database: stable points must be at least two distinct points") {
  // {36, 36} has two entries but is one point: it used to be accepted, and then every add()
  // failed with "cannot fit the stable points".
  const auto stable = netsketch::ExpressionAlignment::stable_points;
  CHECK(message_of([&] { ExampleDatabase<double>(netsketch::ibug68(), {}, stable, {36, 36}); },
                   Status::invalid_parameter)
            .find("stable_points: expected at least 2 distinct points, got 1") != std::string::npos);
  // Two distinct points suffice for a 2D similarity, collinear or not (the nose bridge is).
  ExampleDatabase<double> bridge(netsketch::ibug68(), {}, stable, {27, 28, 29, 30, 30});
  bridge.add("001", "smiling", london("neutral", "001"), london("smiling", "001"));
  CHECK(bridge.size() == 1);
  // A layout without stable points cannot align pairs on them, nor on iBUG 68's indices...
  netsketch::Layout small;
  small.name = "small";
  small.point_count = 20;
  small.eye_corners = {0, 1};
  CHECK(message_of([&] { ExampleDatabase<double>(small, {}, stable); }, Status::invalid_parameter)
            .find("stable_points: expected at least 2 distinct points, got 0") != std::string::npos);
  CHECK(message_of([&] { ExampleDatabase<double>(small, {}, stable, {27, 28}); }, Status::invalid_parameter)
            .find("stable_points: point 27 outside [0, 20)") != std::string::npos);
  // ...and needs none when they are not used.
  CHECK(ExampleDatabase<double>(small).size() == 0);
  // By default the layout's own are used.
  CHECK(ExampleDatabase<double>(netsketch::ibug68(), {}, stable).stable_points() == netsketch::ibug68().stable_points);
}

TEST_CASE("model/example_database: without_identity keeps every other pair bit for bit, with its transform") {
  // Two labels, so one identity has two pairs; stable-point alignment, so the settings a fold
  // must carry over differ from the defaults.
  netsketch::ExampleDatabase<double> db(netsketch::ibug68(), {},
                                        netsketch::ExpressionAlignment::stable_points);
  const auto& paper = london_database();
  for (Eigen::Index i = 0; i < 5; ++i) {
    const std::string id = paper.examples().identity(i);
    db.add(id, "smiling", london("neutral", id), london("smiling", id));
  }
  const std::string twice = paper.examples().identity(2);
  db.add(twice, "neutral again", london("neutral", twice), london("neutral", twice));
  REQUIRE(db.size() == 6);

  const auto fold = db.without_identity(twice);
  REQUIRE(fold.size() == 4);
  CHECK(fold.alignment() == db.alignment());
  CHECK(fold.stable_points() == db.stable_points());
  CHECK(fold.layout().point_count == db.layout().point_count);
  CHECK(fold.examples().of_identity(twice).size() == 0);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < db.size(); ++i) {
    if (db.examples().identity(i) == twice) continue;
    CAPTURE(i);
    CHECK(fold.examples().identity(k) == db.examples().identity(i));
    CHECK(fold.examples().label(k) == db.examples().label(i));
    CHECK(fold.examples().neutral(k) == db.examples().neutral(i));        // exactly: not re-aligned
    CHECK(fold.examples().expression(k) == db.examples().expression(i));
    CHECK(fold.transform(k).scale() == db.transform(i).scale());
    CHECK(fold.transform(k).rotation() == db.transform(i).rotation());
    CHECK(fold.transform(k).translation() == db.transform(i).translation());
    ++k;
  }
  // The components the pipeline reads follow.
  const int mouth = db.component_index("mouth");
  CHECK(fold.component(mouth).size() == 4);
  CHECK(fold.component(mouth).expression(0) == db.component(mouth).expression(0));
  // An identity with no pair: a copy.
  const auto same = db.without_identity("nobody");
  REQUIRE(same.size() == db.size());
  for (Eigen::Index i = 0; i < db.size(); ++i)
    CHECK(same.examples().expression(i) == db.examples().expression(i));
}
