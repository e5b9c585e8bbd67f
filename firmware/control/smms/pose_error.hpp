// Full-pose tracking errors of chapter 7, between a frame x = [p; xi] and a target x_d:
//   (7.8)-(7.9)  e^l = p - p_d,   e^xi = xi (x) xi_d*,   e^a = e^xi(1) [e^xi(2) e^xi(3) e^xi(4)]^T
//                e^a = (eta eta_d + eps^T eps_d)(-eta eps_d + eta_d eps - S(eps) eps_d)
//   (7.10)       e = [e^l; e^a],   e_dot = [p_dot - p_d_dot; w - w_d]
// (7.27) and (7.32) use the same form for the leader and the followers. e^a = e_eta e_eps =
// 1/2 sin(theta) n for a rotation error theta about n: it is the same for xi and -xi (Lemma
// 3.2), zero at alignment, and (like any such map) also at theta = pi. Its rate is not the
// printed e_dot^a = w - w_d but about (w - w_d)/2 near alignment: the surfaces (7.11), (7.29),
// (7.34) still vanish only at e = 0, with the angular time constant scaled; kept as printed.
// Seed typo corrected: (7.32) prints (eta_i eta_i^j + eps_i^T eps_j); by (7.9) with xi_d =
// xi_i^j it is eps_i^T eps_i^j (the transformed neighbour, not the raw eps_j).
#pragma once

#include "firmware/math/quaternion.hpp"
#include "firmware/math/types.hpp"

namespace antsm::control::smms {

// (7.9): e^a of xi against xi_d.
inline Vec3 orientation_error(const Quatd& xi, const Quatd& xi_d) {
  const Quatd e = math::quaternion_error<double>(xi, xi_d);
  return e(0) * e.tail<3>();
}

// (7.8)-(7.10): [p - p_d; e^a] of two poses in R^7.
inline Vec6 pose_error(const Vec7& x, const Vec7& x_d) {
  Vec6 e;
  e << x.head<3>() - x_d.head<3>(), orientation_error(Quatd(x.tail<4>()), Quatd(x_d.tail<4>()));
  return e;
}

// (7.4): X = [p; eta eps] in R^6, the pose coordinates of the wrench regressor (and of the
// regressor Phi of (3.29) in the full-pose laws).
inline Vec6 pose_coordinates(const Vec7& x) {
  Vec6 c;
  c << x.head<3>(), x(3) * x.tail<3>();
  return c;
}

}  // namespace antsm::control::smms
