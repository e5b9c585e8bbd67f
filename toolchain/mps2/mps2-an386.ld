/* Joint board, QEMU mps2-an386 (Cortex-M4F). QEMU maps 4 MiB at 0x0 (ZBT SSRAM1, where
 * -kernel loads the image) and 4 MiB at 0x20000000; the regions below are sized like an
 * STM32F4-class part (512 KiB flash, 128 KiB RAM). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 512K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
__stack_size = 4K;
INCLUDE sections.ld
