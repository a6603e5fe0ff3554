cmake_minimum_required(VERSION 3.16)
project(netsketch_consumer_add_subdirectory LANGUAGES CXX)
# An engine that brings its own Eigen target: netsketch must use it and not look for another
# (a find_package(Eigen3) would fail here: run_consumer.cmake disables that package).
add_library(Eigen3::Eigen INTERFACE IMPORTED)
set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${EIGEN_INCLUDE_DIR}")
add_subdirectory(${NETSKETCH_SOURCE_DIR} netsketch)
# As a subproject netsketch must build nothing of its own.
foreach(t netsketch_tests netsketch_no_malloc netsketch-animate)
  if(TARGET ${t})
    message(FATAL_ERROR "netsketch built ${t} as a subproject")
  endif()
endforeach()
add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE netsketch::netsketch)
# The engine's own install: its program, never netsketch's headers (run_consumer.cmake checks).
install(TARGETS consumer)
