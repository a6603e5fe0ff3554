/// @file
/// The VMC protocol's blendshape messages (Virtual Motion Capture's OSC protocol, which VSeeFace,
/// VNyan, Warudo and other receivers read over UDP): per frame one bundle holding
/// "/VMC/Ext/Blend/Val" (string name, float value) for every shape, then "/VMC/Ext/Blend/Apply",
/// after which the receiver applies them together.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/io/osc.hpp>
#include <netsketch/status.hpp>

#include <cstddef>
#include <string_view>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Appends the frame's bundle to `osc` (usually cleared first: one bundle, one datagram):
/// `names[i]` = `values[i]` for i < count, then Apply. Returns invalid_parameter, with nothing
/// written, for a non-finite value; else the writer's status (overflow when the buffer is too
/// small: about 32 bytes a shape, 44 more for the bundle and Apply). Never allocates, never throws.
inline Status write_vmc_blendshapes(OscWriter& osc, const std::string_view* names, const float* values,
                                    std::size_t count) noexcept {
  for (std::size_t i = 0; i < count; ++i)
    if (!netsketch::is_finite(values[i])) return Status::invalid_parameter;
  osc.begin_bundle();
  for (std::size_t i = 0; i < count; ++i) osc.message("/VMC/Ext/Blend/Val", names[i], values[i]);
  osc.message("/VMC/Ext/Blend/Apply");
  osc.end_bundle();
  return osc.status();
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
