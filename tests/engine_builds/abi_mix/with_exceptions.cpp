// netsketch_abi_mix: a program that mixes a translation unit built without exceptions
// (without_exceptions.cpp, linked first) and one built with them, as an engine's runtime and its
// tools do. Each must keep its own set-up checks: here a bad shape must throw and be caught.
// Without the ABI namespace (config.hpp) both units' inline functions had the same names, the
// linker kept the first unit's (abort), and this catch was never reached. The set-up error
// handler, installed by the other unit, must see this unit's error once, before the catch: one
// handler for both builds (errors.hpp).
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>

#include <cstdio>
#include <string>

int valid_shape_without_exceptions();
void install_engine_handler();
extern std::string engine_log;
extern int engine_log_calls;

int main() {
  if (valid_shape_without_exceptions() != 0) return 1;
  install_engine_handler();
  const netsketch::Shape<double> three = netsketch::Shape<double>::Zero(2, 3);
  try {
    netsketch::check_shape("tool face", three, 68);
  } catch (const netsketch::invalid_argument& e) {
    std::printf("caught: %s\n", e.what());
    if (engine_log_calls != 1 || engine_log != e.what()) {
      std::printf("the handler installed by the unit without exceptions saw %d errors ('%s')\n", engine_log_calls,
                  engine_log.c_str());
      return 1;
    }
    std::printf("the engine's handler saw it too: %s\n", engine_log.c_str());
    return 0;
  }
  std::puts("not thrown");
  return 1;
}
