# ctest: an engine's runtime on a baked rig (baked_rig.cpp, built with -fno-exceptions -fno-rtti
# -ffast-math). netsketch-bake writes a rig from London sketch 001 with netsketch-animate's
# defaults; netsketch-animate --rig animates the py-feat track from its first frame; the engine
# program loads the same rig and must step every frame to the same landmarks, allocate nothing
# per step and refuse a NaN frame, and the rig it builds itself from the data files must step
# exactly as the baked one (it checks and says so).
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(track ${DATA}/tracks/pyfeat_man.lm68.txt)
file(STRINGS ${track} first LIMIT_COUNT 1)
string(REGEX MATCH "^[0-9]+" first_frame "${first}")
include(${CMAKE_CURRENT_LIST_DIR}/../cmake/run_step.cmake)
run_step(netsketch-bake ${BAKE} --sketch ${DATA}/london/sketch/001.tem --landmarks ${DATA}/london/neutral/001.pts
    --data ${DATA} --out ${OUT}/engine.rig)
run_step("netsketch-animate --rig" ${ANIMATE} --track ${track} --rig ${OUT}/engine.rig --neutral-frame ${first_frame}
    --frame-svgs none --out ${OUT}/animate)
run_step("the engine program" ${EXE} ${OUT}/engine.rig ${track} ${OUT}/animate/landmarks.csv ${DATA})
