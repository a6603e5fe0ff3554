/// @file
/// read_example_database: the example database a transfer reads, from `--database` sources (the
/// recipe the tools, the C API, the benchmarks and the tests share).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/io/example_pairs.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/status.hpp>

#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The iBUG 68 database of every pair the sources hold (read_database_source's specs: a
/// directory of pairs, "ICT_FILE,identities=N,seed=S"), in order, aligned as a performance is
/// (head motion removed on the stable points, ExpressionAlignment::stable_points). Throws
/// netsketch::invalid_argument (no source, or none holding a pair) and what the readers throw
/// (naming the source and file). Allocates.
template <typename Scalar = double>
ExampleDatabase<Scalar> read_example_database(const std::vector<std::string>& sources) {
  if (sources.empty())
    detail::raise_invalid_argument("database: expected at least one source, got none", Status::invalid_parameter);
  ExampleDatabase<Scalar> db(ibug68(), {}, ExpressionAlignment::stable_points);
  for (const std::string& spec : sources)
    for (const ExamplePair<Scalar>& pair : read_database_source<Scalar>(spec))
      db.add(pair.identity, pair.label, pair.neutral, pair.expression);
  if (db.size() == 0)
    detail::raise_invalid_argument("database: no example pair in the sources given", Status::invalid_parameter);
  return db;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
