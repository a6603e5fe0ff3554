# ctest: a write error. netsketch-animate under a 200 KB file size limit (ulimit -f 200, as a
# full disk would stop it): 200 frames of landmarks.csv (about 480 KB) cannot be written. The
# run must exit non-zero with an error naming landmarks.csv and the system's reason (EFBIG: the
# tool ignores SIGXFSZ, which would otherwise kill it mid-file), and leave no landmarks.csv, no
# DONE and no .partial file: nothing that looks complete.
file(REMOVE_RECURSE ${OUT})
execute_process(
  COMMAND bash -c "ulimit -f 200; exec \"$0\" \"$@\"" ${EXE}
          --track ${DATA}/tracks/pexels_woman.lm68.txt --max-frames 200 --levels 1
          --sketch ${DATA}/london/sketch/001.tem --landmarks ${DATA}/london/neutral/001.pts
          --data ${DATA} --out ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("rc ${rc}\n${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "netsketch-animate exited 0 although landmarks.csv could not be written")
endif()
if(NOT err MATCHES "error: [^\n]*landmarks\\.csv: writing failed \\(File too large\\)")
  message(FATAL_ERROR "the error does not name landmarks.csv and the reason")
endif()
foreach(f landmarks.csv DONE animation.html contact_sheet.svg measures.svg)
  if(EXISTS ${OUT}/${f})
    message(FATAL_ERROR "${f} exists after the failed run")
  endif()
endforeach()
file(GLOB_RECURSE partial ${OUT}/*.partial)
if(partial)
  message(FATAL_ERROR "partial files left: ${partial}")
endif()
message("the write error named landmarks.csv, exit ${rc}, nothing complete-looking left")
