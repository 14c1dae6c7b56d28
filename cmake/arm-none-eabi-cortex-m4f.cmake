# CMake toolchain file: bare-metal Arm Cortex-M4F (ARMv7E-M, single-precision FPv4 FPU,
# hard-float ABI) with the GNU Arm Embedded toolchain (Debian: gcc-arm-none-eabi,
# libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib).
#
#   cmake -S bench/embedded -B build/embedded \
#         -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi-cortex-m4f.cmake
#
# The flags are those a drive firmware builds the core with:
#   -fno-math-errno  lets std::sqrt be the VSQRT.F32 instruction (otherwise a libm call that
#                    may set errno, ~150 instructions more per step);
#   -fno-exceptions -fno-rtti, -ffunction-sections -fdata-sections + --gc-sections;
#   never -ffast-math / -ffinite-math-only: the core's NaN detection depends on IEEE
#   semantics, and the core refuses to compile under them (predstop/types.hpp).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size")

# try_compile cannot link without a startup and a linker script: build a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(PREDSTOP_M4F_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(CMAKE_C_FLAGS_INIT
    "${PREDSTOP_M4F_CPU_FLAGS} -fno-math-errno -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT
    "${PREDSTOP_M4F_CPU_FLAGS} -fno-math-errno -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti")
set(CMAKE_ASM_FLAGS_INIT "${PREDSTOP_M4F_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${PREDSTOP_M4F_CPU_FLAGS} --specs=nano.specs -Wl,--gc-sections")
# Release is -O2, as the numbers of bench/embedded are quoted (CMake's own default is -O3; the
# *_RELEASE_INIT variables would only be prepended to it, so the cache entries are set here).
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "C flags of Release builds")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "C++ flags of Release builds")

# Headers and libraries come from the cross sysroot; programs (python3, qemu) from the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
