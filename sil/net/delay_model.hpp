// Per-channel time-varying delay T(t) = T_bar + delta(t) (3.31): constant, uniform jitter,
// normal jitter truncated to a bound, or the replay of a recorded trace (cyclic when the run
// outlasts it).
//
// Jitter is independent from packet to packet by default (correlation_s = 0); normal jitter
// is then truncated by rejection, so no probability piles up at the bounds. With
// correlation_s > 0, delta(t) varies smoothly, as the thesis assumes (|d delta/dt| <= 1,
// §5.2.2) and as measured delays do: a unit Gaussian AR(1) process z with correlation time
// correlation_s is mapped to the jitter's marginal (uniform: j (2 Phi(z) - 1), exactly
// uniform on [-j, j]; normal: sigma z clipped at the bound). Packets then rarely overtake
// each other.
#pragma once

#include "sil/common/random.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace antsm::sil {

enum class DelayKind : std::uint8_t { kConstant, kUniform, kNormal, kTrace };

struct DelayTraceSample {
  double t_s;
  double delay_s;
};

struct DelaySpec {
  DelayKind kind = DelayKind::kConstant;
  double mean_s = 0.0;                  // T_bar (ignored by kTrace)
  double jitter_s = 0.0;                // uniform: half-width; normal: standard deviation
  double bound_s = 0.0;                 // normal: |delta| <= bound_s
  std::vector<DelayTraceSample> trace;  // kTrace: increasing t_s, delay_s >= 0
  double correlation_s = 0.0;  // 0: independent per packet; else the AR(1) correlation time

  // Largest delay the spec can produce.
  double max_delay_s() const;
  double min_delay_s() const;
  // Throws std::invalid_argument naming `where` if the spec is inconsistent.
  void validate(const std::string& where) const;
};

// Reads a delay trace CSV with columns t_s,delay_s (header line required), after the checks of
// read_data_file (sil/common/data_file.hpp: a regular file of at most kMaxDataFileBytes, lines
// of at most kMaxDataLineChars). Throws std::runtime_error naming the file and line of a
// malformed entry, DataFileError for a file refused.
std::vector<DelayTraceSample> read_delay_trace(const std::string& path);

class DelayProcess {
 public:
  DelayProcess(DelaySpec spec, std::uint64_t seed);
  // Delay of a packet sent at t_send_s.
  double sample(double t_send_s);

 private:
  double correlated_unit_normal(double t_send_s);

  DelaySpec spec_;
  Random rng_;
  std::size_t trace_index_ = 0;
  double z_ = 0.0;
  double last_t_s_ = 0.0;
  bool started_ = false;
};

}  // namespace antsm::sil
