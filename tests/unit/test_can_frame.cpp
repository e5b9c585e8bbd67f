#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/cob_id.hpp"

#include <gtest/gtest.h>

namespace antsm::protocol {
namespace test_can_frame_local {

TEST(CanFrame, LittleEndianFieldsAsCiA301SendsThem) {
  std::array<std::uint8_t, 8> d{};
  put_le(d, 1, 2, 0x6041);  // an index as an SDO carries it
  EXPECT_EQ(d[1], 0x41);
  EXPECT_EQ(d[2], 0x60);
  put_i32(d, 4, -2);
  EXPECT_EQ(d[4], 0xFE);
  EXPECT_EQ(d[7], 0xFF);
  EXPECT_EQ(get_i32(d, 4), -2);
  EXPECT_EQ(get_le(d, 1, 2), 0x6041U);
  put_i16(d, 0, -32768);
  EXPECT_EQ(get_i16(d, 0), -32768);
}

TEST(CanFrame, WellFormedChecksDlcAndIdentifierWidth) {
  CanFrame f;
  f.id = 0x7FF;
  f.dlc = 8;
  EXPECT_TRUE(well_formed(f));
  f.id = 0x800;
  EXPECT_FALSE(well_formed(f));
  f.extended = true;
  EXPECT_TRUE(well_formed(f));
  f.dlc = 9;
  EXPECT_FALSE(well_formed(f));
}

TEST(CobId, ClassifiesThePredefinedConnectionSet) {
  const auto kind = [](std::uint32_t id) {
    CanFrame f;
    f.id = id;
    return classify(f);
  };
  EXPECT_EQ(kind(0x000).kind, CobKind::kNmt);
  EXPECT_EQ(kind(0x080).kind, CobKind::kSync);
  EXPECT_EQ(kind(0x081).kind, CobKind::kEmcy);
  EXPECT_EQ(kind(0x081).node, 1);
  EXPECT_EQ(kind(0x18A).kind, CobKind::kTpdo1);
  EXPECT_EQ(kind(0x18A).node, 10);
  EXPECT_EQ(kind(0x201).kind, CobKind::kRpdo1);
  EXPECT_EQ(kind(0x5FF).kind, CobKind::kSdoTx);
  EXPECT_EQ(kind(0x611).kind, CobKind::kSdoRx);
  EXPECT_EQ(kind(0x77F).kind, CobKind::kHeartbeat);
  EXPECT_EQ(kind(0x700).kind, CobKind::kUnknown);  // node-ID 0 is not a node
  EXPECT_EQ(kind(0x100).kind, CobKind::kUnknown);  // TIME: not used here
  CanFrame ext;
  ext.id = 0x181;
  ext.extended = true;
  EXPECT_EQ(classify(ext).kind, CobKind::kUnknown);
}

}  // namespace test_can_frame_local
}  // namespace antsm::protocol
