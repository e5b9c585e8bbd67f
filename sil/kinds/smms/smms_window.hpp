// The metrics window of a chapter-7 run (smms_run.hpp): the samples, running sums and
// run-long maxima that SmmsRun::finish() turns into SmmsResult.
#pragma once

#include "firmware/math/types.hpp"
#include "sil/scenario/scenario.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace antsm::sil {

// Window samples of a quantity, by component or by norm.
struct Samples {
  std::vector<double> values;
  void add3(const Vec3& v) { values.insert(values.end(), {v(0), v(1), v(2)}); }
  void add(double v) { values.push_back(v); }
};

// Running mean and variance of a 3-vector, per axis.
struct Moments {
  Vec3 sum = Vec3::Zero();
  Vec3 sq = Vec3::Zero();
  double n = 0.0;
  void add(const Vec3& v) {
    sum += v;
    sq += v.cwiseProduct(v);
    n += 1.0;
  }
  Vec3 mean() const { return n > 0.0 ? Vec3(sum / n) : Vec3::Zero(); }
  double pooled_sd() const {
    if (n <= 0.0) {
      return 0.0;
    }
    const Vec3 m = mean();
    return std::sqrt((sq / n - m.cwiseProduct(m)).cwiseMax(0.0).mean());
  }
};

struct SmmsWindow {
  explicit SmmsWindow(const Scenario& sc);

  Samples master_p;
  Samples master_o;
  Samples object_p;
  Samples object_o;
  Samples follower_p;
  Samples follower_o;
  Samples internal_f;
  Samples internal_t;
  Samples prediction;
  Moments measured;
  Moments predicted;
  Samples master_norm;
  Samples object_norm;
  Samples follower_norm;
  Vec6 sum_object = Vec6::Zero();
  Vec6 sum_leader = Vec6::Zero();
  Vec6 sum_follower = Vec6::Zero();
  Vec3 sum_additional = Vec3::Zero();
  Vec3 sum_allocated = Vec3::Zero();
  Vec3 internal_f_max = Vec3::Zero();
  Vec3 internal_t_max = Vec3::Zero();
  Vec3 printed_f_max = Vec3::Zero();
  Vec3 printed_t_max = Vec3::Zero();
  double resultant_max = 0.0;
  double squeeze_max = 0.0;
  double squeeze_initial = 0.0;
  std::size_t samples = 0;
  std::array<double, 3> saturated{};
  std::array<std::uint64_t, 3> rejected{};
  std::array<Vec3, 3> tau_max{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  std::array<bool, 3> diverged{};
  double master_converged = 0.0;
  double object_converged = 0.0;
  double max_age_m0 = 0.0;
  double max_age_0m = 0.0;
  double max_age_i0 = 0.0;
};

}  // namespace antsm::sil
