#include "sil/report/phase_lag.hpp"

#include <algorithm>
#include <cstring>
#include <span>

namespace antsm::sil {

namespace {

// Eight neighbouring shifts are summed side by side (one per vector lane) over the rows
// they share, and each over its own rows before and after.
constexpr long kLanes = 8;

// Two lanes per vector: the GCC/Clang vector extension, each lane its own IEEE sum.
using V2 = double __attribute__((vector_size(16)));

class LagSearch {
 public:
  LagSearch(const PathColumns& x, const PathColumns& l, const LagWindow& w)
      : x_(x), l_(l), w_(w), n_(static_cast<long>(x[0].size())) {}

  // Rows r of shift k: in the window and with a leader row r - k.
  long lo(long k) const { return std::max(static_cast<long>(w_.first), k); }
  long hi(long k) const { return std::min(static_cast<long>(w_.last), n_ + k); }

  void add_rows(long k, long from, long to, double& sum) const {
    for (long r = from; r < to; ++r) {
      for (std::size_t d = 0; d < 3; ++d) {
        const double e =
            x_[d][static_cast<std::size_t>(r)] - l_[d][static_cast<std::size_t>(r - k)];
        sum += e * e;
      }
    }
  }

  // Rows [from, to) for the shifts k_max, k_max - 1, ..., k_max - 7 (lane m: k_max - m).
  void add_shared_rows(long k_max, long from, long to, std::array<double, kLanes>& sum) const {
    std::array<V2, kLanes / 2> acc{};
    for (std::size_t q = 0; q < acc.size(); ++q) {
      acc[q] = V2{sum[2 * q], sum[2 * q + 1]};
    }
    for (long r = from; r < to; ++r) {
      for (std::size_t d = 0; d < 3; ++d) {
        const double xr = x_[d][static_cast<std::size_t>(r)];
        const V2 xv{xr, xr};
        const auto lr = std::span<const double>(l_[d]).subspan(static_cast<std::size_t>(r - k_max),
                                                               static_cast<std::size_t>(kLanes));
        for (std::size_t q = 0; q < acc.size(); ++q) {
          V2 v;
          std::memcpy(&v, &lr[2 * q], sizeof v);
          const V2 e = xv - v;
          acc[q] += e * e;
        }
      }
    }
    for (std::size_t q = 0; q < acc.size(); ++q) {
      sum[2 * q] = acc[q][0];
      sum[2 * q + 1] = acc[q][1];
    }
  }

  // The sums of the shifts k_max - lanes + 1 ... k_max; lane m holds k_max - m.
  std::array<double, kLanes> block(long k_max, long lanes) const {
    std::array<double, kLanes> sum{};
    // lo() and hi() do not decrease with k: every lane has [lo(k_max), hi(smallest shift)).
    const long shared_from = lo(k_max);
    const long shared_to = hi(k_max - lanes + 1);
    if (lanes < kLanes || shared_from >= shared_to) {
      for (long m = 0; m < lanes; ++m) {
        add_rows(k_max - m, lo(k_max - m), hi(k_max - m), sum[static_cast<std::size_t>(m)]);
      }
      return sum;
    }
    for (long m = 0; m < kLanes; ++m) {
      add_rows(k_max - m, lo(k_max - m), shared_from, sum[static_cast<std::size_t>(m)]);
    }
    add_shared_rows(k_max, shared_from, shared_to, sum);
    for (long m = 0; m < kLanes; ++m) {
      add_rows(k_max - m, shared_to, hi(k_max - m), sum[static_cast<std::size_t>(m)]);
    }
    return sum;
  }

 private:
  const PathColumns& x_;
  const PathColumns& l_;
  LagWindow w_;
  long n_;
};

}  // namespace

long best_lag_samples(const PathColumns& follower, const PathColumns& leader, const LagWindow& w) {
  const LagSearch s(follower, leader, w);
  double best = 1e300;
  long best_k = 0;
  for (long k0 = -w.max_ahead; k0 <= w.max_back; k0 += kLanes) {
    const long lanes = std::min(kLanes, w.max_back - k0 + 1);
    const long k_max = k0 + lanes - 1;
    const std::array<double, kLanes> sum = s.block(k_max, lanes);
    for (long m = lanes - 1; m >= 0; --m) {  // in increasing shift: the first minimum wins
      const long k = k_max - m;
      const long count = s.hi(k) - s.lo(k);
      if (count <= 0) {
        continue;
      }
      const double mean = sum[static_cast<std::size_t>(m)] / static_cast<double>(count);
      if (mean < best) {
        best = mean;
        best_k = k;
      }
    }
  }
  return best_k;
}

}  // namespace antsm::sil
