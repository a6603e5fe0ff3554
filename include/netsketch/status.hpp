/// @file
/// Status: what every noexcept call returns instead of throwing.
#pragma once

#include <netsketch/config.hpp>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Outcome of a call that does not throw. Per-frame calls leave their outputs untouched unless the
/// status is `ok`.
enum class Status {
  ok = 0,
  non_finite_input,   ///< a NaN or an infinity in the input
  size_mismatch,      ///< an argument's size differs from the one the object was set up for
  not_positive_semidefinite,  ///< a Hessian with a clearly negative curvature direction
  not_symmetric,      ///< a Hessian that differs from its transpose beyond rounding
  degenerate_input,   ///< coincident or collinear points, a zero scale, an empty shape
  not_initialized,    ///< a per-frame call before the offline set-up succeeded
  not_converged,      ///< the iteration limit was reached (a safeguard; the methods are finite)
  invalid_parameter,  ///< a setting outside its domain (negative tolerance, K = 0, ...)
  overflow,           ///< finite input too large: an intermediate overflowed (rescale it)
  implausible_head_motion,  ///< a frame's head moved or scaled beyond TransferSettings::head_motion
};

/// A short, stable, human-readable name ("size_mismatch"). Never allocates.
constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::ok: return "ok";
    case Status::non_finite_input: return "non_finite_input";
    case Status::size_mismatch: return "size_mismatch";
    case Status::not_positive_semidefinite: return "not_positive_semidefinite";
    case Status::not_symmetric: return "not_symmetric";
    case Status::degenerate_input: return "degenerate_input";
    case Status::not_initialized: return "not_initialized";
    case Status::not_converged: return "not_converged";
    case Status::invalid_parameter: return "invalid_parameter";
    case Status::overflow: return "overflow";
    case Status::implausible_head_motion: return "implausible_head_motion";
  }
  return "unknown";
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
