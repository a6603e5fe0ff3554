# ctest compiled_setup: -DNM=nm -DOBJECT=<probe.cpp's object> -DLIBRARY=<libnetsketch_compiled.a>.
# Each function src/compiled_setup.cpp instantiates, for float and double, must be undefined (U)
# in the probe's object and defined (T or W) in the library: the unit linked with
# netsketch::compiled calls the library's copy and compiles none of its own.
foreach(v NM OBJECT LIBRARY)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_compiled_setup.cmake: -D${v}=... is required")
  endif()
endforeach()
function(symbols file out)
  execute_process(COMMAND ${NM} -C ${file} OUTPUT_VARIABLE text RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} -C ${file} failed (${rc}): ${err}")
  endif()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()
symbols(${OBJECT} probe)
symbols(${LIBRARY} library)
set(failures 0)
foreach(s float double)
  set(offset "Offset<${s}, -1, 2> ?")
  set(tps "ThinPlateSpline<${s}, -1, 2> ?")
  # The constructor by its first parameter, so a copy or move constructor never stands in for it.
  foreach(name "TransferContext<${s}>::TransferContext\\([a-z_:0-9]*RigInputs<${s}>"
               "StructureLevel<${s}>::prepare\\("
               "ComponentLevel<[a-z_:0-9]*${offset}>::prepare\\("
               "ComponentLevel<[a-z_:0-9]*${tps}>::prepare\\("
               "ComponentRefinementLevel<[a-z_:0-9]*${offset}>::prepare\\("
               "ComponentRefinementLevel<[a-z_:0-9]*${tps}>::prepare\\("
               "RenderLevel<${s}>::prepare\\(")
    if(NOT probe MATCHES "\n *U [a-z_:0-9]*${name}")
      message(SEND_ERROR "probe.cpp's object does not call ${name} as an undefined symbol")
      math(EXPR failures "${failures} + 1")
    endif()
    if(probe MATCHES "\n[0-9a-f]+ [TtWw] [a-z_:0-9]*${name}")
      message(SEND_ERROR "probe.cpp's object compiled its own ${name}: it should be the library's")
      math(EXPR failures "${failures} + 1")
    endif()
    if(NOT library MATCHES "\n[0-9a-f]+ [TW] [a-z_:0-9]*${name}")
      message(SEND_ERROR "libnetsketch_compiled does not define ${name}")
      math(EXPR failures "${failures} + 1")
    endif()
  endforeach()
endforeach()
if(failures GREATER 0)
  message(FATAL_ERROR "compiled_setup: ${failures} failure(s)")
endif()
message(STATUS "compiled_setup: the probe calls each of the 14 set-up functions from the library")
