// libFuzzer target for read_pts. Only netsketch::parse_error is an expected outcome; any other
// exception, a sanitizer report or a failed invariant crashes and is reported.
// On success: the landmark count is the header's n_points (read here independently), every
// coordinate is finite, write_pts then read_pts gives the same bits, and the fixed-size reader
// agrees with the dynamic one.
#include <Eigen/Core>
#include <cstring>
#include <netsketch/io/pts.hpp>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"

namespace {

// The n_points of a text the reader accepted: the second line is `n_points: N`.
long declared_count(const std::string& text) {
  std::istringstream in(text);
  std::string line, key;
  std::getline(in, line);
  std::getline(in, line);
  std::istringstream fields(line);
  long n = -1;
  fields >> key >> n;
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = netsketch_fuzz::text(data, size);
  Eigen::Matrix2Xd shape;
  try {
    std::istringstream in(text);
    shape = netsketch::read_pts(in, "fuzz.pts");
  } catch (const netsketch::parse_error&) {
    return 0;
  }
  NETSKETCH_FUZZ_CHECK(shape.cols() > 0);
  NETSKETCH_FUZZ_CHECK(shape.cols() == declared_count(text));
  NETSKETCH_FUZZ_CHECK(netsketch::all_finite(shape));

  std::stringstream written;
  netsketch::write_pts(written, shape);
  const Eigen::Matrix2Xd back = netsketch::read_pts(written, "rewritten.pts");
  NETSKETCH_FUZZ_CHECK(back.cols() == shape.cols());
  NETSKETCH_FUZZ_CHECK(std::memcmp(back.data(), shape.data(),
                                   sizeof(double) * std::size_t(shape.size())) == 0);

  bool fixed_ok = true;
  try {
    std::istringstream in(text);
    const netsketch::Shape<double, 68> fixed = netsketch::read_pts<double, 68>(in, "fuzz.pts");
    NETSKETCH_FUZZ_CHECK(fixed == shape);
  } catch (const netsketch::parse_error&) {
    fixed_ok = false;
  }
  NETSKETCH_FUZZ_CHECK(fixed_ok == (shape.cols() == 68));
  return 0;
}
