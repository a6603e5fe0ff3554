/// @file
/// The tools' stop request: a first SIGINT or SIGTERM sets `stop_requested()` (the tool ends its
/// loop and completes every file); the handler resets itself (SA_RESETHAND), so a second one
/// ends the tool at once, as the user asked twice.
#pragma once

#include <signal.h>

#include <atomic>

namespace tools {

inline std::atomic<bool>& stop_flag() noexcept {
  static std::atomic<bool> flag{false};
  return flag;
}
extern "C" inline void on_stop_signal(int) { stop_flag() = true; }

inline bool stop_requested() noexcept { return stop_flag(); }

/// Installs the handler for SIGINT and SIGTERM.
inline void install_stop_signals() noexcept {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace tools
