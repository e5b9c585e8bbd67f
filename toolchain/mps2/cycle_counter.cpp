// SysTick and DWT registers of the ARMv7-M system control space (see cycle_counter.hpp).
#include "cycle_counter.hpp"

#include <cstdint>

namespace antsm::board {
namespace {

volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);  // NOLINT: memory-mapped register
}

constexpr std::uintptr_t kSystCsr = 0xE000'E010;
constexpr std::uintptr_t kSystRvr = 0xE000'E014;
constexpr std::uintptr_t kSystCvr = 0xE000'E018;
constexpr std::uintptr_t kDemcr = 0xE000'EDFC;
constexpr std::uintptr_t kDwtCtrl = 0xE000'1000;
constexpr std::uintptr_t kDwtCyccnt = 0xE000'1004;
constexpr std::uint32_t kDemcrTrcena = 1U << 24U;
constexpr std::uint32_t kDwtCtrlNoCyccnt = 1U << 25U;
constexpr std::uint32_t kDwtCtrlCyccntena = 1U;

}  // namespace

void systick_start() {
  reg(kSystCsr) = 0;
  reg(kSystRvr) = 0x00FF'FFFF;
  reg(kSystCvr) = 0;                // any write clears the counter
  reg(kSystCsr) = (1U << 2U) | 1U;  // CLKSOURCE = core clock, ENABLE, no TICKINT
}

std::uint32_t systick_now() {
  return reg(kSystCvr);
}

bool dwt_start() {
  reg(kDemcr) = reg(kDemcr) | kDemcrTrcena;
  if ((reg(kDwtCtrl) & kDwtCtrlNoCyccnt) != 0U) {
    return false;
  }
  reg(kDwtCyccnt) = 0;
  reg(kDwtCtrl) = reg(kDwtCtrl) | kDwtCtrlCyccntena;
  const std::uint32_t a = reg(kDwtCyccnt);
  asm volatile("nop\n nop\n nop\n nop\n nop\n nop\n nop\n nop");
  return reg(kDwtCyccnt) != a;
}

std::uint32_t dwt_cycles() {
  return reg(kDwtCyccnt);
}

}  // namespace antsm::board
