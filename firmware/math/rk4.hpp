// Classical fixed-step fourth-order Runge-Kutta step over a fixed-size state.
// f(t, x) returns dx/dt with the type of x; nothing is allocated.
#pragma once

namespace antsm::math {

template <typename State, typename Derivative>
State rk4_step(Derivative&& f, double t, const State& x, double h) {
  const State k1 = f(t, x);
  const State k2 = f(t + 0.5 * h, State(x + (0.5 * h) * k1));
  const State k3 = f(t + 0.5 * h, State(x + (0.5 * h) * k2));
  const State k4 = f(t + h, State(x + h * k3));
  return State(x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
}

}  // namespace antsm::math
