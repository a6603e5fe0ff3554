find_package(doctest REQUIRED)
include(doctest)

# One test executable; one source file per public header (tests/<dir>/<header>.cpp).
file(GLOB_RECURSE NETSKETCH_TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/deformation/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(netsketch_tests test_main.cpp ${NETSKETCH_TEST_SOURCES})
target_link_libraries(netsketch_tests PRIVATE netsketch::netsketch doctest::doctest)
target_include_directories(netsketch_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(netsketch_tests PRIVATE
  NETSKETCH_TEST_DATA_DIR="${NETSKETCH_DATA_DIR}")
netsketch_warnings(netsketch_tests)
doctest_discover_tests(netsketch_tests)

# The per-frame paths must not allocate. Eigen's own check (EIGEN_RUNTIME_NO_MALLOC) is an
# eigen_assert, silent under NDEBUG, so this executable makes eigen_assert throw and also counts
# every global operator new.
# More per-module no-malloc cases live in tests/no_malloc/*.cpp (each includes no_malloc_guard.hpp
# first); the counting operator new is defined once, in no_malloc.cpp.
file(GLOB NETSKETCH_NO_MALLOC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/no_malloc/*.cpp)
add_executable(netsketch_no_malloc no_malloc.cpp ${NETSKETCH_NO_MALLOC_SOURCES})
target_link_libraries(netsketch_no_malloc PRIVATE netsketch::netsketch doctest::doctest)
target_include_directories(netsketch_no_malloc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(netsketch_no_malloc PRIVATE
  NETSKETCH_TEST_DATA_DIR="${NETSKETCH_DATA_DIR}")
netsketch_warnings(netsketch_no_malloc)
# GCC sees malloc/free inside our replacement operator new/delete and warns about the pairing.
target_compile_options(netsketch_no_malloc PRIVATE
  $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)
add_test(NAME no_malloc COMMAND netsketch_no_malloc)

# Tests build optimised (thousands of random problems) but keep every assert, ours and Eigen's.
# In an optimised build (Release: -O3) they build at -O2: about a third less compile time on these
# template-heavy files (docs/ci.md), still optimised; the tools, examples and benchmarks keep the
# build type's own level, as users build them.
foreach(t netsketch_tests netsketch_no_malloc)
  target_compile_options(${t} PRIVATE -UNDEBUG $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<CONFIG:Release>>:-O2>)
endforeach()

# Precompiled headers: Eigen and doctest are parsed once per target, not once per file (about 3.5 s
# of each file's compile). The no-malloc files must see the guard before Eigen, so its header
# leads that target's precompiled header; the two main files configure doctest themselves.
if(NETSKETCH_PRECOMPILED_HEADERS)
  set(netsketch_common_headers <Eigen/Core> <Eigen/Dense> <doctest/doctest.h> <algorithm> <cmath>
      <limits> <random> <string> <vector>)
  target_precompile_headers(netsketch_tests PRIVATE ${netsketch_common_headers})
  set_source_files_properties(test_main.cpp no_malloc.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
  target_precompile_headers(netsketch_no_malloc PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}/no_malloc_guard.hpp" ${netsketch_common_headers})
endif()

# Packaging: a consumer through find_package() after install, and one through add_subdirectory().
foreach(mode find_package add_subdirectory)
  add_test(NAME consumer_${mode}
    COMMAND ${CMAKE_COMMAND}
      -DMODE=${mode}
      -DNETSKETCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DNETSKETCH_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode}
      -DCXX=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumers/run_consumer.cmake)
  set_tests_properties(consumer_${mode} PROPERTIES LABELS packaging)
endforeach()

# The repository's data/ against the reference copy it was taken from (skipped without it).
add_test(NAME data_matches_reference
  COMMAND ${CMAKE_COMMAND} -DDATA=${NETSKETCH_DATA_DIR} -DREFERENCE=${NETSKETCH_REFERENCE_DATA_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/data/check_reference.cmake)
set_tests_properties(data_matches_reference PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
