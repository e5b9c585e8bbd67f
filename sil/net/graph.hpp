// The communication graph G = (nu, epsilon, A, b) of §3.4.1: n followers, adjacency
// A = [a_ij] with a_ij > 0 when follower i receives from follower j, and leader weights
// b_i > 0 when follower i receives the leader. Validation rejects malformed graphs with a
// message naming the entry; the report states the connectivity notions of §3.4.2.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace antsm::sil {

class GraphError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GraphReport {
  bool leader_globally_reachable = false;
  bool followers_strongly_connected = false;
  bool followers_weakly_connected = false;
  bool followers_balanced = false;
  std::vector<double> in_degree;   // sum_j a_ij
  std::vector<double> out_degree;  // sum_i a_ij
};

class Graph {
 public:
  // Throws GraphError naming `where` (the scenario key) and the offending entry.
  Graph(std::vector<std::vector<double>> adjacency, std::vector<double> leader_weights,
        const std::string& where = "network");

  int followers() const { return static_cast<int>(b_.size()); }
  double a(int i, int j) const {
    return a_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  }
  double b(int i) const { return b_[static_cast<std::size_t>(i)]; }
  // sum_j a_ij + b_i, the normaliser of the thesis's control laws.
  double total_weight(int i) const;
  const GraphReport& report() const { return report_; }

 private:
  void validate_shape(const std::string& where) const;
  void require_leader_reachable(const std::string& where);
  void classify();

  std::vector<std::vector<double>> a_;
  std::vector<double> b_;
  GraphReport report_;
};

}  // namespace antsm::sil
