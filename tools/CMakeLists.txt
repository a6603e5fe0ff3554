# Command-line tools: netsketch-eval (the paper's model experiments).
add_executable(netsketch-eval eval/main.cpp)
target_link_libraries(netsketch-eval PRIVATE netsketch::netsketch Threads::Threads)
target_compile_definitions(netsketch-eval PRIVATE NETSKETCH_EXAMPLES_DATA_DIR="${NETSKETCH_DATA_DIR}")
netsketch_warnings(netsketch-eval)

if(NETSKETCH_BUILD_TESTS)
  # End to end on a subset of the real London pairs: the CSV and plot must appear, and at
  # variance 16 NET must beat the morphable model and the noisy input (checked in the script).
  add_test(NAME tool_eval_noise
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch-eval>
            -DDATA=${NETSKETCH_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/eval_out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/eval/check_noise.cmake)
endif()
