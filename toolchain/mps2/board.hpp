// Board support of the QEMU mps2 machines (AN500: Cortex-M7, AN386: Cortex-M4F) shared by
// every target image: start-up (startup.cpp), semihosting console and exit
// (semihosting.hpp), SysTick and DWT counters (cycle_counter.hpp).
//
// Start-up order (Reset_Handler): enable the FPU (CPACR) before any compiled code runs,
// copy .data, zero .bss, paint the stack, run the static constructors, enable the
// configurable faults, call main(), report its return value as the exit code.
#pragma once

#include "cycle_counter.hpp"
#include "semihosting.hpp"

#include <cstddef>

namespace antsm::board {

// Bytes of the reserved stack that were ever written (the painted pattern overwritten):
// the measured high-water mark, a lower bound that the static analysis of
// toolchain/checks/check_stack.py must not fall below.
std::size_t stack_high_water_bytes();
// Size of the reserved stack (the linker script's __stack_size).
std::size_t stack_reserved_bytes();

}  // namespace antsm::board
