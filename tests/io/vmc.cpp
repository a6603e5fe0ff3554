// Tests for io/vmc.hpp: the VMC protocol's blend shapes as OSC 1.0 bytes laid out by hand from
// the specification's grammar (one bundle: a /VMC/Ext/Blend/Val message per shape, then
// /VMC/Ext/Blend/Apply), the exact size it needs, and refusals that leave nothing written.
#include "io/osc_bytes.hpp"

#include <doctest/doctest.h>

#include <netsketch/io/osc.hpp>
#include <netsketch/io/vmc.hpp>

#include <limits>
#include <string_view>
#include <vector>

TEST_CASE("vmc: one bundle of Blend/Val per shape, then Blend/Apply") {
  unsigned char buffer[512];
  netsketch::OscWriter w(buffer, sizeof buffer);
  const std::string_view names[] = {"A"};
  const float values[] = {1.0f};
  REQUIRE(netsketch::write_vmc_blendshapes(w, names, values, 1) == netsketch::Status::ok);
  std::vector<unsigned char> expected{'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 32};
  for (char c : std::string_view("/VMC/Ext/Blend/Val")) expected.push_back(static_cast<unsigned char>(c));
  expected.insert(expected.end(), {0, 0, ',', 's', 'f', 0, 'A', 0, 0, 0, 0x3f, 0x80, 0, 0, 0, 0, 0, 28});
  for (char c : std::string_view("/VMC/Ext/Blend/Apply")) expected.push_back(static_cast<unsigned char>(c));
  expected.insert(expected.end(), {0, 0, 0, 0, ',', 0, 0, 0});
  CHECK(netsketch_test::osc_bytes(w) == expected);

  const std::string_view two[] = {"jawOpen", "browInnerUp"};
  const float nan[] = {0.5f, std::numeric_limits<float>::quiet_NaN()};
  w.clear();
  CHECK(netsketch::write_vmc_blendshapes(w, two, nan, 2) == netsketch::Status::invalid_parameter);
  CHECK(w.size() == 0);
  // The size it takes, exactly: a buffer of that size holds it, one byte less refuses it whole.
  CHECK(netsketch::vmc_blendshapes_size(names, 1) == expected.size());
  const float fine[] = {0.5f, 0.25f};
  const std::size_t need = netsketch::vmc_blendshapes_size(two, 2);
  std::vector<unsigned char> exact(need);
  netsketch::OscWriter fits(exact.data(), exact.size());
  CHECK(netsketch::write_vmc_blendshapes(fits, two, fine, 2) == netsketch::Status::ok);
  CHECK(fits.size() == need);
  netsketch::OscWriter full(exact.data(), need - 1);
  CHECK(netsketch::write_vmc_blendshapes(full, two, fine, 2) == netsketch::Status::overflow);
  CHECK(full.size() == 0);
  CHECK(full.status() == netsketch::Status::ok);  // nothing was tried: the writer is still usable
}
