/* Arm controller, QEMU mps2-an500 (Cortex-M7). QEMU maps 4 MiB at 0x0 (ZBT SSRAM1, where
 * -kernel loads the image) and 4 MiB at 0x20000000 (SSRAM2/3); the regions below are sized
 * like an STM32H7-class part (1 MiB flash, 512 KiB RAM) so the size budgets mean something
 * for hardware. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 512K
}
__stack_size = 24K;
INCLUDE sections.ld
