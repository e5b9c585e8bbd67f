#include "sil/net/delay_model.hpp"

#include "sil/common/data_file.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string_view>

namespace antsm::sil {

double DelaySpec::max_delay_s() const {
  switch (kind) {
    case DelayKind::kConstant:
      return mean_s;
    case DelayKind::kUniform:
      return mean_s + jitter_s;
    case DelayKind::kNormal:
      return mean_s + bound_s;
    case DelayKind::kTrace: {
      double m = 0.0;
      for (const auto& s : trace) {
        m = std::max(m, s.delay_s);
      }
      return m;
    }
  }
  return mean_s;
}

double DelaySpec::min_delay_s() const {
  switch (kind) {
    case DelayKind::kConstant:
      return mean_s;
    case DelayKind::kUniform:
      return mean_s - jitter_s;
    case DelayKind::kNormal:
      return mean_s - bound_s;
    case DelayKind::kTrace: {
      double m = trace.empty() ? 0.0 : trace.front().delay_s;
      for (const auto& s : trace) {
        m = std::min(m, s.delay_s);
      }
      return m;
    }
  }
  return mean_s;
}

void DelaySpec::validate(const std::string& where) const {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument(where + ": " + what);
  };
  if (kind == DelayKind::kTrace) {
    if (trace.size() < 2) {
      fail("a delay trace needs at least two samples");
    }
    for (std::size_t i = 0; i < trace.size(); ++i) {
      if (!(trace[i].delay_s >= 0.0) || !std::isfinite(trace[i].delay_s)) {
        fail("trace sample " + std::to_string(i + 1) + " has delay " +
             std::to_string(trace[i].delay_s) + " s; expected a finite value >= 0");
      }
      if (i > 0 && !(trace[i].t_s > trace[i - 1].t_s)) {
        fail("trace times must increase strictly (sample " + std::to_string(i + 1) + ")");
      }
    }
    return;
  }
  if (!(correlation_s >= 0.0) || !std::isfinite(correlation_s)) {
    fail("correlation_s = " + std::to_string(correlation_s) + "; expected a finite value >= 0");
  }
  if (!std::isfinite(mean_s) || mean_s < 0.0) {
    fail("mean_s = " + std::to_string(mean_s) + "; expected a finite value >= 0");
  }
  if (kind == DelayKind::kNormal && !(bound_s > 0.0)) {
    fail("normal jitter needs bound_s > 0 (the truncation of delta)");
  }
  if ((kind == DelayKind::kUniform || kind == DelayKind::kNormal) && !(jitter_s > 0.0)) {
    fail("jitter_s = " + std::to_string(jitter_s) + "; expected > 0 for " +
         (kind == DelayKind::kUniform ? "uniform" : "normal") + " jitter");
  }
  if (min_delay_s() < 0.0) {
    fail("the delay can become negative (mean_s - jitter = " + std::to_string(min_delay_s()) +
         " s); expected mean_s >= the jitter bound");
  }
}

std::vector<DelayTraceSample> read_delay_trace(const std::string& path) {
  const std::string text = read_data_file(path, kMaxDataFileBytes);
  DataLines lines(text, path);
  std::string_view line;
  lines.next(line);  // header
  std::vector<DelayTraceSample> out;
  while (lines.next(line)) {
    if (line.empty()) {
      continue;
    }
    std::istringstream row{std::string(line)};
    DelayTraceSample s{};
    char comma = 0;
    if (!(row >> s.t_s >> comma >> s.delay_s) || comma != ',') {
      throw std::runtime_error(path + ":" + std::to_string(lines.number()) +
                               ": expected 't_s,delay_s', found '" + std::string(line) + "'");
    }
    out.push_back(s);
  }
  return out;
}

DelayProcess::DelayProcess(DelaySpec spec, std::uint64_t seed)
    : spec_(std::move(spec)), rng_(seed) {}

double DelayProcess::correlated_unit_normal(double t_send_s) {
  if (!started_) {
    started_ = true;
    z_ = rng_.normal();  // stationary start
  } else {
    const double a = std::exp(-(t_send_s - last_t_s_) / spec_.correlation_s);
    z_ = a * z_ + std::sqrt(1.0 - a * a) * rng_.normal();
  }
  last_t_s_ = t_send_s;
  return z_;
}

double DelayProcess::sample(double t_send_s) {
  const DelaySpec& s = spec_;
  const bool correlated = s.correlation_s > 0.0;
  switch (s.kind) {
    case DelayKind::kConstant:
      return s.mean_s;
    case DelayKind::kUniform:
      if (correlated) {
        const double u = 0.5 * std::erfc(-correlated_unit_normal(t_send_s) / std::numbers::sqrt2);
        return s.mean_s + s.jitter_s * (2.0 * u - 1.0);
      }
      return s.mean_s + rng_.uniform(-s.jitter_s, s.jitter_s);
    case DelayKind::kNormal:
      if (correlated) {
        const double d = s.jitter_s * correlated_unit_normal(t_send_s);
        return s.mean_s + std::clamp(d, -s.bound_s, s.bound_s);
      }
      for (;;) {
        const double d = s.jitter_s * rng_.normal();
        if (std::fabs(d) <= s.bound_s) {
          return s.mean_s + d;
        }
      }
    case DelayKind::kTrace: {
      const double span = s.trace.back().t_s - s.trace.front().t_s;
      double t = t_send_s - s.trace.front().t_s;
      t = s.trace.front().t_s + (t >= 0.0 ? std::fmod(t, span) : 0.0);
      // Zero-order hold on the trace; the index only moves forward except on wrap-around.
      if (trace_index_ >= s.trace.size() || s.trace[trace_index_].t_s > t) {
        trace_index_ = 0;
      }
      while (trace_index_ + 1 < s.trace.size() && s.trace[trace_index_ + 1].t_s <= t) {
        ++trace_index_;
      }
      return s.trace[trace_index_].delay_s;
    }
  }
  return s.mean_s;
}

}  // namespace antsm::sil
