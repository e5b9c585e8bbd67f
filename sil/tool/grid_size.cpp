#include "sil/tool/grid_size.hpp"

#include "sil/tool/exit_codes.hpp"

#include <algorithm>
#include <string>

namespace antsm::sil {

std::size_t bounded_sweep_run_count(const std::vector<SweepAxis>& axes, int repeat) {
  constexpr std::size_t kCap = kMaxSweepRuns + 1;
  std::size_t total = std::min(static_cast<std::size_t>(std::max(repeat, 0)), kCap);
  for (const SweepAxis& a : axes) {
    // total <= kCap, so total * n overflows only for n beyond SIZE_MAX / kCap: cap it first.
    total = std::min(total * std::min(a.values.size(), kCap), kCap);
  }
  return total;
}

void check_sweep_size(const std::vector<SweepAxis>& axes, int repeat) {
  if (bounded_sweep_run_count(axes, repeat) <= kMaxSweepRuns) {
    return;
  }
  std::string product;
  double runs = std::max(repeat, 0);
  for (const SweepAxis& a : axes) {
    product += "--vary " + a.key + " (" + std::to_string(a.values.size()) + " values) x ";
    runs *= static_cast<double>(a.values.size());
  }
  throw Rejected("sweep: " + product + "--repeat " + std::to_string(repeat) + " is " +
                 (runs < 1e15 ? std::to_string(static_cast<long long>(runs)) : "more than 10^15") +
                 " runs; expected at most " + std::to_string(kMaxSweepRuns) +
                 " (fewer --vary values or repeats; split a larger study into sweeps)");
}

}  // namespace antsm::sil
