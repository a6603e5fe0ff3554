# ctest: a sketch that no frame could animate. London sketch 001 with one stroke point moved to
# x = 1e300: the old tool read it, every step failed (level 3's warp of that point is not
# finite) and it exited 0 with the still neutral sketch. The .tem reader now refuses it where it
# is read (netsketch::max_coordinate): the run must exit non-zero naming the file, the line and
# the limit, and leave no DONE and no landmarks.csv. (The tool's own rule for a run whose steps
# all fail, exit 1 "no frame could be animated", is not reached by any input the readers accept
# that we know of: the neutral and known-expression frames are always animated and succeed.)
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
if(NOT err MATCHES "error: [^\n]*far.tem:2: point 0: x is '1e300', outside \\[-1e\\+06, 1e\\+06\\] px")
  message(FATAL_ERROR "the error does not name the file, the line and the coordinate limit")
endif()
foreach(f DONE landmarks.csv animation.html)
  if(EXISTS ${OUT}/run/${f})
    message(FATAL_ERROR "${f} written by a run that animated nothing")
  endif()
endforeach()
message("a sketch no frame could animate: exit ${rc} naming far.tem:2, no DONE")
