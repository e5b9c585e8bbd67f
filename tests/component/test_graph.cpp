#include "sil/net/graph.hpp"

#include <gtest/gtest.h>

namespace antsm::sil {
namespace {

std::string error_of(std::vector<std::vector<double>> a, std::vector<double> b) {
  try {
    Graph g(std::move(a), std::move(b));
  } catch (const GraphError& e) {
    return e.what();
  }
  return "";
}

TEST(Graph, Section435FullyConnected) {
  // §4.3.5: four fully connected followers, b = [1 0 0 1].
  const Graph g({{0, 1, 1, 1}, {1, 0, 1, 1}, {1, 1, 0, 1}, {1, 1, 1, 0}}, {1, 0, 0, 1});
  EXPECT_TRUE(g.report().leader_globally_reachable);
  EXPECT_TRUE(g.report().followers_strongly_connected);
  EXPECT_TRUE(g.report().followers_weakly_connected);
  EXPECT_TRUE(g.report().followers_balanced);
  EXPECT_DOUBLE_EQ(g.total_weight(0), 4.0);
  EXPECT_DOUBLE_EQ(g.total_weight(1), 3.0);
}

TEST(Graph, Section424Pair) {
  // §4.2.4: A = [0 0; 1 0], b = [1 0]: a chain, weakly connected and unbalanced.
  const Graph g({{0, 0}, {1, 0}}, {1, 0});
  EXPECT_TRUE(g.report().leader_globally_reachable);
  EXPECT_FALSE(g.report().followers_strongly_connected);
  EXPECT_TRUE(g.report().followers_weakly_connected);
  EXPECT_FALSE(g.report().followers_balanced);
  EXPECT_EQ(g.report().in_degree, (std::vector<double>{0, 1}));
  EXPECT_EQ(g.report().out_degree, (std::vector<double>{1, 0}));
}

TEST(Graph, DisconnectedFollowersAreNotWeaklyConnected) {
  const Graph g({{0, 0}, {0, 0}}, {1, 1});
  EXPECT_FALSE(g.report().followers_weakly_connected);
  EXPECT_TRUE(g.report().leader_globally_reachable);
}

TEST(Graph, ValidationNamesTheEntry) {
  EXPECT_NE(error_of({{0, 1}, {1, 0}}, {0, 0}).find("not globally reachable"), std::string::npos);
  EXPECT_NE(error_of({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, {1, 0, 0}).find("follower(s) 2, 3"),
            std::string::npos);
  EXPECT_NE(error_of({{0, -1}, {1, 0}}, {1, 0}).find("adjacency[1][2] = -1"), std::string::npos);
  EXPECT_NE(error_of({{1, 0}, {1, 0}}, {1, 0}).find("a_ii = 0"), std::string::npos);
  EXPECT_NE(error_of({{0, 0}}, {1, 0}).find("has 1 rows, expected 2"), std::string::npos);
  EXPECT_NE(error_of({{0, 0}, {1}}, {1, 0}).find("row 2 has 1 entries"), std::string::npos);
  EXPECT_NE(error_of({{0, 0}, {1, 0}}, {1, -2}).find("leader_weights[2] = -2"), std::string::npos);
  EXPECT_NE(error_of({}, {}).find("no followers"), std::string::npos);
}

}  // namespace
}  // namespace antsm::sil
