/// @file
/// The London pairs as an ExampleDatabase, built once per test run (82 real smiles).
#pragma once

#include "test_data.hpp"

#include <netsketch/model/example_database.hpp>

namespace netsketch_test {

/// Every London identity's neutral -> smiling pair, aligned to the canonical frame.
inline netsketch::ExampleDatabase<double> make_london_database(netsketch::ExpressionAlignment alignment) {
  netsketch::ExampleDatabase<double> out(netsketch::ibug68(), {}, alignment);
  for (const std::string& id : london_ids())
    out.add(id, "smiling", london("neutral", id), london("smiling", id));
  return out;
}

/// With each smile in its neutral's frame (the paper's alignment), built once per test run.
inline const netsketch::ExampleDatabase<double>& london_database() {
  static const netsketch::ExampleDatabase<double> db =
      make_london_database(netsketch::ExpressionAlignment::neutral_transform);
  return db;
}

/// The same pairs with the head motion between the two photos removed on the stable points
/// (ExpressionAlignment::stable_points): what is left is expression.
inline const netsketch::ExampleDatabase<double>& london_stable_database() {
  static const netsketch::ExampleDatabase<double> db =
      make_london_database(netsketch::ExpressionAlignment::stable_points);
  return db;
}

}  // namespace netsketch_test
