// Tests for status.hpp: every Status has its own name, the one the docs, the C interface
// (netsketch_status_string) and the tools' messages print, so a renamed or reordered value
// fails here; a value outside the enumeration is "unknown"; to_string works at compile time.
#include <netsketch/status.hpp>

#include <doctest/doctest.h>

#include <set>
#include <string>

TEST_CASE("base/status: each value's stable name, in the enumeration's order") {
  using netsketch::Status;
  // The order is the C interface's numbering (NETSKETCH_OK = 0 ... ), so it is part of the ABI.
  const char* const names[] = {"ok", "non_finite_input", "size_mismatch", "not_positive_semidefinite",
                               "not_symmetric", "degenerate_input", "not_initialized", "not_converged",
                               "invalid_parameter", "overflow", "implausible_head_motion"};
  std::set<std::string> seen;
  for (int i = 0; i < int(sizeof names / sizeof names[0]); ++i) {
    CAPTURE(i);
    CHECK(std::string(netsketch::to_string(static_cast<Status>(i))) == names[i]);
    seen.insert(netsketch::to_string(static_cast<Status>(i)));
  }
  CHECK(seen.size() == sizeof names / sizeof names[0]);  // no two alike
  CHECK(std::string(netsketch::to_string(static_cast<Status>(11))) == "unknown");
  CHECK(std::string(netsketch::to_string(static_cast<Status>(-1))) == "unknown");
  static_assert(netsketch::to_string(Status::ok)[0] == 'o', "to_string is constexpr");
}
