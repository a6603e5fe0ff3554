# A C program on the installed C interface: find_package(netsketch_c), a C-only project. The
# static library brings the C++ runtime it needs; the shared one stands alone.
cmake_minimum_required(VERSION 3.16)
project(netsketch_consumer_c_package LANGUAGES C)
find_package(netsketch_c REQUIRED)
set(sources ../../c_api/c_program.c ../../c_api/counting_malloc.c)
add_executable(consumer_static ${sources})
target_link_libraries(consumer_static PRIVATE netsketch::c m)
add_executable(consumer_shared ${sources})
target_link_libraries(consumer_shared PRIVATE netsketch::c_shared m)
