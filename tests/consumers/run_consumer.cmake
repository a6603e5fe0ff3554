# Builds and runs a small consumer project against netsketch, the way a user would.
# MODE=find_package: a plain top-level configure of netsketch with neither doctest nor Google
#   Benchmark to be found (it must still configure, saying what it skips), installed to a
#   scratch prefix, then find_package(netsketch).
# MODE=add_subdirectory: the consumer brings its own Eigen target and pulls the source tree in
#   with add_subdirectory(); netsketch must not look for Eigen, must give its include directory
#   as a system one (-isystem: the consumer's warnings are for its own code) and must not install
#   its headers with the consumer.
# MODE=c_package: this build tree (NETSKETCH_BINARY_DIR, its C interface libraries built)
#   installed to a scratch prefix, then a C-only project with find_package(netsketch_c) builds
#   tests/c_api/c_program.c on the static and on the shared library and runs both on DATA_DIR.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# run(VAR COMMAND...): runs it, fails with its output unless it succeeds; VAR gets the output.
function(run var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(${var} "${out}${err}" PARENT_SCOPE)
endfunction()

set(consumer_src ${NETSKETCH_SOURCE_DIR}/tests/consumers/${MODE})
set(prefix ${WORK_DIR}/prefix)
if(MODE STREQUAL "c_package")
  run(out ${CMAKE_COMMAND} --install ${NETSKETCH_BINARY_DIR} --prefix ${prefix})
  run(out ${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix})
  run(out ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
  foreach(kind static shared)
    run(out ${WORK_DIR}/build/consumer_${kind} ${DATA_DIR} ${DATA_DIR}/tracks/pyfeat_man.lm68.txt)
    message("consumer_${kind}: ${out}")
  endforeach()
  return()
endif()
if(MODE STREQUAL "find_package")
  # The Eigen this tree found (Eigen3_DIR), so a machine with Eigen outside the default paths
  # does not fail here for the wrong reason.
  set(eigen_hint "")
  if(EIGEN3_DIR)
    set(eigen_hint -DEigen3_DIR=${EIGEN3_DIR})
  endif()
  run(out ${CMAKE_COMMAND} -S ${NETSKETCH_SOURCE_DIR} -B ${WORK_DIR}/netsketch ${eigen_hint}
      -DCMAKE_CXX_COMPILER=${CXX} -DNETSKETCH_BUILD_EXAMPLES=OFF -DNETSKETCH_BUILD_C_API=OFF
      -DCMAKE_DISABLE_FIND_PACKAGE_doctest=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON)
  foreach(skipped "doctest not found: the tests are not built"
                  "Google Benchmark not found: the benchmarks are not built")
    string(FIND "${out}" "${skipped}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "the plain configure did not say '${skipped}':\n${out}")
    endif()
  endforeach()
  run(out ${CMAKE_COMMAND} --install ${WORK_DIR}/netsketch --prefix ${prefix})
  run(out ${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/build -DCMAKE_CXX_COMPILER=${CXX}
      -DCMAKE_PREFIX_PATH=${prefix})
else()
  run(out ${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/build -DCMAKE_CXX_COMPILER=${CXX}
      -DNETSKETCH_SOURCE_DIR=${NETSKETCH_SOURCE_DIR} -DEIGEN_INCLUDE_DIR=${EIGEN_INCLUDE_DIR}
      -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
  file(READ ${WORK_DIR}/build/compile_commands.json commands)
  string(FIND "${commands}" "-isystem ${NETSKETCH_SOURCE_DIR}/include" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "netsketch's include directory is not a system one for the consumer:\n"
                        "${commands}")
  endif()
endif()
run(out ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(out ${WORK_DIR}/build/consumer)
if(MODE STREQUAL "add_subdirectory")
  run(out ${CMAKE_COMMAND} --install ${WORK_DIR}/build --prefix ${prefix})
  if(NOT EXISTS ${prefix}/bin/consumer)
    message(FATAL_ERROR "the consumer's own install did not run: no ${prefix}/bin/consumer")
  endif()
  file(GLOB_RECURSE installed_headers ${prefix}/*.hpp)
  if(installed_headers)
    message(FATAL_ERROR "netsketch installed its headers with the consumer: ${installed_headers}")
  endif()
endif()
