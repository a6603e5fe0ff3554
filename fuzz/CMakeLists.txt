# Fuzz targets for the readers: libFuzzer under AddressSanitizer + UndefinedBehaviorSanitizer.
# A standalone project, so the main build never needs clang:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build-fuzz
# scripts/fuzz.sh does this, makes the seed corpora from the real data and runs every target.
cmake_minimum_required(VERSION 3.16)
project(netsketch_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang; configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14 (Debian: clang-14, libclang-rt-14-dev)")
endif()

# The library's target and warning flags, without its tests, examples or benchmarks (they are off
# for a non-top-level project). The fuzz targets are held to -Werror like the tests.
option(NETSKETCH_WERROR "Treat warnings as errors on netsketch's own targets" ON)
# The headers as ordinary (not system) includes: the readers being fuzzed get our warnings too.
set(NETSKETCH_SYSTEM_INCLUDES OFF)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. netsketch EXCLUDE_FROM_ALL)

# -O1 keeps the sanitizers' reports readable and the execs fast; no NDEBUG, so Eigen's own bounds
# asserts stay on and count as crashes.
set(NETSKETCH_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer)
foreach(target pts track tem ict database_spec sketch_svg rig_file openface_csv openseeface)
  add_executable(fuzz_${target} ${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE netsketch::netsketch)
  target_compile_options(fuzz_${target} PRIVATE ${NETSKETCH_FUZZ_FLAGS} -g -O1)
  target_link_options(fuzz_${target} PRIVATE ${NETSKETCH_FUZZ_FLAGS})
  netsketch_warnings(fuzz_${target})
endforeach()

# Not a fuzz target: writes fuzz_sketch_svg's seeds from a real London sketch with the library's
# own writer (scripts/fuzz.sh runs it), so the seeds are exactly what write_sketch_svg produces.
add_executable(sketch_svg_seed sketch_svg_seed.cpp)
target_link_libraries(sketch_svg_seed PRIVATE netsketch::netsketch)
netsketch_warnings(sketch_svg_seed)
# Likewise the rig file reader's seeds: small real rigs' payloads.
add_executable(rig_file_seed rig_file_seed.cpp)
target_link_libraries(rig_file_seed PRIVATE netsketch::netsketch)
netsketch_warnings(rig_file_seed)
