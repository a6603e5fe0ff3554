/// @file
/// Line reading, tokenising and locale-independent number conversion shared by the io readers.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <istream>
#include <limits>
#include <netsketch/config.hpp>
#include <netsketch/errors.hpp>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace netsketch::detail {

/// Reads lines and counts them (1-based), so that every error can say where it is. A trailing
/// '\r' is dropped: files written on Windows read the same.
class LineReader {
 public:
  explicit LineReader(std::istream& in) : in_(in) {}
  /// The next line into `line`; false at end of input.
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++line_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  /// Number of the line last read (0 before the first).
  long line() const noexcept { return line_; }

 private:
  std::istream& in_;
  long line_ = 0;
};

inline bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r' || c == '\n';
}

/// Splits `line` at whitespace into views of it; `tokens` is cleared first and reused, so a
/// reader allocates only while the longest line grows it.
inline void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// Parses the whole token as a T (integer or floating point) with std::from_chars: no locale (a
/// German locale's decimal comma must not change what a file means), no leading '+', no trailing
/// characters. NaN and infinities parse; the caller rejects them with a clearer message.
template <typename T>
bool parse_number(std::string_view token, T& value) noexcept {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  std::from_chars_result r{};
  if constexpr (std::is_floating_point_v<T>)
    r = std::from_chars(first, last, value, std::chars_format::general);
  else
    r = std::from_chars(first, last, value);
  return r.ec == std::errc() && r.ptr == last;
}

/// A token as shown in a message: quoted, and cut at 40 characters so that a binary file does not
/// flood the terminal.
inline std::string shown(std::string_view token) {
  constexpr std::size_t max_len = 40;
  if (token.size() > max_len) return "'" + std::string(token.substr(0, max_len)) + "...'";
  return "'" + std::string(token) + "'";
}

/// Appends the shortest text that reads back as exactly `value` (std::to_chars), locale-free.
template <typename T>
void append_number(std::string& out, T value) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), value);
  out.append(buf, r.ptr);
}

/// Out of line and cold, like raise_invalid_argument.
[[noreturn]] NETSKETCH_COLD inline void raise_parse_error(const std::string& file, long line,
                                                          const std::string& what) {
#if NETSKETCH_HAS_EXCEPTIONS
  throw netsketch::parse_error(file, line, what);
#else
  (void)file;
  (void)line;
  (void)what;
  std::abort();
#endif
}

/// Writers' failures (a file that cannot be created, a full disk) are not parse errors: they throw
/// std::runtime_error, which parse_error also derives from.
[[noreturn]] NETSKETCH_COLD inline void raise_io_error(const std::string& what) {
#if NETSKETCH_HAS_EXCEPTIONS
  throw std::runtime_error(what);
#else
  (void)what;
  std::abort();
#endif
}

}  // namespace netsketch::detail
