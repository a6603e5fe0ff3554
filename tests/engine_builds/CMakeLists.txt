# The library as engines build it, each a small executable with its own flags (docs/design.md):
#   fast_math       the finiteness guards under -ffast-math (core/finite.hpp)
#   no_exceptions   every header under -fno-exceptions; a set-up error prints, then aborts
#   abi_mix         one program, a unit without exceptions (linked first) and one with them:
#                   each keeps its own set-up checks (the ABI namespace, config.hpp)
#   threads         performers of one rig stepped in parallel under ThreadSanitizer
#   baked_rig       a baked rig loaded and animated under -fno-exceptions -fno-rtti -ffast-math:
#                   no allocation per step, a NaN frame refused, netsketch-animate --rig's output
# The top-level CMakeLists.txt adds this directory after the tools: Ninja starts ready steps in
# the order they are defined, and these short compiles then fill the end of the build instead of
# delaying the long ones (docs/ci.md).

find_package(doctest REQUIRED)

# engine_build_test(NAME SOURCE...): a test executable like tests/CMakeLists.txt's (the library,
# doctest, tests/ on the include path, the real data, our warnings, asserts on, -O2 in Release).
function(engine_build_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE netsketch::netsketch doctest::doctest)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE NETSKETCH_TEST_DATA_DIR="${NETSKETCH_DATA_DIR}")
  netsketch_warnings(${name})
  target_compile_options(${name} PRIVATE
    -UNDEBUG $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<CONFIG:Release>>:-O2>)
endfunction()

# -ffast-math, as many engines build: a NaN landmark must still be refused.
engine_build_test(netsketch_fast_math fast_math.cpp)
target_compile_options(netsketch_fast_math PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffast-math>)
target_link_options(netsketch_fast_math PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffast-math>)
add_test(NAME fast_math COMMAND netsketch_fast_math)

# -fno-exceptions, as console and Unreal builds are.
engine_build_test(netsketch_no_exceptions no_exceptions.cpp)
target_compile_options(netsketch_no_exceptions PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-exceptions> $<$<CXX_COMPILER_ID:MSVC>:/EHs-c->)
add_test(NAME no_exceptions
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch_no_exceptions>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/no_exceptions.cmake)

# An engine's runtime on a baked rig, built as the strictest engines build: no exceptions, no
# RTTI, fast math; malloc counted (tests/c_api/counting_malloc.c), so glibc only.
if(TARGET netsketch-bake AND TARGET netsketch-animate AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  enable_language(C)
  engine_build_test(netsketch_baked_rig baked_rig.cpp ${PROJECT_SOURCE_DIR}/tests/c_api/counting_malloc.c)
  target_compile_options(netsketch_baked_rig PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -ffast-math -O1>)  # -O1: a shorter compile (docs/ci.md)
  target_link_options(netsketch_baked_rig PRIVATE -ffast-math)
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize" OR CMAKE_EXE_LINKER_FLAGS MATCHES "-fsanitize")
    set_source_files_properties(${PROJECT_SOURCE_DIR}/tests/c_api/counting_malloc.c
                                PROPERTIES COMPILE_DEFINITIONS NETSKETCH_TEST_SANITIZED=1)
  endif()
  add_test(NAME baked_rig_engine
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch_baked_rig> -DBAKE=$<TARGET_FILE:netsketch-bake>
            -DANIMATE=$<TARGET_FILE:netsketch-animate> -DDATA=${NETSKETCH_DATA_DIR}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/baked_rig_out -P ${CMAKE_CURRENT_SOURCE_DIR}/baked_rig.cmake)
endif()

# Both in one program; the unit without exceptions first on the link line, so that without the
# ABI namespace the linker would keep its versions.
engine_build_test(netsketch_abi_mix abi_mix/without_exceptions.cpp abi_mix/with_exceptions.cpp)
set_source_files_properties(abi_mix/without_exceptions.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-exceptions>;$<$<CXX_COMPILER_ID:MSVC>:/EHs-c->")
add_test(NAME abi_mix COMMAND netsketch_abi_mix)

# -fsanitize=thread: performers on one shared rig in parallel threads (pipeline/performer.hpp).
# -O1, as ThreadSanitizer's documentation advises; GCC and Clang both ship its runtime (Debian's
# libtsan2 comes with g++-12).
# ThreadSanitizer does not combine with AddressSanitizer: a tree built under it (scripts/test.sh
# --sanitize-all) leaves this test to build/, and says so.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[a-z,]*address")
  message(STATUS "netsketch: the threads test is left out of this tree (ThreadSanitizer cannot "
                 "combine with CMAKE_CXX_FLAGS' AddressSanitizer); a tree without it runs it")
elseif(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  find_package(Threads REQUIRED)
  engine_build_test(netsketch_threads threads.cpp)
  # -g1: line tables only, enough for a report's file and line, at a fraction of -g's compile.
  target_compile_options(netsketch_threads PRIVATE -fsanitize=thread -O1 -g1)
  target_link_options(netsketch_threads PRIVATE -fsanitize=thread)
  target_link_libraries(netsketch_threads PRIVATE Threads::Threads)
  add_test(NAME threads COMMAND netsketch_threads)
  # A race is a ThreadSanitizer report, which must fail the test, not only print.
  set_tests_properties(threads PROPERTIES ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66")
endif()
