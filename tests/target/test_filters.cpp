// The first-order low-pass filter (zero-order-hold exact) and the filtered differentiator of
// firmware/math on the target, against their closed-form responses.
#include "firmware/math/filtered_differentiator.hpp"
#include "firmware/math/low_pass_filter.hpp"
#include "target_test.hpp"

#include <cmath>

namespace {
using antsm::Vec;
using namespace antsm::math;
constexpr double kT = 1e-3;  // 1 kHz
}  // namespace

TARGET_TEST(low_pass_filter, step_response_is_exact) {
  auto f = LowPassFilter<double, 1>::make(kThesisFilterTimeConstant_s, kT);
  EXPECT_TRUE(f.has_value());
  f->reset(Vec<double, 1>::Zero());
  for (int n = 1; n <= 500; ++n) {
    f->step(Vec<double, 1>::Ones());
    if (n % 100 == 0) {
      // y = 1 - exp(-n T / tau): exact for a held input, so only rounding (n steps) remains
      const double expected = 1.0 - std::exp(-n * kT / kThesisFilterTimeConstant_s);
      EXPECT_NEAR(f->output()(0), expected, 1e-13);
    }
  }
}

TARGET_TEST(low_pass_filter, rejects_invalid_parameters_and_inputs) {
  EXPECT_TRUE(!LowPassFilter<double, 2>::make(0.0, kT).has_value());
  EXPECT_TRUE(!LowPassFilter<double, 2>::make(0.09, -kT).has_value());
  auto f = LowPassFilter<float, 2>::make(0.09F, 1e-3F);
  EXPECT_TRUE(f.has_value() && !f->step(Vec<float, 2>(NAN, 0.0F)));
}

TARGET_TEST(filtered_differentiator, ramp_gives_its_slope) {
  auto d = FilteredDifferentiator<double, 3>::make(0.02, kT);
  EXPECT_TRUE(d.has_value());
  const Vec<double, 3> v(0.5, -1.0, 2.0);
  d->reset(Vec<double, 3>::Zero());
  for (int n = 1; n <= 1000; ++n) {
    d->step(v * (n * kT));
  }
  // After 50 time constants the velocity lag exp(-50) is gone and the acceleration too.
  EXPECT_NEAR((d->velocity() - v).norm(), 0.0, 1e-9);
  EXPECT_NEAR(d->acceleration().norm(), 0.0, 1e-6);
}
