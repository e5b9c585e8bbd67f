// `antsm bus-load`: the printed budget and its verdict.
#include "sil/tool/bus_load_report.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace antsm::sil {
namespace {

TEST(BusLoadReport, DefaultArmIsWithinSeventyPercent) {
  std::ostringstream s;
  EXPECT_EQ(print_bus_load(s, protocol::BusConfig{}, 0.70), 0);
  EXPECT_NE(s.str().find("597600 bit/s = 59.76 % of the bus"), std::string::npos) << s.str();
  EXPECT_NE(s.str().find("within budget"), std::string::npos);
}

TEST(BusLoadReport, SeparateCommandFramesAreOverBudget) {
  protocol::BusConfig c;
  c.shared_command_pdo = false;
  std::ostringstream s;
  EXPECT_EQ(print_bus_load(s, c, 0.70), 1);
  EXPECT_NE(s.str().find("OVER BUDGET"), std::string::npos) << s.str();
}

}  // namespace
}  // namespace antsm::sil
