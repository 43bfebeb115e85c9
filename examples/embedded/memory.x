/* QEMU `mps2-an386` (ARM AN386: Cortex-M4 on the MPS2 board).
 *
 * QEMU's hw/arm/mps2.c maps, for AN385/AN386:
 *   0x0000_0000  ZBT SSRAM1, 4 MiB: code memory (the -kernel ELF is loaded
 *                here and the vector table is read from 0x0)
 *   0x2000_0000  ZBT SSRAM2/3, 4 MiB: data memory
 * Both are RAM in QEMU; on the real board SSRAM1 plays the role of flash.
 */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
