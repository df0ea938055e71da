/* Memory map of QEMU's mps2-an385/an386 boards. The lengths are a realistic
 * microcontroller budget (512 KiB flash, 128 KiB RAM), not the boards' 4 MiB:
 * the link fails if the firmware outgrows a real part. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 512K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
  /* Three deploy slots of 64 KiB (targets/mps2/blob_slots.hpp) at the start of the boards'
   * 16 MiB PSRAM at 0x21000000, QEMU's machine RAM: `imb deploy --flash FILE`
   * backs it with a file (targets/hil/qemu_link.cpp), so what the firmware
   * writes there survives QEMU being killed, as flash survives a power loss.
   * No section lives there (QEMU's loader must never overwrite it): the
   * firmware only reads and writes it through the symbols below. */
  SLOTS (rw)  : ORIGIN = 0x21000000, LENGTH = 192K
}
__imbrt_blob_slots_start = ORIGIN(SLOTS);
__imbrt_blob_slots_size = LENGTH(SLOTS);

ENTRY(reset_handler)
_stack_top = ORIGIN(RAM) + LENGTH(RAM);
/* Budgets of an image, set per image with -Wl,--defsym (targets/mps2/CMakeLists.txt);
 * images without one are only bound by the part. */
PROVIDE(__imbrt_ram_budget = LENGTH(RAM));
PROVIDE(__imbrt_stack_budget = 8K);

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH

  .text : {
    *(.text*)
    KEEP(*(.init)) KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array*)) PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
  .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array*)) PROVIDE_HIDDEN(__init_array_end = .); } > FLASH
  .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(.fini_array*)) PROVIDE_HIDDEN(__fini_array_end = .); } > FLASH

  _data_load = LOADADDR(.data);
  .data : { . = ALIGN(4); _data_start = .; *(.data*) . = ALIGN(4); _data_end = .; } > RAM AT > FLASH

  .bss (NOLOAD) : { . = ALIGN(4); _bss_start = .; *(.bss*) *(COMMON) . = ALIGN(4); _bss_end = .; } > RAM

  /* At least 8 KiB must remain for the stack. */
  ASSERT(_bss_end + 8K <= _stack_top, "RAM overflow: less than 8 KiB left for the stack")
  ASSERT(_bss_end - ORIGIN(RAM) <= __imbrt_ram_budget, "RAM budget exceeded: .data + .bss is larger than __imbrt_ram_budget")
  ASSERT(_bss_end + __imbrt_stack_budget <= _stack_top, "stack budget does not fit in RAM after .bss")
}
