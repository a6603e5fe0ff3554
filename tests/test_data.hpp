/// @file
/// Where the tests find the real data of ../shared/data, and a clear failure when it is absent.
#pragma once

#include <netsketch/io/pts.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace netsketch_test {

/// The data directory: $NETSKETCH_DATA if set, else the one CMake was configured with.
inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("NETSKETCH_DATA")) return env;
  return NETSKETCH_TEST_DATA_DIR;
}

/// The path of `relative` inside the data directory. A test that needs real data fails (never
/// skips) when it is missing: CI has the data, so a silent skip would hide a broken set-up.
inline std::filesystem::path require_data(const std::string& relative) {
  const auto path = data_dir() / relative;
  if (!std::filesystem::exists(path))
    FAIL("real data missing: " << path.string()
                               << " (set NETSKETCH_DATA or -DNETSKETCH_DATA_DIR to the directory"
                                  " holding london/, ict/, tracks/; see docs/data.md)");
  return path;
}

/// The London identities (file stems of london/neutral/*.pts), sorted.
inline std::vector<std::string> london_ids() {
  std::vector<std::string> ids;
  for (const auto& e : std::filesystem::directory_iterator(require_data("london/neutral")))
    if (e.path().extension() == ".pts") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end());
  return ids;
}

/// One London face: `set` is "neutral" or "smiling".
inline Eigen::Matrix2Xd london(const std::string& set, const std::string& id) {
  return netsketch::read_pts(require_data("london/" + set + "/" + id + ".pts"));
}

}  // namespace netsketch_test
