# libFuzzer target over the core: configure a build dir of its own with clang, e.g.
#   cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DPREDSTOP_BUILD_FUZZ=ON \
#         -DPREDSTOP_BUILD_SIM=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PREDSTOP_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
add_executable(fuzz_core fuzz_core.cpp)
target_link_libraries(fuzz_core PRIVATE predstop::predstop predstop_warnings)
target_compile_options(fuzz_core PRIVATE -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(fuzz_core PRIVATE -fsanitize=fuzzer,address,undefined)
