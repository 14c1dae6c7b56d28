#pragma once
//! \file firmware.hpp
//! Bare-metal support for the mps2-an386 images: semihosting output and exit, the SysTick
//! instruction counter (QEMU -icount: every instruction advances virtual time by 2^shift ns,
//! SysTick counts the 25 MHz processor clock, so ticks/instructions is a constant > 2 and the
//! count of a region is recovered exactly), and the painted stack's high-water mark. On the
//! host (the driver's x86 build) the platform is host_platform.hpp, without counter or paint.
//! Below the platform: the benchmarks' one copy of the measured region (begin_measure(),
//! measured_ticks(), measured_stack()), the output line and the counter's calibration.
//! Formatting is integer-only: no printf, so no soft-double helper is linked.

#include <cstdint>
#include <cstring>
#include <limits>

#if !defined(__arm__)
#include "host_platform.hpp"
#else
extern "C" std::uint32_t __stack_bottom[];
extern "C" std::uint32_t __stack_top[];

namespace predstop_fw {

inline constexpr bool kMeasures = true;  //!< this platform counts instructions and stack
inline constexpr std::uint32_t kPaint = 0x5AC3A55Cu;  //!< stack paint pattern

//! Semihosting call (Arm semihosting 2.0: BKPT 0xAB in Thumb state).
inline int semihost(int op, const void* arg) noexcept {
  register int r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

//! Print a NUL-terminated string on the host (SYS_WRITE0).
inline void write(const char* s) noexcept { semihost(0x04, s); }

//! End the simulation: status 0 → exit code 0, anything else → a nonzero exit code.
[[noreturn]] inline void exit(int status) noexcept {
  // SYS_EXIT with ADP_Stopped_ApplicationExit (0x20026) or ADP_Stopped_RunTimeErrorUnknown.
  semihost(0x18, reinterpret_cast<const void*>(status == 0 ? 0x20026 : 0x20023));
  for (;;) {
  }
}

//! SysTick registers (Armv7-M, System Control Space).
inline volatile std::uint32_t& systick(std::uintptr_t offset) noexcept {
  return *reinterpret_cast<volatile std::uint32_t*>(0xE000E010u + offset);
}

//! Free-running 24-bit down-counter on the processor clock, no interrupt.
inline void start_counter() noexcept {
  systick(0x0) = 0;            // CSR: off
  systick(0x4) = 0x00FFFFFFu;  // RVR: full 24-bit range
  systick(0x8) = 0;            // CVR: any write clears
  systick(0x0) = 0x5;          // CSR: ENABLE | CLKSOURCE = processor clock, TICKINT = 0
}

//! Current counter value (counts down).
inline std::uint32_t counter() noexcept { return systick(0x8); }

//! Ticks elapsed between two counter() readings (modulo the 24-bit wrap).
inline std::uint32_t elapsed(std::uint32_t start, std::uint32_t end) noexcept {
  return (start - end) & 0x00FFFFFFu;
}

//! Current stack pointer.
inline std::uint32_t* stack_pointer() noexcept {
  std::uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

//! Paint the free stack below the current stack pointer (leaving a 64-byte margin).
__attribute__((always_inline)) inline void paint_stack() noexcept {
  std::uint32_t* const limit = stack_pointer() - 16;
  for (volatile std::uint32_t* p = __stack_bottom; p < limit; ++p) *p = kPaint;
}

//! Lowest stack address written since the last paint.
inline const std::uint32_t* stack_low_water() noexcept {
  const volatile std::uint32_t* p = __stack_bottom;
  while (p < __stack_top && *p == kPaint) ++p;
  return const_cast<const std::uint32_t*>(p);
}

//! Bytes of stack used since the startup paint (the whole program's high-water mark).
inline std::uint32_t stack_high_water() noexcept {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(stack_low_water()));
}

//! Decimal text of an unsigned number into buf (at least 11 bytes); returns the end.
inline char* put_unsigned(char* buf, std::uint32_t v) noexcept {
  char tmp[10];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0);
  while (n > 0) *buf++ = tmp[--n];
  return buf;
}

//! Eight hex digits of v into buf; returns the end.
inline char* put_hex(char* buf, std::uint32_t v) noexcept {
  for (int shift = 28; shift >= 0; shift -= 4) {
    const std::uint32_t d = (v >> shift) & 0xFu;
    *buf++ = static_cast<char>(d < 10 ? '0' + d : 'a' + d - 10);
  }
  return buf;
}

}  // namespace predstop_fw
#endif  // __arm__

namespace predstop_fw {

inline std::uint32_t g_start = 0;         //!< counter at the start of the measured region
inline const std::uint32_t* g_sp = nullptr;  //!< stack pointer there

//! Paint the free stack and read the counter: everything after this is the measured call.
__attribute__((always_inline)) inline void begin_measure() {
  if constexpr (kMeasures) {
    paint_stack();
    g_sp = stack_pointer();
  }
  asm volatile("" ::: "memory");
  g_start = counter();
  asm volatile("" ::: "memory");
}

//! Counter ticks since begin_measure().
__attribute__((always_inline)) inline std::uint32_t measured_ticks() {
  asm volatile("" ::: "memory");
  const std::uint32_t end = counter();
  asm volatile("" ::: "memory");
  return elapsed(g_start, end);
}

//! Stack bytes the measured region used below the stack pointer of begin_measure().
__attribute__((always_inline)) inline std::uint32_t measured_stack() {
  if constexpr (!kMeasures) return 0;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(g_sp) -
                                    reinterpret_cast<std::uintptr_t>(stack_low_water()));
}

//! One output line: a tag, then unsigned numbers and floats (as 8 hex digits of their bits).
struct Line {
  char buf[160];
  char* p = buf;
  Line& tag(char c) {
    *p++ = c;
    return *this;
  }
  Line& u(std::uint32_t v) {
    *p++ = ' ';
    p = put_unsigned(p, v);
    return *this;
  }
  Line& f(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    *p++ = ' ';
    p = put_hex(p, bits);
    return *this;
  }
  void send() {
    *p++ = '\n';
    *p = '\0';
    write(buf);
  }
};

//! One sample of a replayed input table (chain_inputs.inc, blend_inputs.inc: four floats per
//! sample as their bits, t [s], the measured angle [rad], the measured current [A], the
//! decoder's flags), the angle NaN where the decoder flagged the sample.
struct Replayed {
  float t, angle, current, flags;
};
inline Replayed replayed(const std::uint32_t* data, int k) noexcept {
  Replayed r;
  std::memcpy(&r.t, &data[4 * k], 4);
  std::memcpy(&r.angle, &data[4 * k + 1], 4);
  std::memcpy(&r.current, &data[4 * k + 2], 4);
  std::memcpy(&r.flags, &data[4 * k + 3], 4);
  if (r.flags != 0.0f) r.angle = std::numeric_limits<float>::quiet_NaN();
  return r;
}

//! One measured call (an N line: call category ticks stack_bytes case k), right after
//! measured_ticks(): the stack is read before the line's buffer covers the paint.
//! Internal linkage: each image's copy is specialized to its own calls, as a file's own would be.
[[maybe_unused]] static void report_call(std::uint32_t call, std::uint32_t category, std::uint32_t ticks,
                        std::uint32_t which_case, int k) {
  const std::uint32_t used = measured_stack();
  Line().tag('N').u(call).u(category).u(ticks).u(used).u(which_case).u(static_cast<std::uint32_t>(k)).send();
}

//! Counter calibration (K lines): the empty region and a block of 200 NOPs.
inline void calibrate_counter() {
  if constexpr (kMeasures) {
    begin_measure();
    const std::uint32_t empty = measured_ticks();
    begin_measure();
    asm volatile(".rept 200\n nop\n .endr" ::: "memory");
    const std::uint32_t block = measured_ticks();
    Line().tag('K').u(0).u(empty).send();
    Line().tag('K').u(200).u(block).send();
  }
}

}  // namespace predstop_fw
