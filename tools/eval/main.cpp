// netsketch-eval: the paper's model experiments (section 6.1) on real data.
//
//   netsketch-eval noise      MSE against landmark noise: NET, morphable model, ASM (Fig. 5)
//   netsketch-eval synthesis  special case 2, a known expression from the neutral face (Fig. 9)
//   netsketch-eval detail     a personal detail no example has, small database (6.1.2)
//   netsketch-eval sdr        eyebrow square difference rate of animated targets (Table 2, Fig. 12)
//   netsketch-eval recognition  rank-1 identification of animated targets (Table 1)
//
// Every experiment's targets are left out of their own database. `netsketch-eval CMD --help`
// shows the options.
#include "detail.hpp"
#include "noise.hpp"
#include "recognition.hpp"
#include "sdr.hpp"
#include "synthesis.hpp"

#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>

namespace {
const char* usage =
    "netsketch-eval noise|synthesis|detail|sdr|recognition [options]   (netsketch-eval CMD --help for options)";
}

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::printf("usage: %s\n", usage);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "noise") {
      examples::Options options(argc - 1, argv + 1, eval::noise_usage);
      return eval::noise_command(options);
    }
    if (command == "synthesis") {
      examples::Options options(argc - 1, argv + 1, eval::synthesis_usage);
      return eval::synthesis_command(options);
    }
    if (command == "detail") {
      examples::Options options(argc - 1, argv + 1, eval::detail_usage);
      return eval::detail_command(options);
    }
    if (command == "sdr") {
      examples::Options options(argc - 1, argv + 1, eval::sdr_usage);
      return eval::sdr_command(options);
    }
    if (command == "recognition") {
      examples::Options options(argc - 1, argv + 1, eval::recognition_usage);
      return eval::recognition_command(options);
    }
    std::fprintf(stderr, "netsketch-eval: unknown command '%s'\nusage: %s\n", command.c_str(), usage);
    return 2;
  } catch (const std::bad_alloc&) {  // one not met by a while_doing that says what it was
    std::fprintf(stderr, "netsketch-eval %s: error: out of memory while running the experiment\n",
                 command.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "netsketch-eval %s: error: %s\n", command.c_str(), e.what());
    return 1;
  }
}
