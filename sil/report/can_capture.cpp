#include "sil/report/can_capture.hpp"

#include "sil/common/hex.hpp"

#include <ostream>
#include <utility>

namespace antsm::sil {

namespace {

// pcap headers are in the writer's byte order; readers detect it from the magic number.
// Written little-endian explicitly, so the file does not depend on the host.
void put_le32(std::ostream& o, std::uint32_t v) {
  const std::array<char, 4> b{static_cast<char>(v & 0xFFU), static_cast<char>((v >> 8U) & 0xFFU),
                              static_cast<char>((v >> 16U) & 0xFFU),
                              static_cast<char>((v >> 24U) & 0xFFU)};
  o.write(b.data(), b.size());
}

void put_le16(std::ostream& o, std::uint16_t v) {
  const std::array<char, 2> b{static_cast<char>(v & 0xFFU), static_cast<char>((v >> 8U) & 0xFFU)};
  o.write(b.data(), b.size());
}

constexpr std::uint32_t kRecordBytes = 16;

}  // namespace

std::array<std::uint8_t, 16> socketcan_record(const hal::Frame& f) {
  std::uint32_t id = f.extended ? (f.id & 0x1FFFFFFFU) | 0x80000000U : f.id & 0x7FFU;
  if (f.remote) {
    id |= 0x40000000U;
  }
  std::array<std::uint8_t, 16> r{};
  r[0] = static_cast<std::uint8_t>(id >> 24U);  // network byte order (LINKTYPE_CAN_SOCKETCAN)
  r[1] = static_cast<std::uint8_t>((id >> 16U) & 0xFFU);
  r[2] = static_cast<std::uint8_t>((id >> 8U) & 0xFFU);
  r[3] = static_cast<std::uint8_t>(id & 0xFFU);
  const std::uint8_t dlc = f.dlc > 8 ? 8 : f.dlc;
  r[4] = dlc;
  for (std::size_t k = 0; k < dlc && !f.remote; ++k) {
    r[8 + k] = f.data[k];
  }
  return r;
}

std::string candump_line(const hal::Frame& f, std::int64_t t_ns, const std::string& iface) {
  const std::int64_t t = t_ns < 0 ? 0 : t_ns;
  const std::string micros = std::to_string((t / 1000) % 1'000'000);
  std::string s = "(" + std::to_string(t / 1'000'000'000) + "." +
                  std::string(6 - micros.size(), '0') + micros + ") " + iface + " ";
  if (f.extended) {
    append_hex(s, f.id & 0x1FFFFFFFU, 8);
  } else {
    append_hex(s, f.id & 0x7FFU, 3);
  }
  s.push_back('#');
  if (f.remote) {
    s.push_back('R');
  } else {
    for (std::size_t k = 0; k < f.dlc && k < 8; ++k) {
      append_hex(s, f.data[k], 2);
    }
  }
  s.push_back('\n');
  return s;
}

CanCapture::CanCapture(const std::filesystem::path& path, std::string iface)
    : file_(path), iface_(std::move(iface)), candump_(path.extension() == ".log") {
  if (candump_) {
    return;  // a candump log has no header
  }
  std::ostream& o = file_.stream();
  put_le32(o, kPcapNanosecondMagic);
  put_le16(o, 2);  // version 2.4
  put_le16(o, 4);
  put_le32(o, 0);             // reserved (was thiszone)
  put_le32(o, 0);             // reserved (was sigfigs)
  put_le32(o, kRecordBytes);  // snapshot length
  put_le32(o, kLinktypeCanSocketcan);
}

void CanCapture::write(const hal::Frame& f) {
  if (candump_) {
    file_.stream() << candump_line(f, f.timestamp_ns, iface_);
    ++frames_;
    return;
  }
  const std::int64_t t = f.timestamp_ns < 0 ? 0 : f.timestamp_ns;
  std::ostream& o = file_.stream();
  put_le32(o, static_cast<std::uint32_t>(t / 1'000'000'000));
  put_le32(o, static_cast<std::uint32_t>(t % 1'000'000'000));
  put_le32(o, kRecordBytes);
  put_le32(o, kRecordBytes);
  const auto r = socketcan_record(f);
  for (const std::uint8_t b : r) {
    o.put(static_cast<char>(b));
  }
  ++frames_;
}

void CanCapture::commit() {
  file_.commit();
}

}  // namespace antsm::sil
