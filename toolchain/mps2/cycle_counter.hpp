// Time measurement on the target.
//
// DWT cycle counter (ARMv7-M DWT_CYCCNT, Cortex-M7 and M4): the core clock cycles, the figure
// a cycle-accurate WCET measurement on hardware needs. The arm controller image calls
// dwt_start() and reports dwt_available(); QEMU 7.2 does not model the DWT, so there it is
// unavailable and the images fall back to the SysTick counter.
//
// SysTick (free-running, 24 bits, core clock): under QEMU's `-icount shift=0` the virtual
// clock advances 1 ns per instruction executed and the mps2 core clock is 25 MHz, so one
// SysTick count is 40 instructions: systick_elapsed() * kInstructionsPerSystickCount is an
// instruction count with a resolution of 40 instructions, not a cycle count.
#pragma once

#include <cstdint>

namespace antsm::board {

// Core clock of the QEMU mps2 boards (SYSCLK of AN386/AN500).
inline constexpr std::uint32_t kQemuCoreClockHz = 25'000'000;
// Instructions per SysTick count under -icount shift=0 (1 ns per instruction).
inline constexpr std::uint32_t kInstructionsPerSystickCount = 1'000'000'000 / kQemuCoreClockHz;

// Starts SysTick as a free-running down counter at the core clock, no interrupt.
void systick_start();
std::uint32_t systick_now();
// Counts from `start` to `end` (two systick_now() readings less than 2^24 counts apart).
constexpr std::uint32_t systick_elapsed(std::uint32_t start, std::uint32_t end) {
  return (start - end) & 0x00FF'FFFFU;  // a down counter
}

// Enables the DWT cycle counter (DEMCR.TRCENA, DWT_CTRL.CYCCNTENA) and resets it; true if
// the counter is implemented and counts.
bool dwt_start();
std::uint32_t dwt_cycles();

}  // namespace antsm::board
