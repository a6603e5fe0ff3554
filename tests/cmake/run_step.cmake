# For the ctest scripts run with cmake -P: run_step(WHAT COMMAND...) runs the command, prints its
# output, stops the script naming WHAT when it exits non-zero, and leaves its output (stdout then
# stderr) in run_output for the caller's checks.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc})")
  endif()
  set(run_output "${out}${err}" PARENT_SCOPE)
endfunction()
