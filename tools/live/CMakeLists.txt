# netsketch-live: a tracker in, the page and VMC out (tools/live/main.cpp). It runs the rig
# through the C interface's shared library, so it compiles in seconds: the animation is compiled
# once, in src/.
add_executable(netsketch-live main.cpp)
target_link_libraries(netsketch-live PRIVATE netsketch::netsketch netsketch::c_shared PkgConfig::HTTPLIB
                                             Threads::Threads)
target_compile_definitions(netsketch-live PRIVATE NETSKETCH_EXAMPLES_DATA_DIR="${NETSKETCH_DATA_DIR}")
netsketch_warnings(netsketch-live)

if(NETSKETCH_BUILD_TESTS)
  # End to end on loopback: a shipped track replayed as OpenSeeFace packets, the page in headless
  # Chromium (screenshots against the record), a VMC receiver, the parameters, the refusals
  # (check_live.py says what it checks). Chromium is scripts/install-deps.sh's; without it the
  # test says SKIPPED.
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME tool_live
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_live.py $<TARGET_FILE:netsketch-live>
              ${NETSKETCH_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/live_out)
    # Timed screenshots and a replay at the track's pace: nothing else on the cores meanwhile.
    set_tests_properties(tool_live PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:" RUN_SERIAL TRUE TIMEOUT 300)
  endif()
endif()
