#include "firmware/model/joint_dynamics.hpp"

#include "firmware/math/rk4.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

namespace antsm::model {
namespace test_joint_dynamics_local {

template <typename A>
using State = Vec<double, 2 * A::kDof>;

template <typename A>
State<A> unforced_rate(const A& arm, const State<A>& x) {
  constexpr int n = A::kDof;
  const typename A::JointVector q = x.template head<n>();
  const typename A::JointVector qd = x.template tail<n>();
  State<A> dx;
  dx << qd, forward_dynamics(arm, q, qd, A::JointVector::Zero().eval());
  return dx;
}

// Relative drift of the total energy of an unforced, frictionless RK4 simulation.
template <typename A>
double energy_drift(const A& arm, const State<A>& x0, double h, double duration) {
  constexpr int n = A::kDof;
  const auto energy = [&](const State<A>& x) {
    return mechanical_energy(arm, typename A::JointVector(x.template head<n>()),
                             typename A::JointVector(x.template tail<n>()));
  };
  const double e0 = energy(x0);
  double scale = 0.0;
  State<A> x = x0;
  double worst = 0.0;
  const int steps = static_cast<int>(duration / h);
  for (int k = 0; k < steps; ++k) {
    x = math::rk4_step([&](double, const State<A>& s) { return unforced_rate(arm, s); }, k * h, x,
                       h);
    worst = std::max(worst, std::fabs(energy(x) - e0));
    scale = std::max(scale, kinetic_energy(arm, typename A::JointVector(x.template head<n>()),
                                           typename A::JointVector(x.template tail<n>())));
  }
  return worst / scale;  // relative to the largest kinetic energy reached
}

TEST(JointDynamics, OmniConservesEnergyUnforced) {
  // Released from rest off-equilibrium, the Omni swings through kinetic energies of ~1e-3 J;
  // RK4 at the 10 kHz physics rate keeps |E - E0| below 1e-9 of that over 5 s.
  State<PhantomOmni> x0;
  x0 << 0.3, 1.2, -0.4, 2.0, 0.0, 0.0;
  EXPECT_LT(energy_drift(PhantomOmni(), x0, 1e-4, 5.0), 1e-9);
}

TEST(JointDynamics, TwoLinkConservesEnergyUnforced) {
  State<TwoLinkPlanar> x0;
  x0 << 1.047, 1.047, 0.0, 0.0;
  EXPECT_LT(energy_drift(TwoLinkPlanar(), x0, 1e-3, 10.0), 1e-7);
}

TEST(JointDynamics, ForwardInvertsInverseDynamics) {
  const PhantomOmni omni;
  test::Sampler s(71);
  for (int k = 0; k < 50; ++k) {
    const Vec3 q = s.uniform<3>(-2.0, 2.0);
    const Vec3 qd = s.uniform<3>(-2.0, 2.0);
    const Vec3 qdd = s.uniform<3>(-5.0, 5.0);
    EXPECT_LT((forward_dynamics(omni, q, qd, inverse_dynamics(omni, q, qd, qdd)) - qdd).norm(),
              1e-10);
  }
}

TEST(JointDynamics, NonPositiveDefiniteInertiaIsReported) {
  // A model with corrupt parameters (negative inertia) must not produce NaN accelerations.
  OmniParameters p;
  p.theta3 = -1.0;
  const PhantomOmni bad(p);
  Vec3 qdd(1.0, 1.0, 1.0);
  EXPECT_FALSE(
      forward_dynamics(bad, Vec3(0.0, 0.5, -1.0), Vec3::Zero().eval(), Vec3::Zero().eval(), qdd));
  EXPECT_EQ(qdd, Vec3::Zero());
}

TEST(JointDynamics, PowerBalanceUnderTorque) {
  // dE/dt = qd^T tau for (3.25) without friction: skew-symmetry of dM/dt - 2C at work.
  const PhantomOmni omni;
  const Vec3 q(0.1, 0.8, -1.2);
  const Vec3 qd(0.5, -0.7, 0.9);
  const Vec3 tau(0.05, -0.1, 0.02);
  const Vec3 qdd = forward_dynamics(omni, q, qd, tau);
  const double h = 1e-6;
  const double e_plus = mechanical_energy(omni, Vec3(q + h * qd), Vec3(qd + h * qdd));
  const double e_minus = mechanical_energy(omni, Vec3(q - h * qd), Vec3(qd - h * qdd));
  EXPECT_NEAR((e_plus - e_minus) / (2.0 * h), qd.dot(tau), 1e-9);
}

}  // namespace test_joint_dynamics_local
}  // namespace antsm::model
