// CANopen predefined connection set (CiA 301 §7.3.5): the COB-IDs of NMT, SYNC, EMCY, the
// first two PDO pairs, SDO and heartbeat for node-IDs 1..127, and the classification of a
// received identifier. Extended or remote frames are not part of this set.
#pragma once

#include "firmware/protocol/can_frame.hpp"

#include <cstdint>

namespace antsm::protocol {

inline constexpr std::uint32_t kCobNmt = 0x000;
inline constexpr std::uint32_t kCobSync = 0x080;
inline constexpr std::uint32_t kCobEmcy = 0x080;  // + node-ID
inline constexpr std::uint32_t kCobTpdo1 = 0x180;
inline constexpr std::uint32_t kCobRpdo1 = 0x200;
inline constexpr std::uint32_t kCobTpdo2 = 0x280;
inline constexpr std::uint32_t kCobRpdo2 = 0x300;
inline constexpr std::uint32_t kCobSdoTx = 0x580;  // server -> client
inline constexpr std::uint32_t kCobSdoRx = 0x600;  // client -> server
inline constexpr std::uint32_t kCobHeartbeat = 0x700;

inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;

constexpr bool valid_node_id(unsigned id) {
  return id >= kMinNodeId && id <= kMaxNodeId;
}

enum class CobKind : std::uint8_t {
  kNmt,
  kSync,
  kEmcy,
  kTpdo1,
  kRpdo1,
  kTpdo2,
  kRpdo2,
  kSdoTx,
  kSdoRx,
  kHeartbeat,
  kUnknown,
};

struct CobId {
  CobKind kind = CobKind::kUnknown;
  std::uint8_t node = 0;  // 0 for NMT and SYNC
};

constexpr CobId classify(const CanFrame& f) {
  if (f.extended || f.remote || f.id > kStandardIdMask) {
    return {};
  }
  if (f.id == kCobNmt) {
    return {CobKind::kNmt, 0};
  }
  if (f.id == kCobSync) {
    return {CobKind::kSync, 0};
  }
  const auto base = f.id & 0x780U;
  const auto node = static_cast<std::uint8_t>(f.id & 0x7FU);
  if (!valid_node_id(node)) {
    return {};
  }
  switch (base) {
    case kCobEmcy:
      return {CobKind::kEmcy, node};
    case kCobTpdo1:
      return {CobKind::kTpdo1, node};
    case kCobRpdo1:
      return {CobKind::kRpdo1, node};
    case kCobTpdo2:
      return {CobKind::kTpdo2, node};
    case kCobRpdo2:
      return {CobKind::kRpdo2, node};
    case kCobSdoTx:
      return {CobKind::kSdoTx, node};
    case kCobSdoRx:
      return {CobKind::kSdoRx, node};
    case kCobHeartbeat:
      return {CobKind::kHeartbeat, node};
    default:
      return {};
  }
}

}  // namespace antsm::protocol
