/// @file
/// What the fuzz targets share: the input as a string, and an invariant check that crashes (so
/// libFuzzer reports the input) instead of throwing (which a target might catch).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

// Always on, also under NDEBUG: an invariant that fails is the finding.
#define NETSKETCH_FUZZ_CHECK(condition)                                                     \
  do {                                                                                      \
    if (!(condition)) {                                                                     \
      std::fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__,        \
                   #condition);                                                             \
      std::abort();                                                                         \
    }                                                                                       \
  } while (0)

namespace netsketch_fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace netsketch_fuzz
