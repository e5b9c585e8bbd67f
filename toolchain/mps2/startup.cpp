// Vector table, reset and fault handlers and the bare C++ run time of the mps2 images (see
// board.hpp). No heap exists: the linker script defines none and check_no_heap_symbols
// fails the build if an allocator is linked.
#include "board.hpp"

#include <cstddef>
#include <cstdint>

extern "C" {
// Linker script symbols (toolchain/mps2/sections.ld).
extern std::uint32_t __stack_limit;  // NOLINT(bugprone-reserved-identifier)
extern std::uint32_t __stack_top;    // NOLINT(bugprone-reserved-identifier)
extern std::uint32_t __data_load;    // NOLINT(bugprone-reserved-identifier)
extern std::uint32_t __data_start;   // NOLINT(bugprone-reserved-identifier)
extern std::uint32_t __data_end;     // NOLINT(bugprone-reserved-identifier)
extern std::uint32_t __bss_start;    // NOLINT(bugprone-reserved-identifier)
extern std::uint32_t __bss_end;      // NOLINT(bugprone-reserved-identifier)
using InitFunction = void (*)();
extern InitFunction __preinit_array_start[];  // NOLINT
extern InitFunction __preinit_array_end[];    // NOLINT
extern InitFunction __init_array_start[];     // NOLINT
extern InitFunction __init_array_end[];       // NOLINT

void Reset_Handler();
void antsm_reset_c();
void antsm_exit_with(int code);
void antsm_fault_entry();
void antsm_fault_report(const std::uint32_t* frame, std::uint32_t exc_return);
void antsm_unexpected_interrupt();
}

namespace {

constexpr std::uint32_t kStackPaint = 0xA5A5'A5A5U;

volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);  // NOLINT: memory-mapped register
}
constexpr std::uintptr_t kScbVtor = 0xE000'ED08;
constexpr std::uintptr_t kScbCcr = 0xE000'ED14;
constexpr std::uintptr_t kScbShcsr = 0xE000'ED24;
constexpr std::uintptr_t kScbCfsr = 0xE000'ED28;
constexpr std::uintptr_t kScbHfsr = 0xE000'ED2C;
constexpr std::uintptr_t kScbMmfar = 0xE000'ED34;
constexpr std::uintptr_t kScbBfar = 0xE000'ED38;

using Handler = void (*)();

}  // namespace

// The vector table: initial stack pointer, then the 15 system exceptions and the first 16
// external interrupts (unused by the images; any that fires is reported as a fault).
extern "C" __attribute__((section(".vectors"), used)) const Handler antsm_vectors[32] = {
    reinterpret_cast<Handler>(&__stack_top),  // NOLINT: the architecture's table layout
    Reset_Handler,
    antsm_fault_entry,  // NMI
    antsm_fault_entry,  // HardFault
    antsm_fault_entry,  // MemManage
    antsm_fault_entry,  // BusFault
    antsm_fault_entry,  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    antsm_unexpected_interrupt,  // SVCall
    antsm_unexpected_interrupt,  // DebugMonitor
    nullptr,
    antsm_unexpected_interrupt,  // PendSV
    antsm_unexpected_interrupt,  // SysTick (the images poll it; its interrupt stays off)
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
    antsm_unexpected_interrupt,
};

// The first instructions after reset. Naked and in assembly: the compiler may use VFP
// registers in any C++ function (a vpush in a prologue), so CP10/CP11 are given full access
// in CPACR before the first one runs. Then the C++ run time is set up, main() runs (called
// from assembly: C++ code may not call main) and its result becomes the exit code.
extern "C" __attribute__((naked, noreturn)) void Reset_Handler() {
  asm volatile(
      "ldr r0, =0xE000ED88 \n"  // CPACR
      "ldr r1, [r0]        \n"
      "orr r1, r1, #(0xF << 20) \n"
      "str r1, [r0]        \n"
      "dsb                 \n"
      "isb                 \n"
      "bl antsm_reset_c    \n"
      "bl main             \n"
      "b antsm_exit_with   \n");
}

// A product start-up for a real part adds here what QEMU does not model: clock tree and flash
// wait states, the M7's instruction and data caches, the independent watchdog.
extern "C" void antsm_reset_c() {
  reg(kScbVtor) = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(antsm_vectors));
  const std::uint32_t* src = &__data_load;
  for (std::uint32_t* dst = &__data_start; dst < &__data_end;) {
    *dst++ = *src++;
  }
  for (std::uint32_t* dst = &__bss_start; dst < &__bss_end;) {
    *dst++ = 0;
  }
  // Paint the stack below the current frame (and a 64-byte margin) for the high-water mark.
  std::uintptr_t sp = 0;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (volatile std::uint32_t* p = &__stack_limit; reinterpret_cast<std::uintptr_t>(p) + 64U < sp;
       ++p) {
    *p = kStackPaint;
  }
  // Usage, bus and memory-management faults as their own exceptions (reported with their
  // status registers), and division by zero traps.
  reg(kScbShcsr) = reg(kScbShcsr) | (1U << 16U) | (1U << 17U) | (1U << 18U);
  reg(kScbCcr) = reg(kScbCcr) | (1U << 4U);
  for (InitFunction* f = __preinit_array_start; f < __preinit_array_end; ++f) {
    (*f)();
  }
  for (InitFunction* f = __init_array_start; f < __init_array_end; ++f) {
    (*f)();
  }
}

extern "C" __attribute__((noreturn)) void antsm_exit_with(int code) {
  antsm::board::exit(code);
}

// Passes the stacked exception frame (MSP or PSP, from EXC_RETURN bit 2) to the reporter.
extern "C" __attribute__((naked)) void antsm_fault_entry() {
  asm volatile(
      "tst lr, #4    \n"
      "ite eq        \n"
      "mrseq r0, msp \n"
      "mrsne r0, psp \n"
      "mov r1, lr    \n"
      "b antsm_fault_report \n");
}

extern "C" __attribute__((noreturn)) void antsm_fault_report(const std::uint32_t* frame,
                                                             std::uint32_t exc_return) {
  using antsm::board::write;
  using antsm::board::write_hex;
  std::uint32_t ipsr = 0;
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  write("\nFAULT: exception ");
  antsm::board::write_uint(ipsr & 0x1FFU);
  write(" (2 NMI, 3 HardFault, 4 MemManage, 5 BusFault, 6 UsageFault)\n  pc=");
  write_hex(frame[6]);
  write(" lr=");
  write_hex(frame[5]);
  write(" xpsr=");
  write_hex(frame[7]);
  write(" exc_return=");
  write_hex(exc_return);
  write("\n  cfsr=");
  write_hex(reg(kScbCfsr));
  write(" hfsr=");
  write_hex(reg(kScbHfsr));
  write(" mmfar=");
  write_hex(reg(kScbMmfar));
  write(" bfar=");
  write_hex(reg(kScbBfar));
  write("\n");
  antsm::board::exit(3);
}

extern "C" __attribute__((noreturn)) void antsm_unexpected_interrupt() {
  std::uint32_t ipsr = 0;
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  antsm::board::write("\nFAULT: unexpected exception ");
  antsm::board::write_uint(ipsr & 0x1FFU);
  antsm::board::write("\n");
  antsm::board::exit(3);
}

namespace antsm::board {

std::size_t stack_reserved_bytes() {
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) -
                                  reinterpret_cast<std::uintptr_t>(&__stack_limit));
}

std::size_t stack_high_water_bytes() {
  const std::uint32_t* p = &__stack_limit;
  while (p < &__stack_top && *p == kStackPaint) {
    ++p;
  }
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) -
                                  reinterpret_cast<std::uintptr_t>(p));
}

}  // namespace antsm::board

// The bare C++ run time. Static objects are never destroyed (the firmware never returns
// from main), so destructor registration is a no-op and allocates nothing.
extern "C" {
void* __dso_handle = nullptr;  // NOLINT(bugprone-reserved-identifier)
int __aeabi_atexit(void*, void (*)(void*), void*) {
  return 0;
}  // NOLINT
int __cxa_atexit(void (*)(void*), void*, void*) {
  return 0;
}  // NOLINT
__attribute__((noreturn)) void __cxa_pure_virtual() {  // NOLINT
  antsm::board::write("\nFAULT: pure virtual call\n");
  antsm::board::exit(3);
}
// newlib's abort() ends here (a failed std:: precondition, e.g. std::__throw_* without
// exceptions).
__attribute__((noreturn)) void _exit(int code) {  // NOLINT(bugprone-reserved-identifier)
  antsm::board::write("\nFAULT: _exit/abort\n");
  antsm::board::exit(code == 0 ? 4 : code);
}
}
