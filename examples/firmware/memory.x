/* An STM32F4-class part: 512 KiB flash, 128 KiB RAM (adjust to your chip). */
MEMORY
{
  FLASH : ORIGIN = 0x08000000, LENGTH = 512K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
