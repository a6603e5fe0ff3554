// libFuzzer target for read_tem. Only netsketch::parse_error is an expected outcome.
// On success: the point count is the first line's, points are finite, every line has points and
// every index is in range (validate_template agrees), and write_tem then read_tem gives the same
// bits and lines; writing that again gives the same text.
#include <cstring>
#include <netsketch/core/shape.hpp>
#include <netsketch/io/tem.hpp>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = netsketch_fuzz::text(data, size);
  netsketch::Template<> t;
  try {
    std::istringstream in(text);
    t = netsketch::read_tem(in, "fuzz.tem");
  } catch (const netsketch::parse_error&) {
    return 0;
  }
  {
    std::istringstream in(text);
    long declared = -1;
    in >> declared;
    NETSKETCH_FUZZ_CHECK(t.points.cols() == declared);
  }
  NETSKETCH_FUZZ_CHECK(netsketch::all_finite(t.points));
  for (const auto& line : t.lines) {
    NETSKETCH_FUZZ_CHECK(!line.indices.empty());
    for (int i : line.indices) NETSKETCH_FUZZ_CHECK(i >= 0 && i < t.points.cols());
  }
  NETSKETCH_FUZZ_CHECK(netsketch::validate_template(t) == netsketch::Status::ok);

  std::stringstream written;
  netsketch::write_tem(written, t);
  const std::string first = written.str();
  const netsketch::Template<> back = netsketch::read_tem(written, "rewritten.tem");
  NETSKETCH_FUZZ_CHECK(back.points.cols() == t.points.cols());
  NETSKETCH_FUZZ_CHECK(std::memcmp(back.points.data(), t.points.data(),
                                   sizeof(double) * std::size_t(t.points.size())) == 0);
  NETSKETCH_FUZZ_CHECK(back.lines == t.lines);
  std::ostringstream again;
  netsketch::write_tem(again, back);
  NETSKETCH_FUZZ_CHECK(again.str() == first);
  return 0;
}
