// CAN frames as text lines in candump's compact form, `ID#DATA` (hex; ID 3 digits, DATA 0-8
// bytes as pairs), one per line: what antsm-canopen-bridge and antsm-vcan-canopen --relay
// exchange with a CANopen master (tests/canopen).
#pragma once

#include "hal/can_bus.hpp"
#include "sil/common/hex.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace antsm::sil::canopen {

// Appends `f` as a line.
inline void append_line(std::string& out, const hal::Frame& f) {
  append_hex(out, f.id & 0xFFFU, 3);  // three digits: the lines carry 11-bit identifiers
  out.push_back('#');
  for (std::size_t k = 0; k < f.dlc; ++k) {
    append_hex(out, f.data[k], 2);
  }
  out.push_back('\n');
}

inline int hex_digit(char c) {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  return -1;
}

// `ID#DATA`, or nothing with the reason in `why`.
inline std::optional<hal::Frame> parse_line(std::string_view line, std::string& why) {
  const auto hash = line.find('#');
  if (hash == std::string_view::npos || hash == 0 || hash > 3) {
    why = "expected ID#DATA with a 1-3 digit hex ID";
    return std::nullopt;
  }
  hal::Frame f;
  f.id = 0;
  for (std::size_t k = 0; k < hash; ++k) {
    const int d = hex_digit(line[k]);
    if (d < 0) {
      why = "the ID is not hex";
      return std::nullopt;
    }
    f.id = (f.id << 4U) | static_cast<std::uint32_t>(d);
  }
  const std::size_t digits = line.size() - hash - 1;
  if (f.id > 0x7FF || digits % 2 != 0 || digits > 16) {
    why = "expected an 11-bit ID and 0-8 data bytes as hex pairs";
    return std::nullopt;
  }
  f.dlc = static_cast<std::uint8_t>(digits / 2);
  for (std::size_t k = 0; k < f.dlc; ++k) {
    const int hi = hex_digit(line[hash + 1 + 2 * k]);
    const int lo = hex_digit(line[hash + 2 + 2 * k]);
    if (hi < 0 || lo < 0) {
      why = "a data byte is not hex";
      return std::nullopt;
    }
    f.data[k] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  return f;
}

// Complete lines out of a byte stream: feed() what was read, then next() until nullopt.
class LineReader {
 public:
  void feed(std::string_view bytes) { pending_.append(bytes); }
  // The next complete line without its end (a trailing CR dropped), empty lines skipped.
  std::optional<std::string> next() {
    for (auto nl = pending_.find('\n'); nl != std::string::npos; nl = pending_.find('\n')) {
      std::string line = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      ++number_;
      if (!line.empty() && line.back() == '\r') {
        line.pop_back();
      }
      if (!line.empty()) {
        return line;
      }
    }
    return std::nullopt;
  }
  long number() const { return number_; }  // of the line next() returned last

 private:
  std::string pending_;
  long number_ = 0;
};

}  // namespace antsm::sil::canopen
