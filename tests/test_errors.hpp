/// @file
/// Checks on the errors the offline API throws.
#pragma once

#include <netsketch/errors.hpp>

#include <doctest/doctest.h>

#include <string>

namespace netsketch_test {

/// Runs f, which must throw netsketch::invalid_argument with `expected_status`; returns the
/// message so the test can check what it names.
template <typename F>
std::string message_of(F&& f, netsketch::Status expected_status) {
  try {
    f();
  } catch (const netsketch::invalid_argument& e) {
    CHECK(e.status() == expected_status);
    return e.what();
  }
  FAIL("no netsketch::invalid_argument thrown");
  return {};
}

/// Runs read(path), which must throw netsketch::parse_error for `path` at `line`, with a message
/// "path:line: ..." containing `fragment`. `content` is the file's text, shown on failure.
template <typename Read>
void expect_parse_error(const std::string& path, Read&& read, long line, const std::string& fragment,
                        const std::string& content) {
  bool thrown = false;
  try {
    read();
  } catch (const netsketch::parse_error& e) {
    thrown = true;
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(e.file() == path);
    CHECK(e.line() == line);
    CHECK(what.find(path + ":" + std::to_string(line) + ": ") == 0);
    CHECK(what.find(fragment) != std::string::npos);
  }
  CHECK_MESSAGE(thrown, "no parse_error for:\n" << content);
}

}  // namespace netsketch_test
