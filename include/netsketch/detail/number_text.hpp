/// @file
/// Numbers as text, the shortest that reads back exactly and locale-free: for messages anywhere
/// in the library and for the writers (detail/text_io.hpp, io's reader, builds on it).
#pragma once

#include <charconv>
#include <netsketch/config.hpp>
#include <string>
#include <system_error>

namespace netsketch {
inline namespace NETSKETCH_ABI {
namespace detail {

/// Appends the shortest text that reads back as exactly `value` (std::to_chars), locale-free.
template <typename T>
void append_number(std::string& out, T value) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), value);
  out.append(buf, r.ptr);
}

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
