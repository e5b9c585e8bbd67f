#include "firmware/protocol/sdo_server.hpp"

#include <gtest/gtest.h>

#include <string>

namespace antsm::protocol {
namespace test_sdo_server_local {

constexpr std::uint8_t kNode = 0x11;

ObjectDictionary<8> sdo_test_dictionary() {
  ObjectDictionary<8> od;
  od.add({0x1000, 0, OdType::kU32, OdAccess::kConst, 0, 0xFFFFFFFF, 0x00020192});
  od.add({0x1017, 0, OdType::kU16, OdAccess::kReadWrite, 0, 0xFFFF, 100});
  od.add({0x1018, 1, OdType::kU32, OdAccess::kReadOnly, 0, 0xFFFFFFFF, 0x12345678});
  od.add({0x6060, 0, OdType::kI8, OdAccess::kReadWrite, 10, 10, 10});
  od.add({0x6071, 0, OdType::kI16, OdAccess::kReadWrite, -1000, 1000, 0});
  od.add({0x2000, 0, OdType::kU8, OdAccess::kWriteOnly, 0, 1, 0});
  return od;
}

std::uint32_t abort_code(const CanFrame& r) {
  EXPECT_EQ(r.data[0], 0x80);
  return get_le(r.data, 4, 4);
}

TEST(SdoServer, ExpeditedUploadOfEachSize) {
  auto od = sdo_test_dictionary();
  SdoServer s(kNode);
  const auto r = s.handle(SdoServer::upload_request(kNode, 0x1000, 0), od);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->id, 0x591U);
  EXPECT_EQ(r->dlc, 8);
  EXPECT_EQ(r->data[0], 0x43);  // 4 bytes, expedited, size indicated
  EXPECT_EQ(get_le(r->data, 1, 2), 0x1000U);
  EXPECT_EQ(get_le(r->data, 4, 4), 0x00020192U);
  const auto hb = s.handle(SdoServer::upload_request(kNode, 0x1017, 0), od);
  EXPECT_EQ(hb->data[0], 0x4B);  // 2 bytes
  EXPECT_EQ(get_le(hb->data, 4, 2), 100U);
  const auto mode = s.handle(SdoServer::upload_request(kNode, 0x6060, 0), od);
  EXPECT_EQ(mode->data[0], 0x4F);  // 1 byte
  EXPECT_EQ(mode->data[4], 10);
}

TEST(SdoServer, ExpeditedDownloadWithRangeAndSignedValues) {
  auto od = sdo_test_dictionary();
  SdoServer s(kNode);
  auto r = s.handle(SdoServer::download_request(kNode, 0x1017, 0, 250, 2), od);
  EXPECT_EQ(r->data[0], 0x60);
  EXPECT_EQ(od.get(0x1017), 250);
  r = s.handle(SdoServer::download_request(kNode, 0x6071, 0, static_cast<std::uint16_t>(-500), 2),
               od);
  EXPECT_EQ(r->data[0], 0x60);
  EXPECT_EQ(od.get(0x6071), -500);
  r = s.handle(SdoServer::download_request(kNode, 0x6071, 0, 1001, 2), od);
  EXPECT_EQ(abort_code(*r), sdo_abort::kValueTooHigh);
  r = s.handle(SdoServer::download_request(kNode, 0x6071, 0, static_cast<std::uint16_t>(-1001), 2),
               od);
  EXPECT_EQ(abort_code(*r), sdo_abort::kValueTooLow);
  r = s.handle(SdoServer::download_request(kNode, 0x6060, 0, 8, 1), od);  // not CST
  EXPECT_EQ(abort_code(*r), sdo_abort::kValueTooLow);
  EXPECT_EQ(od.get(0x6071), -500);  // nothing half-written
  EXPECT_EQ(s.counters().downloads, 2U);
}

TEST(SdoServer, AbortCodesOfCiA301) {
  auto od = sdo_test_dictionary();
  SdoServer s(kNode);
  EXPECT_EQ(abort_code(*s.handle(SdoServer::upload_request(kNode, 0x1234, 0), od)),
            sdo_abort::kNoObject);
  EXPECT_EQ(abort_code(*s.handle(SdoServer::upload_request(kNode, 0x1018, 7), od)),
            sdo_abort::kNoSubIndex);
  EXPECT_EQ(abort_code(*s.handle(SdoServer::download_request(kNode, 0x1018, 1, 1, 4), od)),
            sdo_abort::kReadOnly);
  EXPECT_EQ(abort_code(*s.handle(SdoServer::download_request(kNode, 0x1000, 0, 1, 4), od)),
            sdo_abort::kReadOnly);  // const
  EXPECT_EQ(abort_code(*s.handle(SdoServer::upload_request(kNode, 0x2000, 0), od)),
            sdo_abort::kWriteOnly);
  EXPECT_EQ(abort_code(*s.handle(SdoServer::download_request(kNode, 0x1017, 0, 1, 4), od)),
            sdo_abort::kLengthTooHigh);
  EXPECT_EQ(abort_code(*s.handle(SdoServer::download_request(kNode, 0x1018, 1, 1, 1), od)),
            sdo_abort::kReadOnly);  // access is checked before length
  EXPECT_EQ(abort_code(*s.handle(SdoServer::download_request(kNode, 0x6071, 0, 1, 1), od)),
            sdo_abort::kLengthTooLow);
  CanFrame seg = SdoServer::download_request(kNode, 0x1017, 0, 4, 4);
  seg.data[0] = 0x21;  // initiate a segmented download of 4 bytes into a 2-byte object
  EXPECT_EQ(abort_code(*s.handle(seg, od)), sdo_abort::kLengthTooHigh);
  CanFrame block = SdoServer::upload_request(kNode, 0x1017, 0);
  block.data[0] = 0xC0;  // ccs 6: block download
  EXPECT_EQ(abort_code(*s.handle(block, od)), sdo_abort::kCommandSpecifier);
  CanFrame unknown = SdoServer::upload_request(kNode, 0x1017, 0);
  unknown.data[0] = 0xE0;  // ccs 7
  EXPECT_EQ(abort_code(*s.handle(unknown, od)), sdo_abort::kCommandSpecifier);
  EXPECT_EQ(abort_code(*s.handle(SdoServer::download_request(kNode, 0x1017, 0, 5, 2), od, false)),
            sdo_abort::kDeviceState);
  EXPECT_EQ(od.get(0x1017), 100);
}

CanFrame segment_request(std::uint8_t cmd) {
  CanFrame f;
  f.id = kCobSdoRx + kNode;
  f.dlc = 8;
  f.data[0] = cmd;
  return f;
}

TEST(SdoServer, SegmentedUploadOfATextWithItsToggleBit) {
  ObjectDictionary<4> od;
  constexpr const char* kName = "antsm joint board";  // 17 bytes: 7 + 7 + 3
  ASSERT_TRUE(od.add({0x1008, 0, OdType::kVisibleString, OdAccess::kConst}, kName));
  SdoServer s(kNode);
  const auto init = s.handle(SdoServer::upload_request(kNode, 0x1008, 0), od);
  ASSERT_TRUE(init.has_value());
  EXPECT_EQ(init->data[0], 0x41);  // segmented, size indicated
  EXPECT_EQ(get_le(init->data, 4, 4), 17U);
  std::string got;
  bool toggle = false;
  for (int k = 0; k < 3; ++k) {
    const auto seg = s.handle(segment_request(toggle ? 0x70 : 0x60), od);
    ASSERT_TRUE(seg.has_value());
    EXPECT_EQ(seg->data[0] & 0x10, toggle ? 0x10 : 0x00);
    const std::size_t n = 7U - ((seg->data[0] >> 1U) & 0x07U);
    for (std::size_t j = 0; j < n; ++j) {
      got.push_back(static_cast<char>(seg->data[1 + j]));
    }
    EXPECT_EQ((seg->data[0] & 0x01) != 0, k == 2) << "c set on the last segment only";
    toggle = !toggle;
  }
  EXPECT_EQ(got, kName);
  EXPECT_EQ(s.counters().uploads, 1U);
  EXPECT_FALSE(s.transfer_in_progress());
  // Another segment now has no transfer; a wrong toggle bit aborts one.
  EXPECT_EQ(abort_code(*s.handle(segment_request(0x60), od)), sdo_abort::kCommandSpecifier);
  ASSERT_EQ(s.handle(SdoServer::upload_request(kNode, 0x1008, 0), od)->data[0], 0x41);
  EXPECT_EQ(abort_code(*s.handle(segment_request(0x70), od)), sdo_abort::kToggleBit);
  EXPECT_FALSE(s.transfer_in_progress());
}

TEST(SdoServer, SegmentedDownloadIsStoredWhenComplete) {
  auto od = sdo_test_dictionary();
  SdoServer s(kNode);
  CanFrame init = SdoServer::download_request(kNode, 0x1017, 0, 2, 4);
  init.data[0] = 0x21;  // segmented, 2 bytes indicated
  ASSERT_EQ(s.handle(init, od)->data[0], 0x60);
  CanFrame first = segment_request(0x0C);  // t = 0, 1 byte, more follow
  first.data[1] = 0xFA;
  ASSERT_EQ(s.handle(first, od)->data[0], 0x20);
  EXPECT_EQ(od.get(0x1017), 100) << "nothing is stored before the last segment";
  CanFrame last = segment_request(0x1D);  // t = 1, 1 byte, last
  last.data[1] = 0x00;
  ASSERT_EQ(s.handle(last, od)->data[0], 0x30);
  EXPECT_EQ(od.get(0x1017), 250);
  EXPECT_EQ(s.counters().downloads, 1U);
  // The value is judged like an expedited one's: out of range, nothing changes.
  init = SdoServer::download_request(kNode, 0x6071, 0, 2, 4);
  init.data[0] = 0x21;
  ASSERT_EQ(s.handle(init, od)->data[0], 0x60);
  CanFrame big = segment_request(0x0B);  // t = 0, 2 bytes, last
  put_le(big.data, 1, 2, 2000);
  EXPECT_EQ(abort_code(*s.handle(big, od)), sdo_abort::kValueTooHigh);
  EXPECT_EQ(od.get(0x6071), 0);
  // More bytes than indicated abort, as does a last segment short of the size.
  ASSERT_EQ(s.handle(init, od)->data[0], 0x60);
  EXPECT_EQ(abort_code(*s.handle(segment_request(0x03), od)), sdo_abort::kLengthTooHigh);
  ASSERT_EQ(s.handle(init, od)->data[0], 0x60);
  EXPECT_EQ(abort_code(*s.handle(segment_request(0x0D), od)), sdo_abort::kLengthTooLow);
}

TEST(SdoServer, AnUnfinishedTransferTimesOut) {
  ObjectDictionary<4> od;
  ASSERT_TRUE(od.add({0x1008, 0, OdType::kVisibleString, OdAccess::kConst}, "a longer name"));
  SdoServer s(kNode);
  ASSERT_EQ(s.handle(SdoServer::upload_request(kNode, 0x1008, 0), od, OdOpenAccess{}, 0)->data[0],
            0x41);
  EXPECT_FALSE(s.poll(SdoServer::kTimeoutNs).has_value());
  const auto a = s.poll(SdoServer::kTimeoutNs + 1);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(abort_code(*a), sdo_abort::kTimeout);
  EXPECT_EQ(get_le(a->data, 1, 2), 0x1008U);
  EXPECT_EQ(s.counters().timeouts, 1U);
  EXPECT_FALSE(s.poll(3 * SdoServer::kTimeoutNs).has_value());
}

TEST(SdoServer, ShortFramesAndOtherNodesGetNoAnswer) {
  auto od = sdo_test_dictionary();
  SdoServer s(kNode);
  CanFrame f = SdoServer::upload_request(kNode, 0x1000, 0);
  f.dlc = 4;
  EXPECT_FALSE(s.handle(f, od).has_value());
  EXPECT_EQ(s.counters().rejected, 1U);
  EXPECT_FALSE(s.handle(SdoServer::upload_request(0x12, 0x1000, 0), od).has_value());
  CanFrame client_abort = SdoServer::upload_request(kNode, 0x1000, 0);
  client_abort.data[0] = 0x80;
  EXPECT_FALSE(s.handle(client_abort, od).has_value());
  EXPECT_EQ(s.counters().aborts_received, 1U);
}

TEST(ObjectDictionary, RejectsDuplicatesOverflowAndBadRanges) {
  ObjectDictionary<2> od;
  EXPECT_TRUE(od.add({0x1017, 0, OdType::kU16, OdAccess::kReadWrite, 0, 10, 0}));
  EXPECT_FALSE(od.add({0x1017, 0, OdType::kU16, OdAccess::kReadWrite, 0, 10, 0}));
  EXPECT_FALSE(od.ok());
  ObjectDictionary<1> small;
  EXPECT_TRUE(small.add({0x1017, 0, OdType::kU16, OdAccess::kReadWrite, 0, 10, 0}));
  EXPECT_FALSE(small.add({0x1018, 0, OdType::kU16, OdAccess::kReadWrite, 0, 10, 0}));
  EXPECT_FALSE(small.set(0x1017, 0, 11));
  EXPECT_TRUE(small.set(0x1017, 0, 10));
  EXPECT_EQ(od_from_raw(OdType::kI8, 0xFF), -1);
  EXPECT_EQ(od_to_raw(OdType::kI16, -2), 0xFFFEU);
}

}  // namespace test_sdo_server_local
}  // namespace antsm::protocol
