// The error statistics the thesis reports.
//
// box_stats(): mean, median, interquartile range and the outlier count of a MATLAB box plot
// (Tables 4.2-4.5): quartiles by MATLAB's prctile convention (the i-th of n sorted values is
// the 100 (i - 0.5)/n percentile, linear in between, clamped at the ends) and outliers
// outside [q1 - 1.5 IQR, q3 + 1.5 IQR].
//
// transition_metrics(): the waveform parameters of Appendix D for one transition from level
// s1 to level s2: the 10%-90% transition duration (IEEE Std 181), the overshoot and
// undershoot (D.2)-(D.3) in the pre- and post-transition aberration regions of the compound
// waveform of Fig. 5.2(b) (split where the logistic gain switches, see metrics.cpp), and the
// settling time into the final state boundary. The waveform is first normalised to a
// positive-going 0 -> 1 transition, so "overshoot" always means beyond the final level in
// the direction of travel. State boundaries are +-band of the amplitude |A| (the thesis
// writes "s +- 5% s", which is undefined for a state at 0). Reading the regions as IEEE
// 181's windows around the fixed instants instead would make the pre-transition overshoot
// equal the state boundary by construction, while the thesis reports 0 for smooth runs.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace antsm::sil {

struct BoxStats {
  std::size_t n = 0;
  double mean = 0.0;
  double stddev = 0.0;
  double median = 0.0;
  double q1 = 0.0;
  double q3 = 0.0;
  double iqr = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::size_t outliers = 0;
};

// MATLAB prctile of sorted data, p in [0, 100].
double percentile_sorted(std::span<const double> sorted, double p);
BoxStats box_stats(std::span<const double> values);

struct TransitionMetrics {
  bool valid = false;      // false when the waveform never crosses 10% and 50%
  double amplitude = 0.0;  // |A| = |s2 - s1|
  double t10_s = 0.0;
  double t50_s = 0.0;
  double t90_s = 0.0;
  double transition_s = 0.0;  // t90 - t10
  double overshoot_pre_pct = 0.0;
  double undershoot_pre_pct = 0.0;
  double overshoot_post_pct = 0.0;
  double undershoot_post_pct = 0.0;
  bool settled = false;
  double settling_s = 0.0;  // from the first sample to the last exit from the s2 boundary
};

TransitionMetrics transition_metrics(std::span<const double> t, std::span<const double> y,
                                     double s1, double s2, double band = 0.05,
                                     double split_s = 0.0);

}  // namespace antsm::sil
