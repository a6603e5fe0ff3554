# ctest: netsketch-animate's batch mode, 2 tracks x 2 London sketches, 40 frames each. Fails
# unless every job wrote its directory (40 frame SVGs, 40 finite landmarks.csv rows), batch.csv
# has a row per job, every job's report came out in one piece under its name, and the option
# errors of a batch name what is wrong.
file(REMOVE_RECURSE ${OUT})
set(tracks pexels_woman pyfeat_man)
set(sketches 001 002)
set(args --data ${DATA} --max-frames 40 --out ${OUT})
foreach(t ${tracks})
  list(APPEND args --track ${DATA}/tracks/${t}.lm68.txt)
endforeach()
foreach(s ${sketches})
  list(APPEND args --sketch ${DATA}/london/sketch/${s}.tem --landmarks ${DATA}/london/neutral/${s}.pts)
endforeach()
execute_process(COMMAND ${EXE} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "netsketch-animate (batch) failed (${rc})")
endif()

foreach(t ${tracks})
  foreach(s ${sketches})
    set(job ${t}.lm68__${s})
    file(GLOB frames ${OUT}/${job}/frames/frame_*.svg)
    list(LENGTH frames written)
    if(NOT written EQUAL 40)
      message(FATAL_ERROR "${job}: ${written} frame SVGs, expected 40")
    endif()
    file(STRINGS ${OUT}/${job}/landmarks.csv rows REGEX "^[0-9]")
    list(LENGTH rows row_count)
    if(NOT row_count EQUAL 40)
      message(FATAL_ERROR "${job}: ${row_count} landmarks.csv rows, expected 40")
    endif()
    file(READ ${OUT}/${job}/landmarks.csv csv)
    if(csv MATCHES "nan|inf")
      message(FATAL_ERROR "${job}: landmarks.csv has a non-finite value")
    endif()
    if(NOT out MATCHES "${job}: 40 frames, 0 failed steps")
      message(FATAL_ERROR "${job}: no report line '40 frames, 0 failed steps'")
    endif()
  endforeach()
endforeach()

file(STRINGS ${OUT}/batch.csv lines REGEX "^[^#]")
list(LENGTH lines line_count)
list(GET lines 0 header)
if(NOT header MATCHES "^track,sketch,frames,failed_steps,mouth_correlation,identity_ours,identity_blanz,")
  message(FATAL_ERROR "batch.csv: unexpected header '${header}'")
endif()
if(NOT line_count EQUAL 5)
  math(EXPR row_count "${line_count} - 1")
  message(FATAL_ERROR "batch.csv: ${row_count} rows, expected 4")
endif()
file(READ ${OUT}/batch.csv csv)
if(csv MATCHES "nan|inf")
  message(FATAL_ERROR "batch.csv has a non-finite value")
endif()

# Each job's report is one block of lines: the prefixes change exactly 3 times.
string(REPLACE "\n" ";" out_lines "${out}")
set(blocks "")
set(last "")
foreach(line ${out_lines})
  if(line MATCHES "^([A-Za-z0-9_.-]+__[A-Za-z0-9_.-]+): " AND NOT CMAKE_MATCH_1 STREQUAL last)
    set(last ${CMAKE_MATCH_1})
    list(APPEND blocks ${last})
  endif()
endforeach()
list(LENGTH blocks block_count)
if(NOT block_count EQUAL 4)
  message(FATAL_ERROR "the job reports interleave or are missing: blocks ${blocks}")
endif()

# Errors: unpaired sketches and landmarks, and one track's frame numbers given to several.
execute_process(
  COMMAND ${EXE} --track ${DATA}/tracks/pyfeat_man.lm68.txt --data ${DATA} --out ${OUT}/bad
          --sketch ${DATA}/london/sketch/001.tem --sketch ${DATA}/london/sketch/002.tem
          --landmarks ${DATA}/london/neutral/001.pts
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "2 --sketch and 1 --landmarks")
  message(FATAL_ERROR "mismatched --sketch/--landmarks: rc ${rc}, message: ${err}")
endif()
execute_process(
  COMMAND ${EXE} --track ${DATA}/tracks/pyfeat_man.lm68.txt --track ${DATA}/tracks/pexels_woman.lm68.txt
          --sketch ${DATA}/london/sketch/001.tem --landmarks ${DATA}/london/neutral/001.pts
          --neutral-frame 10 --data ${DATA} --out ${OUT}/bad
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--neutral-frame: frame numbers of one track, but 2 --track files")
  message(FATAL_ERROR "--neutral-frame with 2 tracks: rc ${rc}, message: ${err}")
endif()
