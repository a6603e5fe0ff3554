function(netsketch_example name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE netsketch::netsketch)
  # The levels' set-up from netsketch::compiled, as an engine's loading code would take it
  # (docs/design.md, "Compiled set-up"): draw_from_buffers compiles in 24 s instead of 85.
  target_link_libraries(${name} PRIVATE netsketch::compiled)
  # The option parser and face drawing the tools share (tools/common/).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_compile_definitions(${name} PRIVATE NETSKETCH_EXAMPLES_DATA_DIR="${NETSKETCH_DATA_DIR}")
  netsketch_warnings(${name})
endfunction()

netsketch_example(denoise_expression)
netsketch_example(draw_from_buffers)

if(NETSKETCH_BUILD_TESTS)
  # Examples run as tests, on the real data. NET must beat the noisy input it was given at the
  # larger noise levels; the output is parsed here so a regression fails the test.
  add_test(NAME example_denoise_expression
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:denoise_expression>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/denoise_out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_denoise.cmake)
  # The engine's buffers equal the transfer's own output on every frame (the example exits 1
  # otherwise), and the frames drawn from them alone were written.
  add_test(NAME example_draw_from_buffers
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:draw_from_buffers>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/draw_out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_draw.cmake)
endif()
