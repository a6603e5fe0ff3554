# ctest: the SVG sketch path end to end. netsketch-animate on a London .tem template writes the
# sketch as sketch.svg; animating that SVG (with the same .pts) must give byte-identical frames
# and landmarks, so the SVG writer, the strict SVG reader and the tool agree on every point.
file(REMOVE_RECURSE ${OUT})
set(common --track ${DATA}/tracks/pyfeat_man.lm68.txt --landmarks ${DATA}/london/neutral/014.pts
           --data ${DATA} --max-frames 60)
execute_process(COMMAND ${EXE} ${common} --sketch ${DATA}/london/sketch/014.tem --out ${OUT}/tem
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}/tem/sketch.svg)
  message(FATAL_ERROR "netsketch-animate on the .tem failed (${rc}) or wrote no sketch.svg")
endif()
execute_process(COMMAND ${EXE} ${common} --sketch ${OUT}/tem/sketch.svg --out ${OUT}/svg
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "netsketch-animate on its own sketch.svg failed (${rc})")
endif()
file(GLOB frames RELATIVE ${OUT}/tem/frames ${OUT}/tem/frames/frame_*.svg)
list(LENGTH frames count)
if(NOT count EQUAL 60)
  message(FATAL_ERROR "${count} frames from the .tem run, expected 60")
endif()
foreach(f IN LISTS frames ITEMS ../landmarks.csv ../sketch.svg)
  file(SHA256 ${OUT}/tem/frames/${f} a)
  if(NOT EXISTS ${OUT}/svg/frames/${f})
    message(FATAL_ERROR "the SVG run wrote no ${f}")
  endif()
  file(SHA256 ${OUT}/svg/frames/${f} b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "${f} differs between the .tem and the SVG sketch")
  endif()
endforeach()
message("60 frames, landmarks.csv and sketch.svg identical from the .tem and from its SVG")
