/// @file
/// One checker, two faces: the reporters that let a noexcept validator and a throwing check share
/// the same code without the validator ever building a message.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {
namespace detail {

// A checker is written once as `template <class Report> Status check_x(..., Report report)`; at
// every failure it calls `report(status, [&] { return message; })` and then returns the status.
// The message is a lambda so that the noexcept path, which passes IgnoreIssue, never runs the
// string building (and so never allocates), while the throwing path gets the full text. Writing
// the checks twice would let the Status and the message drift apart.

/// Reporter of the noexcept validators: drops the message unbuilt.
struct IgnoreIssue {
  template <typename MakeMessage>
  void operator()(Status /*status*/, MakeMessage&& /*make_message*/) const noexcept {}
};

/// Reporter of the throwing checks: builds the message and throws netsketch::invalid_argument.
struct RaiseIssue {
  template <typename MakeMessage>
  [[noreturn]] void operator()(Status status, MakeMessage&& make_message) const {
    raise_invalid_argument(std::string(make_message()), status);
  }
};

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
