# Runs tests/engine_builds/no_exceptions.cpp's executable (EXE) in each mode: "status" must print ok and exit
# 0; "setup" and "parse" must fail (abort) with netsketch's message on stderr.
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
