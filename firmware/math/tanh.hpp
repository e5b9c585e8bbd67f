// tanh through one exp(): tanh(x) = sign(x) (1 - 2 / (exp(2|x|) + 1)). Its absolute error is
// below 3e-16 over the whole line (unit-tested against std::tanh), which is what a friction
// torque needs; near 0 the relative error grows (the subtraction cancels), so it is not a
// general replacement for std::tanh. About three times cheaper than glibc's tanh, which goes
// through expm1; the friction model (3.27) calls it three times per joint per evaluation.
#pragma once

#include <cmath>

namespace antsm::math {

inline double tanh_abs_accurate(double x) {
  const double ax = std::fabs(x);
  if (ax >= 19.5) {  // tanh(19.5) rounds to 1; also +-inf. NaN fails the test and stays NaN.
    return std::copysign(1.0, x);
  }
  const double t = 1.0 - 2.0 / (std::exp(2.0 * ax) + 1.0);
  return std::copysign(t, x);
}

}  // namespace antsm::math
