# The core as a drive builds it: the cheap predictive step against a reference root, the
# -ffast-math guard, the drive-integration example on the host, and the Cortex-M4F images under
# QEMU (bench/embedded/run --check: soft-double/libm check, host/target agreement, bounds).
predstop_add_gtest(test_predictive_stop_fast_path test_predictive_stop_fast_path.cpp)

add_executable(drive_loop_host ${PROJECT_SOURCE_DIR}/examples/drive_loop/drive_loop.cpp)
target_link_libraries(drive_loop_host PRIVATE predstop::predstop predstop_warnings)
add_test(NAME drive_loop_host COMMAND drive_loop_host)

# Compiler-flag checks and the cross-compiled images: left to the plain build (not sanitized).
if(NOT PREDSTOP_SANITIZE)
  get_target_property(_predstop_eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(_predstop_core_flags -std=c++17 -fsyntax-only -I${PROJECT_SOURCE_DIR}/cpp/include)
  foreach(_dir IN LISTS _predstop_eigen_dirs)
    list(APPEND _predstop_core_flags -isystem ${_dir})
  endforeach()
  foreach(_flag -ffast-math -ffinite-math-only)
    string(REPLACE "-f" "" _name "${_flag}")
    add_test(NAME core_rejects_${_name}
             COMMAND ${CMAKE_CXX_COMPILER} ${_predstop_core_flags} ${_flag}
                     ${CMAKE_CURRENT_SOURCE_DIR}/fast_math_rejected.cpp)
    set_tests_properties(core_rejects_${_name} PROPERTIES
      PASS_REGULAR_EXPRESSION "predstop: built with -ffast-math or -ffinite-math-only")
  endforeach()
  add_test(NAME core_accepts_no_math_errno
           COMMAND ${CMAKE_CXX_COMPILER} ${_predstop_core_flags} -fno-math-errno
                   ${CMAKE_CURRENT_SOURCE_DIR}/fast_math_rejected.cpp)

  find_program(PREDSTOP_BASH bash REQUIRED)
  add_test(NAME embedded_m4f
           COMMAND ${PREDSTOP_BASH} ${PROJECT_SOURCE_DIR}/bench/embedded/run --check
                   ${CMAKE_BINARY_DIR}/embedded-check)
  set_tests_properties(embedded_m4f PROPERTIES TIMEOUT 600)
endif()
