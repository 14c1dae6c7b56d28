find_package(GTest REQUIRED)
include(GoogleTest)

# predstop_add_gtest(<name> <sources>... [LIBS <targets>...]): one GoogleTest binary per suite.
function(predstop_add_gtest name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE predstop::predstop predstop_warnings GTest::gtest_main
                        ${ARG_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endfunction()

# The two largest translation units first (each instantiates the whole core in float and
# double, ~4–5 min apiece): defined last, they were built last, alone, at the build's end.
# random_core: a seeded random driver over every core class and free function
# (tests/fuzz/core_harness.hpp).
set(PREDSTOP_RANDOM_CASES 300000 CACHE STRING "cases of the random_core ctest")
add_executable(random_core ${PROJECT_SOURCE_DIR}/tests/fuzz/random_core.cpp)
target_link_libraries(random_core PRIVATE predstop::predstop predstop_warnings)
add_test(NAME random_core COMMAND random_core ${PREDSTOP_RANDOM_CASES} 1)
set_tests_properties(random_core PROPERTIES TIMEOUT 300)
predstop_add_gtest(test_numeric_robustness test_numeric_robustness.cpp)

predstop_add_gtest(test_status test_status.cpp)
predstop_add_gtest(test_event_time test_event_time.cpp)
predstop_add_gtest(test_kinematics test_kinematics.cpp)
predstop_add_gtest(test_predictive_stop test_predictive_stop.cpp)
predstop_add_gtest(test_reactive_stop test_reactive_stop.cpp)
predstop_add_gtest(test_ramp_stop test_ramp_stop.cpp)
predstop_add_gtest(test_blend_landing test_blend_landing.cpp)
predstop_add_gtest(test_pid test_pid.cpp)
predstop_add_gtest(test_drive_aware_stop test_drive_aware_stop.cpp)
predstop_add_gtest(test_creep_approach test_creep_approach.cpp)
predstop_add_gtest(test_identification test_identification.cpp)
predstop_add_gtest(test_adaptation test_adaptation.cpp)
predstop_add_gtest(test_significance_gate test_significance_gate.cpp)
predstop_add_gtest(test_bridge_cutoff test_bridge_cutoff.cpp)
predstop_add_gtest(test_current_offset test_current_offset.cpp)
predstop_add_gtest(test_landing_band test_landing_band.cpp)
# A suite that replaces malloc to count allocations. A sanitizer must own malloc (its allocator
# detects the memory errors), so such a suite is built only without PREDSTOP_SANITIZE.
function(predstop_add_malloc_counting_gtest name)
  if(NOT PREDSTOP_SANITIZE)
    predstop_add_gtest(${ARGV})
  endif()
endfunction()

predstop_add_malloc_counting_gtest(test_no_allocation test_no_allocation.cpp)

# Build and packaging checks: they test the compiler flags a drive uses and the installed
# package, not memory safety, so a sanitizer build (PREDSTOP_SANITIZE) leaves them to the plain one.
if(NOT PREDSTOP_SANITIZE)
  # The core must build for drives without exceptions or RTTI, warnings as errors.
  add_executable(core_strict_compile core_strict_compile.cpp)
  target_link_libraries(core_strict_compile PRIVATE predstop::predstop)
  target_compile_options(core_strict_compile PRIVATE
    -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror)
  add_test(NAME core_strict_compile COMMAND core_strict_compile)

  # Install predstop into a temporary prefix and build examples/consumer against it.
  add_test(NAME installed_consumer
    COMMAND ${CMAKE_COMMAND}
      -DPREDSTOP_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed_consumer
      -DCMAKE_GENERATOR=${CMAKE_GENERATOR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/installed_consumer.cmake)
  set_tests_properties(installed_consumer PROPERTIES TIMEOUT 600)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/sim_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/magnet_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/embedded_tests.cmake)
predstop_add_gtest(test_brake_monitor test_brake_monitor.cpp)
predstop_add_gtest(test_time_resolution test_time_resolution.cpp)

