cmake_minimum_required(VERSION 3.16)
project(netsketch VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only facial expression transfer to sketches (NET model, Yang et al. 2011)")

# Tests, examples and benchmarks are on by default only when netsketch is the top-level project,
# so an engine that add_subdirectory()s it builds nothing it did not ask for.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(NETSKETCH_TOP_LEVEL ON)
else()
  set(NETSKETCH_TOP_LEVEL OFF)
endif()
# The tests need doctest and the benchmarks Google Benchmark. Until the user sets them, the two
# options follow what is installed, at every configure: on when netsketch is the top-level
# project and the package is found, off (saying so) when it is not, so a plain configure (to
# install the headers, say) needs neither, and installing the package later turns them on.
# Set by the user (-DNETSKETCH_BUILD_TESTS=ON), an option is theirs: a missing package is then a
# configure error naming it.
# netsketch_auto_option(NAME DOC DEFAULT): NAME follows DEFAULT until the user changes it.
function(netsketch_auto_option name doc default)
  if(DEFINED CACHE{${name}} AND NOT "${${name}}" STREQUAL "${${name}_AUTO}")
    # The user's value (a -D without a type leaves the entry untyped).
    set_property(CACHE ${name} PROPERTY TYPE BOOL)
    set_property(CACHE ${name} PROPERTY HELPSTRING "${doc}")
    return()
  endif()
  set(${name} ${default} CACHE BOOL "${doc}" FORCE)
  set(${name}_AUTO ${default} CACHE INTERNAL "the value netsketch_auto_option last chose")
endfunction()
set(netsketch_tests_default OFF)
set(netsketch_bench_default OFF)
if(NETSKETCH_TOP_LEVEL)
  find_package(doctest QUIET)
  find_package(benchmark QUIET)
  if(doctest_FOUND)
    set(netsketch_tests_default ON)
  endif()
  if(benchmark_FOUND)
    set(netsketch_bench_default ON)
  endif()
endif()
netsketch_auto_option(NETSKETCH_BUILD_TESTS "Build the tests (ctest)" ${netsketch_tests_default})
netsketch_auto_option(NETSKETCH_BUILD_BENCH "Build the Google Benchmark programs"
                      ${netsketch_bench_default})
if(NETSKETCH_TOP_LEVEL AND NOT doctest_FOUND AND NOT NETSKETCH_BUILD_TESTS)
  message(STATUS "netsketch: doctest not found: the tests are not built (Debian: doctest-dev, "
                 "or scripts/install-deps.sh)")
endif()
if(NETSKETCH_TOP_LEVEL AND NOT benchmark_FOUND AND NOT NETSKETCH_BUILD_BENCH)
  message(STATUS "netsketch: Google Benchmark not found: the benchmarks are not built (Debian: "
                 "libbenchmark-dev)")
endif()
# Which tests: the doctest suite (netsketch_tests), and the rest (the no-malloc executable, the
# tools', examples' and packaging tests). scripts/test.sh builds the suite under the sanitizers
# in one tree and the rest optimised in another, so each is compiled once (docs/ci.md).
option(NETSKETCH_TEST_SUITE "With the tests: the doctest suite" ON)
option(NETSKETCH_TEST_SUITE_ONLY "With the tests: only the doctest suite" OFF)
option(NETSKETCH_BUILD_EXAMPLES "Build the examples and command-line tools" ${NETSKETCH_TOP_LEVEL})
# Install rules (headers, the CMake package) only for the top-level project: an engine that
# add_subdirectory()s netsketch installs its own program, not our headers.
option(NETSKETCH_INSTALL "Generate netsketch's install rules" ${NETSKETCH_TOP_LEVEL})
# The C interface's libraries (src/): a compile of their own, so only for the top-level project
# unless asked for.
option(NETSKETCH_BUILD_C_API "Build the C interface libraries netsketch_c and netsketch_c_shared"
       ${NETSKETCH_TOP_LEVEL})
option(NETSKETCH_PRECOMPILED_HEADERS "Precompile Eigen and doctest for the test executables" ON)
# Test files that instantiate the same templates compile together (tests/CMakeLists.txt): about a
# quarter less compile time in a full build; OFF rebuilds only the edited test file.
option(NETSKETCH_UNITY_TESTS "Compile related test files as one translation unit" ON)
option(NETSKETCH_WERROR "Treat warnings as errors on netsketch's own targets" ${NETSKETCH_TOP_LEVEL})
set(NETSKETCH_DATA_DIR "${PROJECT_SOURCE_DIR}/data" CACHE PATH
    "The real face data (see docs/data.md): the repository's own copy unless told otherwise")
# The reference copy the repository's data/ was taken from, with the videos netsketch-track's
# test reads; tests that need it say they are skipped when it is absent (a bare clone).
set(NETSKETCH_REFERENCE_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "The reference data (../shared/data): compared with data/, and its videos for netsketch-track")

# An engine may bring its own Eigen target (its own copy, or a patched one): use it as it is.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 NO_MODULE REQUIRED)  # no version: Eigen 5 refuses a "3.3" request
endif()
# Before any target: the install paths below must be known when the target's interface is set.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_library(netsketch INTERFACE)
add_library(netsketch::netsketch ALIAS netsketch)
target_compile_features(netsketch INTERFACE cxx_std_17)
target_link_libraries(netsketch INTERFACE Eigen3::Eigen)
# For a project that add_subdirectory()s netsketch our headers are system headers, as Eigen's
# are: its warning flags (-Werror, -Wconversion, ...) are for its own code. Our own targets see
# them as ordinary headers, so our warnings do apply to them. (An installed package's imported
# target is a system include for its consumers anyway.)
# NETSKETCH_SYSTEM_INCLUDES overrides (fuzz/ sets it OFF: it holds the readers to -Werror).
if(NOT DEFINED NETSKETCH_SYSTEM_INCLUDES)
  if(NETSKETCH_TOP_LEVEL)
    set(NETSKETCH_SYSTEM_INCLUDES OFF)
  else()
    set(NETSKETCH_SYSTEM_INCLUDES ON)
  endif()
endif()
if(NETSKETCH_SYSTEM_INCLUDES)
  set(netsketch_include_kind SYSTEM)
else()
  set(netsketch_include_kind "")
endif()
target_include_directories(netsketch ${netsketch_include_kind} INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# Warnings only on our own targets (never global flags: a consumer's build is theirs).
function(netsketch_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                             -Wno-sign-conversion)
    if(NETSKETCH_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
    # GCC 12's middle-end warnings fire on Eigen's inlined SIMD code at -O2 (false positives on
    # fixed-size stores and on outputs written through MatrixBase); they stay on for Clang.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-stringop-overread
                                               -Wno-array-bounds)
    endif()
  elseif(MSVC)
    target_compile_options(${target} PRIVATE /W4 $<$<BOOL:${NETSKETCH_WERROR}>:/WX>)
  endif()
endfunction()

# --- install + export: find_package(netsketch) -------------------------------------------------
if(NETSKETCH_INSTALL)
  install(TARGETS netsketch EXPORT netsketchTargets)
  install(DIRECTORY include/netsketch DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT netsketchTargets NAMESPACE netsketch::
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/netsketch)
  configure_package_config_file(cmake/netsketchConfig.cmake.in
    ${PROJECT_BINARY_DIR}/netsketchConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/netsketch)
  # Header-only: any architecture may use the installed package.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/netsketchConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/netsketchConfig.cmake
                ${PROJECT_BINARY_DIR}/netsketchConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/netsketch)
endif()

# netsketch::compiled always (built only when something links it), the C libraries when asked.
add_subdirectory(src)
if(NETSKETCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NETSKETCH_BUILD_EXAMPLES)
  find_package(Threads REQUIRED)
  # The tools before the example: their compiles are the longest (Ninja starts ready steps in
  # the order they are defined; docs/ci.md).
  add_subdirectory(tools)
  add_subdirectory(examples)
endif()
if(NETSKETCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(NETSKETCH_BUILD_TESTS AND NOT NETSKETCH_TEST_SUITE_ONLY)
  add_subdirectory(tests/engine_builds)
  if(NETSKETCH_BUILD_C_API)
    add_subdirectory(tests/c_api)
  endif()
  add_subdirectory(tests/readme)
endif()
