#include "firmware/node/joint_board_dictionary.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace antsm::node {
namespace test_joint_board_dictionary_local {

// What a generator of the EDS and the README table relies on: every row has a name of its
// own, and the dictionary built from the rows holds exactly them.
TEST(JointBoardDictionary, TheTableBuildsTheDictionaryRowForRow) {
  JointBoardDefaults d;
  d.max_torque_permille = 700;
  d.rpdo_cob_id = 0x202;
  const auto rows = joint_board_table(d, 5);
  JointBoardDictionary od;
  ASSERT_TRUE(build_joint_board_dictionary(od, d, 5));
  std::size_t entries = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const protocol::OdEntry& want = rows[k].entry;
    ASSERT_GT(std::strlen(rows[k].name), 0U);
    if (rows[k].header) {
      // An ARRAY or RECORD: its sub-entries follow, and it names none of them itself.
      ASSERT_LT(k + 1, rows.size());
      EXPECT_EQ(rows[k + 1].entry.index, want.index) << rows[k].name;
      EXPECT_NE(rows[k].object, protocol::OdObject::kVar) << rows[k].name;
      continue;
    }
    ++entries;
    // Names are unique within an object (an EDS reader looks them up per index).
    for (std::size_t j = 0; j < k; ++j) {
      if (!rows[j].header && rows[j].entry.index == want.index) {
        EXPECT_STRNE(rows[j].name, rows[k].name);
      }
    }
    const protocol::OdEntry* e = od.find(want.index, want.sub);
    ASSERT_NE(e, nullptr) << rows[k].name;
    EXPECT_EQ(e->type, want.type) << rows[k].name;
    EXPECT_EQ(e->access, want.access) << rows[k].name;
    EXPECT_EQ(e->min, want.min) << rows[k].name;
    EXPECT_EQ(e->max, want.max) << rows[k].name;
    EXPECT_EQ(e->value, want.value) << rows[k].name;
    EXPECT_EQ(e->flags, want.flags) << rows[k].name;
    if (want.type == protocol::OdType::kVisibleString) {
      EXPECT_STREQ(od.text(want.index, want.sub), rows[k].text) << rows[k].name;
    }
  }
  EXPECT_EQ(od.size(), entries);
  // Node-relative defaults follow the node-ID (COB-ID EMCY 0x80 + 5).
  EXPECT_EQ(od.get(entry::kEmcyCobId), 0x85U);
  EXPECT_EQ(od.get(entry::kTpdo1CobId) & od::kCobCanIdMask, 0x185U);
  // Set-up values reach the defaults, and the target torque's range follows the maximum.
  EXPECT_EQ(od.get(entry::kRpdo1CobId), 0x202U);
  EXPECT_EQ(od.find(od::kTargetTorque, 0)->max, 700);
  EXPECT_EQ(od.find(od::kTargetTorque, 0)->min, -700);
}

TEST(JointBoardDictionary, TypedKeysMatchTheirEntries) {
  JointBoardDictionary od;
  ASSERT_TRUE(build_joint_board_dictionary(od, {}));
  EXPECT_TRUE(od.holds(entry::kMaxTorque));
  EXPECT_TRUE(od.holds(entry::kPositionMin));
  EXPECT_TRUE(od.holds(entry::kModeDisplay));
  EXPECT_EQ(od.get(entry::kPositionMin), -6000);
  EXPECT_EQ(od.get(entry::kEncoderIncrements), 15000U);
  EXPECT_EQ(od.get(entry::kModeDisplay), 10);
}

}  // namespace test_joint_board_dictionary_local
}  // namespace antsm::node
