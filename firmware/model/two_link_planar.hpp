// The 2-link planar manipulator (§3.2.5, §3.3.3): FK (3.20), Jacobian (3.21) and joint-space
// M, C, G with the data of [78] used throughout chapters 4 and 5.
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/model/arm_model.hpp"
#include "firmware/model/dh.hpp"
#include "firmware/model/pose.hpp"

namespace antsm::model {

// §3.3.3 data "with proper units": l in m, m in kg, I in kg m^2, g in m/s^2.
struct TwoLinkParameters {
  double l1 = 1.0;
  double l2 = 0.8;
  double lc1 = 0.5;
  double lc2 = 0.5;
  double i1 = 5.0;
  double i2 = 5.0;
  double m1 = 0.5;
  double m2 = 1.5;
  double g = 9.8;
};

class TwoLinkPlanar {
 public:
  static constexpr int kDof = 2;
  using JointVector = Vec<double, 2>;
  using JointMatrix = Mat<double, 2, 2>;
  using Jacobian = Mat<double, 6, 2>;

  TwoLinkPlanar() = default;
  explicit TwoLinkPlanar(const TwoLinkParameters& p) : p_(p) {}

  const TwoLinkParameters& parameters() const { return p_; }

  // Table 3.1.
  DhTable<2> dh_table() const;

  // (3.20): p = [l1 c1 + l2 c12, l1 s1 + l2 s12, 0], R = Rz(q1 + q2).
  Pose forward_kinematics(const JointVector& q) const;

  // (3.21).
  Jacobian geometric_jacobian(const JointVector& q) const;
  Jacobian geometric_jacobian_derivative(const JointVector& q, const JointVector& qd) const;

  JointMatrix inertia(const JointVector& q) const;
  // C of §3.3.3; it equals the Christoffel form (unit-tested), so dM/dt - 2C is skew.
  JointMatrix coriolis(const JointVector& q, const JointVector& qd) const;
  JointVector gravity(const JointVector& q) const;
  // inertia, coriolis * qd and gravity together.
  DynamicsTerms<2> dynamics(const JointVector& q, const JointVector& qd) const;

  // dynamics() in two halves (SplitDynamics): position_terms(q, t) fills M(q), G(q) and the
  // coefficient c = m2 l1 lc2 sin q2 of C(q, .); coriolis_qd(t, qd) = C(q, qd) qd.
  struct PositionTerms {
    JointMatrix inertia;
    JointVector gravity;
    double c = 0.0;
  };
  void position_terms(const JointVector& q, PositionTerms& t) const;
  static JointVector coriolis_qd(const PositionTerms& t, const JointVector& qd);
  // U = (m1 lc1 + m2 l1) g s1 + m2 lc2 g s12, whose gradient is gravity().
  double potential_energy(const JointVector& q) const;

  // The thesis gives no limits for this arm: unlimited (+-inf), no static friction.
  static JointLimits<2> limits();

 private:
  // The position half, written where the caller wants it (dynamics() fills its result).
  void position_part(const JointVector& q, JointMatrix& inertia, JointVector& gravity,
                     double& c) const;

  TwoLinkParameters p_{};
};

}  // namespace antsm::model
