# The C interface (include/netsketch.h, src/) as its users meet it:
#   c_api_program  a plain C99 program on the static library: errors, sizes, strokes, the rest
#                  pose, a whole track, NaN frames, NULLs (c_program.c says what it checks)
#   c_api_ctypes   Python's ctypes on the shared library: every frame of a track equal to
#                  netsketch-animate's landmarks.csv for the same inputs, to float rounding, on
#                  the rig built from the files and on the one netsketch-bake writes
enable_language(C)
# netsketch_c_test_program(NAME SOURCE...): a plain C99 program on the C library, with our
# warnings and the shared helpers (track_text.h); tests/readme's C snippet uses it too.
function(netsketch_c_test_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE netsketch::c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/c_api)
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${NETSKETCH_WERROR}>:-Werror>)
    target_link_libraries(${name} PRIVATE m)
  endif()
endfunction()
netsketch_c_test_program(netsketch_c_program c_program.c counting_malloc.c)
# A tree built under a sanitizer (scripts/test.sh --sanitize-all): its runtime owns malloc, so the
# C program does not count allocations there (and says so); the no-malloc test covers them.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize" OR CMAKE_EXE_LINKER_FLAGS MATCHES "-fsanitize")
  set_source_files_properties(counting_malloc.c PROPERTIES COMPILE_DEFINITIONS NETSKETCH_TEST_SANITIZED=1)
endif()
# With netsketch-bake built, the program also loads a rig it baked from the same sources.
if(TARGET netsketch-bake)
  add_test(NAME c_api_bake
    COMMAND netsketch-bake --sketch ${NETSKETCH_DATA_DIR}/london/sketch/001.tem
            --landmarks ${NETSKETCH_DATA_DIR}/london/neutral/001.pts --data ${NETSKETCH_DATA_DIR}
            --k 10 --lambda 0.1 --out ${CMAKE_CURRENT_BINARY_DIR}/c_api.rig)
  set_tests_properties(c_api_bake PROPERTIES FIXTURES_SETUP c_api_rig)
  set(baked_rig ${CMAKE_CURRENT_BINARY_DIR}/c_api.rig)
  set(bake_argument --bake $<TARGET_FILE:netsketch-bake>)
endif()
add_test(NAME c_api_program
  COMMAND netsketch_c_program ${NETSKETCH_DATA_DIR} ${NETSKETCH_DATA_DIR}/tracks/pyfeat_man.lm68.txt ${baked_rig})
if(TARGET netsketch-bake)
  set_tests_properties(c_api_program PROPERTIES FIXTURES_REQUIRED c_api_rig)
endif()

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "netsketch: python3 not found: the c_api_ctypes test is left out (Debian: python3, "
                 "or scripts/install-deps.sh)")
elseif(NOT TARGET netsketch-animate)
  message(STATUS "netsketch: the c_api_ctypes test needs netsketch-animate (NETSKETCH_BUILD_EXAMPLES)")
else()
  add_test(NAME c_api_ctypes
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/ctypes_check.py
            --library $<TARGET_FILE:netsketch_c_shared> --animate $<TARGET_FILE:netsketch-animate>
            --data ${NETSKETCH_DATA_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/ctypes_out
            ${bake_argument})
endif()

# The installed C package from a C-only project (tests/consumers/run_consumer.cmake, c_package).
add_test(NAME consumer_c_package
  COMMAND ${CMAKE_COMMAND} -DMODE=c_package -DNETSKETCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DNETSKETCH_BINARY_DIR=${PROJECT_BINARY_DIR} -DDATA_DIR=${NETSKETCH_DATA_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_c_package
          -P ${PROJECT_SOURCE_DIR}/tests/consumers/run_consumer.cmake)
set_tests_properties(consumer_c_package PROPERTIES LABELS packaging)
