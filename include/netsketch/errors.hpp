/// @file
/// The exception types of the offline (set-up) API, the one place that throws them, and the
/// set-up error handler an engine installs to see every set-up error first.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/status.hpp>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>

// Outside the ABI namespace on purpose: units built with and without exceptions share one
// handler (nothing here differs between the two builds), so an engine installs it once.
namespace netsketch {

/// The three kinds of set-up error, as the handler sees them.
enum class SetupErrorKind : int {
  invalid_argument = 0,  ///< netsketch::invalid_argument: a bad argument (its Status is `status`)
  parse_error = 1,       ///< netsketch::parse_error: a file that cannot be read or parsed
  io_error = 2,          ///< std::runtime_error: a file that cannot be written
};

/// One set-up error: what the exception it becomes would carry.
struct SetupError {
  SetupErrorKind kind;
  /// invalid_argument: the netsketch::Status value (as int) its noexcept validator returns for
  /// the same input; -1 for the file errors.
  int status;
  /// The exception's what(): the argument or the file and line, what was expected, what was
  /// given ("face.pts:2: n_points: expected 68 (the layout's landmark count), found 60").
  const char* message;
};

/// Called with every set-up error before it is thrown, or, in a build without exceptions,
/// before the message goes to stderr and the process aborts: the engine's log, crash reporter or
/// dialog gets the error in its own words. It runs on the thread that hit the error, must not
/// throw, and may end the process itself (std::_Exit with the engine's own code, say). Per-frame
/// calls never get here: they return a Status, and so do the C interface's set-up calls, whose
/// errors do not reach it either (error_hook::Quiet). One handler per linked image: a shared
/// library with hidden symbols (libnetsketch_c.so) has its own.
using SetupErrorHandler = void (*)(const SetupError& error, void* user);

// Not `detail`: a second netsketch::detail beside the ABI namespace's would make every
// qualified netsketch::detail:: name ambiguous.
namespace error_hook {
struct SetupErrorHook {
  std::mutex mutex;
  SetupErrorHandler handler = nullptr;
  void* user = nullptr;
};
inline SetupErrorHook& setup_error_hook() noexcept {
  static SetupErrorHook hook;
  return hook;
}
// Calls that catch every set-up error and return it as a Status and a message (the C
// interface's) keep it from the handler on their thread while they run: the handler must not end
// a process whose caller was going to get a status.
inline int& quiet_depth() noexcept {
  thread_local int depth = 0;
  return depth;
}
/// While one lives, this thread's set-up errors skip the handler (they are thrown as always).
struct Quiet {
  Quiet() noexcept { ++quiet_depth(); }
  ~Quiet() { --quiet_depth(); }
  Quiet(const Quiet&) = delete;
  Quiet& operator=(const Quiet&) = delete;
};
}  // namespace error_hook

/// Installs `handler` (with `user`, passed back on each call) for the whole process and returns
/// the one it replaces; nullptr removes it. Safe to call from any thread.
inline SetupErrorHandler set_setup_error_handler(SetupErrorHandler handler, void* user = nullptr) noexcept {
  error_hook::SetupErrorHook& hook = error_hook::setup_error_hook();
  const std::lock_guard<std::mutex> lock(hook.mutex);
  const SetupErrorHandler previous = hook.handler;
  hook.handler = handler;
  hook.user = user;
  return previous;
}

namespace error_hook {
/// Hands a set-up error to the installed handler, if any (the raise functions call it first).
NETSKETCH_COLD inline void report(SetupErrorKind kind, int status, const std::string& message) noexcept {
  if (quiet_depth() > 0) return;
  SetupErrorHandler handler = nullptr;
  void* user = nullptr;
  {
    SetupErrorHook& hook = setup_error_hook();
    const std::lock_guard<std::mutex> lock(hook.mutex);
    handler = hook.handler;
    user = hook.user;
  }
  if (handler != nullptr) handler(SetupError{kind, status, message.c_str()}, user);
}
}  // namespace error_hook

}  // namespace netsketch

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
  ::netsketch::error_hook::report(SetupErrorKind::invalid_argument, static_cast<int>(status), what);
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
