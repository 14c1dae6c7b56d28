// Reset handler and vector table for the Cortex-M4F of QEMU's mps2-an386 (mps2_an386.ld):
// enable the FPU through CPACR, copy .data from its load address, clear .bss, paint the stack
// (so firmware.hpp can read its high-water mark), run static constructors, call main() and
// report its return value to the host through semihosting.
#include <cstdint>

#include "firmware.hpp"

extern "C" {
extern std::uint32_t __data_start[], __data_end[], __data_load[];
extern std::uint32_t __bss_start[], __bss_end[];
extern std::uint32_t __stack_bottom[], __stack_top[];
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
[[noreturn]] void predstop_fw_start();
[[noreturn]] void Reset_Handler();
[[noreturn]] void Default_Handler();
}

extern "C" [[noreturn]] void Default_Handler() {
  predstop_fw::write("fault: unexpected exception\n");
  predstop_fw::exit(3);
}

// Cortex-M vector table: initial SP, then the system exceptions (NMI … SysTick). Interrupts
// are never enabled by the firmware; every other entry traps to Default_Handler.
extern "C" __attribute__((section(".isr_vector"), used))
void (*const predstop_vector_table[16])() = {
    reinterpret_cast<void (*)()>(__stack_top),
    Reset_Handler,
    Default_Handler,  // NMI
    Default_Handler,  // HardFault
    Default_Handler,  // MemManage
    Default_Handler,  // BusFault
    Default_Handler,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    Default_Handler,  // SVCall
    Default_Handler,  // DebugMonitor
    nullptr,
    Default_Handler,  // PendSV
    Default_Handler,  // SysTick
};

extern "C" [[noreturn]] __attribute__((naked, noinline)) void Reset_Handler() {
  // Naked: no frame; everything below runs before the stack is painted or C++ is ready.
  asm volatile(
      // CPACR (0xE000ED88): CP10 and CP11 full access (bits 20–23) → the FPU is usable.
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "ldr r0, =__stack_top\n"
      "mov sp, r0\n"
      "b predstop_fw_start\n");
}

extern "C" [[noreturn]] void predstop_fw_start() {
  for (std::uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (std::uint32_t* p = __bss_start; p < __bss_end; ++p) *p = 0;
  predstop_fw::paint_stack();
  for (void (**ctor)() = __init_array_start; ctor < __init_array_end; ++ctor) (*ctor)();
  predstop_fw::exit(main());
}
