# Command-line tools. What they share (option parsing, atomic files, plots, drawings, UDP, the
# database and rig options) is in common/, included as "common/NAME.hpp" by every tool here and in
# live/ and track/, and by the examples.
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
# netsketch-bake and netsketch-animate take the levels' set-up from netsketch::compiled
# (docs/design.md, "Compiled set-up"): bake's compile is mostly that set-up (16 against 43 s,
# docs/ci.md); animate's is not (121 against 118 s), but linked so, its frames are compared with
# the C library's, which compiles the set-up itself (tests/c_api/, to float rounding).
# netsketch-eval instantiates NET and the models directly and would gain nothing.

# netsketch-animate first: the longest compile starts first (Ninja starts ready steps in the
# order they are defined; docs/ci.md).
# netsketch-animate: the main job (a sketch animated by a tracked performance).
add_executable(netsketch-animate animate/main.cpp)
target_link_libraries(netsketch-animate PRIVATE netsketch::compiled Threads::Threads)
target_compile_definitions(netsketch-animate PRIVATE NETSKETCH_EXAMPLES_DATA_DIR="${NETSKETCH_DATA_DIR}")
netsketch_warnings(netsketch-animate)

# netsketch-bake: a rig prepared offline into one file (netsketch-animate --rig, netsketch_rig_load).
add_executable(netsketch-bake bake/main.cpp)
target_link_libraries(netsketch-bake PRIVATE netsketch::compiled Threads::Threads)
# -O1: half the compile of -O3 (69 against 133 s) for a bake of 0.9 s against 0.4 s, run once
# per target, offline; the rig files are identical (docs/ci.md).
target_compile_options(netsketch-bake PRIVATE $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<CONFIG:Release>>:-O1>)
target_compile_definitions(netsketch-bake PRIVATE NETSKETCH_EXAMPLES_DATA_DIR="${NETSKETCH_DATA_DIR}")
netsketch_warnings(netsketch-bake)

# netsketch-eval (the paper's model experiments).
add_executable(netsketch-eval eval/main.cpp)
target_link_libraries(netsketch-eval PRIVATE netsketch::netsketch Threads::Threads)
target_compile_definitions(netsketch-eval PRIVATE NETSKETCH_EXAMPLES_DATA_DIR="${NETSKETCH_DATA_DIR}")
netsketch_warnings(netsketch-eval)

# Under AddressSanitizer an address-space limit (ulimit -v) stops the program before main (its
# shadow memory is terabytes of address space): the memory tests say so to their scripts.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  set(NETSKETCH_ASAN 1)
else()
  set(NETSKETCH_ASAN 0)
endif()

if(NETSKETCH_BUILD_TESTS)
  # End to end on a subset of the real London pairs: the CSV and plot must appear, and at
  # variance 16 NET must beat the morphable model and the noisy input (checked in the script).
  add_test(NAME tool_eval_noise
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch-eval>
            -DDATA=${NETSKETCH_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/eval_out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/eval/check_noise.cmake)
  # The animation experiments (Tables 1-2) on subsets: proposed above both baselines.
  add_test(NAME tool_eval_transfer
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch-eval>
            -DDATA=${NETSKETCH_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/eval_transfer_out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/eval/check_transfer.cmake)
  add_test(NAME tool_animate
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch-animate>
            -DDATA=${NETSKETCH_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/animate_out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/animate/check_animate.cmake)
  # Batch mode: 2 tracks x 2 London sketches, 40 frames each, on all cores (checked in the script).
  add_test(NAME tool_animate_batch
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch-animate>
            -DDATA=${NETSKETCH_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/animate_batch_out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/animate/check_animate_batch.cmake)
  # Every option of both tools and of denoise_expression: refused values exit 1 naming the
  # option (range, trailing characters, overflow, empty strings, out of memory).
  add_test(NAME tool_options
    COMMAND ${CMAKE_COMMAND} -DANIMATE=$<TARGET_FILE:netsketch-animate>
            -DEVAL=$<TARGET_FILE:netsketch-eval> -DDENOISE=$<TARGET_FILE:denoise_expression>
            -DDATA=${NETSKETCH_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/options_out
            -DASAN=${NETSKETCH_ASAN} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_options.cmake)
  set_tests_properties(tool_options PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  # An SVG sketch animates exactly like the .tem it was written from.
  add_test(NAME tool_animate_svg
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch-animate>
            -DDATA=${NETSKETCH_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/animate_svg_out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/animate/check_animate_svg.cmake)
  # A baked rig animates byte for byte as the files it was baked from (check_animate_rig.cmake).
  add_test(NAME tool_animate_rig
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch-animate> -DBAKE=$<TARGET_FILE:netsketch-bake>
            -DDATA=${NETSKETCH_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/animate_rig_out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/animate/check_animate_rig.cmake)
  # Outputs that never look complete when they are not (each script says what it checks): a
  # rerun into a used --out, a write error, SIGINT/SIGTERM, a batch with a failing job, a run
  # whose every step fails, a static track's undefined correlation, and a 10^6-frame track
  # under a 1.5 GB memory limit.
  foreach(check rerun write_error batch_failure no_good_step static)
    add_test(NAME tool_animate_${check}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch-animate>
              -DDATA=${NETSKETCH_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/animate_${check}_out
              -P ${CMAKE_CURRENT_SOURCE_DIR}/animate/check_animate_${check}.cmake)
  endforeach()
  add_test(NAME tool_animate_interrupt
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/animate/check_animate_interrupt.sh
            $<TARGET_FILE:netsketch-animate> ${NETSKETCH_DATA_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/animate_interrupt_out)
  # Memory flat in the track's length (check_animate_long.cmake): 2 x 10^4 frames under 250 MB in
  # every optimised run (the old tool needed 500 MB); 10^6 frames under 1.5 GB with the label
  # "long" (about a minute here, 20 times that on CI's machine: scripts/test.sh --long runs it).
  # Under AddressSanitizer the address-space cap cannot work (its shadow memory), and its
  # resident-memory cap would measure ASan's own quarantine: only the long test is registered.
  function(netsketch_memory_test name frames step limit_mb)
    add_test(NAME tool_animate_${name}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch-animate>
              -DDATA=${NETSKETCH_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/animate_${name}_out
              -DFRAMES=${frames} -DSTEP=${step} -DLIMIT_MB=${limit_mb} -DASAN=${NETSKETCH_ASAN}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/animate/check_animate_long.cmake)
  endfunction()
  netsketch_memory_test(long 1000000 50 1500)
  if(NOT NETSKETCH_ASAN)
    netsketch_memory_test(memory 20000 20 250)
  endif()
  # 550 MB of track and 50 MB of landmarks on disk, both cores busy: alone, with room.
  set_tests_properties(tool_animate_long PROPERTIES RUN_SERIAL TRUE TIMEOUT 3000 LABELS long)
endif()

# netsketch-live (tools/live): with the C interface and cpp-httplib (Debian's libcpp-httplib-dev,
# which scripts/install-deps.sh installs) for its page.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
endif()
if(NETSKETCH_BUILD_C_API AND HTTPLIB_FOUND)
  add_subdirectory(live)
else()
  message(STATUS "netsketch-live skipped: it needs NETSKETCH_BUILD_C_API and cpp-httplib (Debian package "
                 "libcpp-httplib-dev: scripts/install-deps.sh installs it)")
endif()

# netsketch-track (tools/track): the video front end, built only when dlib and OpenCV are
# installed (scripts/install-deps.sh --video); without them the rest of the build is unchanged.
find_package(dlib QUIET)
find_package(OpenCV QUIET COMPONENTS core imgproc videoio)
if(dlib_FOUND AND OpenCV_FOUND)
  add_subdirectory(track)
else()
  set(missing "")
  if(NOT dlib_FOUND)
    list(APPEND missing dlib)
  endif()
  if(NOT OpenCV_FOUND)
    list(APPEND missing "OpenCV (core imgproc videoio)")
  endif()
  list(JOIN missing " and " missing)
  message(STATUS "netsketch-track skipped: ${missing} not found (Debian packages libdlib-dev "
                 "libdlib-data libopencv-dev enable it: scripts/install-deps.sh --video)")
endif()
