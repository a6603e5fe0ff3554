# The README's snippets, compiled exactly as printed and run on the data, from the folder that
# holds it (the snippets name data/london, as a user in a clone would; extract_snippets.py copies
# them out at build time, and a README snippet it does not know, or one gone, is a build error
# naming the README's line):
#   readme_snippets   the C++ snippets (NET, the hierarchy with a second performer and live, the
#                     QP), each checked for what it must have done (snippets.cpp)
#   readme_c_snippet  the C snippet, on a rig built from the data files
#   readme_c_snippet_baked  the same on the rig netsketch-bake wrote (tests/c_api's)
# The hierarchy's float instantiations cost compile time; at -O1 (docs/ci.md) the cases run in
# a few seconds all the same.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "netsketch: python3 not found: the README snippets' tests are left out (Debian: "
                 "python3, which scripts/install-deps.sh installs)")
  return()
endif()
get_filename_component(data_name ${NETSKETCH_DATA_DIR} NAME)
if(NOT data_name STREQUAL "data")
  message(STATUS "netsketch: the README snippets' tests are left out: they read data/... as "
                 "printed, and NETSKETCH_DATA_DIR (${NETSKETCH_DATA_DIR}) is not a folder named data")
  return()
endif()
get_filename_component(snippet_working_dir ${NETSKETCH_DATA_DIR} DIRECTORY)
find_package(doctest REQUIRED)

set(snippet_dir ${CMAKE_CURRENT_BINARY_DIR}/snippets)
set(snippet_files ${snippet_dir}/net.inc ${snippet_dir}/hierarchy.inc ${snippet_dir}/qp.inc
                  ${snippet_dir}/c_api.inc)
add_custom_command(
  OUTPUT ${snippet_files}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/extract_snippets.py
          ${PROJECT_SOURCE_DIR}/README.md ${snippet_dir}
  DEPENDS ${PROJECT_SOURCE_DIR}/README.md ${CMAKE_CURRENT_SOURCE_DIR}/extract_snippets.py
  COMMENT "Copying the README's snippets out"
  VERBATIM)
add_custom_target(netsketch_readme_snippets_extracted DEPENDS ${snippet_files})

add_executable(netsketch_readme_snippets snippets.cpp)
add_dependencies(netsketch_readme_snippets netsketch_readme_snippets_extracted)
target_link_libraries(netsketch_readme_snippets PRIVATE netsketch::netsketch doctest::doctest)
target_include_directories(netsketch_readme_snippets PRIVATE ${snippet_dir})
netsketch_warnings(netsketch_readme_snippets)
target_compile_options(netsketch_readme_snippets PRIVATE
  -UNDEBUG $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<CONFIG:Release>>:-O1>)
add_test(NAME readme_snippets COMMAND netsketch_readme_snippets)
set_tests_properties(readme_snippets PROPERTIES WORKING_DIRECTORY ${snippet_working_dir})

if(TARGET netsketch::c)
  enable_language(C)
  netsketch_c_test_program(netsketch_readme_c_snippet c_snippet.c)  # tests/c_api/CMakeLists.txt
  add_dependencies(netsketch_readme_c_snippet netsketch_readme_snippets_extracted)
  target_include_directories(netsketch_readme_c_snippet PRIVATE ${snippet_dir})
  add_test(NAME readme_c_snippet
    COMMAND netsketch_readme_c_snippet ${NETSKETCH_DATA_DIR}/tracks/pyfeat_man.lm68.txt)
  set_tests_properties(readme_c_snippet PROPERTIES WORKING_DIRECTORY ${snippet_working_dir})
  if(TARGET netsketch-bake)  # tests/c_api's c_api_bake, which writes the rig, is defined then
    add_test(NAME readme_c_snippet_baked
      COMMAND netsketch_readme_c_snippet ${NETSKETCH_DATA_DIR}/tracks/pyfeat_man.lm68.txt
              ${PROJECT_BINARY_DIR}/tests/c_api/c_api.rig)
    set_tests_properties(readme_c_snippet_baked PROPERTIES WORKING_DIRECTORY ${snippet_working_dir}
                         FIXTURES_REQUIRED c_api_rig)
  endif()
endif()
