// Tests for errors.hpp: the set-up error handler sees every set-up error once, before it is
// thrown, with the exception's own kind, Status and message (the three raise points: a bad
// argument, a file that does not parse, a file that cannot be written), gets its user pointer
// back, and is replaced or removed by set_setup_error_handler. The build without exceptions,
// where the handler is the engine's last word before the abort, is
// tests/engine_builds/no_exceptions.cpp ("hook").
#include "test_errors.hpp"

#include <netsketch/errors.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/svg.hpp>
#include <netsketch/pipeline/source_alignment.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Seen {
  std::vector<netsketch::SetupErrorKind> kinds;
  std::vector<int> statuses;
  std::vector<std::string> messages;
};

void record(const netsketch::SetupError& error, void* user) {
  Seen& seen = *static_cast<Seen*>(user);
  seen.kinds.push_back(error.kind);
  seen.statuses.push_back(error.status);
  seen.messages.push_back(error.message);
}

// Installs `record` for one test and restores what was there.
struct Installed {
  Seen seen;
  netsketch::SetupErrorHandler previous;
  Installed() : previous(netsketch::set_setup_error_handler(record, &seen)) {}
  ~Installed() { netsketch::set_setup_error_handler(previous); }
};

}  // namespace

TEST_CASE("base/errors: a bad argument reaches the handler with its Status and message, then throws") {
  Installed hook;
  const netsketch::Shape<double> three = netsketch::Shape<double>::Zero(2, 3);
  std::string what;
  netsketch::Status status = netsketch::Status::ok;
  try {
    const netsketch::SourceAlignment<double> alignment(three);
    (void)alignment;
  } catch (const netsketch::invalid_argument& e) {
    what = e.what();
    status = e.status();
  }
  REQUIRE(!what.empty());
  REQUIRE(hook.seen.messages.size() == 1);
  CHECK(hook.seen.kinds[0] == netsketch::SetupErrorKind::invalid_argument);
  CHECK(hook.seen.statuses[0] == static_cast<int>(status));
  CHECK(hook.seen.messages[0] == what);
}

TEST_CASE("base/errors: a file that does not parse reaches it as parse_error, with file and line") {
  Installed hook;
  std::istringstream in("version: 1\nn_points: 68\n{\n1 2\n");
  std::string what;
  try {
    (void)netsketch::read_pts(in, "face.pts");
  } catch (const netsketch::parse_error& e) {
    what = e.what();
  }
  REQUIRE(what.rfind("face.pts:5: ", 0) == 0);
  REQUIRE(hook.seen.messages.size() == 1);
  CHECK(hook.seen.kinds[0] == netsketch::SetupErrorKind::parse_error);
  CHECK(hook.seen.statuses[0] == -1);
  CHECK(hook.seen.messages[0] == what);
}

TEST_CASE("base/errors: a file that cannot be written reaches it as io_error") {
  Installed hook;
  const netsketch::SvgDocument svg(10, 10);
  const std::filesystem::path directory = std::filesystem::temp_directory_path();  // not a file
  std::string what;
  try {
    svg.save(directory);
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  REQUIRE(!what.empty());
  REQUIRE(hook.seen.messages.size() == 1);
  CHECK(hook.seen.kinds[0] == netsketch::SetupErrorKind::io_error);
  CHECK(hook.seen.messages[0] == what);
}

namespace {
void raise_one() {
  netsketch::detail::raise_invalid_argument("x: expected 1, got 2", netsketch::Status::invalid_parameter);
}
}  // namespace

TEST_CASE("base/errors: set_setup_error_handler returns the handler it replaces; nullptr removes it") {
  Installed first;  // restores what was there, whatever fails below
  Seen second;
  CHECK((netsketch::set_setup_error_handler(record, &second) == record));
  CHECK_THROWS_AS(raise_one(), netsketch::invalid_argument);
  CHECK(first.seen.messages.empty());  // the user pointer is the newest one's
  REQUIRE(second.messages.size() == 1);
  CHECK(second.messages[0] == "x: expected 1, got 2");
  CHECK(second.statuses[0] == static_cast<int>(netsketch::Status::invalid_parameter));
  CHECK((netsketch::set_setup_error_handler(nullptr) == record));
  CHECK_THROWS_AS(raise_one(), netsketch::invalid_argument);
  CHECK(second.messages.size() == 1);  // removed: not called again
}

TEST_CASE("base/errors: under error_hook::Quiet (the C interface's set-up calls) the handler is not called") {
  Installed hook;
  {
    const netsketch::error_hook::Quiet quiet;
    {
      const netsketch::error_hook::Quiet nested;
      CHECK_THROWS_AS(raise_one(), netsketch::invalid_argument);
    }
    CHECK_THROWS_AS(raise_one(), netsketch::invalid_argument);  // still quiet: the outer one lives
    CHECK(hook.seen.messages.empty());
  }
  CHECK_THROWS_AS(raise_one(), netsketch::invalid_argument);
  CHECK(hook.seen.messages.size() == 1);  // heard again once the last Quiet is gone
}
