// The phase lag of a follower behind the leader: the shift k (in samples; the leader ahead
// for k > 0) that minimises the mean squared distance between the follower's path x(r) and
// the leader's shifted path l(r - k), over the rows r of a window that have a leader row
// r - k. Used for the "lags by about one delay per hop" figures of §4.2.3.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace antsm::sil {

// Three coordinates, each a column of samples on one time grid.
using PathColumns = std::array<std::vector<double>, 3>;

struct LagWindow {
  std::size_t first = 0;  // rows [first, last) of the window
  std::size_t last = 0;
  long max_ahead = 0;  // shifts searched: -max_ahead ... max_back
  long max_back = 0;
};

// The best shift; the smallest one among equal means; 0 if no shift has a row. Each shift's
// sum runs over its rows in increasing order, coordinate by coordinate, however the search
// groups the work, so the result is the same as summing one shift at a time.
long best_lag_samples(const PathColumns& follower, const PathColumns& leader, const LagWindow& w);

}  // namespace antsm::sil
