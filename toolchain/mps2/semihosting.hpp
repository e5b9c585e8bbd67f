// ARM semihosting (the "Angel" interface of the Arm debug architecture): a BKPT 0xAB with the
// operation in r0 and its argument in r1, serviced by the debugger or, here, by QEMU's
// `-semihosting-config enable=on,target=native`. Only what the images and the on-target
// tests need: console output and an exit code. On a board without a debugger attached a
// semihosting call is a HardFault; a product build replaces this with a UART (see
// toolchain/README.md).
#pragma once

#include <cstdint>

namespace antsm::board {

// SYS_WRITE0: writes a NUL-terminated string to the host console.
void write(const char* text);
// Decimal, hexadecimal and fixed-point output, without printf (newlib's pulls in the heap).
void write_int(std::int64_t value);
void write_uint(std::uint64_t value);
void write_hex(std::uint32_t value);
// value with `decimals` digits after the point; non-finite values print as nan/inf.
void write_fixed(double value, int decimals);
// SYS_EXIT_EXTENDED: ends the QEMU run with `code` as its exit status. Never returns.
[[noreturn]] void exit(int code);

}  // namespace antsm::board
