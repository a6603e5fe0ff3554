// Tests for io/svg.hpp's writer: a document saves as its text, and a failed write (a full disk,
// here /dev/full) is an error naming the file, not a silently empty or truncated file.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <netsketch/io/svg.hpp>
#include <sstream>
#include <stdexcept>

#include "temp_file.hpp"

namespace fs = std::filesystem;

TEST_CASE("io/svg: save writes str(), and a write that fails at the close throws") {
  netsketch::SvgDocument svg(20, 10);
  svg.rect(1, 2, 3, 4);
  svg.text(5, 6, "a < b");
  const netsketch_test::TempFile f("doc.svg");
  svg.save(f.path());
  std::ifstream in(f.path(), std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  CHECK(s.str() == svg.str());
  CHECK(s.str().find("a &lt; b") != std::string::npos);
  // A small document is still in the stream's buffer after `out << str()`: only the close
  // writes it, and only a check after the close sees the full disk.
  if (!fs::exists("/dev/full")) return;
  CHECK_THROWS_WITH_AS(svg.save("/dev/full"), "/dev/full: write failed", std::runtime_error);
  const fs::path bad("/nonexistent_dir_netsketch/doc.svg");
  CHECK_THROWS_WITH_AS(svg.save(bad), (bad.string() + ": cannot open for writing").c_str(),
                       std::runtime_error);
}
