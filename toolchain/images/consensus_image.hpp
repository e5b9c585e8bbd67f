// What the two consensus-follower images share (arm_controller_consensus.cpp,
// arm_controller_consensus_ukf.cpp): the adaptive NTSM of (5.15)-(5.17) on a Phantom Omni
// (FK, analytic Jacobian, M, C, G every period) in the consensus role
// (firmware/node/roles/consensus_role.hpp). Its one neighbour is the leader (agent 0,
// b = 1), whose state packets the image makes: a fixed point 3 cm from the start pose. The
// test passes if the tracking error, 30 mm at the start, ends below 1 mm. With
// kEstimator, the role runs the CD-UKF joint-state estimator of §4.3.1 in the loop: the
// law sees the estimated angles and velocities instead of the boards' samples.
#pragma once

#include "arm_image.hpp"
#include "firmware/control/adaptive_ntsm.hpp"
#include "firmware/node/roles/consensus_role.hpp"

namespace antsm::image {

using ConsensusLaw = control::AdaptiveNtsm<model::PhantomOmni, 3>;
using ConsensusRole = node::ConsensusRole<model::PhantomOmni, ConsensusLaw>;

inline control::AdaptiveNtsmConfig consensus_law_config() {
  control::AdaptiveNtsmConfig c;  // alpha = 7/5, beta = 1, the §4.2.4 Omni gains
  c.kappa.kappa0 = 10.0;
  c.switching.kind = control::SwitchingKind::kSaturation;
  c.switching.delta = 0.08;
  c.nominal_delay = kPeriod;
  return c;
}

// The estimator of the §4.3.5 set-up, sized for this image's boards: 4096-count encoders
// (a quantisation step of 1.5e-3 rad, variance step^2 / 12 = 2e-7 rad^2) and the plant's
// viscous friction, which the nominal model lacks, as velocity process noise.
inline estimation::JointEstimatorConfig<3> consensus_estimator_config() {
  estimation::JointEstimatorConfig<3> c;
  c.period_s = 1e-3;
  c.measurement_variance = Vec3::Constant(2e-7);
  c.process_intensity << 1e-8, 1e-8, 1e-8, 1e-2, 1e-2, 1e-2;
  c.initial_variance << 1e-6, 1e-6, 1e-6, 1e-4, 1e-4, 1e-4;
  return c;
}

template <bool kEstimator>
node::ConsensusRoleConfig<3> consensus_role_config() {
  node::ConsensusRoleConfig<3> c;
  c.links[0] = node::ConsensusLink{0, 1.0, true};
  c.link_count = 1;
  c.period_s = 1e-3;
  if constexpr (kEstimator) {
    c.estimator = consensus_estimator_config();
    c.estimate_in_loop = true;
  }
  return c;
}

template <bool kEstimator>
struct ConsensusTest {
  static constexpr const char* kName =
      kEstimator ? "consensus follower, adaptive NTSM (5.15)-(5.17), CD-UKF in the loop"
                 : "consensus follower, adaptive NTSM (5.15)-(5.17)";
  ConsensusRole role_{model::PhantomOmni(), consensus_role_config<kEstimator>(), std::in_place,
                      model::PhantomOmni(), consensus_law_config()};
  Arrival<ConsensusRole::Inbox> arrival_{role_.inbox(0), 1};
  protocol::AgentOutbox leader_{0};
  protocol::AgentOutbox self_{1};
  protocol::StateMessage target_{};
  double initial_error_ = 0.0;

  static Vec3 q0() { return {0.1, 0.8, -1.2}; }
  ConsensusRole& role() { return role_; }
  void peers(TimeNs now, const Plant& plant) {
    if (target_.state.pose.head<3>().isZero()) {
      target_.state.pose.head<3>() = plant.arm.forward_kinematics(q0()).p + Vec3(0.03, 0.0, 0.0);
    }
    arrival_.encode(leader_, now, target_, now);
  }
  void receive() { arrival_.deliver(); }
  bool publish(TimeNs now) { return image::publish(self_, now, role_.message(), 2); }
  static Vec3 force(const Plant& /*plant*/) { return Vec3::Zero(); }
  void started(const Plant& plant) {
    initial_error_ = (plant.position() - target_.state.pose.head<3>()).norm();
  }
  bool passed(const Plant& plant) const {
    const double e = (plant.position() - target_.state.pose.head<3>()).norm();
    board::write("  tracking error ");
    board::write_fixed(initial_error_ * 1e3, 2);
    board::write(" mm -> ");
    board::write_fixed(e * 1e3, 2);
    board::write(" mm\n");
    bool ok = check(e < 1e-3, "tracking error below 1 mm at the end");
    if constexpr (kEstimator) {
      const auto* est = role_.estimator();
      ok = check(est != nullptr && est->rejected() == 0 &&
                     est->filter().counters().covariance_resets == 0,
                 "the estimator ran every period without a covariance reset") &&
           ok;
    }
    return ok;
  }
};

}  // namespace antsm::image
