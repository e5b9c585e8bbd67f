#include "sil/tool/bus_load_report.hpp"

#include <iomanip>
#include <string>

namespace antsm::sil {

int print_bus_load(std::ostream& out, const protocol::BusConfig& c, double limit) {
  const protocol::BusLoad b = protocol::bus_load(c);
  const double period_us = 1e6 / c.control_rate_hz;
  const auto row = [&](const char* what, double frames, double bits_each, double per_s) {
    out << "  " << std::left << std::setw(34) << what << std::right << std::setw(8) << std::fixed
        << std::setprecision(0) << frames << std::setw(10) << bits_each << std::setw(12) << per_s
        << std::setw(8) << std::setprecision(2) << 100.0 * per_s / c.bitrate_bps << " %\n";
  };
  out << "CAN bus budget: " << c.joints << " joints, " << std::setprecision(0) << std::fixed
      << c.control_rate_hz << " Hz, " << c.bitrate_bps / 1e6 << std::setprecision(3)
      << " Mbit/s classic CAN, worst-case bit stuffing (period " << std::setprecision(1)
      << period_us << " us)\n"
      << "  " << std::left << std::setw(34) << "frame" << std::right << std::setw(8) << "frames"
      << std::setw(10) << "bits" << std::setw(12) << "bit/s" << std::setw(10) << "load\n";
  const double rate = c.control_rate_hz;
  row("SYNC (0x080, 0 bytes)", 1, b.sync_bits, b.sync_bits * rate);
  row(c.shared_command_pdo ? "command RPDO, shared (8 bytes)" : "command RPDO per joint (8 bytes)",
      b.command_frames, protocol::worst_case_frame_bits(8), b.command_bits * rate);
  row("feedback TPDO per joint (8 bytes)", c.joints, protocol::worst_case_frame_bits(8),
      b.feedback_bits * rate);
  if (c.heartbeat_ms > 0) {
    const std::string what = "heartbeats (1 byte, every " + std::to_string(c.heartbeat_ms) + " ms)";
    row(what.c_str(), c.joints + 1, protocol::worst_case_frame_bits(1), b.heartbeat_bits_per_s);
  }
  out << "  total " << std::setprecision(0) << b.bits_per_s << " bit/s = " << std::setprecision(2)
      << 100.0 * b.load << " % of the bus (limit " << 100.0 * limit
      << " %): " << (b.load <= limit ? "within budget" : "OVER BUDGET") << "\n";
  return b.load <= limit ? 0 : 1;
}

}  // namespace antsm::sil
