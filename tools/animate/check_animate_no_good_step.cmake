# ctest: a run in which no frame can be animated. London sketch 001 with one stroke point moved
# to x = 1e300: level 3's warp of that point is not finite, so every step fails (and the old
# tool exited 0 with the still neutral sketch). The run must exit non-zero saying that no frame
# could be animated, and leave no DONE and no landmarks.csv. (Failed steps among good ones are
# only reported: the other tests' real tracks animate with 0 failed steps.)
file(REMOVE_RECURSE ${OUT})
file(STRINGS ${DATA}/london/sketch/001.tem lines)
list(GET lines 1 point)
string(REGEX REPLACE "^[^\t ]+" "1e300" far "${point}")
list(REMOVE_AT lines 1)
list(INSERT lines 1 "${far}")
list(JOIN lines "\n" tem)
file(WRITE ${OUT}/far.tem "${tem}\n")
execute_process(
  COMMAND ${EXE} --track ${DATA}/tracks/pyfeat_man.lm68.txt --max-frames 20 --levels 1,3
          --sketch ${OUT}/far.tem --landmarks ${DATA}/london/neutral/001.pts --data ${DATA}
          --out ${OUT}/run
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("rc ${rc}\n${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "exit 0 although no frame could be animated")
endif()
if(NOT err MATCHES "error: no frame could be animated: all 20 steps failed \\(the first: frame 0: ")
  message(FATAL_ERROR "the error does not say that no frame could be animated")
endif()
foreach(f DONE landmarks.csv animation.html)
  if(EXISTS ${OUT}/run/${f})
    message(FATAL_ERROR "${f} written by a run that animated nothing")
  endif()
endforeach()
message("no good step: exit ${rc} with the reason, no DONE")
