/* Memory of a typical exoskeleton joint-controller MCU: an STM32F405/F407-class
 * Cortex-M4F at 168 MHz, restricted to 512 KiB of flash (half of the F405's 1 MiB, so the
 * image also fits 512 KiB parts such as the STM32F401RE / F446RC) and its 128 KiB of
 * contiguous SRAM (SRAM1 112 KiB + SRAM2 16 KiB at 0x2000_0000; the 64 KiB CCM is left
 * for the application).
 *
 * cortex-m-rt's link.x puts .vector_table and .text in FLASH, .data (initial values in
 * FLASH) and .bss in RAM, and the stack at the top of RAM growing down.
 */
MEMORY
{
  FLASH : ORIGIN = 0x08000000, LENGTH = 512K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
