// Worst-case bus load of the periodic traffic of one arm's classic CAN bus. Frame length
// with worst-case bit stuffing (Davis, Burns, Bril, Lukkien, "Controller Area Network (CAN)
// schedulability analysis: refuted, revisited and revised", Real-Time Systems 35, 2007):
//   bits = g + 8 s + 13 + floor((g + 8 s - 1) / 4),  g = 34 (11-bit id) or 54 (29-bit id),
// for s data bytes: g + 8 s bits are exposed to stuffing, 13 are not (CRC delimiter, ACK
// slot and delimiter, end of frame, interframe space).
#pragma once

#include <cstdint>

namespace antsm::protocol {

constexpr std::uint32_t worst_case_frame_bits(std::uint32_t data_bytes, bool extended = false) {
  const std::uint32_t g = extended ? 54U : 34U;
  return g + 8U * data_bytes + 13U + (g + 8U * data_bytes - 1U) / 4U;
}

struct BusConfig {
  std::uint32_t joints = 3;
  double control_rate_hz = 1000.0;   // SYNC, command and feedback PDOs per period
  double bitrate_bps = 1'000'000.0;  // classic CAN
  std::uint32_t heartbeat_ms = 100;  // every node (joints + arm controller); 0: none
  bool shared_command_pdo = true;    // false: one 8-byte command RPDO per joint
};

struct BusLoad {
  std::uint32_t sync_bits = 0;       // per period
  std::uint32_t command_bits = 0;    // per period
  std::uint32_t feedback_bits = 0;   // per period
  std::uint32_t command_frames = 0;  // per period
  double heartbeat_bits_per_s = 0.0;
  double bits_per_s = 0.0;
  double load = 0.0;  // fraction of the bitrate
};

constexpr BusLoad bus_load(const BusConfig& c) {
  BusLoad b;
  b.sync_bits = worst_case_frame_bits(0);
  b.command_frames = c.shared_command_pdo ? (c.joints + 2U) / 3U : c.joints;
  b.command_bits = b.command_frames * worst_case_frame_bits(8);
  b.feedback_bits = c.joints * worst_case_frame_bits(8);
  if (c.heartbeat_ms > 0) {
    b.heartbeat_bits_per_s = static_cast<double>((c.joints + 1U) * worst_case_frame_bits(1)) *
                             1000.0 / static_cast<double>(c.heartbeat_ms);
  }
  b.bits_per_s =
      static_cast<double>(b.sync_bits + b.command_bits + b.feedback_bits) * c.control_rate_hz +
      b.heartbeat_bits_per_s;
  b.load = c.bitrate_bps > 0.0 ? b.bits_per_s / c.bitrate_bps : 0.0;
  return b;
}

}  // namespace antsm::protocol
