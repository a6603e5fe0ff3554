find_package(benchmark REQUIRED)
# ALGLIB (Debian libalglib-dev) is the dense-QP peer of bench/simplex_qp.cpp; without it the
# benchmark still builds and says so in its output.
find_package(ALGLIB QUIET)

function(netsketch_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE netsketch::netsketch benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE NETSKETCH_BENCH_DATA_DIR="${NETSKETCH_DATA_DIR}")
  netsketch_warnings(${name})
  set_target_properties(${name} PROPERTIES OUTPUT_NAME bench_${name})
endfunction()

netsketch_benchmark(simplex_qp)
if(ALGLIB_FOUND)
  target_include_directories(simplex_qp SYSTEM PRIVATE ${ALGLIB_INCLUDE_DIRS})
  target_link_libraries(simplex_qp PRIVATE ${ALGLIB_LIB})
  target_compile_definitions(simplex_qp PRIVATE NETSKETCH_BENCH_HAVE_ALGLIB=1)
else()
  message(STATUS "netsketch: ALGLIB not found; bench_simplex_qp runs without the ALGLIB peer")
  target_compile_definitions(simplex_qp PRIVATE NETSKETCH_BENCH_HAVE_ALGLIB=0)
endif()

# The models' per-frame reconstruct (morphable model, ASM; NET joins as one more fixture).
netsketch_benchmark(models)

# The whole per-frame step of the hierarchy (HierarchicalTransfer::step), per level set.
netsketch_benchmark(frame)
# ... and through the C interface (BM_CApiStep), against the same call in C++. The shared library:
# its symbols but the C functions are local, so its instantiations never merge with this file's.
if(TARGET netsketch_c_shared)
  target_link_libraries(frame PRIVATE netsketch::c_shared)
  target_compile_definitions(frame PRIVATE NETSKETCH_BENCH_HAVE_C_API=1)
else()
  target_compile_definitions(frame PRIVATE NETSKETCH_BENCH_HAVE_C_API=0)
endif()

# Deformation policies (TPS, RBF, parabola curves): one executable from bench/deformation*.cpp.
file(GLOB NETSKETCH_DEFORMATION_BENCH CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deformation*.cpp)
if(NETSKETCH_DEFORMATION_BENCH)
  add_executable(deformation ${NETSKETCH_DEFORMATION_BENCH})
  target_link_libraries(deformation PRIVATE netsketch::netsketch benchmark::benchmark_main)
  target_compile_definitions(deformation PRIVATE NETSKETCH_BENCH_DATA_DIR="${NETSKETCH_DATA_DIR}")
  netsketch_warnings(deformation)
  set_target_properties(deformation PROPERTIES OUTPUT_NAME bench_deformation)
endif()
