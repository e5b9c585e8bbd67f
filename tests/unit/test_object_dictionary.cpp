#include "firmware/protocol/object_dictionary.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <type_traits>

namespace antsm::protocol {
namespace test_object_dictionary_local {

ObjectDictionary<8> od_test_dictionary() {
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
  EXPECT_EQ(sdo_abort_code(OdResult::kTypeMismatch), 0x06070010U);
}

TEST(ObjectDictionary, ClientReadsAnswerBytesOrWhyNot) {
  const auto od = od_test_dictionary();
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
  auto od = od_test_dictionary();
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

constexpr OdKey<std::uint16_t> kHeartbeat{0x1017};
constexpr OdKey<std::int16_t> kTarget{0x6071};
constexpr OdKey<std::uint32_t> kVendor{0x1018, 1};

TEST(ObjectDictionary, TypedKeysReadTheEntryAsItsType) {
  auto od = od_test_dictionary();
  ASSERT_EQ(od.set(kTarget, -500), OdResult::kOk);
  static_assert(std::is_same_v<decltype(od.get(kTarget)), std::int16_t>);
  EXPECT_EQ(od.get(kTarget), -500);
  EXPECT_EQ(od.get(kVendor), 0x12345678U);
  // Another type than the entry's, or no entry: 0, and holds() says so.
  constexpr OdKey<std::uint16_t> target_as_u16{0x6071};
  EXPECT_TRUE(od.holds(kTarget));
  EXPECT_FALSE(od.holds(target_as_u16));
  EXPECT_EQ(od.get(target_as_u16), 0);
  EXPECT_EQ(od.get(OdKey<std::uint8_t>{0x1234}), 0);
  EXPECT_EQ(od.set(target_as_u16, 5), OdResult::kTypeMismatch);
  EXPECT_EQ(od.set(kTarget, 1001), OdResult::kValueTooHigh);
  EXPECT_EQ(od.set(OdKey<std::uint8_t>{0x1018, 9}, 1), OdResult::kNoSubIndex);
  EXPECT_EQ(od.get(kTarget), -500);
}

TEST(ObjectDictionary, SlotsNeedASealedDictionaryAndPublishWithinRange) {
  auto od = od_test_dictionary();
  EXPECT_FALSE(od.slot(kTarget).valid());  // positions may still move
  od.seal();
  EXPECT_FALSE(od.add({0x2001, 0, OdType::kU8, OdAccess::kReadWrite, 0, 1, 0}));
  EXPECT_FALSE(od.ok());
  const OdSlot<std::int16_t> target = od.slot(kTarget);
  ASSERT_TRUE(target.valid());
  EXPECT_FALSE(od.slot(OdKey<std::uint16_t>{0x6071}).valid());  // wrong type
  EXPECT_FALSE(od.slot(OdKey<std::uint16_t>{0x1234}).valid());
  EXPECT_TRUE(od.publish(target, 250));
  EXPECT_EQ(od.get(target), 250);
  EXPECT_EQ(od.get(kTarget), 250);  // the same entry
  EXPECT_FALSE(od.publish(target, -1001));
  EXPECT_EQ(od.get(target), 250);
  const OdSlot<std::int16_t> invalid;
  EXPECT_FALSE(od.publish(invalid, 1));
  EXPECT_EQ(od.get(invalid), 0);
}

TEST(ObjectDictionary, RevisionMovesOnConfigurationWritesOnly) {
  auto od = od_test_dictionary();
  od.seal();
  const std::uint32_t r0 = od.revision();
  EXPECT_TRUE(od.publish(od.slot(kTarget), 100));  // process data: no change of configuration
  EXPECT_EQ(od.revision(), r0);
  EXPECT_FALSE(od.set(0x1017, 0, 0x10000));  // refused writes change nothing
  EXPECT_NE(od.write(0x1017, 0, 5, 2, false), OdResult::kOk);
  EXPECT_EQ(od.revision(), r0);
  EXPECT_TRUE(od.set(0x1017, 0, 200));
  EXPECT_EQ(od.revision(), r0 + 1);
  EXPECT_EQ(od.set(kHeartbeat, 300), OdResult::kOk);
  EXPECT_EQ(od.revision(), r0 + 2);
  EXPECT_EQ(od.write(0x1017, 0, 400, 2, true), OdResult::kOk);
  EXPECT_EQ(od.revision(), r0 + 3);
  EXPECT_EQ(od.get(kHeartbeat), 400);
}

// A two-row table, collected as OdRows the way a generator would.
template <typename Row>
constexpr void two_rows(std::int64_t target_max, std::uint16_t heartbeat, Row&& row) {
  row("Producer heartbeat time", kHeartbeat, OdAccess::kReadWrite, heartbeat);
  row("Target torque", kTarget, OdAccess::kReadWrite, -target_max, target_max, 0);
}
constexpr std::array<OdRow, 2> collect(std::int64_t target_max, std::uint16_t heartbeat) {
  std::array<OdRow, 2> rows{};
  std::size_t k = 0;
  two_rows(target_max, heartbeat, OdRows{[&](const OdRow& r) { rows[k++] = r; }});
  return rows;
}

TEST(OdRows, TakeTheTypeFromTheKeyAndTablesAreChecked) {
  constexpr auto rows = collect(800, 100);
  static_assert(rows[0].entry.type == OdType::kU16 && rows[0].entry.min == 0 &&
                rows[0].entry.max == 0xFFFF && rows[0].entry.value == 100);  // full range
  static_assert(rows[1].entry.type == OdType::kI16 && rows[1].entry.min == -800 &&
                rows[1].entry.max == 800 && rows[1].entry.access == OdAccess::kReadWrite);
  static_assert(od_table_valid(rows));
  static_assert(!od_table_valid(std::array{rows[0], rows[0]}));  // one key twice
  static_assert(!od_table_valid(collect(40000, 100)));           // beyond INT16
  constexpr OdRow outside{"Heartbeat", {0x1017, 0, OdType::kU16, OdAccess::kReadWrite, 10, 20, 5}};
  static_assert(!od_table_valid(std::array{outside}));  // default outside its range
  static_assert(od_type_min(OdType::kI8) == -128 && od_type_max(OdType::kU32) == 0xFFFFFFFF);
  EXPECT_STREQ(rows[1].name, "Target torque");
}

}  // namespace test_object_dictionary_local
}  // namespace antsm::protocol
