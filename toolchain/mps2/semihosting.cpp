// Semihosting calls and a minimal number formatter (see semihosting.hpp).
#include "semihosting.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace antsm::board {
namespace {

constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

std::uint32_t semihost_call(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void write(const char* text) {
  semihost_call(kSysWrite0, text);
}

void write_uint(std::uint64_t value) {
  std::array<char, 24> buf{};
  std::size_t i = buf.size() - 1;  // buf[last] stays NUL
  do {
    buf[--i] = static_cast<char>('0' + static_cast<int>(value % 10U));
    value /= 10U;
  } while (value != 0U && i > 0);
  write(&buf[i]);
}

void write_int(std::int64_t value) {
  if (value < 0) {
    write("-");
    write_uint(static_cast<std::uint64_t>(-(value + 1)) + 1U);
  } else {
    write_uint(static_cast<std::uint64_t>(value));
  }
}

void write_hex(std::uint32_t value) {
  std::array<char, 11> buf{};
  buf[0] = '0';
  buf[1] = 'x';
  for (std::size_t k = 0; k < 8; ++k) {
    const std::uint32_t nibble = (value >> (28U - 4U * k)) & 0xFU;
    buf[2 + k] = static_cast<char>(nibble < 10U ? '0' + nibble : 'a' + nibble - 10U);
  }
  write(buf.data());
}

void write_fixed(double value, int decimals) {
  if (std::isnan(value)) {
    write("nan");
    return;
  }
  if (std::isinf(value)) {
    write(value < 0 ? "-inf" : "inf");
    return;
  }
  if (value < 0) {
    write("-");
    value = -value;
  }
  double scale = 1.0;
  for (int k = 0; k < decimals && value * scale * 10.0 < 9.0e18; ++k) {
    scale *= 10.0;  // fewer decimals for large values: the scaled value must fit 64 bits
  }
  if (value >= 9.0e18) {
    write(">9e18");
    return;
  }
  const auto scaled = static_cast<std::uint64_t>(std::llround(value * scale));
  const auto unit = static_cast<std::uint64_t>(scale);
  write_uint(scaled / unit);
  if (unit > 1U) {
    write(".");
    std::uint64_t frac = scaled % unit;
    for (std::uint64_t d = unit / 10U; d > 0; d /= 10U) {
      const char digit[2] = {static_cast<char>('0' + static_cast<int>(frac / d)), '\0'};
      write(digit);
      frac %= d;
    }
  }
}

void exit(int code) {
  const std::array<std::uint32_t, 2> block = {kAdpStoppedApplicationExit,
                                              static_cast<std::uint32_t>(code)};
  for (;;) {  // the debugger ends the program; spin if none does
    semihost_call(kSysExitExtended, block.data());
  }
}

}  // namespace antsm::board
