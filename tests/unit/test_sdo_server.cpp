#include "firmware/protocol/sdo_server.hpp"

#include <gtest/gtest.h>

namespace antsm::protocol {
namespace {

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
  CanFrame seg = SdoServer::download_request(kNode, 0x1017, 0, 0, 2);
  seg.data[0] = 0x21;  // initiate segmented download
  EXPECT_EQ(abort_code(*s.handle(seg, od)), sdo_abort::kCommandSpecifier);
  CanFrame unknown = SdoServer::upload_request(kNode, 0x1017, 0);
  unknown.data[0] = 0xE0;  // ccs 7
  EXPECT_EQ(abort_code(*s.handle(unknown, od)), sdo_abort::kCommandSpecifier);
  EXPECT_EQ(abort_code(*s.handle(SdoServer::download_request(kNode, 0x1017, 0, 5, 2), od, false)),
            sdo_abort::kDeviceState);
  EXPECT_EQ(od.get(0x1017), 100);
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

}  // namespace
}  // namespace antsm::protocol
