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

}  // namespace netsketch_test
