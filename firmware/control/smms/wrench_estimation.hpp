// Environmental wrench estimation on the leader and prediction on the master (§7.2.1), the
// chapter-6 per-axis estimator (teleop/force_estimator.hpp) and predictor
// (teleop/force_predictor.hpp) at K = 6 wrench components:
//   (7.4)  Phi_0,e{k} = [x_0_dot(k), X_0(k), 1]^T,  x_0_dot = [p_0_dot; w_0],  X_0 = [p_0; eta_0
//          eps_0]
//   (7.5)-(7.6)  Theta_hat_dot{k} = -H{k} Phi{k} (Phi{k}^T Theta_hat{k} - h_0(k)),
//                d/dt H{k}^-1 = Phi{k} Phi{k}^T,  H{k}(0) = h0 I_3
//   (7.7)  h_hat_0{k} = Theta_hat{k}(t - T_0m)^T Phi_m{k},  Phi_m{k} = [x_m_dot(k), X_m(k), 1]^T
// Seed typos corrected: (7.4) prints five ones in the last row of a 6-column matrix (six);
// (7.5) drops the dot of Theta_hat and (7.6) shares one H_0 over the six axes, as (6.5)-(6.6)
// do (one H{k} per axis, force_estimator.hpp); (7.7) writes X_xi,m(k) in Phi_m{k} where the
// text defines X_m = [p_m; x_xi,m]. (7.7) evaluates the leader's environment at the master's
// state, i.e. it assumes the master and the leader task frames coincide (as (6.8) does); the
// caller may map the master motion to the leader's grasp first (grasp.hpp).
#pragma once

#include "firmware/control/smms/pose_error.hpp"
#include "firmware/control/smms/task_motion.hpp"
#include "firmware/control/teleop/force_estimator.hpp"
#include "firmware/control/teleop/force_predictor.hpp"

namespace antsm::control::smms {

using WrenchEstimator = teleop::ForceEstimator<6>;  // (7.5)-(7.6)
using WrenchEstimate = teleop::ForceEstimate<6>;
using WrenchPacket = teleop::EnvironmentPacket<6>;  // Theta_hat with the leader's X_0, x_0_dot
using WrenchPredictor = teleop::ForcePredictor<6>;  // (7.7)
using WrenchPrediction = teleop::ForcePrediction<6>;
using WrenchParameters = teleop::AxisParameters<6>;  // row k = Theta{k}^T = [b_k, k_k, c_k]

// The states of the regressor (7.4) for a motion: X = [p; eta eps] and x_dot = [p_dot; w].
struct WrenchRegressorState {
  Vec6 coordinates = Vec6::Zero();  // X
  Vec6 rate = Vec6::Zero();         // x_dot
};

inline WrenchRegressorState wrench_regressor_state(const TaskMotion& x) {
  return WrenchRegressorState{pose_coordinates(x.pose), x.twist};
}

// (7.5)-(7.6): one estimator sample from the leader's motion and its measured wrench h_0.
inline WrenchEstimate estimate_wrench(WrenchEstimator& estimator, TimeNs now,
                                      const TaskMotion& leader, const Vec6& h_0) {
  const WrenchRegressorState s = wrench_regressor_state(leader);
  return estimator.step(now, s.coordinates, s.rate, h_0);
}

// The packet the leader sends after an estimator step (time stamp `now`).
inline WrenchPacket wrench_packet(const WrenchEstimator& estimator, TimeNs now,
                                  const TaskMotion& leader) {
  const WrenchRegressorState s = wrench_regressor_state(leader);
  WrenchPacket p;
  p.theta = estimator.theta();
  p.position = s.coordinates;
  p.velocity = s.rate;
  p.sent = now;
  p.valid = true;
  return p;
}

// (7.7) at the master's motion.
inline WrenchPrediction predict_wrench(const WrenchPredictor& predictor, TimeNs now,
                                       const TaskMotion& master) {
  const WrenchRegressorState s = wrench_regressor_state(master);
  return predictor.step(now, s.coordinates, s.rate);
}

}  // namespace antsm::control::smms
