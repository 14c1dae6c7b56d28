#pragma once
//! \file host_platform.hpp
//! The x86 stand-in for firmware.hpp: the driver compiled for the host prints the same output
//! lines through stdio (so they can be compared with the image's) and has no counter or stack
//! paint (it prints no measurement lines).

#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace predstop_fw {

inline constexpr bool kMeasures = false;

inline void write(const char* s) noexcept { std::fputs(s, stdout); }
[[noreturn]] inline void exit(int status) noexcept { std::exit(status); }
inline void start_counter() noexcept {}
inline std::uint32_t counter() noexcept { return 0; }
inline std::uint32_t elapsed(std::uint32_t, std::uint32_t) noexcept { return 0; }
inline std::uint32_t* stack_pointer() noexcept { return nullptr; }
inline void paint_stack() noexcept {}
inline const std::uint32_t* stack_low_water() noexcept { return nullptr; }
inline std::uint32_t stack_high_water() noexcept { return 0; }

inline char* put_unsigned(char* buf, std::uint32_t v) noexcept {
  return buf + std::sprintf(buf, "%u", static_cast<unsigned>(v));
}
inline char* put_hex(char* buf, std::uint32_t v) noexcept {
  return buf + std::sprintf(buf, "%08x", static_cast<unsigned>(v));
}

}  // namespace predstop_fw
