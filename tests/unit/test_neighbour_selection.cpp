#include "firmware/control/neighbour_selection.hpp"

#include <gtest/gtest.h>

namespace antsm::control {
namespace test_neighbour_selection_local {

FollowerInput<3> four_agents(double w1, double w2, double w3, double leader) {
  FollowerInput<3> in;
  in.neighbour_count = 3;
  const double w[3] = {w1, w2, w3};
  for (int j = 0; j < 3; ++j) {
    auto& n = in.neighbours[static_cast<std::size_t>(j)];
    n.weight = 1.0;
    n.valid = true;
    n.state.energy_index = w[j];
  }
  in.leader.weight = leader;
  in.leader.valid = leader > 0.0;
  return in;
}

SelectionConfig cfg(double desired) {
  SelectionConfig c;
  c.desired_index = desired;
  return c;
}

TEST(NeighbourSelection, KeepsNeighboursAtOrAboveTheDesiredIndex) {
  const auto in = four_agents(0.9, 0.5, 0.86, 0.0);
  const auto o = selection_indexes(in.neighbours, 3, 0.0, cfg(0.85));
  EXPECT_EQ(o[0], 1.0);
  EXPECT_EQ(o[1], 0.0);
  EXPECT_EQ(o[2], 1.0);
}

TEST(NeighbourSelection, ExactlyAtTheThresholdIsHalfOrFull) {
  // Remark 4.11.
  const auto in = four_agents(0.85, 0.2, 0.2, 0.0);
  EXPECT_EQ(selection_indexes(in.neighbours, 3, 0.0, cfg(0.85))[0], 0.5);
  SelectionConfig full = cfg(0.85);
  full.full_weight_at_threshold = true;
  EXPECT_EQ(selection_indexes(in.neighbours, 3, 0.0, full)[0], 1.0);
}

TEST(NeighbourSelection, FallsBackToTheLeastWorstNeighbourWithoutLeader) {
  // Remark 4.10, b_i = 0: no neighbour reaches 0.85, the best of them (0.6) is kept.
  const auto in = four_agents(0.3, 0.6, 0.1, 0.0);
  const auto o = selection_indexes(in.neighbours, 3, 0.0, cfg(0.85));
  EXPECT_EQ(o[0], 0.0);
  EXPECT_EQ(o[1], 1.0);
  EXPECT_EQ(o[2], 0.0);
}

TEST(NeighbourSelection, FallsBackToTheLeaderAloneWhenConnected) {
  // Remark 4.10, b_i = 1: every neighbour is dropped; the leader term stays in the law.
  const auto in = four_agents(0.3, 0.6, 0.1, 1.0);
  const auto o = selection_indexes(in.neighbours, 3, 1.0, cfg(0.85));
  EXPECT_EQ(o[0] + o[1] + o[2], 0.0);
}

TEST(NeighbourSelection, IgnoresNeighboursWithoutDataOrEdge) {
  auto in = four_agents(0.95, 0.99, 0.95, 0.0);
  in.neighbours[1].valid = false;  // best index but no packet yet
  in.neighbours[2].weight = 0.0;   // no edge a_ij
  const auto o = selection_indexes(in.neighbours, 3, 0.0, cfg(0.85));
  EXPECT_EQ(o[0], 1.0);
  EXPECT_EQ(o[1], 0.0);
  EXPECT_EQ(o[2], 0.0);
}

TEST(NeighbourSelector, ReevaluatesEveryTnsAndHoldsInBetween) {
  NeighbourSelector sel(cfg(0.85));  // T_ns = 0.1 s
  auto in = four_agents(0.9, 0.9, 0.9, 0.0);
  in.now = 0;
  sel.apply(in);
  EXPECT_EQ(in.neighbours[1].weight, 1.0);
  auto later = four_agents(0.9, 0.2, 0.9, 0.0);  // agent 2's index drops at 50 ms
  later.now = 50'000'000;
  sel.apply(later);
  EXPECT_EQ(later.neighbours[1].weight, 1.0);  // held until t_p = 0.1 s
  later = four_agents(0.9, 0.2, 0.9, 0.0);
  later.now = 100'000'000;
  sel.apply(later);
  EXPECT_EQ(later.neighbours[1].weight, 0.0);
  EXPECT_EQ(later.neighbours[0].weight, 1.0);
  EXPECT_EQ(sel.indexes()[1], 0.0);
}

}  // namespace test_neighbour_selection_local
}  // namespace antsm::control
