// The Cortex-M4 check of an export (built with arm-none-eabi-gcc, run under qemu-system-arm on
// mps2-an386).
#pragma once

#include <optional>
#include <string>

namespace fwexport {

struct CortexM4Result {
  bool ran = false;  // false: toolchain or QEMU missing
  std::string skipped_why;
  int flash_bytes = 0;  // the network's .text + .rodata + .data (arm-none-eabi-size)
  int ram_bytes = 0;    // its .data + .bss (the state struct is the caller's)
  bool bit_identical = false;
  double instructions_per_step = 0;  // QEMU -icount with SysTick
  std::string log;
};

/// Builds the network and its test program for Cortex-M4 (hard float ABI, -Os) and runs it.
CortexM4Result checkCortexM4(const std::string& dir, const std::string& prefix);

}  // namespace fwexport
