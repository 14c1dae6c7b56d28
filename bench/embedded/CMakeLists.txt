# Bare-metal Cortex-M4F images of the predstop core for QEMU's mps2-an386 board.
# Configure with the cross toolchain file (bench/embedded/run does this):
#   cmake -S bench/embedded -B build/embedded \
#         -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi-cortex-m4f.cmake -DCMAKE_BUILD_TYPE=Release
cmake_minimum_required(VERSION 3.20)
project(predstop_embedded LANGUAGES C CXX)

if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "bench/embedded is a cross build: pass "
                      "-DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi-cortex-m4f.cmake")
endif()

get_filename_component(PREDSTOP_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
# Eigen is header-only: the host's Debian package serves the target as well.
find_path(PREDSTOP_EIGEN_INCLUDE_DIR Eigen/Core PATHS /usr/include/eigen3 /usr/local/include/eigen3
          NO_CMAKE_FIND_ROOT_PATH REQUIRED)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# The startup, the linker script and the core headers every image shares.
add_library(predstop_m4f_board INTERFACE)
target_sources(predstop_m4f_board INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/startup.cpp)
target_include_directories(predstop_m4f_board INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR} ${PREDSTOP_ROOT}/cpp/include)
target_include_directories(predstop_m4f_board SYSTEM INTERFACE ${PREDSTOP_EIGEN_INCLUDE_DIR})
target_compile_options(predstop_m4f_board INTERFACE -Wall -Wextra -Werror)
target_link_options(predstop_m4f_board INTERFACE
  -nostartfiles -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
target_link_libraries(predstop_m4f_board INTERFACE m)

# predstop_m4f_image(<name> <sources>...): an ELF image with its link map next to it.
function(predstop_m4f_image name)
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_link_libraries(${name} PRIVATE predstop_m4f_board)
  target_link_options(${name} PRIVATE -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS
               ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
endfunction()

# The benchmark driver (shared input set, instruction counts, outputs for the host comparison),
# plus a function using double math that nothing calls: the check's negative control.
predstop_m4f_image(predstop_fw_bench driver.cpp double_control.cpp)
target_link_options(predstop_fw_bench PRIVATE -Wl,-u,predstop_double_control)
# What a drive links: decoder + tracking observer + predictive stop, nothing else.
predstop_m4f_image(predstop_fw_minimal minimal.cpp)
# The drive-integration example, cross-compiled.
predstop_m4f_image(predstop_drive_loop ${PREDSTOP_ROOT}/examples/drive_loop/drive_loop.cpp)
target_include_directories(predstop_drive_loop PRIVATE ${PREDSTOP_ROOT}/examples/drive_loop)
# The default chain (current observer, drive-aware stop, speed PI, brake monitor, identification
# front end) on five replayed paper runs: its counts per call and sample, and its image size.
predstop_m4f_image(predstop_fw_chain chain.cpp)
# The braking learner alone (its finish_stop() measured per stop; its text and bss are its own).
predstop_m4f_image(predstop_fw_learner learner.cpp)
# The blend landing (predictive mode "blend"): its own current observer on every sample and
# BlendLanding::step from the actuation to rest, on six replayed blend runs.
predstop_m4f_image(predstop_fw_blend blend.cpp)
