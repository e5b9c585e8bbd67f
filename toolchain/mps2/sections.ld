/* Sections of every mps2 image, included by the board's linker script after its MEMORY
 * (FLASH for code and constants, RAM for data) and __stack_size. Layout of RAM: the stack
 * first, so an overflow runs off the bottom of RAM into unmapped memory and faults instead
 * of corrupting data; then .data and .bss. There is no heap section: nothing may allocate. */
ENTRY(Reset_Handler)

SECTIONS
{
  .vectors ORIGIN(FLASH) :
  {
    KEEP(*(.vectors))
  } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  /* Unwind tables of library objects; the firmware itself is built without exceptions. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_limit = .;
    . = . + __stack_size;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM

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

  /DISCARD/ : { *(.fini_array*) *(.init) *(.fini) }
}
