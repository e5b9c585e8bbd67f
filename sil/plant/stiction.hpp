// Static friction and stick-slip of the Omni joints (Table 3.4 gives the breakaway torque)
// as the LuGre model [Canudas de Wit et al. 1995], per joint:
//   g(v)  = tau_c + (tau_s - tau_c) exp(-(v / v_s)^2)      (Stribeck curve)
//   z_dot = v - sigma0 |v| z / g(v)                        (bristle deflection)
//   tau   = sigma0 z + sigma1(v) z_dot,  sigma1(v) = sigma1 exp(-(v / v_s)^2)
// The velocity-dependent micro-damping keeps sigma1 from acting as extra viscous friction
// while sliding; viscous friction stays with (3.27). The thesis gives only tau_s, so tau_c,
// v_s and the bristle stiffness are stated assumptions of each scenario. The defaults keep
// a step load below tau_s from ringing past v_s (which would break the joint loose): with
// 0.1 mrad of pre-sliding deflection and overdamped bristles (zeta = 2; at zeta = 1 a step of
// 77 % of tau_s already slips, see the plant tests) the Omni's joints stick.
#pragma once

#include "firmware/math/types.hpp"

#include <cmath>

namespace antsm::sil {

struct StictionJoint {
  double tau_static = 0.0;             // breakaway torque tau_s (Table 3.4), N m; 0 disables
  double coulomb_ratio = 0.5;          // tau_c / tau_s
  double stribeck_velocity = 0.01;     // v_s, rad/s
  double breakaway_deflection = 1e-4;  // z at breakaway, rad: sigma0 = tau_s / this
  double damping_ratio = 2.0;          // sigma1 = 2 zeta sqrt(sigma0 m), m the joint inertia
};

class LuGre {
 public:
  LuGre() = default;
  LuGre(const StictionJoint& j, double joint_inertia)
      : enabled_(j.tau_static > 0.0),
        tau_s_(j.tau_static),
        tau_c_(j.coulomb_ratio * j.tau_static),
        v_s_(j.stribeck_velocity),
        sigma0_(enabled_ ? j.tau_static / j.breakaway_deflection : 0.0),
        sigma1_(2.0 * j.damping_ratio * std::sqrt(sigma0_ * joint_inertia)) {}

  bool enabled() const { return enabled_; }

  struct Rates {
    double z_dot;   // bristle deflection rate
    double torque;  // friction torque on the joint
  };

  // z_dot and the friction torque at deflection z and joint velocity v (one exp()).
  Rates evaluate(double z, double v) const {
    if (!enabled_) {
      return {0.0, 0.0};
    }
    const double r = v / v_s_;
    const double r2 = r * r;
    // exp(-r^2) underflows to 0 well before r^2 = 745; skipping it avoids libm's slow path.
    const double bump = r2 < 700.0 ? std::exp(-r2) : 0.0;
    const double g = tau_c_ + (tau_s_ - tau_c_) * bump;
    const double z_dot = v - sigma0_ * std::fabs(v) * z / g;
    return {z_dot, sigma0_ * z + sigma1_ * bump * z_dot};
  }

  // Exact update of z over a step h at constant velocity v: z relaxes exponentially to its
  // sliding value g(v) sign(v) / sigma0 at rate sigma0 |v| / g(v). Stable for any stiffness,
  // which is why the plant integrates z this way instead of inside RK4.
  double relax(double z, double v, double h) const {
    if (!enabled_ || v == 0.0) {
      return z;
    }
    const double r = v / v_s_;
    const double r2 = r * r;
    const double g = tau_c_ + (tau_s_ - tau_c_) * (r2 < 700.0 ? std::exp(-r2) : 0.0);
    const double z_ss = std::copysign(g / sigma0_, v);
    return z_ss + (z - z_ss) * std::exp(-sigma0_ * std::fabs(v) * h / g);
  }

  double sigma0() const { return sigma0_; }

 private:
  bool enabled_ = false;
  double tau_s_ = 0.0;
  double tau_c_ = 0.0;
  double v_s_ = 1.0;
  double sigma0_ = 0.0;
  double sigma1_ = 0.0;
};

}  // namespace antsm::sil
