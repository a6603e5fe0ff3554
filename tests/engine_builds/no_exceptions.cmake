# Runs tests/engine_builds/no_exceptions.cpp's executable (EXE) in each mode: "status" must print ok and exit
# 0; "setup" and "parse" must fail (abort) with netsketch's message on stderr; "hook" must end
# with its handler's exit code and log line.
function(expect mode want_ok message)
  execute_process(COMMAND ${EXE} ${mode} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(want_ok AND NOT rc EQUAL 0)
    message(FATAL_ERROR "${mode}: expected exit 0, got '${rc}'\n${out}${err}")
  endif()
  if(NOT want_ok AND rc EQUAL 0)
    message(FATAL_ERROR "${mode}: expected a failure (abort), got exit 0\n${out}${err}")
  endif()
  string(FIND "${out}${err}" "${message}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${mode}: expected '${message}' in the output, got:\n${out}${err}")
  endif()
endfunction()
expect(status TRUE "ok")
expect(setup FALSE "netsketch: source neutral: expected 68 landmarks, got 3")
expect(parse FALSE "netsketch: face.pts:1: expected 'version: 1'")
# The handler's own exit code, not an abort: the engine had the last word.
execute_process(COMMAND ${EXE} hook RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 42)
  message(FATAL_ERROR "hook: expected the handler's exit code 42, got '${rc}'\n${out}${err}")
endif()
string(FIND "${err}" "engine log: set-up error (kind 1, status -1): face.pts:1: expected 'version: 1'" at)
if(at EQUAL -1)
  message(FATAL_ERROR "hook: expected the engine's log line on stderr, got:\n${out}${err}")
endif()
