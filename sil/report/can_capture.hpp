// CAN traffic as a pcap file (the classic libpcap format with nanosecond time stamps, magic
// 0xA1B23C4D) of link type LINKTYPE_CAN_SOCKETCAN (227): each record is the 16-byte
// struct can_frame of SocketCAN with the identifier word in network byte order (bit 31
// extended format, bit 30 remote request), the DLC, three reserved bytes and eight data
// bytes. Wireshark and tshark read it; `-d can.subdissector,canopen` (or Decode As) names the
// CANopen dissector (scripts/antsm_pdo.lua decodes the PDOs' values). A path ending in .log
// gets candump's log format instead, one frame per line, `(seconds.micros) IFACE ID#DATA`
// (`ID#R` for a remote request), which canplayer and python-can read; IFACE is the arm's
// name. The file is written to a temporary name and renamed on commit().
#pragma once

#include "hal/can_bus.hpp"
#include "sil/report/atomic_file.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

namespace antsm::sil {

inline constexpr std::uint32_t kLinktypeCanSocketcan = 227;
inline constexpr std::uint32_t kPcapNanosecondMagic = 0xA1B23C4D;

// The 16 bytes of one record's packet data.
std::array<std::uint8_t, 16> socketcan_record(const hal::Frame& f);
// One line of candump's log format (with its newline), for a time stamp in ns.
std::string candump_line(const hal::Frame& f, std::int64_t t_ns, const std::string& iface);

class CanCapture {
 public:
  explicit CanCapture(const std::filesystem::path& path, std::string iface = "can0");
  // Appends one frame stamped with f.timestamp_ns (>= 0) since the capture's epoch.
  void write(const hal::Frame& f);
  // Completes the file; throws std::runtime_error naming the file on an I/O error.
  void commit();
  std::uint64_t frames() const { return frames_; }
  const std::filesystem::path& path() const { return file_.target(); }

 private:
  AtomicFile file_;
  std::string iface_;
  bool candump_ = false;
  std::uint64_t frames_ = 0;
};

}  // namespace antsm::sil
