/* Linker script for QEMU's mps2-an386 board (Arm MPS2 + AN386: Cortex-M4F, 25 MHz).
 * Code and constants at 0x00000000 (the board's 4 MiB SSRAM1, where a real part has flash),
 * data, bss and the stack in the 4 MiB SSRAM2/3 at 0x20000000. The stack is a fixed region
 * below the top of the used RAM; startup.cpp paints it so the high-water mark can be read. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_SIZE = DEFINED(STACK_SIZE) ? STACK_SIZE : 0x2000;   /* 8 KiB [bytes] */

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_bottom = .;
    . = . + STACK_SIZE;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM

  /* newlib's nano malloc is never linked (the core does not allocate); end marks the heap. */
  end = .;
  _end = .;
}
