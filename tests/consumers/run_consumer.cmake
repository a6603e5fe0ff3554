# Builds and runs a small consumer project against netsketch, the way a user would.
# MODE=find_package: install netsketch to a scratch prefix, then find_package(netsketch).
# MODE=add_subdirectory: the consumer pulls the source tree in with add_subdirectory().
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()

set(consumer_src ${NETSKETCH_SOURCE_DIR}/tests/consumers/${MODE})
if(MODE STREQUAL "find_package")
  run(${CMAKE_COMMAND} --install ${NETSKETCH_BINARY_DIR} --prefix ${WORK_DIR}/prefix)
  run(${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/build -DCMAKE_CXX_COMPILER=${CXX}
      -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
else()
  run(${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/build -DCMAKE_CXX_COMPILER=${CXX}
      -DNETSKETCH_SOURCE_DIR=${NETSKETCH_SOURCE_DIR})
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer)
