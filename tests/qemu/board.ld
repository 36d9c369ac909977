/* QEMU's mps2-an386 and mps2-an500: 4 MB of SSRAM at 0 (code) and at 0x20000000
 * (data, stack at its top). QEMU loads every section where it is linked. */
MEMORY
{
    CODE (rx) : ORIGIN = 0x00000000, LENGTH = 4M
    RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
SECTIONS
{
    .text : { KEEP(*(.vectors)) *(.text*) *(.rodata*) } > CODE
    .ARM.exidx : { *(.ARM.exidx*) } > CODE
    .data : { *(.data*) } > RAM
    .bss (NOLOAD) : { __bss_start__ = .; *(.bss*) *(COMMON) . = ALIGN(4); __bss_end__ = .; } > RAM
    __stack_top = ORIGIN(RAM) + LENGTH(RAM);
}
