// Compiled with -fno-exceptions and linked FIRST into netsketch_abi_mix
// (tests/engine_builds/CMakeLists.txt): an engine's runtime translation unit. It instantiates the
// throwing set-up checks, which here abort, so its object carries that version of every inline
// function they use. It also installs the set-up error handler, as an engine's runtime would:
// the handler is shared by both builds, so the tool unit's errors reach it too.
#include <netsketch/core/shape.hpp>
#include <netsketch/errors.hpp>

#include <string>

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "tests/engine_builds/abi_mix/without_exceptions.cpp must be compiled with -fno-exceptions"
#endif

std::string engine_log;  // what the engine's handler saw, for the tool unit's check
int engine_log_calls = 0;

void install_engine_handler() {
  netsketch::set_setup_error_handler([](const netsketch::SetupError& error, void*) {
    engine_log = error.message;
    ++engine_log_calls;
  });
}

int valid_shape_without_exceptions() {
  const netsketch::Shape<double> face = netsketch::Shape<double>::Zero(2, 68);
  netsketch::check_shape("engine face", face, 68);  // valid: returns
  return 0;
}
