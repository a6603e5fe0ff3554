// Compiled with -fno-exceptions and linked FIRST into netsketch_abi_mix
// (tests/engine_builds/CMakeLists.txt): an engine's runtime translation unit. It instantiates the
// throwing set-up checks, which here abort, so its object carries that version of every inline
// function they use.
#include <netsketch/core/shape.hpp>

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "tests/engine_builds/abi_mix/without_exceptions.cpp must be compiled with -fno-exceptions"
#endif

int valid_shape_without_exceptions() {
  const netsketch::Shape<double> face = netsketch::Shape<double>::Zero(2, 68);
  netsketch::check_shape("engine face", face, 68);  // valid: returns
  return 0;
}
