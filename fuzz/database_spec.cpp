// libFuzzer target for the --database spec parser (parse_database_source: text only; the part
// of read_database_source that touches the file system is not fuzzed). Only
// netsketch::invalid_argument is an expected outcome.
// On success: PATH is non-empty and holds no comma, every value is in its domain, and the spec
// written by to_string parses back to the same source.
#include <cmath>
#include <netsketch/io/example_pairs.hpp>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string spec = netsketch_fuzz::text(data, size);
  netsketch::DatabaseSource source;
  try {
    source = netsketch::parse_database_source(spec);
  } catch (const netsketch::invalid_argument&) {
    return 0;
  }
  const std::string path = source.path.string();
  NETSKETCH_FUZZ_CHECK(!path.empty());
  NETSKETCH_FUZZ_CHECK(path.find(',') == std::string::npos);
  NETSKETCH_FUZZ_CHECK(spec.compare(0, path.size(), path) == 0);
  NETSKETCH_FUZZ_CHECK(source.ict_options == (spec.size() > path.size()));
  NETSKETCH_FUZZ_CHECK(source.identities >= 1);
  NETSKETCH_FUZZ_CHECK(std::isfinite(source.identity_scale) && source.identity_scale >= 0.0);
  NETSKETCH_FUZZ_CHECK(source.recipe_jitter >= 0.0 && source.recipe_jitter <= 1.0);

  const std::string written = netsketch::to_string(source);
  const netsketch::DatabaseSource back = netsketch::parse_database_source(written);
  NETSKETCH_FUZZ_CHECK(back == source);
  NETSKETCH_FUZZ_CHECK(netsketch::to_string(back) == written);
  return 0;
}
