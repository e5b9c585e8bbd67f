// The SIL's CAN bus: finite mailboxes and FIFOs, arbitration by identifier, exact bit time.
#include "hal/loopback/loopback_bus.hpp"

#include "firmware/protocol/bus_load.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

namespace antsm::hal::loopback {
namespace {

Frame frame(std::uint32_t id, std::uint8_t dlc, std::uint8_t fill = 0xA5) {
  Frame f;
  f.id = id;
  f.dlc = dlc;
  f.data.fill(fill);
  return f;
}

TEST(LoopbackBus, FrameLengthLiesBetweenNominalAndWorstCaseStuffing) {
  // Nominal (no stuff bits): 47 + 8 s bits for 11-bit identifiers, 67 + 8 s for 29-bit,
  // both with the 3-bit interframe space; the worst case is Davis et al.'s bound.
  std::mt19937 rng(9);
  for (int k = 0; k < 20000; ++k) {
    Frame f;
    f.extended = (k % 3) == 0;
    f.id = static_cast<std::uint32_t>(rng()) & (f.extended ? 0x1FFFFFFFU : 0x7FFU);
    f.dlc = static_cast<std::uint8_t>(rng() % 9);
    for (auto& b : f.data) {
      b = static_cast<std::uint8_t>(rng());
    }
    const std::uint32_t bits = frame_bits(f);
    const std::uint32_t nominal = (f.extended ? 67U : 47U) + 8U * f.dlc;
    ASSERT_GE(bits, nominal);
    ASSERT_LE(bits, protocol::worst_case_frame_bits(f.dlc, f.extended));
  }
  // Long runs of equal bits are stuffed: an all-zero frame needs more bits than one whose
  // data alternates.
  EXPECT_GT(frame_bits(frame(0x000, 8, 0x00)), frame_bits(frame(0x2AA, 8, 0x55)));
}

// The frame written out bit by bit, as a transmitter does: the fields, the CRC-15 computed
// one bit at a time, then a complementary bit inserted after every five equal bits of the
// stream being sent (stuff bits included). A receiver's check: the unstuffed bits with the
// CRC appended leave the register cleared.
std::uint32_t reference_frame_bits(const Frame& f) {
  std::vector<bool> bits;
  const auto put = [&](std::uint32_t value, int width) {
    for (int k = width - 1; k >= 0; --k) {
      bits.push_back(((value >> k) & 1U) != 0);
    }
  };
  put(0, 1);
  if (f.extended) {
    put((f.id >> 18U) & 0x7FFU, 11);
    put(3, 2);
    put(f.id & 0x3FFFFU, 18);
    put(f.remote ? 1U : 0U, 1);
    put(0, 2);
  } else {
    put(f.id & 0x7FFU, 11);
    put(f.remote ? 1U : 0U, 1);
    put(0, 2);
  }
  put(f.dlc & 0x0FU, 4);
  for (int k = 0; !f.remote && k < std::min<int>(f.dlc, 8); ++k) {
    put(f.data[static_cast<std::size_t>(k)], 8);
  }
  const auto crc_of = [](const std::vector<bool>& v) {
    std::uint32_t crc = 0;
    for (const bool b : v) {
      const bool top = ((crc >> 14U) & 1U) != 0;
      crc = (crc << 1U) & 0x7FFFU;
      if (b != top) {
        crc ^= 0x4599U;
      }
    }
    return crc;
  };
  put(crc_of(bits), 15);
  EXPECT_EQ(crc_of(bits), 0U);
  std::vector<bool> wire;
  int run = 0;
  for (const bool b : bits) {
    run = !wire.empty() && wire.back() == b ? run + 1 : 1;
    wire.push_back(b);
    if (run == 5) {
      wire.push_back(!b);
      run = 1;
    }
  }
  return static_cast<std::uint32_t>(wire.size()) + 10U + 3U;
}

TEST(LoopbackBus, FrameLengthEqualsTheBitByBitTransmitter) {
  std::mt19937 rng(21);
  // Bytes with long runs of equal bits as well as random ones: runs across field
  // boundaries, runs longer than a machine word, stuff bits that start the next run.
  const std::array<std::uint8_t, 6> runs{0x00, 0xFF, 0x0F, 0xF0, 0x1F, 0xE0};
  for (int k = 0; k < 200000; ++k) {
    Frame f;
    f.extended = (k % 2) == 0;
    const std::uint32_t id_mask = f.extended ? 0x1FFFFFFFU : 0x7FFU;
    const auto pick = rng() % 4;
    f.id = pick == 0 ? 0U : pick == 1 ? id_mask : static_cast<std::uint32_t>(rng()) & id_mask;
    f.remote = rng() % 8 == 0;
    f.dlc = static_cast<std::uint8_t>(rng() % 16);  // 9-15: the DLC field, 8 data bytes
    const bool runny = rng() % 2 == 0;
    for (auto& b : f.data) {
      b = runny ? runs[rng() % runs.size()] : static_cast<std::uint8_t>(rng());
    }
    ASSERT_EQ(frame_bits(f), reference_frame_bits(f))
        << "id 0x" << std::hex << f.id << " ext " << f.extended << " dlc " << std::dec << int{f.dlc}
        << " remote " << f.remote;
  }
}

TEST(LoopbackBus, LowestIdentifierWinsArbitration) {
  Bus bus;
  Port& a = bus.attach();
  Port& b = bus.attach();
  Port& rx = bus.attach();
  bus.advance(0);
  ASSERT_EQ(a.send(frame(0x181, 8)), SendResult::kQueued);
  ASSERT_EQ(b.send(frame(0x080, 0)), SendResult::kQueued);
  bus.advance(1'000'000);
  Frame f;
  ASSERT_TRUE(rx.receive(f));
  EXPECT_EQ(f.id, 0x080U);
  ASSERT_TRUE(rx.receive(f));
  EXPECT_EQ(f.id, 0x181U);
  EXPECT_FALSE(rx.receive(f));
  // The sender does not receive its own frame; the other sender does.
  ASSERT_TRUE(a.receive(f));
  EXPECT_EQ(f.id, 0x080U);
}

TEST(LoopbackBus, TransmissionTakesItsBitTime) {
  Bus bus;  // 1 Mbit/s: one bit per microsecond
  Port& tx = bus.attach();
  Port& rx = bus.attach();
  bus.advance(0);
  const Frame f = frame(0x191, 8);
  const auto bits = static_cast<std::int64_t>(frame_bits(f));
  tx.send(f);
  bus.advance(bits * 1000 - 1);
  Frame got;
  EXPECT_FALSE(rx.receive(got));
  bus.advance(bits * 1000);
  ASSERT_TRUE(rx.receive(got));
  EXPECT_EQ(got, f);
  EXPECT_EQ(got.timestamp_ns, bits * 1000);
}

TEST(LoopbackBus, MailboxesAndFifosAreFiniteAndReportOverflow) {
  BusParams p;
  p.tx_mailboxes = 3;
  p.rx_fifo = 4;
  Bus bus(p);
  Port& tx = bus.attach();
  Port& rx = bus.attach();
  bus.advance(0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(tx.send(frame(0x200 + static_cast<std::uint32_t>(k), 8)), SendResult::kQueued);
  }
  EXPECT_EQ(tx.send(frame(0x210, 8)), SendResult::kMailboxesFull);
  EXPECT_EQ(tx.status().tx_rejected, 1U);
  EXPECT_EQ(tx.send(frame(0x800, 8)), SendResult::kInvalid);
  for (int k = 0; k < 10; ++k) {  // the receiver never reads
    bus.advance((k + 1) * 1'000'000LL);
    tx.send(frame(0x300 + static_cast<std::uint32_t>(k), 8));
  }
  bus.advance(20'000'000);
  EXPECT_EQ(rx.status().rx_overruns, 13U - 4U);
}

TEST(LoopbackBus, AcceptanceFilters) {
  Bus bus;
  Port& tx = bus.attach();
  Port& rx = bus.attach();
  const Filter sync_only{0x080, 0x7FF, false};
  ASSERT_TRUE(rx.set_filters({&sync_only, 1}));
  bus.advance(0);
  tx.send(frame(0x181, 8));
  tx.send(frame(0x080, 0));
  bus.advance(1'000'000);
  Frame f;
  ASSERT_TRUE(rx.receive(f));
  EXPECT_EQ(f.id, 0x080U);
  EXPECT_FALSE(rx.receive(f));
}

TEST(LoopbackBus, MeasuredLoadOfThreeJointsAtOneKilohertz) {
  // SYNC, one shared command PDO and three feedback PDOs every millisecond for 1 s: the
  // measured load must lie between the nominal frame lengths and the worst-case budget.
  Bus bus;
  Port& master = bus.attach();
  std::array<Port*, 3> joints{&bus.attach(), &bus.attach(), &bus.attach()};
  std::mt19937 rng(4);
  for (int k = 0; k < 1000; ++k) {
    const std::int64_t t = k * 1'000'000LL;
    bus.advance(t);
    master.send(frame(0x080, 0));
    master.send(frame(0x201, 8, static_cast<std::uint8_t>(rng())));
    for (std::size_t j = 0; j < 3; ++j) {
      joints[j]->send(
          frame(0x191 + static_cast<std::uint32_t>(j), 8, static_cast<std::uint8_t>(rng())));
    }
  }
  bus.advance(1'000'000'000LL);
  const double nominal = (47.0 + 4 * (47.0 + 64.0)) * 1000.0 / 1e6;
  const double worst = (55.0 + 4 * 135.0) * 1000.0 / 1e6;
  EXPECT_EQ(bus.stats().frames, 5000U);
  EXPECT_GE(bus.stats().load(), nominal);
  EXPECT_LE(bus.stats().load(), worst);
}

}  // namespace
}  // namespace antsm::hal::loopback
