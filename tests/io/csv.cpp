// Tests for io/csv.hpp: the exact text of a table (comments, header, rows), quoting of every field
// that needs it, numbers that read back exactly, the checks, and saving to a file.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <netsketch/io/csv.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "temp_file.hpp"

namespace {

namespace fs = std::filesystem;
using netsketch::CsvField;
using netsketch::CsvTable;

template <typename T>
T parsed(const std::string& s) {
  T v{};
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  REQUIRE(r.ec == std::errc());
  REQUIRE(r.ptr == s.data() + s.size());
  return v;
}

}  // namespace

TEST_CASE("io/csv: comments, header and rows, exactly") {
  CsvTable t({"identity", "k", "mse", "ok"});
  t.add_comment("database", "london");
  t.add_comment("seed", "1");
  t.add_row({"london/001", 10, 0.25, true});
  t.add_row({std::string("ict/000"), std::size_t(3), 1e-20f, false});
  t.add_row({std::string_view("x"), -7, -0.0, std::int64_t(-9000000000)});
  CHECK(t.columns() == 4);
  CHECK(t.rows() == 3);
  CHECK(t.str() ==
        "# database: london\n"
        "# seed: 1\n"
        "identity,k,mse,ok\n"
        "london/001,10,0.25,true\n"
        "ict/000,3,1e-20,false\n"
        "x,-7,-0,-9000000000\n");
  std::ostringstream out;
  t.write(out);
  CHECK(out.str() == t.str());
}

TEST_CASE("io/csv: fields that need it are quoted, quotes doubled") {
  CsvTable t({"a", "b"});
  t.add_row({"1,5", "say \"hi\""});
  t.add_row({"two\nlines", "cr\rhere"});
  t.add_row({" padded", "trailing "});
  t.add_row({"#not a comment", "#fine here"});
  t.add_row({"", "plain"});
  CHECK(t.str() ==
        "a,b\n"
        "\"1,5\",\"say \"\"hi\"\"\"\n"
        "\"two\nlines\",\"cr\rhere\"\n"
        "\" padded\",\"trailing \"\n"
        "\"#not a comment\",#fine here\n"
        ",plain\n");
  // A one-column row with an empty field would read as a blank line.
  CsvTable one({"#id"});
  one.add_row({""});
  one.add_row({"x"});
  CHECK(one.str() == "\"#id\"\n\"\"\nx\n");
}

TEST_CASE("io/csv: numbers are written in the shortest text that reads back exactly") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  std::vector<double> values = {0.1,
                                1.0 / 3.0,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::denorm_min(),
                                -1e-310,
                                123456789012345678.0};
  for (int i = 0; i < 200; ++i) values.push_back(u(rng) / 3.0);
  CsvTable t({"double", "float"});
  for (double v : values) t.add_row({v, static_cast<float>(v)});
  std::istringstream in(t.str());
  std::string line;
  std::getline(in, line);
  CHECK(line == "double,float");
  for (double v : values) {
    REQUIRE(std::getline(in, line));
    const auto comma = line.find(',');
    CHECK(parsed<double>(line.substr(0, comma)) == v);
    CHECK(parsed<float>(line.substr(comma + 1)) == static_cast<float>(v));
  }
  CHECK(CsvField(0.1).text() == "0.1");  // shortest, not %.17g's 0.10000000000000001
  CHECK(CsvField(std::numeric_limits<double>::quiet_NaN()).text() == "nan");
  CHECK(CsvField(-std::numeric_limits<double>::infinity()).text() == "-inf");
  CHECK(CsvField(std::uint64_t(18446744073709551615ULL)).text() == "18446744073709551615");
}

TEST_CASE("io/csv: checks: columns, row widths, comment lines") {
  CHECK(netsketch_test::message_of([] { CsvTable t(std::vector<std::string>{}); },
                                  netsketch::Status::size_mismatch) ==
        "columns: expected at least one column, got none");
  CsvTable t({"a", "b", "c"});
  t.add_row({1, 2, 3});
  CHECK(netsketch_test::message_of([&] { t.add_row({1, 2}); },
                                  netsketch::Status::size_mismatch) ==
        "row 1: expected 3 fields (the header's), got 2");
  CHECK(t.rows() == 1);  // the refused row is not kept
  const auto comment = [&](const std::string& k, const std::string& v) {
    return netsketch_test::message_of([&] { t.add_comment(k, v); },
                                      netsketch::Status::invalid_parameter);
  };
  CHECK(comment("", "x") == "comment '': expected a non-empty key");
  CHECK(comment("a:b", "x") == "comment 'a:b': the key must not contain ':'");
  CHECK(comment("k", "two\nlines") ==
        "comment 'k': the key and value must be one line (no line break)");
  CHECK(comment("k\r", "x").find("must be one line") != std::string::npos);
  t.add_comment("note", "a value: with a colon, and commas");
  CHECK(t.str() == "# note: a value: with a colon, and commas\na,b,c\n1,2,3\n");
}

TEST_CASE("io/csv: save writes the file, and names it when it cannot") {
  CsvTable t({"x"});
  t.add_row({1.5});
  const netsketch_test::TempFile f("table.csv");
  t.save(f.path());
  std::ifstream in(f.path(), std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  CHECK(s.str() == "x\n1.5\n");
  const fs::path bad("/nonexistent_dir_netsketch/table.csv");
  CHECK_THROWS_WITH_AS(t.save(bad), (bad.string() + ": cannot open the file for writing").c_str(),
                       std::runtime_error);
  // A full disk: the small table only reaches the device at the close, which is checked.
  if (fs::exists("/dev/full"))
    CHECK_THROWS_WITH_AS(t.save("/dev/full"), "/dev/full: writing failed", std::runtime_error);
}
