// The 3-DOF Phantom Omni haptic device (§3.2.5, §3.3.3): closed-form kinematics (3.22)-(3.23),
// the measured-to-model angle conversion (3.24), joint-space M, C, G with the Table 3.3
// parameters, and the Table 3.4 mechanical limits.
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/model/arm_model.hpp"
#include "firmware/model/dh.hpp"
#include "firmware/model/pose.hpp"

namespace antsm::model {

// Table 3.3 (estimated values). Units: l in m, g in N/kg, theta1-4 in kg m^2, theta5-6 in kg m.
struct OmniParameters {
  double l1 = 0.0;
  double l2 = 0.135;
  double l3 = 0.130;
  double g = 9.8;
  double theta1 = 3.7e-3;
  double theta2 = 7.0e-3;
  double theta3 = 8.0e-3;
  double theta4 = 0.4e-3;
  double theta5 = 9.1e-3;
  double theta6 = 5.2e-3;
};

class PhantomOmni {
 public:
  static constexpr int kDof = 3;
  using JointVector = Vec<double, 3>;
  using JointMatrix = Mat<double, 3, 3>;
  using Jacobian = Mat<double, 6, 3>;

  PhantomOmni() = default;
  explicit PhantomOmni(const OmniParameters& p) : p_(p) {}

  const OmniParameters& parameters() const { return p_; }

  // Table 3.2, corrected: link 1 has twist alpha_1 = pi/2 (the printed 0 contradicts (3.22),
  // whose third column [s1, -c1, 0] needs it) and link 3 has length l3 (printed l2).
  DhTable<3> dh_table() const;

  // (3.22): R = [c1 c23, -c1 s23, s1; s1 c23, -s1 s23, -c1; s23, c23, 0],
  // p = [r c1, r s1, l1 + h] with r = l2 c2 + l3 c23, h = l2 s2 + l3 s23 (l1 = 0 in Table 3.3).
  Pose forward_kinematics(const JointVector& q) const;

  // (3.23), corrected: the seed prints the second column of J_o as zero; joints 2 and 3 share
  // the axis z1 = [s1, -c1, 0], so both columns are [s1, -c1, 0].
  Jacobian geometric_jacobian(const JointVector& q) const;
  Jacobian geometric_jacobian_derivative(const JointVector& q, const JointVector& qd) const;

  JointMatrix inertia(const JointVector& q) const;

  // Coriolis/centrifugal matrix from the Christoffel symbols of inertia(): dM/dt - 2C is
  // skew-symmetric. This is the one the plant and the controllers use.
  JointMatrix coriolis(const JointVector& q, const JointVector& qd) const;

  // C exactly as printed in §3.3.3, kept for comparison. It differs in a1, printed with
  // theta4 cos(2 q2 + q3); the Christoffel symbols give theta4 sin(2 q2 + q3), and with the
  // printed term dM/dt - 2C is not skew-symmetric (shown by a unit test).
  JointMatrix coriolis_as_printed(const JointVector& q, const JointVector& qd) const;

  JointVector gravity(const JointVector& q) const;

  // inertia(q), coriolis(q, qd) qd and gravity(q) with shared trigonometry (4 sin/cos pairs
  // instead of 14 calls): the form the plant and the controllers evaluate. It is
  // {t.inertia, coriolis_qd(t, qd), t.gravity} with t from position_terms(q, t)
  // (SplitDynamics).
  DynamicsTerms<3> dynamics(const JointVector& q, const JointVector& qd) const;

  // What dynamics() needs of q alone: M(q), G(q) and a1, a2, a3 of C(q, .).
  struct PositionTerms {
    JointMatrix inertia;
    JointVector gravity;
    double a1 = 0.0;
    double a2 = 0.0;
    double a3 = 0.0;
  };
  void position_terms(const JointVector& q, PositionTerms& t) const;
  static JointVector coriolis_qd(const PositionTerms& t, const JointVector& qd);

  // U(q) = g (theta5 s2 + theta6 s23), whose gradient is gravity().
  double potential_energy(const JointVector& q) const;

  // Table 3.4, in the model's (conventional) joint angles.
  static JointLimits<3> limits();

 private:
  // The position half, written where the caller wants it (dynamics() fills its result).
  void position_part(const JointVector& q, JointMatrix& inertia, JointVector& gravity, double& a1,
                     double& a2, double& a3) const;

  OmniParameters p_{};
};

// (3.24): conventional angles from the angles the Omni driver reports,
// q^c = [-1 0 0; 0 1 0; 0 -1 1] q^o - [0 0 pi/2]^T, and its inverse.
Vec3 omni_model_from_measured(const Vec3& q_measured);
Vec3 omni_measured_from_model(const Vec3& q_model);

}  // namespace antsm::model
