# netsketch_optimised_in_debug(TARGET FLAG...): in a Debug (or untyped) build TARGET compiles
# with -O2 and FLAGs anyway, after the build type's flags on the command line, so these win: a
# debug build that links it runs the library's code at full speed.
function(netsketch_optimised_in_debug target)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    return()
  endif()
  get_property(multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
  if(multi_config)
    target_compile_options(${target} PRIVATE "$<$<CONFIG:Debug>:-O2;${ARGN}>")
  elseif(NOT CMAKE_BUILD_TYPE OR CMAKE_BUILD_TYPE STREQUAL "Debug")
    target_compile_options(${target} PRIVATE -O2 ${ARGN})
  endif()
endfunction()

# netsketch::compiled: the offline set-up of the shipped levels (TransferContext's construction,
# every level's prepare()) instantiated for float and double, one unit each so they build in
# parallel. A target that links it gets NETSKETCH_COMPILED_LEVELS, under which the headers
# declare those functions `extern template`: its units call these instead of compiling them
# (g++ -O2: 18 s instead of 62 for a unit that builds the following transfer and steps it;
# docs/design.md, "Compiled set-up"). Built with
# the project's flags (exceptions, NDEBUG): only -O2 is added in a Debug build, which changes no
# function's definition, so the debug units' inline copies and the library's are the same code.
# Excluded from `all`: built only when a target links it, so a tree that does not (the
# benchmarks, the sanitizer suite, an engine that does not ask for it) spends nothing on it.
foreach(scalar float double)
  add_library(netsketch_compiled_${scalar} OBJECT EXCLUDE_FROM_ALL compiled_setup.cpp)
  target_link_libraries(netsketch_compiled_${scalar} PRIVATE netsketch::netsketch)
  target_compile_definitions(netsketch_compiled_${scalar} PRIVATE NETSKETCH_COMPILED_LEVELS
                                                                  NETSKETCH_COMPILED_SCALAR=${scalar})
  set_target_properties(netsketch_compiled_${scalar} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  netsketch_warnings(netsketch_compiled_${scalar})
  netsketch_optimised_in_debug(netsketch_compiled_${scalar})
endforeach()
add_library(netsketch_compiled STATIC EXCLUDE_FROM_ALL $<TARGET_OBJECTS:netsketch_compiled_float>
                                                       $<TARGET_OBJECTS:netsketch_compiled_double>)
target_link_libraries(netsketch_compiled PUBLIC netsketch::netsketch)
target_compile_definitions(netsketch_compiled INTERFACE NETSKETCH_COMPILED_LEVELS)
set_target_properties(netsketch_compiled PROPERTIES LINKER_LANGUAGE CXX)
add_library(netsketch::compiled ALIAS netsketch_compiled)
if(NOT NETSKETCH_BUILD_C_API)
  return()
endif()

# The C interface (include/netsketch.h): one compile of src/c_api.cpp, linked twice, into
# netsketch_c (static) and netsketch_c_shared (libnetsketch_c.so). Both are built optimised and
# with exceptions whatever the including project's flags: an engine's debug build links them and
# steps at full speed, and an engine built with -fno-exceptions still gets set-up errors as
# statuses and messages (the exceptions stop at the C boundary, inside this file).
add_library(netsketch_c_objects OBJECT c_api.cpp)
target_link_libraries(netsketch_c_objects PRIVATE netsketch::netsketch)
target_compile_definitions(netsketch_c_objects PRIVATE NETSKETCH_C_SHARED)
set_target_properties(netsketch_c_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON        # the same objects serve the shared library
  CXX_VISIBILITY_PRESET hidden        # only the netsketch_* functions are exported
  VISIBILITY_INLINES_HIDDEN ON)
netsketch_warnings(netsketch_c_objects)
# -O2 and NDEBUG in a Debug (or untyped) build; exceptions on under an engine's -fno-exceptions.
# (Its own copy of the levels' set-up, not netsketch::compiled's: that one is built with the
# project's flags, which may be an engine's -fno-exceptions.)
netsketch_optimised_in_debug(netsketch_c_objects -DNDEBUG)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(netsketch_c_objects PRIVATE -fexceptions)
elseif(MSVC)
  target_compile_options(netsketch_c_objects PRIVATE /EHsc)
endif()

foreach(kind STATIC SHARED)
  if(kind STREQUAL "STATIC")
    set(name netsketch_c)
  else()
    set(name netsketch_c_shared)
  endif()
  add_library(${name} ${kind} $<TARGET_OBJECTS:netsketch_c_objects>)
  target_include_directories(${name} ${netsketch_include_kind} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
endforeach()
# A C program links the static library with the C compiler's driver, which does not add the C++
# runtime the library's objects need (__gxx_personality_v0, operator new): name it for them. A
# C++ program links it anyway; the names repeat harmlessly.
set(netsketch_cxx_runtime "")
foreach(lib ${CMAKE_CXX_IMPLICIT_LINK_LIBRARIES})
  if(lib MATCHES "^(stdc\\+\\+|c\\+\\+|c\\+\\+abi|m)$")
    list(APPEND netsketch_cxx_runtime ${lib})
  endif()
endforeach()
target_link_libraries(netsketch_c INTERFACE ${netsketch_cxx_runtime})
# netsketch::c and netsketch::c_shared, in this tree and installed alike.
add_library(netsketch::c ALIAS netsketch_c)
add_library(netsketch::c_shared ALIAS netsketch_c_shared)
set_target_properties(netsketch_c PROPERTIES EXPORT_NAME c)
set_target_properties(netsketch_c_shared PROPERTIES EXPORT_NAME c_shared)
target_compile_definitions(netsketch_c_shared INTERFACE NETSKETCH_C_SHARED)
if(NOT WIN32)
  # libnetsketch_c.so beside libnetsketch_c.a (on Windows the import library would clash).
  set_target_properties(netsketch_c_shared PROPERTIES OUTPUT_NAME netsketch_c)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE AND NOT WIN32)
  target_link_options(netsketch_c_shared PRIVATE
    "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/netsketch_c.map")
  set_property(TARGET netsketch_c_shared APPEND PROPERTY LINK_DEPENDS
    "${CMAKE_CURRENT_SOURCE_DIR}/netsketch_c.map")
endif()
set_target_properties(netsketch_c_shared PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

if(NETSKETCH_INSTALL)
  install(TARGETS netsketch_c netsketch_c_shared EXPORT netsketchCTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${PROJECT_SOURCE_DIR}/include/netsketch.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT netsketchCTargets NAMESPACE netsketch::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/netsketch_c FILE netsketch_cConfig.cmake)
endif()
