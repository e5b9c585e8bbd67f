#include "firmware/model/phantom_omni.hpp"

#include <cmath>
#include <numbers>

namespace antsm::model {

DhTable<3> PhantomOmni::dh_table() const {
  return DhTable<3>{DhLink{0.0, std::numbers::pi / 2.0, p_.l1, 0.0}, DhLink{p_.l2, 0.0, 0.0, 0.0},
                    DhLink{p_.l3, 0.0, 0.0, 0.0}};
}

Pose PhantomOmni::forward_kinematics(const JointVector& q) const {
  const double c1 = std::cos(q(0));
  const double s1 = std::sin(q(0));
  const double c2 = std::cos(q(1));
  const double s2 = std::sin(q(1));
  const double c23 = std::cos(q(1) + q(2));
  const double s23 = std::sin(q(1) + q(2));
  const double r = p_.l2 * c2 + p_.l3 * c23;
  const double h = p_.l2 * s2 + p_.l3 * s23;
  Mat3 rot;
  rot << c1 * c23, -c1 * s23, s1,  //
      s1 * c23, -s1 * s23, -c1,    //
      s23, c23, 0.0;
  return {Vec3(r * c1, r * s1, p_.l1 + h), math::quat_from_rotation<double>(rot)};
}

PhantomOmni::Jacobian PhantomOmni::geometric_jacobian(const JointVector& q) const {
  const double c1 = std::cos(q(0));
  const double s1 = std::sin(q(0));
  const double c2 = std::cos(q(1));
  const double s2 = std::sin(q(1));
  const double c23 = std::cos(q(1) + q(2));
  const double s23 = std::sin(q(1) + q(2));
  const double r = p_.l2 * c2 + p_.l3 * c23;
  const double h = p_.l2 * s2 + p_.l3 * s23;
  Jacobian j;
  j << -r * s1, -h * c1, -p_.l3 * c1 * s23,  //
      r * c1, -h * s1, -p_.l3 * s1 * s23,    //
      0.0, r, p_.l3 * c23,                   //
      0.0, s1, s1,                           //
      0.0, -c1, -c1,                         //
      1.0, 0.0, 0.0;
  return j;
}

PhantomOmni::Jacobian PhantomOmni::geometric_jacobian_derivative(const JointVector& q,
                                                                 const JointVector& qd) const {
  const double c1 = std::cos(q(0));
  const double s1 = std::sin(q(0));
  const double c2 = std::cos(q(1));
  const double s2 = std::sin(q(1));
  const double c23 = std::cos(q(1) + q(2));
  const double s23 = std::sin(q(1) + q(2));
  const double qd23 = qd(1) + qd(2);
  const double r = p_.l2 * c2 + p_.l3 * c23;
  const double h = p_.l2 * s2 + p_.l3 * s23;
  const double rd = -p_.l2 * s2 * qd(1) - p_.l3 * s23 * qd23;
  const double hd = p_.l2 * c2 * qd(1) + p_.l3 * c23 * qd23;
  const double l3 = p_.l3;
  Jacobian d;
  d << -rd * s1 - r * c1 * qd(0), -hd * c1 + h * s1 * qd(0),
      l3 * (s1 * s23 * qd(0) - c1 * c23 * qd23),  //
      rd * c1 - r * s1 * qd(0), -hd * s1 - h * c1 * qd(0),
      -l3 * (c1 * s23 * qd(0) + s1 * c23 * qd23),  //
      0.0, rd, -l3 * s23 * qd23,                   //
      0.0, c1 * qd(0), c1 * qd(0),                 //
      0.0, s1 * qd(0), s1 * qd(0),                 //
      0.0, 0.0, 0.0;
  return d;
}

PhantomOmni::JointMatrix PhantomOmni::inertia(const JointVector& q) const {
  const double c2 = std::cos(q(1));
  const double c3 = std::cos(q(2));
  const double c23 = std::cos(q(1) + q(2));
  const double h11 =
      p_.theta1 + p_.theta2 * c2 * c2 + p_.theta3 * c23 * c23 + 2.0 * p_.theta4 * c2 * c23;
  const double h22 = p_.theta2 + p_.theta3 + 2.0 * p_.theta4 * c3;
  const double h23 = p_.theta3 + p_.theta4 * c3;
  const double h33 = p_.theta3;
  JointMatrix m;
  m << h11, 0.0, 0.0,  //
      0.0, h22, h23,   //
      0.0, h23, h33;
  return m;
}

namespace {

// The printed C of §3.3.3 with a1 passed in, shared by both forms.
Mat3 omni_coriolis(double a1, double a2, double a3, const Vec3& qd) {
  Mat3 c;
  c << -(a1 * qd(1) + a2 * qd(2)), -a1 * qd(0), -a2 * qd(0),  //
      a1 * qd(0), -a3 * qd(2), -a3 * (qd(1) + qd(2)),         //
      a2 * qd(0), a3 * qd(1), 0.0;
  return c;
}

}  // namespace

PhantomOmni::JointMatrix PhantomOmni::coriolis(const JointVector& q, const JointVector& qd) const {
  const double c2 = std::cos(q(1));
  const double s2 = std::sin(q(1));
  const double c23 = std::cos(q(1) + q(2));
  const double s23 = std::sin(q(1) + q(2));
  // a1 = -1/2 dh11/dq2, a2 = -1/2 dh11/dq3, a3 = -1/2 dh22/dq3.
  const double a1 =
      p_.theta2 * c2 * s2 + p_.theta3 * c23 * s23 + p_.theta4 * std::sin(2.0 * q(1) + q(2));
  const double a2 = p_.theta3 * c23 * s23 + p_.theta4 * c2 * s23;
  const double a3 = p_.theta4 * std::sin(q(2));
  return omni_coriolis(a1, a2, a3, qd);
}

PhantomOmni::JointMatrix PhantomOmni::coriolis_as_printed(const JointVector& q,
                                                          const JointVector& qd) const {
  const double c2 = std::cos(q(1));
  const double s2 = std::sin(q(1));
  const double c23 = std::cos(q(1) + q(2));
  const double s23 = std::sin(q(1) + q(2));
  const double a1 =
      p_.theta2 * c2 * s2 + p_.theta3 * c23 * s23 + p_.theta4 * std::cos(2.0 * q(1) + q(2));
  const double a2 = p_.theta3 * c23 * s23 + p_.theta4 * c2 * s23;
  const double a3 = p_.theta4 * std::sin(q(2));
  return omni_coriolis(a1, a2, a3, qd);
}

PhantomOmni::JointVector PhantomOmni::gravity(const JointVector& q) const {
  const double c2 = std::cos(q(1));
  const double c23 = std::cos(q(1) + q(2));
  return {0.0, p_.theta5 * p_.g * c2 + p_.theta6 * p_.g * c23, p_.theta6 * p_.g * c23};
}

void PhantomOmni::position_part(const JointVector& q, JointMatrix& inertia, JointVector& gravity,
                                double& a1, double& a2, double& a3) const {
  const double s2 = std::sin(q(1));
  const double c2 = std::cos(q(1));
  const double s3 = std::sin(q(2));
  const double c3 = std::cos(q(2));
  const double s23 = s2 * c3 + c2 * s3;
  const double c23 = c2 * c3 - s2 * s3;
  const double s2_23 = s2 * c23 + c2 * s23;  // sin(2 q2 + q3)
  const double h11 =
      p_.theta1 + p_.theta2 * c2 * c2 + p_.theta3 * c23 * c23 + 2.0 * p_.theta4 * c2 * c23;
  const double h22 = p_.theta2 + p_.theta3 + 2.0 * p_.theta4 * c3;
  const double h23 = p_.theta3 + p_.theta4 * c3;
  inertia << h11, 0.0, 0.0, 0.0, h22, h23, 0.0, h23, p_.theta3;
  a1 = p_.theta2 * c2 * s2 + p_.theta3 * c23 * s23 + p_.theta4 * s2_23;
  a2 = p_.theta3 * c23 * s23 + p_.theta4 * c2 * s23;
  a3 = p_.theta4 * s3;
  gravity << 0.0, p_.theta5 * p_.g * c2 + p_.theta6 * p_.g * c23, p_.theta6 * p_.g * c23;
}

void PhantomOmni::position_terms(const JointVector& q, PositionTerms& t) const {
  position_part(q, t.inertia, t.gravity, t.a1, t.a2, t.a3);
}

PhantomOmni::JointVector PhantomOmni::coriolis_qd(const PositionTerms& t, const JointVector& qd) {
  return omni_coriolis(t.a1, t.a2, t.a3, qd) * qd;
}

DynamicsTerms<3> PhantomOmni::dynamics(const JointVector& q, const JointVector& qd) const {
  DynamicsTerms<3> d;
  double a1 = 0.0;
  double a2 = 0.0;
  double a3 = 0.0;
  position_part(q, d.inertia, d.gravity, a1, a2, a3);
  d.coriolis_qd = omni_coriolis(a1, a2, a3, qd) * qd;
  return d;
}

double PhantomOmni::potential_energy(const JointVector& q) const {
  return p_.g * (p_.theta5 * std::sin(q(1)) + p_.theta6 * std::sin(q(1) + q(2)));
}

JointLimits<3> PhantomOmni::limits() {
  JointLimits<3> l;
  l.position_min = Vec3(-std::numbers::pi / 3.0, 0.0, -2.45);
  l.position_max = Vec3(std::numbers::pi / 3.0, 1.79, -0.25);
  l.torque_max = Vec3(0.30, 0.29, 0.20);
  l.static_friction = Vec3(0.0, 0.065, 0.028);
  return l;
}

Vec3 omni_model_from_measured(const Vec3& q_measured) {
  return {-q_measured(0), q_measured(1), -q_measured(1) + q_measured(2) - std::numbers::pi / 2.0};
}

Vec3 omni_measured_from_model(const Vec3& q_model) {
  return {-q_model(0), q_model(1), q_model(1) + q_model(2) + std::numbers::pi / 2.0};
}

}  // namespace antsm::model
