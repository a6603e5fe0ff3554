find_package(doctest REQUIRED)
include(doctest)

set(netsketch_test_targets "")  # the test executables this tree builds (options: ../CMakeLists.txt)

# A test executable NAME from the sources given: the library, doctest, the tests' headers, the
# real data's directory, the tests' own data (tests/data: third-party data only tests read) and
# our warnings.
function(netsketch_test_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE netsketch::netsketch doctest::doctest)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE NETSKETCH_TEST_DATA_DIR="${NETSKETCH_DATA_DIR}"
                                             NETSKETCH_TEST_OWN_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  netsketch_warnings(${name})
endfunction()

if(NETSKETCH_TEST_SUITE)
  # One test executable; one source file per public header (tests/<dir>/<header>.cpp).
  # base/: the headers at the top (errors.hpp, ...).
  set(netsketch_suite_dirs base core io deformation model pipeline tools)
  set(NETSKETCH_TEST_SOURCES "")
  foreach(dir ${netsketch_suite_dirs})
    file(GLOB dir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND NETSKETCH_TEST_SOURCES ${dir_sources})
  endforeach()
  netsketch_test_executable(netsketch_tests test_main.cpp ${NETSKETCH_TEST_SOURCES})
  # One ctest per test file (suite_core_alignment, suite_io_tem, ...), each running that file's
  # test cases in one process: a process per test case cost a fifth more under the sanitizers
  # (each loads their runtime and the real data again), one per directory left the heaviest
  # directory alone on one core at the end. doctest names each failing case in the output;
  # netsketch_tests -tc="name" runs one case.
  set(netsketch_suite_files "")
  foreach(source ${NETSKETCH_TEST_SOURCES})
    file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR} ${source})
    string(REGEX REPLACE "\\.cpp$" "" stem "${relative}")
    string(REPLACE "/" "_" name "${stem}")
    add_test(NAME suite_${name} COMMAND netsketch_tests --source-file=*/tests/${relative})
    list(APPEND netsketch_suite_files ${relative})
  endforeach()
  # Every test case is in exactly one of those ctests: the counts must add up.
  add_test(NAME suite_all_cases_registered
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch_tests> "-DFILES=${netsketch_suite_files}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_suite_files.cmake)
  list(APPEND netsketch_test_targets netsketch_tests)
endif()

if(NOT NETSKETCH_TEST_SUITE_ONLY)
  # The per-frame paths must not allocate. Eigen's own check (EIGEN_RUNTIME_NO_MALLOC) is an
  # eigen_assert, silent under NDEBUG, so this executable makes eigen_assert throw and also counts
  # every global operator new.
  # More per-module no-malloc cases live in tests/no_malloc/*.cpp (each includes no_malloc_guard.hpp
  # first); the counting operator new is defined once, in no_malloc.cpp.
  file(GLOB NETSKETCH_NO_MALLOC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/no_malloc/*.cpp)
  netsketch_test_executable(netsketch_no_malloc no_malloc.cpp ${NETSKETCH_NO_MALLOC_SOURCES})
  # GCC sees malloc/free inside our replacement operator new/delete and warns about the pairing.
  target_compile_options(netsketch_no_malloc PRIVATE
    $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)
  add_test(NAME no_malloc COMMAND netsketch_no_malloc)
  # A unit linked with netsketch::compiled compiles none of the levels' set-up (tests/compiled/).
  # (The no-allocation unit stays header-only: it instantiates NET and the models directly, and
  # linking the library saved none of its compile, 158 against 134 s side by side; docs/ci.md.)
  if(CMAKE_NM)  # the check reads the probe's symbols with nm
    add_library(netsketch_compiled_probe_object OBJECT compiled/probe.cpp)
    target_link_libraries(netsketch_compiled_probe_object PRIVATE netsketch::compiled)
    netsketch_warnings(netsketch_compiled_probe_object)
    # Optimised in every build type: at -O0 g++ does not instantiate even an inline function
    # declared `extern template`, so a set-up moved back into its class would pass unseen.
    netsketch_optimised_in_debug(netsketch_compiled_probe_object)
    add_executable(netsketch_compiled_probe $<TARGET_OBJECTS:netsketch_compiled_probe_object>)
    target_link_libraries(netsketch_compiled_probe PRIVATE netsketch::compiled)
    add_test(NAME compiled_setup
      COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
              "-DOBJECT=$<TARGET_OBJECTS:netsketch_compiled_probe_object>"
              -DLIBRARY=$<TARGET_FILE:netsketch_compiled>
              -P ${CMAKE_CURRENT_SOURCE_DIR}/compiled/check_compiled_setup.cmake)
  endif()
  list(APPEND netsketch_test_targets netsketch_no_malloc)
endif()

# Tests build optimised (thousands of random problems) but keep every assert, ours and Eigen's.
# In an optimised build (Release: -O3) they build at -O2: about a third less compile time on these
# template-heavy files (docs/ci.md), still optimised; the tools, examples and benchmarks keep the
# build type's own level, as users build them.
foreach(t ${netsketch_test_targets})
  target_compile_options(${t} PRIVATE -UNDEBUG $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<CONFIG:Release>>:-O2>)
endforeach()
# The no-allocation cases at -O1: what allocates does not depend on the optimisation level (a
# higher one may only elide a new/delete pair, never add one), so -O1 checks at least what -O2
# would, for about a sixth less compile time on build/'s largest unit (229 against 276 s). -O0
# compiles in about 0.8 of -O1's time but runs the cases' set-up 50 times slower (25 s against
# 0.5), and -Og compiles as slowly as -O1 (docs/ci.md, "Commit 094ae3a").
if(TARGET netsketch_no_malloc)
  target_compile_options(netsketch_no_malloc PRIVATE $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<CONFIG:Release>>:-O1>)
endif()

# Precompiled headers: Eigen and doctest are parsed once per target, not once per file (about 3.5 s
# of each file's compile). The no-malloc files must see the guard before Eigen, so its header
# leads that target's precompiled header; the two main files configure doctest themselves.
if(NETSKETCH_PRECOMPILED_HEADERS)
  set(netsketch_common_headers <Eigen/Core> <Eigen/Dense> <doctest/doctest.h> <algorithm> <cmath>
      <limits> <random> <string> <vector>)
  set_source_files_properties(test_main.cpp no_malloc.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
  if(TARGET netsketch_tests)
    target_precompile_headers(netsketch_tests PRIVATE ${netsketch_common_headers})
  endif()
  if(TARGET netsketch_no_malloc)
    target_precompile_headers(netsketch_no_malloc PRIVATE
      "${CMAKE_CURRENT_SOURCE_DIR}/no_malloc_guard.hpp" ${netsketch_common_headers})
  endif()
endif()

# Unity groups (NETSKETCH_UNITY_TESTS): test files compile together, so the templates they share
# (NET, the splines, the hierarchy, the database, Eigen's kernels, for the same scalars) are
# instantiated and optimised once per group, not once per file. Most of a file's compile is
# that shared code, so fewer, larger groups cost less in all: the suite in two halves took 903
# CPU s under clang + ASan + UBSan against about 1480 in eight groups by directory (docs/ci.md).
# NETSKETCH_UNITY_LAYOUT chooses: "halves" (the default: two balanced units, one per core of CI's
# 2-core machine, about 4 GB of memory each), "directories" (eight smaller units, for a machine
# with more cores than memory per core). A file's own helpers carry names unique in the whole
# suite. A file in no group below compiles alone.
set(NETSKETCH_UNITY_LAYOUT "halves" CACHE STRING
    "Test suite unity groups: halves (two units) or directories (eight)")
set_property(CACHE NETSKETCH_UNITY_LAYOUT PROPERTY STRINGS halves directories)
if(NOT NETSKETCH_UNITY_LAYOUT MATCHES "^(halves|directories)$")
  message(FATAL_ERROR "NETSKETCH_UNITY_LAYOUT: expected halves or directories, got "
                      "'${NETSKETCH_UNITY_LAYOUT}'")
endif()
if(NETSKETCH_UNITY_TESTS)
  foreach(t ${netsketch_test_targets})
    set_target_properties(${t} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  endforeach()
  # netsketch_unity_group(DIRECTORY_GROUP HALF FILE...): FILEs (relative to tests/) compile as one
  # unit: the unit DIRECTORY_GROUP, or with the halves layout the unit HALF.
  function(netsketch_unity_group name half)
    foreach(f ${ARGN})
      if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
        message(FATAL_ERROR "tests/CMakeLists.txt: unity group ${name}: no file ${f}")
      endif()
    endforeach()
    if(NETSKETCH_UNITY_LAYOUT STREQUAL "halves")
      set(name ${half})
    endif()
    set_source_files_properties(${ARGN} PROPERTIES UNITY_GROUP ${name})
  endfunction()
  # The halves are balanced by measured cost (docs/ci.md): "solvers" holds the pipeline, NET, the
  # QP, the curves and the data readers, "geometry" the shape models, splines, alignment and the
  # sketch, SVG and track readers.
  netsketch_unity_group(core_alignment geometry core/alignment.cpp core/finite.cpp core/mean_face.cpp
                        core/layout.cpp core/one_euro_filter.cpp core/head_pose.cpp
                        pipeline/source_alignment.cpp pipeline/expression_frames.cpp)
  # core/sketch.cpp here, not with the other core files: the geometry half was the longer by 34 s.
  netsketch_unity_group(core_simplex solvers core/simplex_qp.cpp core/simplex_least_squares.cpp
                        core/knn.cpp core/sketch.cpp core/random.cpp base/errors.cpp
                        base/status.cpp)
  netsketch_unity_group(deformation_rbf geometry deformation/radial_basis.cpp
                        deformation/thin_plate_spline.cpp deformation/warp_folds.cpp
                        deformation/kernels.cpp)
  netsketch_unity_group(deformation_parabola solvers deformation/parabola.cpp
                        deformation/parabola_offset.cpp deformation/offset.cpp
                        deformation/concepts.cpp deformation/correspondence_spline.cpp)
  netsketch_unity_group(model_net solvers model/net.cpp model/blendshapes.cpp model/net_parameters.cpp
                        model/parameter_selection.cpp
                        model/example_database.cpp model/face_matching.cpp model/evaluation.cpp)
  netsketch_unity_group(model_shape geometry model/active_shape_model.cpp
                        model/morphable_model.cpp model/displacement_transfer.cpp)
  netsketch_unity_group(pipeline solvers pipeline/hierarchical_transfer.cpp pipeline/follow.cpp
                        pipeline/live_transfer.cpp pipeline/performer.cpp
                        pipeline/frame_plausibility.cpp
                        pipeline/face_parameters.cpp pipeline/identity_distance.cpp tools/frame_choice.cpp
                        tools/animate_measures.cpp io/rig_file.cpp)
  # The readers in two groups, one per half: all in one half made it the longer by 150 s.
  netsketch_unity_group(io solvers io/csv.cpp io/example_database_sources.cpp io/example_pairs.cpp
                        io/ict.cpp io/ict_pairs.cpp io/openseeface.cpp io/osc.cpp io/vmc.cpp io/pts.cpp io/mediapipe.cpp)
  netsketch_unity_group(io_sketch geometry io/sketch_io.cpp io/svg.cpp io/tem.cpp io/text_io.cpp
                        io/track.cpp io/utf8.cpp io/openface_csv.cpp)
  # The no-allocation cases: one unit (no_malloc.cpp, with the counting operator new and
  # without the precompiled header, stays apart).
  netsketch_unity_group(no_malloc_cases no_malloc_cases no_malloc/core.cpp no_malloc/net.cpp
                        no_malloc/models.cpp
                        no_malloc/parabola.cpp no_malloc/deformation.cpp no_malloc/pipeline.cpp
                        no_malloc/sketch.cpp)
endif()

if(NOT NETSKETCH_TEST_SUITE_ONLY)
  # Packaging: a consumer through find_package() after install, and one through add_subdirectory()
  # that brings its own Eigen target (pointing at the Eigen this tree uses).
  get_target_property(netsketch_eigen_include_dir Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  foreach(mode find_package add_subdirectory)
    add_test(NAME consumer_${mode}
      COMMAND ${CMAKE_COMMAND}
        -DMODE=${mode}
        -DNETSKETCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}
        -DNETSKETCH_BINARY_DIR=${PROJECT_BINARY_DIR}
        -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode}
        -DCXX=${CMAKE_CXX_COMPILER}
        "-DEIGEN_INCLUDE_DIR=${netsketch_eigen_include_dir}"
        -DEIGEN3_DIR=${Eigen3_DIR}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/consumers/run_consumer.cmake)
    set_tests_properties(consumer_${mode} PROPERTIES LABELS packaging)
  endforeach()

  # The repository's data/ against the reference copy it was taken from (skipped without it).
  add_test(NAME data_matches_reference
    COMMAND ${CMAKE_COMMAND} -DDATA=${NETSKETCH_DATA_DIR} -DREFERENCE=${NETSKETCH_REFERENCE_DATA_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/data/check_reference.cmake)
  set_tests_properties(data_matches_reference PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")

  # The layers include one way (core -> deformation -> model -> pipeline -> io): the real headers
  # pass, and copies with a wrong-way include added on purpose fail, naming file and line.
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME layering
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --self-test
              ${PROJECT_SOURCE_DIR}/include)
  else()
    message(STATUS "netsketch: python3 not found: the layering test is left out (Debian: python3, "
                   "which scripts/install-deps.sh installs)")
  endif()
endif()
