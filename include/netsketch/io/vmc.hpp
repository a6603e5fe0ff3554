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

/// The bytes write_vmc_blendshapes takes for these names: the bundle's 16, each Val message's
/// 4 (its size) + 20 (the address) + 4 (",sf") + the name padded + 4 (the value), and Apply's 32.
inline std::size_t vmc_blendshapes_size(const std::string_view* names, std::size_t count) noexcept {
  const auto padded = [](std::size_t n) { return (n / 4 + 1) * 4; };
  std::size_t size = 16 + 4 + padded(std::string_view("/VMC/Ext/Blend/Apply").size()) + 4;
  for (std::size_t i = 0; i < count; ++i)
    size += 4 + padded(std::string_view("/VMC/Ext/Blend/Val").size()) + 4 + padded(names[i].size()) + 4;
  return size;
}

/// Appends the frame's bundle to `osc` (usually cleared first: one bundle, one datagram):
/// `names[i]` = `values[i]` for i < count, then Apply. VMC receivers take blendshape values in
/// 0..1: send the ARKit names (face_parameter_names from first_arkit_parameter), not the Live2D
/// angles in degrees. Returns, with nothing written: invalid_parameter for a non-finite value,
/// overflow when the bundle does not fit (vmc_blendshapes_size), the writer's status when it has
/// already failed. Never allocates, never throws.
inline Status write_vmc_blendshapes(OscWriter& osc, const std::string_view* names, const float* values,
                                    std::size_t count) noexcept {
  if (osc.status() != Status::ok) return osc.status();
  for (std::size_t i = 0; i < count; ++i)
    if (!netsketch::is_finite(values[i])) return Status::invalid_parameter;
  if (vmc_blendshapes_size(names, count) + (osc.open_bundles() > 0 ? 4 : 0) > osc.remaining())
    return Status::overflow;
  osc.begin_bundle();
  for (std::size_t i = 0; i < count; ++i) osc.message("/VMC/Ext/Blend/Val", names[i], values[i]);
  osc.message("/VMC/Ext/Blend/Apply");
  osc.end_bundle();
  return osc.status();
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
