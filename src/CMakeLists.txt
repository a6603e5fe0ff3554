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
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # After the build type's flags on the command line, so these win: -O2 and NDEBUG in a Debug
  # (or untyped) build, exceptions on under an engine's -fno-exceptions.
  get_property(netsketch_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
  if(netsketch_multi_config)
    target_compile_options(netsketch_c_objects PRIVATE "$<$<CONFIG:Debug>:-O2;-DNDEBUG>")
  elseif(NOT CMAKE_BUILD_TYPE OR CMAKE_BUILD_TYPE STREQUAL "Debug")
    target_compile_options(netsketch_c_objects PRIVATE -O2 -DNDEBUG)
  endif()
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
