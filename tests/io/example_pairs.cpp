// Tests for io/example_pairs.hpp: the London set reads as 82 smiling pairs; a directory's layout
// rules (orphan expression files, unpaired neutrals, stray files, hidden files, point counts) are
// enforced and named; the --database spec parses, refuses what it should and reads back from its
// own text; read_database_source gives the London pairs and the ICT pairs.
#include <doctest/doctest.h>

#include "test_errors.hpp"

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <netsketch/io/example_pairs.hpp>
#include <netsketch/io/pts.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "temp_file.hpp"
#include "test_data.hpp"

namespace {

namespace fs = std::filesystem;
using netsketch::DatabaseSource;
using netsketch::PairDirectory;

// A directory under the system temp directory, removed with everything in it when the test ends.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              ("netsketch_test_" + netsketch_test::run_tag() + "_" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

  // Writes `content` to path()/relative, creating the directories on the way.
  void file(const std::string& relative, const std::string& content) const {
    const fs::path p = path_ / relative;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << content;
  }
  // A valid .pts face of `n` points, shifted by `offset`.
  void face(const std::string& relative, double offset = 0.0, int n = 3) const {
    Eigen::Matrix2Xd s(2, n);
    for (int j = 0; j < n; ++j) s.col(j) = Eigen::Vector2d(10.0 * j + offset, 5.0 * j);
    const fs::path p = path_ / relative;
    fs::create_directories(p.parent_path());
    netsketch::write_pts(p, s);
  }

 private:
  fs::path path_;
};

// read_pair_directory(dir) must throw a parse_error for `file` at `line` containing `fragment`.
void pairs_expect_error(const fs::path& dir, const fs::path& file, long line,
                        const std::string& fragment) {
  netsketch_test::expect_parse_error(
      file.string(), [&] { (void)netsketch::read_pair_directory(dir); }, line, fragment,
      "directory " + dir.string());
}

std::string spec_error(const std::string& spec) {
  return netsketch_test::message_of([&] { (void)netsketch::parse_database_source(spec); },
                                    netsketch::Status::invalid_parameter);
}

std::string source_error(const std::string& spec) {
  return netsketch_test::message_of([&] { (void)netsketch::read_database_source(spec); },
                                    netsketch::Status::invalid_parameter);
}

}  // namespace

TEST_CASE("io/example_pairs: the London set is 82 neutral -> smiling pairs") {
  const fs::path london = netsketch_test::require_data("london");
  const PairDirectory<> d = netsketch::read_pair_directory(london);
  CHECK(d.unpaired.empty());
  REQUIRE(d.pairs.size() == 82);
  const auto ids = netsketch_test::london_ids();
  for (std::size_t i = 0; i < d.pairs.size(); ++i) {
    const auto& p = d.pairs[i];
    CHECK(p.identity == "london/" + ids[i]);  // sorted, prefixed by the directory's name
    CHECK(p.label == "smiling");
    CHECK(p.neutral == netsketch_test::london("neutral", ids[i]));
    CHECK(p.expression == netsketch_test::london("smiling", ids[i]));
    CHECK(p.origin == (london / "neutral" / (ids[i] + ".pts")).string() + " + " +
                          (london / "smiling" / (ids[i] + ".pts")).string());
  }
  // sketch/ and photos/ hold no .pts and are not face sets; LICENSE.md and info.csv are ignored.
  // A trailing separator names the same directory.
  const auto slash = netsketch::read_pair_directory<float>(london.string() + "/");
  REQUIRE(slash.pairs.size() == 82);
  CHECK(slash.pairs[0].identity == "london/" + ids[0]);
  CHECK(slash.pairs[0].neutral == d.pairs[0].neutral.cast<float>());
}

TEST_CASE("io/example_pairs: several labels, sorted by identity then label; unpaired reported") {
  const TempDir t("pairs_sorted");
  t.face("neutral/b.pts", 1.0);
  t.face("neutral/a.pts", 2.0);
  t.face("neutral/c.pts", 3.0);  // no expression: unpaired
  t.face("smiling/b.pts", 4.0);
  t.face("smiling/a.pts", 5.0);
  t.face("angry/b.pts", 6.0);
  t.file("neutral/.DS_Store", "junk");     // hidden files are ignored
  t.file(".hidden_dir/x.txt", "junk");     // so are hidden directories
  t.file("sketch/b.tem", "1\n0 0\n0\n");   // a directory without .pts is not a face set
  t.file("README.txt", "about the faces"); // files directly in DIR are ignored
  const PairDirectory<> d = netsketch::read_pair_directory(t.path());
  const std::string prefix = t.path().filename().string() + "/";
  REQUIRE(d.pairs.size() == 3);
  CHECK(d.pairs[0].identity == prefix + "a");
  CHECK(d.pairs[0].label == "smiling");
  CHECK(d.pairs[0].neutral(0, 0) == 2.0);
  CHECK(d.pairs[0].expression(0, 0) == 5.0);
  CHECK(d.pairs[1].identity == prefix + "b");
  CHECK(d.pairs[1].label == "angry");
  CHECK(d.pairs[1].expression(0, 0) == 6.0);
  CHECK(d.pairs[2].identity == prefix + "b");
  CHECK(d.pairs[2].label == "smiling");
  CHECK(d.unpaired == std::vector<std::string>{prefix + "c"});
}

TEST_CASE("io/example_pairs: layout errors name the file") {
  SUBCASE("an expression file without a neutral file") {
    const TempDir t("pairs_orphan");
    t.face("neutral/001.pts");
    t.face("smiling/001.pts");
    t.face("smiling/007.pts");
    pairs_expect_error(t.path(), t.path() / "smiling" / "007.pts", 0,
                       "expression face of identity '007' (label 'smiling') without a neutral face: "
                       "expected " + (t.path() / "neutral" / "007.pts").string());
  }
  SUBCASE("a file that is not .pts in a face set, or a directory") {
    const TempDir t("pairs_stray");
    t.face("neutral/001.pts");
    t.face("smiling/001.pts");
    t.file("smiling/notes.txt", "hello");
    pairs_expect_error(t.path(), t.path() / "smiling" / "notes.txt", 0,
                       "expected only ID.pts files in a face set directory (hidden files are ignored), "
                       "found a file that is not .pts");
    fs::remove(t.path() / "smiling" / "notes.txt");
    t.file("smiling/001.PTS", "");
    pairs_expect_error(t.path(), t.path() / "smiling" / "001.PTS", 0, "a file that is not .pts");
    fs::remove(t.path() / "smiling" / "001.PTS");
    t.face("neutral/more/002.pts");
    pairs_expect_error(t.path(), t.path() / "neutral" / "more", 0, "found a directory");
  }
  SUBCASE("no neutral/ directory, or no directory at all") {
    const TempDir t("pairs_no_neutral");
    t.face("smiling/001.pts");
    pairs_expect_error(t.path(), t.path() / "neutral", 0,
                       "expected the directory of neutral faces (neutral/ID.pts), found none");
    const fs::path missing = t.path() / "nowhere";
    pairs_expect_error(missing, missing, 0,
                       "expected a directory of example pairs (neutral/ID.pts and <label>/ID.pts), "
                       "found nothing");
    const fs::path file = t.path() / "smiling" / "001.pts";
    pairs_expect_error(file, file, 0, "found a file");
  }
  SUBCASE("faces with different point counts") {
    const TempDir t("pairs_counts");
    t.face("neutral/001.pts", 0.0, 3);
    t.face("neutral/002.pts", 0.0, 3);
    t.face("smiling/001.pts", 0.0, 3);
    t.face("smiling/002.pts", 0.0, 4);
    pairs_expect_error(t.path(), t.path() / "smiling" / "002.pts", 0,
                       "expected 3 points like the other faces (" +
                     (t.path() / "neutral" / "001.pts").string() + "), found 4");
  }
  SUBCASE("a .pts file that does not parse: its own parse error, with its line") {
    const TempDir t("pairs_bad_pts");
    t.face("neutral/001.pts");
    t.file("smiling/001.pts", "version: 1\nn_points: 2\n{\n1 2\n3 x\n}\n");
    pairs_expect_error(t.path(), t.path() / "smiling" / "001.pts", 5,
                       "point 1: expected a number for y, found 'x'");
  }
}

TEST_CASE("io/example_pairs: --database specs parse, and read back from their own text") {
  const DatabaseSource plain = netsketch::parse_database_source("data/london");
  CHECK(plain.path == fs::path("data/london"));
  CHECK(!plain.ict_options);
  CHECK(plain.identities == 40);
  CHECK(plain.seed == 1);
  CHECK(plain.identity_scale == 1.75);
  CHECK(plain.recipe_jitter == 0.4);
  CHECK(netsketch::to_string(plain) == "data/london");

  const DatabaseSource full = netsketch::parse_database_source(
      "m/ict_lm68.txt,seed=18446744073709551615,identities=7,jitter=0.25,identity_scale=1.5");
  CHECK(full.path == fs::path("m/ict_lm68.txt"));
  CHECK(full.ict_options);
  CHECK(full.identities == 7);
  CHECK(full.seed == 18446744073709551615ULL);
  CHECK(full.recipe_jitter == 0.25);
  CHECK(full.identity_scale == 1.5);
  CHECK(netsketch::to_string(full) ==
        "m/ict_lm68.txt,identities=7,seed=18446744073709551615,identity_scale=1.5,jitter=0.25");
  CHECK(netsketch::parse_database_source(netsketch::to_string(full)) == full);
  const DatabaseSource one = netsketch::parse_database_source("a=b,seed=3");
  CHECK(one.path == fs::path("a=b"));  // PATH is everything before the first comma
  CHECK(one.seed == 3);
  CHECK(one.identities == 40);
  CHECK(netsketch::parse_database_source(netsketch::to_string(one)) == one);
  DatabaseSource odd = one;
  odd.recipe_jitter = 0.1 + 0.2;  // not a short decimal: still exact through the text
  CHECK(netsketch::parse_database_source(netsketch::to_string(odd)) == odd);
}

TEST_CASE("io/example_pairs: bad --database specs are named with what was expected") {
  CHECK(spec_error("") ==
        "database '': expected PATH (a pair directory or the ICT model) or "
        "PATH,identities=N,seed=S,identity_scale=X,jitter=X (the ICT model), got an empty spec");
  CHECK(spec_error(",seed=1").find("database ',seed=1': expected a path before the first ','") ==
        0);
  CHECK(spec_error("m.txt,") == "database 'm.txt,': expected an option key=value after ',', "
                                "found ''");
  CHECK(spec_error("m.txt,seed") ==
        "database 'm.txt,seed': expected an option key=value after ',', found 'seed'");
  CHECK(spec_error("m.txt,colour=red") ==
        "database 'm.txt,colour=red': unknown option 'colour' (expected identities, seed, "
        "identity_scale or jitter)");
  CHECK(spec_error("m.txt, seed=1").find("unknown option ' seed'") != std::string::npos);
  CHECK(spec_error("m.txt,seed=1,seed=2") == "database 'm.txt,seed=1,seed=2': option 'seed' "
                                             "given twice");
  CHECK(spec_error("m.txt,identities=0") ==
        "database 'm.txt,identities=0': identities: expected a positive integer, found '0'");
  CHECK(spec_error("m.txt,identities=2.5").find("found '2.5'") != std::string::npos);
  // Too many identities is named as such, however many digits (no allocation failure later).
  CHECK(spec_error("m.txt,identities=100001") ==
        "database 'm.txt,identities=100001': identities: expected at most 100000 "
        "(ict_max_identities), found '100001'");
  CHECK(spec_error("m.txt,identities=999999999").find("expected at most 100000") !=
        std::string::npos);
  CHECK(spec_error("m.txt,identities=999999999999").find("expected at most 100000") !=
        std::string::npos);
  CHECK(netsketch::parse_database_source("m.txt,identities=100000").identities == 100000);
  CHECK(spec_error("m.txt,identities=").find("expected a positive integer, found ''") !=
        std::string::npos);
  CHECK(spec_error("m.txt,seed=-1") ==
        "database 'm.txt,seed=-1': seed: expected an unsigned 64-bit integer, found '-1'");
  CHECK(spec_error("m.txt,seed=18446744073709551616").find("unsigned 64-bit") !=
        std::string::npos);
  CHECK(spec_error("m.txt,identity_scale=-1") ==
        "database 'm.txt,identity_scale=-1': identity_scale: expected a finite number >= 0, "
        "found '-1'");
  CHECK(spec_error("m.txt,identity_scale=inf").find("finite number >= 0") != std::string::npos);
  CHECK(spec_error("m.txt,jitter=1.5") ==
        "database 'm.txt,jitter=1.5': jitter: expected a number in [0, 1], found '1.5'");
  CHECK(spec_error("m.txt,jitter=nan").find("jitter: expected a number in [0, 1]") !=
        std::string::npos);
}

TEST_CASE("io/example_pairs: read_database_source: a pair directory or the ICT model") {
  const fs::path london = netsketch_test::require_data("london");
  const auto pairs = netsketch::read_database_source(london.string());
  REQUIRE(pairs.size() == 82);
  CHECK(pairs[0].label == "smiling");

  const fs::path ict = netsketch_test::require_data("ict/ict_lm68.txt");
  const auto generated =
      netsketch::read_database_source(ict.string() + ",identities=3,seed=7,jitter=0.2");
  netsketch::IctSettings s;
  s.recipe_jitter = 0.2;
  const auto expected =
      netsketch::generate_ict_pairs(netsketch::read_ict_model(ict), 3, 7, s);
  REQUIRE(generated.size() == 18);
  for (std::size_t i = 0; i < generated.size(); ++i) {
    CHECK(generated[i].identity == expected[i].identity);
    CHECK(generated[i].label == expected[i].label);
    CHECK(generated[i].expression == expected[i].expression);
  }
  // The model file alone: the defaults (40 identities, 6 expressions each).
  CHECK(netsketch::read_database_source<float>(ict.string()).size() == 240);

  SUBCASE("errors name the spec") {
    const std::string missing = (fs::temp_directory_path() / "netsketch_no_such_db").string();
    CHECK(source_error(missing) ==
          "database '" + missing + "': no such file or directory: " + missing);
    CHECK(source_error(london.string() + ",seed=2") ==
          "database '" + london.string() + ",seed=2': options (identities=, seed=, ...) apply to "
          "the ICT model file, but " + london.string() + " is a directory of pairs");
    const TempDir t("db_unpaired");
    t.face("neutral/001.pts");
    t.face("neutral/002.pts");
    t.face("smiling/002.pts");
    const std::string prefix = t.path().filename().string();
    CHECK(source_error(t.path().string()) ==
          "database '" + t.path().string() + "': 1 identity has a neutral face but no "
          "expression face (" + prefix + "/001): add their expression files or remove their "
          "neutral files");
    const TempDir e("db_empty");
    fs::create_directories(e.path() / "neutral");
    CHECK(source_error(e.path().string()) ==
          "database '" + e.path().string() + "': no example pairs in " + e.path().string() +
          " (expected neutral/ID.pts and <label>/ID.pts)");
    // Reader errors pass through as parse errors.
    const netsketch_test::TempFile bad("bad_model.txt", "jawOpen 1 2\n");
    CHECK_THROWS_AS(netsketch::read_database_source(bad.path().string()),
                    netsketch::parse_error);
  }
}
