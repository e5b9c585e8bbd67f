// Unit-quaternion operations exactly as the thesis uses them (§3.2.4), on 4-vectors
// xi = [eta, eps^T]^T. Angular velocities are expressed in the base frame, which is the
// convention of (3.19).
#pragma once

#include "firmware/math/skew.hpp"
#include "firmware/math/types.hpp"

#include <cmath>

namespace antsm::math {

template <typename S>
S eta(const Quat<S>& q) {
  return q(0);
}

template <typename S>
Vec<S, 3> eps(const Quat<S>& q) {
  return q.template tail<3>();
}

template <typename S>
Quat<S> make_quat(S eta_part, const Vec<S, 3>& eps_part) {
  Quat<S> q;
  q << eta_part, eps_part;
  return q;
}

// Identity quaternion xi^I = [1 0^T]^T (Property 3.2).
template <typename S>
Quat<S> identity_quat() {
  return Quat<S>(S(1), S(0), S(0), S(0));
}

// Quaternion product (§3.2.4):
//   xi1 (x) xi2 = [eta1 eta2 - eps1^T eps2 ; eta1 eps2 + eta2 eps1 + S(eps1) eps2].
template <typename S>
Quat<S> quat_product(const Quat<S>& a, const Quat<S>& b) {
  const Vec<S, 3> ea = eps(a);
  const Vec<S, 3> eb = eps(b);
  return make_quat<S>(eta(a) * eta(b) - ea.dot(eb), eta(a) * eb + eta(b) * ea + ea.cross(eb));
}

// Conjugate xi* = [eta, -eps^T]^T.
template <typename S>
Quat<S> conjugate(const Quat<S>& q) {
  return make_quat<S>(eta(q), -eps(q));
}

// Quaternion error (3.17): e_xi = xi1 (x) xi2*
//   = [eta1 eta2 + eps1^T eps2 ; -eta1 eps2 + eta2 eps1 - S(eps1) eps2].
template <typename S>
Quat<S> quaternion_error(const Quat<S>& xi1, const Quat<S>& xi2) {
  const Vec<S, 3> e1 = eps(xi1);
  const Vec<S, 3> e2 = eps(xi2);
  return make_quat<S>(eta(xi1) * eta(xi2) + e1.dot(e2),
                      -eta(xi1) * e2 + eta(xi2) * e1 - e1.cross(e2));
}

// H(xi) of (3.14), 3x4, with w = 2 H(xi) xi_dot and xi_dot = 1/2 H^T(xi) w.
// Seed typo: its first row reads [-xi(2) xi(1) xi(4) xi(3)]; the entry for xi(4) must be
// -xi(4) (H = [-eps, eta I + S(eps)], consistent with (3.19)). Tested against finite
// differences of a rotating quaternion.
template <typename S>
Mat<S, 3, 4> h_matrix(const Quat<S>& q) {
  Mat<S, 3, 4> h;
  h.col(0) = -eps(q);
  h.template rightCols<3>() = eta(q) * Mat<S, 3, 3>::Identity() + skew<S>(eps(q));
  return h;
}

// Angular velocity from the quaternion rate (3.19): w = 2 [-eps^T ; eta I - S(eps)]^T xi_dot.
template <typename S>
Vec<S, 3> angular_velocity(const Quat<S>& xi, const Quat<S>& xi_dot) {
  return S(2) * h_matrix<S>(xi) * xi_dot;
}

// Quaternion rate from the angular velocity, the inverse map of (3.19) for a unit xi:
// xi_dot = 1/2 [-eps^T ; eta I - S(eps)] w.
template <typename S>
Quat<S> quaternion_rate(const Quat<S>& xi, const Vec<S, 3>& w) {
  return S(0.5) * h_matrix<S>(xi).transpose() * w;
}

// Time derivative of the quaternion error (3.18), with e_w = w2 - w1:
//   e_eta_dot = 1/2 e_eps^T e_w
//   e_eps_dot = -1/2 (e_eta I - S(e_eps)) e_w - S(e_eps) w2.
// Seed typo: it prints "+ S(e_eps)" inside the bracket; differentiating e = xi1 (x) xi2*
// with base-frame rates (3.19) gives the minus sign. Tested against finite differences.
template <typename S>
Quat<S> quaternion_error_rate(const Quat<S>& e, const Vec<S, 3>& w1, const Vec<S, 3>& w2) {
  const Vec<S, 3> ew = w2 - w1;
  const Vec<S, 3> ee = eps(e);
  const Mat<S, 3, 3> se = skew<S>(ee);
  return make_quat<S>(S(0.5) * ee.dot(ew),
                      S(-0.5) * (eta(e) * Mat<S, 3, 3>::Identity() - se) * ew - se * w2);
}

// Rotation matrix of a unit quaternion (Property 3.5):
//   R = (eta^2 - eps^T eps) I + 2 eta S(eps) + 2 eps eps^T.
// Seed typo: it prints (eta^2 + eps^T eps) I + ... + 3 eps eps^T, which is not orthogonal.
// Tested against Eigen::Quaternion::toRotationMatrix().
template <typename S>
Mat<S, 3, 3> rotation_matrix(const Quat<S>& q) {
  const Vec<S, 3> e = eps(q);
  const S n = eta(q);
  return (n * n - e.dot(e)) * Mat<S, 3, 3>::Identity() + S(2) * n * skew<S>(e) +
         S(2) * e * e.transpose();
}

// Unit quaternion of a rotation matrix (Shepperd's method: pivot on the largest of the four
// squared components, so no branch divides by a small number). Returns eta >= 0.
template <typename S>
Quat<S> quat_from_rotation(const Mat<S, 3, 3>& r) {
  const S tr = r.trace();
  Quat<S> q;
  if (tr >= r(0, 0) && tr >= r(1, 1) && tr >= r(2, 2)) {
    const S s = std::sqrt(S(1) + tr) * S(2);
    q << S(0.25) * s, (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s;
  } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
    const S s = std::sqrt(S(1) + r(0, 0) - r(1, 1) - r(2, 2)) * S(2);
    q << (r(2, 1) - r(1, 2)) / s, S(0.25) * s, (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) >= r(2, 2)) {
    const S s = std::sqrt(S(1) + r(1, 1) - r(0, 0) - r(2, 2)) * S(2);
    q << (r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, S(0.25) * s, (r(1, 2) + r(2, 1)) / s;
  } else {
    const S s = std::sqrt(S(1) + r(2, 2) - r(0, 0) - r(1, 1)) * S(2);
    q << (r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, S(0.25) * s;
  }
  return q(0) < S(0) ? Quat<S>(-q) : q;
}

// Lemma 3.2: xi and -xi encode the same rotation, so two orientations are aligned when the
// error is +xi^I or -xi^I. canonical() picks the representative with eta >= 0.
template <typename S>
Quat<S> canonical(const Quat<S>& q) {
  return q(0) < S(0) ? Quat<S>(-q) : q;
}

// Lemma 3.2 as used in (4.10): e - diag(xi_u) sgn(e) with xi_u = [1 0 0 0]^T, i.e. the
// distance of the error from whichever of +xi^I / -xi^I it is nearer. It is zero exactly
// when the orientations are aligned, for either sign. (sgn(0) = 0, so e_eta = 0 is kept.)
template <typename S>
Quat<S> alignment_error(const Quat<S>& e) {
  Quat<S> r = e;
  if (e(0) > S(0)) {
    r(0) -= S(1);
  } else if (e(0) < S(0)) {
    r(0) += S(1);
  }
  return r;
}

// Normalises q; a zero or non-finite q yields the identity and false, so a corrupted
// orientation never propagates as NaN.
template <typename S>
bool normalize(Quat<S>& q) {
  const S n = q.norm();
  if (!(n > S(0)) || !std::isfinite(n)) {
    q = identity_quat<S>();
    return false;
  }
  q /= n;
  return true;
}

}  // namespace antsm::math
