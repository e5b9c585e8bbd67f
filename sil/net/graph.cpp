#include "sil/net/graph.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace antsm::sil {

namespace {

// Nodes reachable from `start` following edges j -> i for a_ij > 0.
std::vector<bool> reachable(const std::vector<std::vector<double>>& a, std::vector<bool> seen) {
  const std::size_t n = a.size();
  bool grew = true;
  while (grew) {
    grew = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (seen[i]) {
        continue;
      }
      for (std::size_t j = 0; j < n; ++j) {
        if (seen[j] && a[i][j] > 0.0) {
          seen[i] = true;
          grew = true;
          break;
        }
      }
    }
  }
  return seen;
}

bool all(const std::vector<bool>& v) {
  return std::all_of(v.begin(), v.end(), [](bool x) { return x; });
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void Graph::validate_shape(const std::string& where) const {
  const std::size_t n = b_.size();
  if (n == 0) {
    throw GraphError(where + ": the graph has no followers (leader_weights is empty)");
  }
  if (a_.size() != n) {
    throw GraphError(where + ".adjacency has " + std::to_string(a_.size()) + " rows, expected " +
                     std::to_string(n) + " (one per follower, as many as leader_weights)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (a_[i].size() != n) {
      throw GraphError(where + ".adjacency row " + std::to_string(i + 1) + " has " +
                       std::to_string(a_[i].size()) + " entries, expected " + std::to_string(n));
    }
    for (std::size_t j = 0; j < n; ++j) {
      const double w = a_[i][j];
      const std::string entry =
          where + ".adjacency[" + std::to_string(i + 1) + "][" + std::to_string(j + 1) + "]";
      if (!std::isfinite(w) || w < 0.0) {
        throw GraphError(entry + " = " + fmt(w) + ": weights must be finite and >= 0");
      }
      if (i == j && w != 0.0) {
        throw GraphError(entry + " = " + fmt(w) +
                         ": a follower is not its own neighbour (a_ii = 0)");
      }
    }
    if (!std::isfinite(b_[i]) || b_[i] < 0.0) {
      throw GraphError(where + ".leader_weights[" + std::to_string(i + 1) + "] = " + fmt(b_[i]) +
                       ": weights must be finite and >= 0");
    }
  }
}

void Graph::require_leader_reachable(const std::string& where) {
  const std::size_t n = b_.size();
  std::vector<bool> from_leader(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    from_leader[i] = b_[i] > 0.0;
  }
  from_leader = reachable(a_, from_leader);
  report_.leader_globally_reachable = all(from_leader);
  if (report_.leader_globally_reachable) {
    return;
  }
  std::string missing;
  for (std::size_t i = 0; i < n; ++i) {
    if (!from_leader[i]) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(i + 1);
    }
  }
  throw GraphError(where +
                   ": the leader is not globally reachable (§3.4.3): no directed path "
                   "from the leader to follower(s) " +
                   missing);
}

void Graph::classify() {
  const std::size_t n = b_.size();
  report_.followers_strongly_connected = true;
  for (std::size_t s = 0; s < n && report_.followers_strongly_connected; ++s) {
    std::vector<bool> seed(n, false);
    seed[s] = true;
    report_.followers_strongly_connected = all(reachable(a_, seed));
  }
  std::vector<std::vector<double>> undirected(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      undirected[i][j] = a_[i][j] + a_[j][i];
    }
  }
  std::vector<bool> seed(n, false);
  seed[0] = true;
  report_.followers_weakly_connected = all(reachable(undirected, seed));
  report_.in_degree.assign(n, 0.0);
  report_.out_degree.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      report_.in_degree[i] += a_[i][j];
      report_.out_degree[j] += a_[i][j];
    }
  }
  report_.followers_balanced = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::fabs(report_.in_degree[i] - report_.out_degree[i]) > 1e-12) {
      report_.followers_balanced = false;
    }
  }
}

Graph::Graph(std::vector<std::vector<double>> adjacency, std::vector<double> leader_weights,
             const std::string& where)
    : a_(std::move(adjacency)), b_(std::move(leader_weights)) {
  validate_shape(where);
  require_leader_reachable(where);
  classify();
}

double Graph::total_weight(int i) const {
  double s = b(i);
  for (int j = 0; j < followers(); ++j) {
    s += a(i, j);
  }
  return s;
}

}  // namespace antsm::sil
