/// @file
/// The exception type of the offline (set-up) API and the one place that throws it.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/status.hpp>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Thrown by offline calls for bad arguments. The message names the argument, what was expected
/// and what was given ("source: expected 68 landmarks, got 67").
class invalid_argument : public std::invalid_argument {
 public:
  invalid_argument(const std::string& what, Status status)
      : std::invalid_argument(what), status_(status) {}
  /// The Status the matching noexcept validator returns for the same input.
  Status status() const noexcept { return status_; }

 private:
  Status status_;
};

/// Thrown by file readers: the message names the file and line.
class parse_error : public std::runtime_error {
 public:
  parse_error(const std::string& file, long line, const std::string& what)
      : std::runtime_error(file + ":" + std::to_string(line) + ": " + what),
        file_(file), line_(line) {}
  const std::string& file() const noexcept { return file_; }
  long line() const noexcept { return line_; }

 private:
  std::string file_;
  long line_;
};

namespace detail {

/// Without exceptions a set-up error cannot be thrown: its message goes to stderr
/// ("netsketch: <what>") and the process aborts, so what went wrong is not lost. Only the
/// throwing set-up calls get here; the per-frame calls return a Status.
[[noreturn]] NETSKETCH_COLD inline void abort_with_message(const std::string& what) noexcept {
  std::fputs("netsketch: ", stderr);
  std::fputs(what.c_str(), stderr);
  std::fputc('\n', stderr);
  std::fflush(stderr);
  std::abort();
}

/// Out of line and cold: keeps string building away from the code that calls it.
[[noreturn]] NETSKETCH_COLD inline void raise_invalid_argument(const std::string& what,
                                                               Status status) {
#if NETSKETCH_HAS_EXCEPTIONS
  throw netsketch::invalid_argument(what, status);
#else
  (void)status;
  abort_with_message(what);
#endif
}

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
