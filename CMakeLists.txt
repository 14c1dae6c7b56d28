cmake_minimum_required(VERSION 3.20)

# The version lives in pyproject.toml only; CMake reads it from there.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml" _predstop_version_line
     REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"$")
string(REGEX REPLACE "^version = \"([0-9.]+)\"$" "\\1" PREDSTOP_VERSION "${_predstop_version_line}")

project(predstop VERSION ${PREDSTOP_VERSION} LANGUAGES CXX)

option(PREDSTOP_BUILD_TESTS "Build the GoogleTest suites and register them with ctest" OFF)
option(PREDSTOP_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" OFF)
option(PREDSTOP_BUILD_PYTHON "Build the pybind11 module predstop._core" OFF)
option(PREDSTOP_BUILD_SIM "Build the SUNDIALS plant simulator predstop::sim" ON)
option(PREDSTOP_BUILD_FUZZ "Build the libFuzzer target tests/fuzz/fuzz_core (needs clang)" OFF)
set(PREDSTOP_SANITIZE "" CACHE STRING
    "Sanitizers for every target of this build, e.g. address,undefined (a separate build dir)")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# --- header-only real-time core -------------------------------------------------------------
add_library(predstop INTERFACE)
add_library(predstop::predstop ALIAS predstop)
target_include_directories(predstop INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(predstop INTERFACE Eigen3::Eigen)
target_compile_features(predstop INTERFACE cxx_std_17)

# Warnings for project-owned translation units only (tests, sim, bindings); never global flags.
add_library(predstop_warnings INTERFACE)
target_compile_options(predstop_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror>)

# --- sanitized build (opt-in, its own build dir: .ci/test uses build/asan) ----------------------
if(PREDSTOP_SANITIZE)
  # -g1: line tables only, enough for the sanitizers' stack traces (file:line) and ~25 % less
  # compile time than full debug info on the Eigen-heavy suites.
  add_compile_options(-fsanitize=${PREDSTOP_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1 -O1)
  add_link_options(-fsanitize=${PREDSTOP_SANITIZE} -fno-sanitize-recover=all)
endif()

# --- compiled plant simulator -----------------------------------------------------------------
if(PREDSTOP_BUILD_SIM)
  add_subdirectory(cpp/sim)
endif()

# --- install + export (C++ consumers: find_package(predstop)) ------------------------------
install(DIRECTORY cpp/include/predstop DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel)
install(TARGETS predstop EXPORT predstopTargets COMPONENT devel)
install(EXPORT predstopTargets NAMESPACE predstop:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/predstop
        COMPONENT devel)
configure_package_config_file(cpp/cmake/predstopConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/predstopConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/predstop)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/predstopConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/predstopConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/predstopConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/predstop COMPONENT devel)

if(PREDSTOP_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()

if(PREDSTOP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(PREDSTOP_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(PREDSTOP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
