/* Memory map of the Arm MPS2 boards AN386 (Cortex-M4) and AN500 (Cortex-M7), as emulated
 * by qemu-system-arm -M mps2-an386 / mps2-an500: 4 MiB SSRAM for code at 0, 4 MiB SSRAM
 * for data at 0x20000000.
 * Used by tools/cross-test.sh to run the bare-metal example; a real board's vendor
 * script takes its place. */
MEMORY
{
    CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    DATA (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(reset_handler)
SECTIONS
{
    .text : {
        KEEP(*(.vectors))
        *(.text*)
        *(.rodata*)
        . = ALIGN(8);
    } > CODE
    .ARM.exidx : { *(.ARM.exidx*) } > CODE
    _sidata = LOADADDR(.data);
    .data : {
        _sdata = .;
        *(.data*)
        . = ALIGN(8);
        _edata = .;
    } > DATA AT > CODE
    .bss (NOLOAD) : {
        _sbss = .;
        *(.bss*)
        *(COMMON)
        . = ALIGN(8);
        _ebss = .;
    } > DATA
    end = .;
    _estack = ORIGIN(DATA) + LENGTH(DATA);
}
