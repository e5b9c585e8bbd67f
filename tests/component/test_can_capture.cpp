// The capture writer of `antsm run --capture`: header and records byte for byte (libpcap's
// nanosecond format, LINKTYPE_CAN_SOCKETCAN with the identifier in network byte order), and
// candump's log lines.
#include "sil/report/can_capture.hpp"

#include "tests/support/scratch_path.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace antsm::sil {
namespace {

std::vector<std::uint8_t> read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t le32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8U) |
         (static_cast<std::uint32_t>(b[at + 2]) << 16U) |
         (static_cast<std::uint32_t>(b[at + 3]) << 24U);
}

TEST(CanCapture, RecordIsSocketcanCanFrameInNetworkOrder) {
  hal::Frame f;
  f.id = 0x191;
  f.dlc = 3;
  f.data = {0xAA, 0xBB, 0xCC, 0xDD, 0, 0, 0, 0};
  auto r = socketcan_record(f);
  EXPECT_EQ(r[0], 0x00);
  EXPECT_EQ(r[2], 0x01);
  EXPECT_EQ(r[3], 0x91);
  EXPECT_EQ(r[4], 3);
  EXPECT_EQ(r[8], 0xAA);
  EXPECT_EQ(r[10], 0xCC);
  EXPECT_EQ(r[11], 0x00);  // beyond the DLC: zero, not the stale byte
  f.extended = true;
  f.remote = true;
  f.id = 0x1ABCDEF0;
  r = socketcan_record(f);
  EXPECT_EQ(r[0], 0xC0 | 0x1A);  // EFF and RTR flags above the 29-bit identifier
  EXPECT_EQ(r[3], 0xF0);
  EXPECT_EQ(r[8], 0x00);  // a remote frame carries no data
}

TEST(CanCapture, FileHasHeaderAndOneRecordPerFrame) {
  const auto dir = test::scratch_path("capture");
  std::filesystem::create_directories(dir);
  const auto path = dir / "bus.pcap";
  std::filesystem::remove(path);
  {
    CanCapture c(path);
    hal::Frame sync;
    sync.id = 0x080;
    sync.timestamp_ns = 1'500'000'123;
    c.write(sync);
    c.write(sync);
    EXPECT_FALSE(std::filesystem::exists(path));  // nothing in place before commit()
    c.commit();
    EXPECT_EQ(c.frames(), 2U);
  }
  const auto b = read_all(path);
  ASSERT_EQ(b.size(), 24U + 2U * (16U + 16U));
  EXPECT_EQ(le32(b, 0), kPcapNanosecondMagic);
  EXPECT_EQ(le32(b, 16), 16U);  // snapshot length
  EXPECT_EQ(le32(b, 20), kLinktypeCanSocketcan);
  EXPECT_EQ(le32(b, 24), 1U);            // seconds
  EXPECT_EQ(le32(b, 28), 500'000'123U);  // nanoseconds
  EXPECT_EQ(le32(b, 32), 16U);
  EXPECT_EQ(le32(b, 36), 16U);
  EXPECT_EQ(b[40 + 2], 0x00);
  EXPECT_EQ(b[40 + 3], 0x80);
  std::filesystem::remove_all(dir);
}

TEST(CanCapture, CandumpLogLinesAreWhatCanplayerReads) {
  hal::Frame f;
  f.id = 0x191;
  f.dlc = 3;
  f.data = {0xAA, 0x0B, 0xCC, 0xDD, 0, 0, 0, 0};
  EXPECT_EQ(candump_line(f, 1'500'123'999, "F1"), "(1.500123) F1 191#AA0BCC\n");
  f.id = 0x080;
  f.dlc = 0;
  EXPECT_EQ(candump_line(f, 7'000, "can0"), "(0.000007) can0 080#\n");
  f.extended = true;
  f.remote = true;
  f.id = 0x1ABCDEF0;
  EXPECT_EQ(candump_line(f, 0, "can0"), "(0.000000) can0 1ABCDEF0#R\n");
  // A .log path selects the format; the file has no header.
  const auto path = test::scratch_path("bus.log");
  std::filesystem::remove(path);
  {
    CanCapture c(path, "F2");
    hal::Frame sync;
    sync.id = 0x080;
    sync.timestamp_ns = 2'000'000;
    c.write(sync);
    c.commit();
  }
  const auto b = read_all(path);
  EXPECT_EQ(std::string(b.begin(), b.end()), "(0.002000) F2 080#\n");
  std::filesystem::remove(path);
}

TEST(CanCapture, AbandonedCaptureLeavesNoFile) {
  const auto path = test::scratch_path("abandoned.pcap");
  std::filesystem::remove(path);
  {
    CanCapture c(path);
    c.write(hal::Frame{});
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace antsm::sil
