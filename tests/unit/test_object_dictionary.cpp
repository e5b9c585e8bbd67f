#include "firmware/protocol/object_dictionary.hpp"

#include <gtest/gtest.h>

namespace antsm::protocol {
namespace {

ObjectDictionary<8> dictionary() {
  ObjectDictionary<8> od;
  od.add({0x1000, 0, OdType::kU32, OdAccess::kConst, 0, 0xFFFFFFFF, 0x00020192});
  od.add({0x1017, 0, OdType::kU16, OdAccess::kReadWrite, 0, 0xFFFF, 100});
  od.add({0x1018, 1, OdType::kU32, OdAccess::kReadOnly, 0, 0xFFFFFFFF, 0x12345678});
  od.add({0x6071, 0, OdType::kI16, OdAccess::kReadWrite, -1000, 1000, 0});
  od.add({0x2000, 0, OdType::kU8, OdAccess::kWriteOnly, 0, 1, 0});
  return od;
}

// CiA 301 Table 22, written out independently of od_result.hpp.
TEST(OdResult, EachResultHasItsCiA301AbortCode) {
  EXPECT_EQ(sdo_abort_code(OdResult::kOk), 0U);
  EXPECT_EQ(sdo_abort_code(OdResult::kNoObject), 0x06020000U);
  EXPECT_EQ(sdo_abort_code(OdResult::kNoSubIndex), 0x06090011U);
  EXPECT_EQ(sdo_abort_code(OdResult::kWriteOnly), 0x06010001U);
  EXPECT_EQ(sdo_abort_code(OdResult::kReadOnly), 0x06010002U);
  EXPECT_EQ(sdo_abort_code(OdResult::kLengthTooHigh), 0x06070012U);
  EXPECT_EQ(sdo_abort_code(OdResult::kLengthTooLow), 0x06070013U);
  EXPECT_EQ(sdo_abort_code(OdResult::kValueTooHigh), 0x06090031U);
  EXPECT_EQ(sdo_abort_code(OdResult::kValueTooLow), 0x06090032U);
  EXPECT_EQ(sdo_abort_code(OdResult::kDeviceState), 0x08000022U);
}

TEST(ObjectDictionary, ClientReadsAnswerBytesOrWhyNot) {
  const auto od = dictionary();
  const OdRead device = od.read(0x1000, 0);
  EXPECT_EQ(device.result, OdResult::kOk);
  EXPECT_EQ(device.raw, 0x00020192U);
  EXPECT_EQ(device.bytes, 4U);
  EXPECT_EQ(od.read(0x1017, 0).bytes, 2U);
  EXPECT_EQ(od.read(0x1234, 0).result, OdResult::kNoObject);
  EXPECT_EQ(od.read(0x1018, 2).result, OdResult::kNoSubIndex);
  EXPECT_EQ(od.read(0x2000, 0).result, OdResult::kWriteOnly);
}

TEST(ObjectDictionary, ClientWritesAreCheckedInCiA301Order) {
  auto od = dictionary();
  // Each failure is reported before the next check would run: access before size, size
  // before the node's consent, consent before range.
  EXPECT_EQ(od.write(0x1018, 1, 5, 1, false), OdResult::kReadOnly);
  EXPECT_EQ(od.write(0x1000, 0, 5, 4, true), OdResult::kReadOnly);
  EXPECT_EQ(od.write(0x1017, 0, 5, 4, false), OdResult::kLengthTooHigh);
  EXPECT_EQ(od.write(0x1017, 0, 5, 1, false), OdResult::kLengthTooLow);
  EXPECT_EQ(od.write(0x6071, 0, 5000, 2, false), OdResult::kDeviceState);
  EXPECT_EQ(od.write(0x6071, 0, 5000, 2, true), OdResult::kValueTooHigh);
  EXPECT_EQ(od.write(0x6071, 0, 0xEC77, 0, true), OdResult::kValueTooLow);  // -5001
  EXPECT_EQ(od.get(0x6071), 0);
  // Only the entry's own size is taken from the bytes: the rest is padding.
  EXPECT_EQ(od.write(0x6071, 0, 0xABCDFE0C, 0, true), OdResult::kOk);  // 0xFE0C = -500
  EXPECT_EQ(od.get(0x6071), -500);
  EXPECT_EQ(od.write(0x2000, 0, 1, 1, true), OdResult::kOk);
  EXPECT_EQ(od.write(0x1017, 1, 5, 2, true), OdResult::kNoSubIndex);
}

}  // namespace
}  // namespace antsm::protocol
