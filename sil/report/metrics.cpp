#include "sil/report/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace antsm::sil {

double percentile_sorted(std::span<const double> sorted, double p) {
  const std::size_t n = sorted.size();
  if (n == 0) {
    return 0.0;
  }
  // Position of the p-th percentile on the 1-based rank scale: rank i <-> 100 (i - 0.5) / n.
  const double rank = p / 100.0 * static_cast<double>(n) + 0.5;
  if (rank <= 1.0) {
    return sorted.front();
  }
  if (rank >= static_cast<double>(n)) {
    return sorted.back();
  }
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const double frac = rank - static_cast<double>(lo);
  return sorted[lo - 1] + frac * (sorted[lo] - sorted[lo - 1]);
}

BoxStats box_stats(std::span<const double> values) {
  BoxStats b;
  b.n = values.size();
  if (b.n == 0) {
    return b;
  }
  std::vector<double> s(values.begin(), values.end());
  // NaN last: operator< alone is no strict weak order with NaN in the data, and std::sort may
  // then read outside the range. Statistics over NaN are NaN; the run then fails
  // (non_finite.hpp).
  std::ranges::sort(s,
                    [](double x, double y) { return !std::isnan(x) && (std::isnan(y) || x < y); });
  double sum = 0.0;
  for (const double v : s) {
    sum += v;
  }
  b.mean = sum / static_cast<double>(b.n);
  double ss = 0.0;
  for (const double v : s) {
    ss += (v - b.mean) * (v - b.mean);
  }
  b.stddev = b.n > 1 ? std::sqrt(ss / static_cast<double>(b.n - 1)) : 0.0;
  b.median = percentile_sorted(s, 50.0);
  b.q1 = percentile_sorted(s, 25.0);
  b.q3 = percentile_sorted(s, 75.0);
  b.iqr = b.q3 - b.q1;
  b.min = s.front();
  b.max = s.back();
  const double lo = b.q1 - 1.5 * b.iqr;
  const double hi = b.q3 + 1.5 * b.iqr;
  for (const double v : s) {
    if (v < lo || v > hi) {
      ++b.outliers;
    }
  }
  return b;
}

namespace {

// First time after index `from` the normalised waveform u crosses `level` upwards, by linear
// interpolation; -1 if never.
double first_crossing(std::span<const double> t, const std::vector<double>& u, double level,
                      std::size_t from, std::size_t& index) {
  for (std::size_t k = std::max<std::size_t>(from, 1); k < u.size(); ++k) {
    if (u[k - 1] < level && u[k] >= level) {
      index = k;
      const double f = (level - u[k - 1]) / (u[k] - u[k - 1]);
      return t[k - 1] + f * (t[k] - t[k - 1]);
    }
  }
  if (!u.empty() && u[0] >= level) {
    index = 0;
    return t[0];
  }
  return -1.0;
}

}  // namespace

TransitionMetrics transition_metrics(std::span<const double> t, std::span<const double> y,
                                     double s1, double s2, double band, double split_s) {
  if (t.size() != y.size()) {
    throw std::invalid_argument("transition_metrics: t and y differ in length");
  }
  TransitionMetrics m;
  m.amplitude = std::fabs(s2 - s1);
  if (t.size() < 2 || !(m.amplitude > 0.0)) {
    return m;
  }
  const double dir = s2 > s1 ? 1.0 : -1.0;
  std::vector<double> u(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    u[k] = dir * (y[k] - s1) / m.amplitude;
  }
  std::size_t i10 = 0;
  std::size_t i50 = 0;
  std::size_t i90 = 0;
  m.t10_s = first_crossing(t, u, 0.1, 0, i10);
  m.t50_s = first_crossing(t, u, 0.5, 0, i50);
  m.t90_s = first_crossing(t, u, 0.9, 0, i90);
  if (m.t50_s < 0.0 || m.t10_s < 0.0) {
    return m;
  }
  m.valid = true;
  // A waveform that crosses 50 % but never 90 % has no 10-90 % duration; its regions then
  // span the time from the 10 % crossing to the 50 % crossing, three times over.
  m.transition_s = m.t90_s >= 0.0 ? m.t90_s - m.t10_s : m.t50_s - m.t10_s;
  // Aberration regions of the compound waveform (Fig. 5.2(b)): "pre" from the 50 % instant up
  // to split_s (where the logistic gain switches), "post" after it; without a split the
  // whole waveform after the 50 % instant is "post". In each region, (D.2) with the final
  // level: OS = max(u) - 1, and (D.3) after the first crossing of the final level:
  // US = 1 - min(u), negative when the waveform stays beyond the level; both 0 when the
  // region never reaches the level.
  const auto region = [&](double from, double to, double& os, double& us) {
    double max_u = -1e300;
    double min_after = 1e300;
    bool crossed = false;
    for (std::size_t k = i50; k < u.size(); ++k) {
      if (t[k] < from || t[k] > to) {
        continue;
      }
      max_u = std::max(max_u, u[k]);
      crossed = crossed || u[k] >= 1.0;
      if (crossed) {
        min_after = std::min(min_after, u[k]);
      }
    }
    os = crossed ? 100.0 * (max_u - 1.0) : 0.0;
    us = crossed ? 100.0 * (1.0 - min_after) : 0.0;
  };
  if (split_s > 0.0) {
    region(m.t50_s, split_s, m.overshoot_pre_pct, m.undershoot_pre_pct);
    region(std::max(split_s, m.t50_s), t.back(), m.overshoot_post_pct, m.undershoot_post_pct);
  } else {
    region(m.t50_s, t.back(), m.overshoot_post_pct, m.undershoot_post_pct);
  }
  // Settling: last sample outside the final boundary.
  std::size_t last_out = u.size();
  for (std::size_t k = u.size(); k-- > 0;) {
    if (std::fabs(u[k] - 1.0) > band) {
      last_out = k;
      break;
    }
  }
  if (last_out == u.size()) {
    m.settled = true;
    m.settling_s = 0.0;
  } else if (last_out + 1 < u.size()) {
    m.settled = true;
    m.settling_s = t[last_out + 1] - t[0];
  }
  return m;
}

}  // namespace antsm::sil
