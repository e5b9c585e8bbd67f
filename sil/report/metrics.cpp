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
  std::sort(s.begin(), s.end());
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
                                     double s1, double s2, double band) {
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
  if (m.t50_s < 0.0 || m.t10_s < 0.0 || m.t90_s < 0.0) {
    return m;
  }
  m.valid = true;
  m.transition_s = m.t90_s - m.t10_s;
  const double width = 3.0 * m.transition_s;
  // Post-transition region: from the first sample after t50 inside the s2 boundary, for three
  // transition durations. Pre-transition region: the three durations up to the last sample
  // before t50 inside the s1 boundary.
  std::size_t post = i50;
  while (post < u.size() && std::fabs(u[post] - 1.0) > band) {
    ++post;
  }
  std::size_t pre = i50 > 0 ? i50 - 1 : 0;
  while (pre > 0 && std::fabs(u[pre]) > band) {
    --pre;
  }
  double max_post = -1e300;
  double min_post = 1e300;
  for (std::size_t k = post; k < u.size() && t[k] <= t[std::min(post, u.size() - 1)] + width; ++k) {
    max_post = std::max(max_post, u[k]);
    min_post = std::min(min_post, u[k]);
  }
  if (post < u.size()) {
    m.overshoot_post_pct = 100.0 * (max_post - 1.0);
    m.undershoot_post_pct = 100.0 * (1.0 - min_post);
  }
  double max_pre = -1e300;
  double min_pre = 1e300;
  for (std::size_t k = 0; k <= pre; ++k) {
    if (t[k] >= t[pre] - width) {
      max_pre = std::max(max_pre, u[k]);
      min_pre = std::min(min_pre, u[k]);
    }
  }
  m.overshoot_pre_pct = 100.0 * max_pre;
  m.undershoot_pre_pct = -100.0 * min_pre;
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
