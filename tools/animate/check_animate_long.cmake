# ctest: memory flat in the track's length. A track of FRAMES frames (pyfeat_man's 72 lines
# repeated with increasing frame numbers, about 550 bytes a line, generated here and removed
# after) under a LIMIT_MB address-space limit (ulimit -v): the old tool, which held the whole
# track and every frame's rows, needed about 25 KB per frame. The frame choice streams all the
# frames (twice); the animation takes every STEP-th line (--frame-step: each still read) and
# writes no frame SVG (--frame-svgs none). Must complete: exit 0, DONE, the frame choice of
# pyfeat_man's own frames, landmarks.csv with a row per animated frame.
# tool_animate_long: 10^6 frames under 1.5 GB (the old tool: 25 GB), label "long" (about a minute
# here; scripts/test.sh --long runs it). tool_animate_memory: 2 x 10^4 frames under 250 MB (the
# old tool: 500 MB), in every run.
foreach(v FRAMES STEP LIMIT_MB)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_animate_long.cmake: -D${v}= is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
string(TIMESTAMP start "%s")
set(track ${OUT}/generated.lm68.txt)
execute_process(
  COMMAND awk -v n=${FRAMES}
          "{ rest[NR - 1] = substr($0, index($0, \" \")) } END { for (i = 0; i < n; i++) print i rest[i % NR] }"
          ${DATA}/tracks/pyfeat_man.lm68.txt
  OUTPUT_FILE ${track} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cannot generate ${track} (${rc})")
endif()
# The memory cap: the address space (ulimit -v), or under AddressSanitizer (-DASAN=1), whose
# shadow memory needs terabytes of address space, its own resident-memory cap.
if(ASAN)
  set(cap "export ASAN_OPTIONS=\"$ASAN_OPTIONS:hard_rss_limit_mb=${LIMIT_MB}\"")
else()
  math(EXPR limit_kb "${LIMIT_MB} * 1000")
  set(cap "ulimit -v ${limit_kb}")
endif()
execute_process(
  COMMAND bash -c "${cap}; exec \"$0\" \"$@\"" ${EXE} --track ${track}
          --sketch ${DATA}/london/sketch/001.tem --landmarks ${DATA}/london/neutral/001.pts
          --data ${DATA} --levels 1 --frame-step ${STEP} --frame-svgs none --out ${OUT}/run
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(TIMESTAMP end "%s")
math(EXPR seconds "${end} - ${start}")
string(REGEX REPLACE "[^\n]*\r" "" err "${err}")  # the progress line
message("${out}${err}\n(${seconds} s with the track's generation)")
file(REMOVE ${track})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "netsketch-animate on ${FRAMES} frames under a ${LIMIT_MB} MB limit failed (${rc})")
endif()
if(NOT EXISTS ${OUT}/run/DONE)
  message(FATAL_ERROR "no DONE")
endif()
# The chosen rest frame is pyfeat_man's own (its choice on 72 frames: 15, the first of the
# repeats: RestPose learns from the track's first 16384 frames, copies of the same 72).
if(NOT out MATCHES "neutral frame 15 ")
  message(FATAL_ERROR "unexpected frame choice")
endif()
if(NOT out MATCHES "([0-9]+) frames \\(every ${STEP} of ${FRAMES} track lines")
  message(FATAL_ERROR "no report of the animated frames")
endif()
set(animated ${CMAKE_MATCH_1})
file(STRINGS ${OUT}/run/landmarks.csv rows REGEX "^[0-9]")
list(LENGTH rows row_count)
math(EXPR at_least "${FRAMES} / ${STEP}")
if(NOT row_count EQUAL animated OR animated LESS at_least)
  message(FATAL_ERROR "landmarks.csv: ${row_count} rows for ${animated} animated frames")
endif()
file(REMOVE_RECURSE ${OUT})
