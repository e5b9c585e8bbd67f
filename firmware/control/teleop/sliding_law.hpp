// What the chapter-6 task-space laws share (task space: the end-effector position, K = 3):
//   sliding surfaces (6.11), (6.17):   s = e_p + beta e_v^alpha
//   the NTSM term of (6.12), (6.18):   -e_v^(2-alpha) / (alpha beta)
//   the adaptive laws of Theorem 6.1 and (6.19):
//       Theta_hat_dot = alpha beta ||s^T diag(e_v^(alpha-1))||_1 M_bar^M+ Phi,
//     printed for the error Theta_tilde = Theta - Theta_hat, so the estimate grows (as in
//     adaptive_ntsm.hpp, an optional ceiling theta_max bounds it). Phi there is the regressor
//     (3.29), 1 + ||x||_1 + ||x_dot||_1^2: the thesis reuses the name Phi_m of (6.8) in (6.12),
//     but the proof (C.1)-(C.2) needs the scalar bound ||rho||_1 <= Theta Phi of (3.29);
//   the torque: u = C_bar x_dot + g_bar + M_bar a + f, tau = J^T u (f = -f_h on the master,
//     +f_e on the slave), evaluated as M J+ (a - J_dot q_dot) + C q_dot + G + J^T f
//     (task_space_law.hpp), then clipped to the device limits; a non-finite torque becomes zero.
// The terms are ntsm_terms.hpp's, the step around them the law core's (sliding_law_core.hpp)
// in the task space below.
#pragma once

#include "firmware/control/adaptive_estimate.hpp"
#include "firmware/control/ntsm_terms.hpp"
#include "firmware/control/sliding_law_core.hpp"
#include "firmware/control/task_space.hpp"

namespace antsm::control::teleop {

inline constexpr int kTaskDim = 3;

template <model::ArmModel A>
using TeleopSpace = TaskSpace<A, kTaskDim>;

}  // namespace antsm::control::teleop
