/// @file
/// What an OscWriter has written, as bytes to compare (tests/io/osc.cpp, vmc.cpp).
#pragma once

#include <netsketch/io/osc.hpp>

#include <vector>

namespace netsketch_test {

inline std::vector<unsigned char> osc_bytes(const netsketch::OscWriter& w) {
  return std::vector<unsigned char>(w.data(), w.data() + w.size());
}

}  // namespace netsketch_test
