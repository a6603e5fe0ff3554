// Tests for io/example_database_sources.hpp: read_example_database holds every pair of every
// source, in order, each normalised as ExampleDatabase::add does it, aligned on the stable
// points; no source, or sources without a pair, are refused by name.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <netsketch/io/example_database_sources.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "test_data.hpp"

TEST_CASE("read_example_database: every pair of the sources, in order, as add() gives them") {
  const std::string london = netsketch_test::require_data("london").string();
  const std::string ict = netsketch_test::require_data("ict/ict_lm68.txt").string() + ",identities=3,seed=7";
  const auto db = netsketch::read_example_database<double>({london, ict});
  // The oracle: the sources read one by one and added by hand.
  netsketch::ExampleDatabase<double> manual(netsketch::ibug68(), {}, netsketch::ExpressionAlignment::stable_points);
  long pairs = 0;
  for (const std::string& spec : {london, ict})
    for (const auto& p : netsketch::read_database_source<double>(spec)) {
      manual.add(p.identity, p.label, p.neutral, p.expression);
      ++pairs;
    }
  REQUIRE(db.size() == manual.size());
  CHECK(db.size() == pairs);
  CHECK(db.size() == 82 + 3 * 6);  // the London smiles, 3 ICT identities x 6 expressions
  CHECK(db.alignment() == netsketch::ExpressionAlignment::stable_points);
  CHECK(db.examples().labels() == manual.examples().labels());
  for (Eigen::Index i = 0; i < db.size(); ++i) {
    CAPTURE(i);
    CHECK(db.examples().identity(i) == manual.examples().identity(i));
    CHECK(db.examples().label(i) == manual.examples().label(i));
    CHECK(db.examples().neutral(i) == manual.examples().neutral(i));
    CHECK(db.examples().expression(i) == manual.examples().expression(i));
  }
}

TEST_CASE("read_example_database: no source, or a source that cannot be read, named") {
  const std::string none = netsketch_test::message_of(
      [] { (void)netsketch::read_example_database<double>({}); }, netsketch::Status::invalid_parameter);
  CHECK(none == "database: expected at least one source, got none");
  const std::string missing = netsketch_test::message_of(
      [] { (void)netsketch::read_example_database<double>({"/no/such/netsketch/source"}); },
      netsketch::Status::invalid_parameter);
  CHECK(missing.find("database '/no/such/netsketch/source': no such file or directory") == 0);
}
