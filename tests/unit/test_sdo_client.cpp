#include "firmware/protocol/sdo_client.hpp"
#include "firmware/protocol/sdo_server.hpp"

#include <gtest/gtest.h>

#include <array>

namespace antsm::protocol {
namespace sdo_client_test {

constexpr std::uint8_t kServer = 0x12;
constexpr TimeNs kTimeout = 50'000'000;

ObjectDictionary<8> dictionary() {
  ObjectDictionary<8> od;
  od.add({0x1000, 0, OdType::kU32, OdAccess::kConst, 0, 0xFFFFFFFF, 0x00020192});
  od.add({0x1017, 0, OdType::kU16, OdAccess::kReadWrite, 0, 0xFFFF, 100});
  od.add({0x6060, 0, OdType::kI8, OdAccess::kReadWrite, 10, 10, 10});
  od.add({0x1008, 0, OdType::kVisibleString, OdAccess::kConst}, "antsm joint board");
  return od;
}

CanFrame response(std::uint8_t cmd, std::uint16_t index, std::uint8_t sub, std::uint32_t data) {
  CanFrame f;
  f.id = kCobSdoTx + kServer;
  f.dlc = 8;
  f.data[0] = cmd;
  put_le(f.data, 1, 2, index);
  f.data[3] = sub;
  put_le(f.data, 4, 4, data);
  return f;
}

void expect_abort(const std::optional<CanFrame>& f, std::uint32_t code) {
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->id, kCobSdoRx + kServer);
  EXPECT_EQ(f->data[0], 0x80);
  EXPECT_EQ(get_le(f->data, 4, 4), code);
}

// The client against the project's server: each request through SdoServer, each response
// back, until the transfer ends.
SdoClientState run(SdoClient& c, CanFrame request, ObjectDictionary<8>& od) {
  SdoServer server(kServer);
  for (int k = 0; k < 16 && c.busy(); ++k) {
    const auto r = server.handle(request, od, OdOpenAccess{true}, 0);
    if (!r) {
      break;
    }
    const auto next = c.on_frame(*r, 0);
    if (!next) {
      break;
    }
    request = *next;
  }
  return c.state();
}

TEST(SdoClient, ReadsAndWritesThroughTheServer) {
  auto od = dictionary();
  SdoClient c(kTimeout);
  EXPECT_EQ(run(c, c.upload(kServer, 0x1000, 0, 0), od), SdoClientState::kDone);
  EXPECT_EQ(c.result().value, 0x00020192U);
  EXPECT_EQ(c.result().bytes, 4);
  EXPECT_EQ(run(c, c.upload(kServer, 0x6060, 0, 0), od), SdoClientState::kDone);
  EXPECT_EQ(c.result().value, 10U);
  EXPECT_EQ(c.result().bytes, 1);
  const CanFrame w = c.download(kServer, 0x1017, 0, 250, 2, 0);
  EXPECT_EQ(w.id, 0x612U);
  EXPECT_EQ(w.data[0], 0x2B);
  EXPECT_EQ(run(c, w, od), SdoClientState::kDone);
  EXPECT_EQ(od.get(0x1017), 250);
  EXPECT_EQ(c.counters().transfers, 3U);
  EXPECT_EQ(c.counters().failures, 0U);
}

TEST(SdoClient, TheServersAbortFailsTheTransferWithItsCode) {
  auto od = dictionary();
  SdoClient c(kTimeout);
  EXPECT_EQ(run(c, c.download(kServer, 0x1000, 0, 1, 4, 0), od), SdoClientState::kFailed);
  EXPECT_EQ(c.result().abort_code, sdo_abort::kReadOnly);
  EXPECT_TRUE(c.result().server_aborted);
  EXPECT_EQ(run(c, c.upload(kServer, 0x2000, 0, 0), od), SdoClientState::kFailed);
  EXPECT_EQ(c.result().abort_code, sdo_abort::kNoObject);
}

TEST(SdoClient, ASegmentedAnswerIsFollowedAndALongerValueRefused) {
  SdoClient c(kTimeout);
  (void)c.upload(kServer, 0x2001, 0, 0);
  // The server answers a 3-byte value segmented, with its size.
  auto next = c.on_frame(response(0x41, 0x2001, 0, 3), 0);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->data[0], 0x60);          // first segment request, toggle 0
  CanFrame seg = response(0x09, 0, 0, 0);  // n = 4 bytes unused, c = 1: 3 bytes
  seg.data[1] = 0x11;
  seg.data[2] = 0x22;
  seg.data[3] = 0x33;
  EXPECT_FALSE(c.on_frame(seg, 0).has_value());
  EXPECT_EQ(c.state(), SdoClientState::kDone);
  EXPECT_EQ(c.result().value, 0x332211U);
  EXPECT_EQ(c.result().bytes, 3);
  // A text does not fit the client's 4 bytes: it aborts (CiA 301: length too high).
  auto od = dictionary();
  EXPECT_EQ(run(c, c.upload(kServer, 0x1008, 0, 0), od), SdoClientState::kFailed);
  EXPECT_EQ(c.result().abort_code, sdo_abort::kLengthTooHigh);
  EXPECT_FALSE(c.result().server_aborted);
}

TEST(SdoClient, OneLastSegmentOfOneToFourBytesIsAllAValueMayTake) {
  SdoClient c(kTimeout);
  // Size not indicated, one last segment of 4 bytes.
  (void)c.upload(kServer, 0x2001, 0, 0);
  (void)c.on_frame(response(0x40, 0x2001, 0, 0), 0);
  CanFrame four = response(0x07, 0, 0, 0);  // toggle 0, 3 unused: 4 bytes, c = 1
  four.data[1] = 0xAA;
  four.data[2] = 0xBB;
  four.data[3] = 0xCC;
  four.data[4] = 0xDD;
  EXPECT_FALSE(c.on_frame(four, 0).has_value());
  EXPECT_EQ(c.state(), SdoClientState::kDone);
  EXPECT_EQ(c.result().value, 0xDDCCBBAAU);
  // A segment that is not the last carries 7 bytes (CiA 301): more than a value holds, even
  // one that claims fewer (n = 6) or none (n = 7).
  for (const std::uint8_t cmd : std::array<std::uint8_t, 3>{0x00, 0x0C, 0x0E}) {
    (void)c.upload(kServer, 0x2001, 0, 0);
    (void)c.on_frame(response(0x40, 0x2001, 0, 0), 0);
    expect_abort(c.on_frame(response(cmd, 0, 0, 0), 0), sdo_abort::kLengthTooHigh);
  }
  // The last segment must bring the size indicated, and at least one byte.
  (void)c.upload(kServer, 0x2001, 0, 0);
  (void)c.on_frame(response(0x41, 0x2001, 0, 4), 0);
  expect_abort(c.on_frame(response(0x0B, 0, 0, 0), 0), sdo_abort::kLengthMismatch);  // 2 bytes
  (void)c.upload(kServer, 0x2001, 0, 0);
  (void)c.on_frame(response(0x41, 0x2001, 0, 0), 0);
  expect_abort(c.on_frame(response(0x0F, 0, 0, 0), 0), sdo_abort::kLengthMismatch);  // none
  (void)c.upload(kServer, 0x2001, 0, 0);
  (void)c.on_frame(response(0x40, 0x2001, 0, 0), 0);
  expect_abort(c.on_frame(response(0x0F, 0, 0, 0), 0), sdo_abort::kLengthMismatch);
}

TEST(SdoClient, AnExpeditedAnswerWithoutSizeIsFourBytes) {
  SdoClient c(kTimeout);
  (void)c.upload(kServer, 0x1000, 0, 0);
  EXPECT_FALSE(c.on_frame(response(0x42, 0x1000, 0, 0x00020192), 0).has_value());
  EXPECT_EQ(c.state(), SdoClientState::kDone);
  EXPECT_EQ(c.result().bytes, 4);
  EXPECT_EQ(c.result().value, 0x00020192U);
}

TEST(SdoClient, TheTimeoutIsOneDeadlineForTheWholeTransfer) {
  SdoClient c(kTimeout);
  (void)c.upload(kServer, 0x2001, 0, 0);
  // A slow server's answers do not extend it.
  ASSERT_TRUE(c.on_frame(response(0x40, 0x2001, 0, 0), kTimeout - 1).has_value());
  expect_abort(c.poll(kTimeout + 1), sdo_abort::kTimeout);
}

TEST(SdoClient, AWrongToggleMultiplexerOrSpecifierAbortsWithItsCode) {
  SdoClient c(kTimeout);
  (void)c.upload(kServer, 0x2001, 0, 0);
  (void)c.on_frame(response(0x41, 0x2001, 0, 4), 0);
  expect_abort(c.on_frame(response(0x10, 0, 0, 0), 0), sdo_abort::kToggleBit);
  EXPECT_EQ(c.state(), SdoClientState::kFailed);
  EXPECT_EQ(c.result().abort_code, sdo_abort::kToggleBit);

  // An answer for another object, or an abort of it, is a stale one: ignored.
  (void)c.upload(kServer, 0x1000, 0, 0);
  EXPECT_FALSE(c.on_frame(response(0x43, 0x1018, 2, 7), 0).has_value());
  EXPECT_FALSE(c.on_frame(response(0x80, 0x1018, 2, sdo_abort::kTimeout), 0).has_value());
  EXPECT_TRUE(c.busy());

  (void)c.download(kServer, 0x1017, 0, 5, 2, 0);
  expect_abort(c.on_frame(response(0x43, 0x1017, 0, 7), 0), sdo_abort::kCommandSpecifier);

  (void)c.upload(kServer, 0x1000, 0, 0);
  (void)c.on_frame(response(0x41, 0x1000, 0, 0), 0);
  expect_abort(c.on_frame(response(0x43, 0x1000, 0, 7), 0), sdo_abort::kCommandSpecifier);
  EXPECT_EQ(c.counters().failures, 3U);
}

TEST(SdoClient, ASilentServerTimesOutAndStrayFramesAreIgnored) {
  SdoClient c(kTimeout);
  (void)c.upload(kServer, 0x1000, 0, 1'000);
  CanFrame other = response(0x43, 0x1000, 0, 1);
  other.id = kCobSdoTx + kServer + 1;  // another server
  EXPECT_FALSE(c.on_frame(other, 2'000).has_value());
  CanFrame short_frame = response(0x43, 0x1000, 0, 1);
  short_frame.dlc = 7;
  EXPECT_FALSE(c.on_frame(short_frame, 3'000).has_value());
  EXPECT_EQ(c.counters().rejected, 1U);
  EXPECT_TRUE(c.busy());
  EXPECT_FALSE(c.poll(1'000 + kTimeout).has_value());  // exactly the timeout: not yet
  expect_abort(c.poll(1'001 + kTimeout), sdo_abort::kTimeout);
  EXPECT_EQ(c.result().abort_code, sdo_abort::kTimeout);
  EXPECT_EQ(c.counters().timeouts, 1U);
  EXPECT_FALSE(c.poll(10 * kTimeout).has_value());  // failed once, not again
  // A response after the end is not a transfer's any more.
  EXPECT_FALSE(c.on_frame(response(0x43, 0x1000, 0, 1), 10 * kTimeout).has_value());
  EXPECT_EQ(c.state(), SdoClientState::kFailed);
}

}  // namespace sdo_client_test
}  // namespace antsm::protocol
