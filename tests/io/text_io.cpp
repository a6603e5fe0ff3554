// Tests for detail/text_io.hpp, the line reader and limits the io readers share: end of input
// and a failed read are told apart, lines are numbered and capped at max_line_length without
// being read whole, a directory is not opened as a file, the whole-file reader is bounded; and
// the track reader (io/track.hpp, which builds on the line reader) inherits all of it.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <istream>
#include <limits>
#include <netsketch/detail/text_io.hpp>
#include <netsketch/io/track.hpp>
#include <sstream>
#include <string>

#include "failing_stream.hpp"
#include "temp_file.hpp"

namespace {

namespace fs = std::filesystem;
using netsketch::detail::LineReader;

// Every line of `in`, joined by '|', and how many LineReader counted.
std::string all_lines(std::istream& in, long& count) {
  LineReader reader(in, "mem");
  std::string line, joined;
  while (reader.next(line)) joined += line + "|";
  count = reader.line();
  return joined;
}

std::string all_lines(const std::string& text) {
  std::istringstream in(text);
  long count = 0;
  return all_lines(in, count);
}

// The first line of a text `length` bytes long (then a second line), read back.
std::size_t first_line_length(std::size_t length) {
  std::istringstream in(std::string(length, 'a') + "\nb\n");
  LineReader reader(in, "mem");
  std::string line;
  REQUIRE(reader.next(line));
  CHECK(line.find_first_not_of('a') == std::string::npos);
  std::string second;
  REQUIRE(reader.next(second));
  CHECK(second == "b");
  CHECK(reader.line() == 2);
  return line.size();
}

}  // namespace

TEST_CASE("io/text_io: LineReader reads every line, numbered, CR dropped, at any length") {
  CHECK(all_lines("") == "");
  CHECK(all_lines("\n") == "|");
  CHECK(all_lines("a\nb") == "a|b|");  // the last line needs no line end
  CHECK(all_lines("a\r\n\r\nb\r\n") == "a||b|");
  CHECK(all_lines("a\n\n\n") == "a|||");
  std::istringstream in("x\ny\n");
  long count = 0;
  CHECK(all_lines(in, count) == "x|y|");
  CHECK(count == 2);
  // Around the 4 KiB chunks it reads in, and at the cap itself.
  for (const std::size_t n : {std::size_t(4094), std::size_t(4095), std::size_t(4096),
                              std::size_t(4097), std::size_t(8190), std::size_t(8191),
                              netsketch::max_line_length}) {
    CAPTURE(n);
    CHECK(first_line_length(n) == n);
  }
  // End of input stays end of input.
  std::istringstream once("a");
  LineReader reader(once, "mem");
  std::string line;
  CHECK(reader.next(line));
  CHECK(!reader.next(line));
  CHECK(!reader.next(line));
  CHECK(line.empty());
}

TEST_CASE("io/text_io: LineReader: a failed read is a parse_error, never the end of the file") {
  netsketch_test::FailingBuf buf("first\nsecond\nthird, cut");
  std::istream in(&buf);
  LineReader reader(in, "disk/track.txt");
  std::string line;
  CHECK(reader.next(line));
  CHECK(reader.next(line));
  CHECK_THROWS_WITH_AS(reader.next(line),
                       "disk/track.txt:3: read failed after line 2 (an I/O error)",
                       netsketch::parse_error);
  // A stream that failed before the reader saw it.
  std::istringstream failed("1 2\n");
  failed.setstate(std::ios::failbit);
  LineReader late(failed, "late.pts");
  CHECK_THROWS_WITH_AS(late.next(line),
                       "late.pts:1: read failed after line 0 (the stream was already in a failed "
                       "state)",
                       netsketch::parse_error);
}

TEST_CASE("io/text_io: LineReader refuses a line over max_line_length without reading it whole") {
  std::istringstream in("ok\n" + std::string(netsketch::max_line_length + 1, 'x') + "\n");
  LineReader reader(in, "big.txt");
  std::string line;
  CHECK(reader.next(line));
  CHECK_THROWS_WITH_AS(reader.next(line),
                       doctest::Contains("big.txt:2: expected a line of at most 1048576 bytes "
                                         "(netsketch::max_line_length), found a longer one"),
                       netsketch::parse_error);
  // An endless line (like /dev/zero) stops at the cap, not when memory runs out.
  netsketch_test::EndlessBuf endless("", '\0', std::size_t(1) << 26);
  std::istream zero(&endless);
  LineReader z(zero, "/dev/zero");
  CHECK_THROWS_AS(z.next(line), netsketch::parse_error);
  CHECK(endless.served() < netsketch::max_line_length + 2 * 65536);
}

TEST_CASE("io/text_io: the track reader reports read errors and over-long lines") {
  // Two complete frames, then the device fails: not a track of two frames.
  std::string text;
  for (int frame = 0; frame < 2; ++frame) {
    text += std::to_string(frame);
    for (int k = 0; k < 136; ++k) text += " 1";
    text += "\n";
  }
  netsketch_test::FailingBuf buf(text);
  std::istream in(&buf);
  netsketch_test::expect_parse_error(
      "disk/track.txt", [&] { (void)netsketch::read_track(in, "disk/track.txt"); }, 3,
      "read failed after line 2 (an I/O error)", "two frames, then a read error");
  std::istringstream big(text + std::string(netsketch::max_line_length + 1, '7') + "\n");
  netsketch_test::expect_parse_error(
      "big.txt", [&] { (void)netsketch::read_track(big, "big.txt"); }, 3,
      "expected a line of at most 1048576 bytes", "a 1 MiB line");
}

TEST_CASE("io/text_io: open_for_reading names a directory, a missing file, and opens a file") {
  const fs::path dir = fs::temp_directory_path() / ("netsketch_test_" + netsketch_test::run_tag() +
                                                    "_dir");
  fs::create_directories(dir);
  CHECK_THROWS_WITH_AS(netsketch::detail::open_for_reading(dir),
                       (dir.string() + ":0: is a directory, expected a file").c_str(),
                       netsketch::parse_error);
  fs::remove(dir);
  CHECK_THROWS_WITH_AS(netsketch::detail::open_for_reading(dir),
                       (dir.string() + ":0: cannot open the file for reading").c_str(),
                       netsketch::parse_error);
  const netsketch_test::TempFile f("open.txt", "hello\n");
  std::ifstream in = netsketch::detail::open_for_reading(f.path(), std::ios::binary);
  std::string word;
  CHECK(std::getline(in, word));
  CHECK(word == "hello");
}

TEST_CASE("io/text_io: read_all reads a whole stream, bounded, and reports a failed read") {
  std::istringstream in("a\nb");
  CHECK(netsketch::detail::read_all(in, "x.svg", 3, "the limit") == "a\nb");
  std::istringstream over("a\nbc");
  CHECK_THROWS_WITH_AS(netsketch::detail::read_all(over, "x.svg", 3, "the limit"),
                       "x.svg:2: expected a file of at most 3 bytes (the limit), found a larger "
                       "one (stopped after 4 bytes)",
                       netsketch::parse_error);
  netsketch_test::FailingBuf buf("<svg/>");
  std::istream failing(&buf);
  CHECK_THROWS_WITH_AS(netsketch::detail::read_all(failing, "x.svg", 100, "the limit"),
                       doctest::Contains("x.svg:1: read failed after byte"),
                       netsketch::parse_error);
  // An endless input stops at the limit.
  netsketch_test::EndlessBuf endless("", 'x', std::size_t(1) << 26);
  std::istream zero(&endless);
  CHECK_THROWS_AS(netsketch::detail::read_all(zero, "z.svg", 1 << 20, "the limit"),
                  netsketch::parse_error);
  CHECK(endless.served() < (std::size_t(1) << 21));
}

TEST_CASE("io/text_io: the coordinate limit: |v| <= max_coordinate, NaN and infinities outside") {
  using netsketch::detail::within_coordinate_limit;
  CHECK(netsketch::max_coordinate == 1e6);
  CHECK(within_coordinate_limit(0.0));
  CHECK(within_coordinate_limit(1e6));
  CHECK(within_coordinate_limit(-1e6f));
  CHECK(!within_coordinate_limit(std::nextafter(1e6, 2e6)));
  CHECK(!within_coordinate_limit(-1e308));
  CHECK(!within_coordinate_limit(std::numeric_limits<double>::infinity()));
  CHECK(!within_coordinate_limit(std::nan("")));
  CHECK(netsketch::detail::coordinate_limit_text() ==
        "outside [-1e+06, 1e+06] px (netsketch::max_coordinate)");
}
