#include "firmware/model/two_link_planar.hpp"

#include <cmath>
#include <limits>

namespace antsm::model {

DhTable<2> TwoLinkPlanar::dh_table() const {
  return DhTable<2>{DhLink{p_.l1, 0.0, 0.0, 0.0}, DhLink{p_.l2, 0.0, 0.0, 0.0}};
}

Pose TwoLinkPlanar::forward_kinematics(const JointVector& q) const {
  const double q12 = q(0) + q(1);
  const Vec3 p(p_.l1 * std::cos(q(0)) + p_.l2 * std::cos(q12),
               p_.l1 * std::sin(q(0)) + p_.l2 * std::sin(q12), 0.0);
  // Rotation about z by q1 + q2: xi = [cos(q12/2), 0, 0, sin(q12/2)], canonical eta >= 0.
  const Quatd xi(std::cos(0.5 * q12), 0.0, 0.0, std::sin(0.5 * q12));
  return {p, math::canonical<double>(xi)};
}

TwoLinkPlanar::Jacobian TwoLinkPlanar::geometric_jacobian(const JointVector& q) const {
  const double q12 = q(0) + q(1);
  const double s1 = std::sin(q(0));
  const double c1 = std::cos(q(0));
  const double s12 = std::sin(q12);
  const double c12 = std::cos(q12);
  Jacobian j;
  j << -p_.l1 * s1 - p_.l2 * s12, -p_.l2 * s12,  //
      p_.l1 * c1 + p_.l2 * c12, p_.l2 * c12,     //
      0.0, 0.0,                                  //
      0.0, 0.0,                                  //
      0.0, 0.0,                                  //
      1.0, 1.0;
  return j;
}

TwoLinkPlanar::Jacobian TwoLinkPlanar::geometric_jacobian_derivative(const JointVector& q,
                                                                     const JointVector& qd) const {
  const double q12 = q(0) + q(1);
  const double qd12 = qd(0) + qd(1);
  const double s1 = std::sin(q(0));
  const double c1 = std::cos(q(0));
  const double s12 = std::sin(q12);
  const double c12 = std::cos(q12);
  Jacobian d = Jacobian::Zero();
  d(0, 0) = -p_.l1 * c1 * qd(0) - p_.l2 * c12 * qd12;
  d(0, 1) = -p_.l2 * c12 * qd12;
  d(1, 0) = -p_.l1 * s1 * qd(0) - p_.l2 * s12 * qd12;
  d(1, 1) = -p_.l2 * s12 * qd12;
  return d;
}

TwoLinkPlanar::JointMatrix TwoLinkPlanar::inertia(const JointVector& q) const {
  const double c2 = std::cos(q(1));
  const double m11 = p_.m1 * p_.lc1 * p_.lc1 +
                     p_.m2 * (p_.l1 * p_.l1 + p_.lc2 * p_.lc2 + 2.0 * p_.l1 * p_.lc2 * c2) + p_.i1 +
                     p_.i2;
  const double m12 = p_.m2 * (p_.lc2 * p_.lc2 + p_.l1 * p_.lc2 * c2) + p_.i2;
  const double m22 = p_.m2 * p_.lc2 * p_.lc2 + p_.i2;
  JointMatrix m;
  m << m11, m12, m12, m22;
  return m;
}

TwoLinkPlanar::JointMatrix TwoLinkPlanar::coriolis(const JointVector& q,
                                                   const JointVector& qd) const {
  const double c = p_.m2 * p_.l1 * p_.lc2 * std::sin(q(1));
  JointMatrix m;
  m << -c * qd(1), -c * (qd(0) + qd(1)),  //
      c * qd(0), 0.0;
  return m;
}

TwoLinkPlanar::JointVector TwoLinkPlanar::gravity(const JointVector& q) const {
  const double c1 = std::cos(q(0));
  const double c12 = std::cos(q(0) + q(1));
  return {(p_.m1 * p_.lc1 + p_.m2 * p_.l1) * p_.g * c1 + p_.m2 * p_.lc2 * p_.g * c12,
          p_.m2 * p_.lc2 * p_.g * c12};
}

namespace {

// C(q, qd) qd from the coefficient c = m2 l1 lc2 sin q2 of coriolis().
Vec<double, 2> two_link_coriolis_qd(double c, const Vec<double, 2>& qd) {
  Mat<double, 2, 2> cm;
  cm << -c * qd(1), -c * (qd(0) + qd(1)),  //
      c * qd(0), 0.0;
  return cm * qd;
}

}  // namespace

// inertia(), gravity() and the coefficient of coriolis() in one: the same expressions, each
// sine and cosine evaluated once (sin q2 and cos q2 in one sincos).
void TwoLinkPlanar::position_part(const JointVector& q, JointMatrix& inertia, JointVector& gravity,
                                  double& c) const {
  const double c2 = std::cos(q(1));
  const double s2 = std::sin(q(1));
  const double c1 = std::cos(q(0));
  const double c12 = std::cos(q(0) + q(1));
  const double m11 = p_.m1 * p_.lc1 * p_.lc1 +
                     p_.m2 * (p_.l1 * p_.l1 + p_.lc2 * p_.lc2 + 2.0 * p_.l1 * p_.lc2 * c2) + p_.i1 +
                     p_.i2;
  const double m12 = p_.m2 * (p_.lc2 * p_.lc2 + p_.l1 * p_.lc2 * c2) + p_.i2;
  const double m22 = p_.m2 * p_.lc2 * p_.lc2 + p_.i2;
  inertia << m11, m12, m12, m22;
  c = p_.m2 * p_.l1 * p_.lc2 * s2;
  gravity << (p_.m1 * p_.lc1 + p_.m2 * p_.l1) * p_.g * c1 + p_.m2 * p_.lc2 * p_.g * c12,
      p_.m2 * p_.lc2 * p_.g * c12;
}

void TwoLinkPlanar::position_terms(const JointVector& q, PositionTerms& t) const {
  position_part(q, t.inertia, t.gravity, t.c);
}

TwoLinkPlanar::JointVector TwoLinkPlanar::coriolis_qd(const PositionTerms& t,
                                                      const JointVector& qd) {
  return two_link_coriolis_qd(t.c, qd);
}

DynamicsTerms<2> TwoLinkPlanar::dynamics(const JointVector& q, const JointVector& qd) const {
  DynamicsTerms<2> d;
  double c = 0.0;
  position_part(q, d.inertia, d.gravity, c);
  d.coriolis_qd = two_link_coriolis_qd(c, qd);
  return d;
}

double TwoLinkPlanar::potential_energy(const JointVector& q) const {
  return (p_.m1 * p_.lc1 + p_.m2 * p_.l1) * p_.g * std::sin(q(0)) +
         p_.m2 * p_.lc2 * p_.g * std::sin(q(0) + q(1));
}

JointLimits<2> TwoLinkPlanar::limits() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  JointLimits<2> l;
  l.position_min = Vec<double, 2>::Constant(-kInf);
  l.position_max = Vec<double, 2>::Constant(kInf);
  l.torque_max = Vec<double, 2>::Constant(kInf);
  l.static_friction = Vec<double, 2>::Zero();
  return l;
}

}  // namespace antsm::model
