// Classic CAN 2.0A/B frames as they are on the wire (identifier, DLC, up to eight data
// bytes), and the little-endian field access CANopen uses (CiA 301 §7.1:
// multi-byte values are sent least significant byte first). Readers check the bounds they
// are given; a frame that is too short for a field is the decoder's to reject, never read.
#pragma once

#include "hal/can_bus.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace antsm::protocol {

inline constexpr std::uint32_t kStandardIdMask = 0x7FFU;
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFU;
inline constexpr std::uint8_t kMaxDlc = 8;

// The frame type is the HAL's (hal/can_bus.hpp): the bytes on the wire plus a receive time.
using CanFrame = hal::Frame;

constexpr bool well_formed(const CanFrame& f) {
  return f.dlc <= kMaxDlc && f.id <= (f.extended ? kExtendedIdMask : kStandardIdMask);
}

// Little-endian unsigned field of `bytes` bytes at offset (offset + bytes <= 8 by contract).
constexpr std::uint32_t get_le(const std::array<std::uint8_t, 8>& d, std::size_t offset,
                               std::size_t bytes) {
  std::uint32_t v = 0;
  for (std::size_t k = 0; k < bytes; ++k) {
    v |= static_cast<std::uint32_t>(d[offset + k]) << (8U * k);
  }
  return v;
}

constexpr void put_le(std::array<std::uint8_t, 8>& d, std::size_t offset, std::size_t bytes,
                      std::uint32_t v) {
  for (std::size_t k = 0; k < bytes; ++k) {
    d[offset + k] = static_cast<std::uint8_t>((v >> (8U * k)) & 0xFFU);
  }
}

constexpr std::int16_t get_i16(const std::array<std::uint8_t, 8>& d, std::size_t offset) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(get_le(d, offset, 2)));
}

constexpr std::int32_t get_i32(const std::array<std::uint8_t, 8>& d, std::size_t offset) {
  return static_cast<std::int32_t>(get_le(d, offset, 4));
}

constexpr void put_i16(std::array<std::uint8_t, 8>& d, std::size_t offset, std::int16_t v) {
  put_le(d, offset, 2, static_cast<std::uint16_t>(v));
}

constexpr void put_i32(std::array<std::uint8_t, 8>& d, std::size_t offset, std::int32_t v) {
  put_le(d, offset, 4, static_cast<std::uint32_t>(v));
}

}  // namespace antsm::protocol
