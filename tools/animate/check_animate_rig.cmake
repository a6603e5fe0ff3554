# ctest: baked rigs end to end. netsketch-bake writes a rig from a London sketch with
# netsketch-animate's defaults (level 2's K and lambda cross-validated); netsketch-animate --rig
# must then give byte-identical frames, landmarks and sketch as netsketch-animate run on the
# sketch and the database files, for the default (follow) transfer and for the paper's. Bad rig
# files and options a rig fixes are refused with exit 1 and a message naming them.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(track --track ${DATA}/tracks/pyfeat_man.lm68.txt --max-frames 40)
set(sketch --sketch ${DATA}/london/sketch/014.tem --landmarks ${DATA}/london/neutral/014.pts)

include(${CMAKE_CURRENT_LIST_DIR}/../../tests/cmake/run_step.cmake)

function(same_outputs a b count)
  file(GLOB frames RELATIVE ${a}/frames ${a}/frames/frame_*.svg)
  list(LENGTH frames n)
  if(NOT n EQUAL count)
    message(FATAL_ERROR "${n} frames in ${a}, expected ${count}")
  endif()
  foreach(f IN LISTS frames ITEMS ../landmarks.csv ../sketch.svg ../DONE)
    if(NOT EXISTS ${b}/frames/${f})
      message(FATAL_ERROR "${b}: no ${f}")
    endif()
    file(SHA256 ${a}/frames/${f} ha)
    file(SHA256 ${b}/frames/${f} hb)
    if(NOT ha STREQUAL hb)
      message(FATAL_ERROR "${f} differs between ${a} and ${b}")
    endif()
  endforeach()
endfunction()

foreach(method follow paper)
  set(options --method ${method})
  if(method STREQUAL "paper")
    list(APPEND options --deformation tps)  # the paper's F_i, and its level 1
  endif()
  run_step("netsketch-bake (${method})" ${BAKE} ${sketch} ${options} --data ${DATA} --out ${OUT}/${method}.rig)
  if(NOT run_output MATCHES "wrote .*${method}.rig: [0-9]+ bytes" OR NOT run_output MATCHES "level 2: mouth +K [0-9]+, lambda")
    message(FATAL_ERROR "netsketch-bake did not report the rig and level 2's choice")
  endif()
  run_step("netsketch-animate (${method}, from the files)" ${EXE} ${track} ${sketch} ${options} --data ${DATA}
      --out ${OUT}/${method}_files)
  run_step("netsketch-animate --rig (${method})" ${EXE} ${track} --rig ${OUT}/${method}.rig --out ${OUT}/${method}_rig)
  if(NOT run_output MATCHES "rig: .*--method ${method}")
    message(FATAL_ERROR "netsketch-animate --rig did not say which rig it animates")
  endif()
  same_outputs(${OUT}/${method}_files ${OUT}/${method}_rig 40)
  message("${method}: 40 frames, landmarks.csv, sketch.svg identical from the files and from the baked rig")
endforeach()

# Refusals: each exits 1 and names what is wrong.
function(refused what expected)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 1 OR NOT err MATCHES "${expected}")
    message(FATAL_ERROR "${what}: expected exit 1 and a message matching '${expected}', got ${rc}:\n${out}${err}")
  endif()
  message("refused as expected (${what}): ${err}")
endfunction()
file(SIZE ${OUT}/follow.rig rig_size)
math(EXPR half "${rig_size} / 2")
execute_process(COMMAND head -c ${half} ${OUT}/follow.rig OUTPUT_FILE ${OUT}/truncated.rig)
refused("a truncated rig" "--rig: rig file .*truncated.rig: at byte 16: .* \\(truncated\\)"
        ${EXE} ${track} --rig ${OUT}/truncated.rig --out ${OUT}/bad)
refused("a file that is not a rig" "not a rig file" ${EXE} ${track} --rig ${DATA}/london/neutral/014.pts --out ${OUT}/bad)
refused("a missing rig" "cannot open" ${EXE} ${track} --rig ${OUT}/none.rig --out ${OUT}/bad)
refused("--rig with --method" "--method: the rig file \\(--rig\\) fixes it"
        ${EXE} ${track} --rig ${OUT}/follow.rig --method paper --out ${OUT}/bad)
refused("--rig with --sketch" "--sketch: the rig file \\(--rig\\) holds the sketch"
        ${EXE} ${track} --rig ${OUT}/follow.rig ${sketch} --out ${OUT}/bad)
refused("netsketch-bake without --out" "--out: required" ${BAKE} ${sketch} --data ${DATA})
refused("netsketch-bake into a missing directory" "--out: .*missing/x.rig.partial: cannot open for writing"
        ${BAKE} ${sketch} --data ${DATA} --k 5 --lambda 0.1 --out ${OUT}/missing/x.rig)
if(EXISTS ${OUT}/missing)
  message(FATAL_ERROR "netsketch-bake created the missing directory")
endif()
