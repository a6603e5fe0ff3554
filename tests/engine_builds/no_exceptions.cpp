// Built with -fno-exceptions (tests/engine_builds/CMakeLists.txt), as console and Unreal builds
// are: every header, the readers and writers included, compiles there; the per-frame validators
// return a Status; a set-up error, which would throw, writes its message to stderr and aborts
// instead of dying silently. tests/engine_builds/no_exceptions.cmake runs each mode and checks
// exit and message.
//   netsketch_no_exceptions status   per-frame calls on bad input: prints "ok", exits 0
//   netsketch_no_exceptions setup    a 3-point face given as a source neutral: aborts
//   netsketch_no_exceptions parse    a .pts without its header: aborts
//   netsketch_no_exceptions hook     the same with a set-up error handler installed: the handler
//                                    (the engine's log) gets kind, file, line and message, and
//                                    ends the process with the engine's own exit code, 42
#include <netsketch/io/csv.hpp>
#include <netsketch/io/example_pairs.hpp>
#include <netsketch/io/ict.hpp>
#include <netsketch/io/ict_pairs.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/io/svg.hpp>
#include <netsketch/io/tem.hpp>
#include <netsketch/io/track.hpp>
#include <netsketch/netsketch.hpp>

#include <cstdio>
#include <cstring>
#include <sstream>

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "tests/engine_builds/no_exceptions.cpp must be compiled with -fno-exceptions"
#endif

namespace {

int per_frame_statuses() {
  using netsketch::Status;
  netsketch::Shape<double> face = netsketch::Shape<double>::Zero(2, 68);
  face(0, 3) = std::strtod("nan", nullptr);
  if (netsketch::validate_shape(face, 68) != Status::non_finite_input) return 1;
  if (netsketch::validate_shape(face, 67) != Status::size_mismatch) return 1;
  netsketch::SimplexQP<double> qp(3);
  Eigen::Vector3d f(0, 0, 0), a;
  if (qp.solve(f, a) != Status::not_initialized) return 1;
  std::puts("ok");
  return 0;
}

// An engine's handler: its log gets the error, then it ends the process its own way.
void engine_handler(const netsketch::SetupError& error, void* user) {
  std::fprintf(stderr, "%s: set-up error (kind %d, status %d): %s\n", static_cast<const char*>(user),
               static_cast<int>(error.kind), error.status, error.message);
  std::fflush(stderr);
  std::_Exit(42);
}

}  // namespace

int main(int argc, char** argv) {
  const char* mode = argc > 1 ? argv[1] : "";
  if (std::strcmp(mode, "status") == 0) return per_frame_statuses();
  if (std::strcmp(mode, "setup") == 0) {
    const netsketch::Shape<double> three = netsketch::Shape<double>::Zero(2, 3);
    const netsketch::SourceAlignment<double> alignment(three);  // aborts, with the message
    return alignment.points() == 3 ? 3 : 4;                     // never reached
  }
  if (std::strcmp(mode, "parse") == 0) {
    std::istringstream in("n_points: 68\n");
    const auto face = netsketch::read_pts(in, "face.pts");  // aborts, with the message
    return face.cols() > 0 ? 3 : 4;
  }
  if (std::strcmp(mode, "hook") == 0) {
    static char engine[] = "engine log";
    netsketch::set_setup_error_handler(engine_handler, engine);
    std::istringstream in("n_points: 68\n");
    const auto face = netsketch::read_pts(in, "face.pts");  // the handler ends the process
    return face.cols() > 0 ? 3 : 4;
  }
  std::fprintf(stderr, "usage: %s status|setup|parse|hook\n", argv[0]);
  return 2;
}
