// Upper-case hexadecimal text, zero-padded to at least a number of digits: what the CAN
// capture lines, the ID#DATA lines of the CANopen tools, the EDS files and the boot-error
// messages print.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace antsm::sil {

// Appends `v` with at least `digits` digits.
inline void append_hex(std::string& out, std::uint64_t v, std::size_t digits) {
  constexpr std::string_view kDigits = "0123456789ABCDEF";
  std::size_t n = 1;
  for (std::uint64_t rest = v >> 4U; rest != 0; rest >>= 4U) {
    ++n;
  }
  n = n < digits ? digits : n;
  for (std::size_t k = n; k-- > 0;) {
    out.push_back(kDigits[(v >> (4U * k)) & 0xFU]);
  }
}

inline std::string hex_digits(std::uint64_t v, std::size_t digits) {
  std::string s;
  append_hex(s, v, digits);
  return s;
}

}  // namespace antsm::sil
