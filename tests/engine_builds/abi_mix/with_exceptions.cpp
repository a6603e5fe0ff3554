// netsketch_abi_mix: a program that mixes a translation unit built without exceptions
// (without_exceptions.cpp, linked first) and one built with them, as an engine's runtime and its
// tools do. Each must keep its own set-up checks: here a bad shape must throw and be caught.
// Without the ABI namespace (config.hpp) both units' inline functions had the same names, the
// linker kept the first unit's (abort), and this catch was never reached.
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>

#include <cstdio>

int valid_shape_without_exceptions();

int main() {
  if (valid_shape_without_exceptions() != 0) return 1;
  const netsketch::Shape<double> three = netsketch::Shape<double>::Zero(2, 3);
  try {
    netsketch::check_shape("tool face", three, 68);
  } catch (const netsketch::invalid_argument& e) {
    std::printf("caught: %s\n", e.what());
    return 0;
  }
  std::puts("not thrown");
  return 1;
}
