// arm-controller-consensus.elf: the arm controller as a consensus follower (chapters 4-5), the
// adaptive NTSM of (5.15)-(5.17) on a Phantom Omni (FK, analytic Jacobian, M, C, G every
// period) in the consensus role (firmware/node/roles/consensus_role.hpp). Its one neighbour
// is the leader (agent 0, b = 1), whose state packets the image makes: a fixed point 3 cm
// from the start pose. Passes if the tracking error, 30 mm at the start, ends below 1 mm.
#include "arm_image.hpp"
#include "firmware/control/adaptive_ntsm.hpp"
#include "firmware/node/roles/consensus_role.hpp"

namespace {

using namespace antsm;

using Law = control::AdaptiveNtsm<model::PhantomOmni, 3>;
using Role = node::ConsensusRole<model::PhantomOmni, Law>;

control::AdaptiveNtsmConfig law_config() {
  control::AdaptiveNtsmConfig c;  // alpha = 7/5, beta = 1, the §4.2.4 Omni gains
  c.kappa.kappa0 = 10.0;
  c.switching.kind = control::SwitchingKind::kSaturation;
  c.switching.delta = 0.08;
  c.nominal_delay = image::kPeriod;
  return c;
}

node::ConsensusRoleConfig<3> role_config() {
  node::ConsensusRoleConfig<3> c;
  c.links[0] = node::ConsensusLink{0, 1.0, true};
  c.link_count = 1;
  c.period_s = 1e-3;
  return c;
}

struct ConsensusTest {
  static constexpr const char* kName = "consensus follower, adaptive NTSM (5.15)-(5.17)";
  Role role_{model::PhantomOmni(), role_config(), std::in_place, model::PhantomOmni(),
             law_config()};
  image::Arrival<Role::Inbox> arrival_{role_.inbox(0)};
  protocol::AgentOutbox leader_{0};
  protocol::AgentOutbox self_{1};
  protocol::StateMessage target_{};
  double initial_error_ = 0.0;

  static Vec3 q0() { return {0.1, 0.8, -1.2}; }
  Role& role() { return role_; }
  void peers(TimeNs now, const image::Plant& plant) {
    if (target_.state.pose.head<3>().isZero()) {
      target_.state.pose.head<3>() = plant.arm.forward_kinematics(q0()).p + Vec3(0.03, 0.0, 0.0);
    }
    arrival_.encode(leader_, now, target_);
  }
  void receive() { arrival_.deliver(); }
  bool publish(TimeNs now) { return image::publish(self_, now, role_.message()); }
  static Vec3 force(const image::Plant& /*plant*/) { return Vec3::Zero(); }
  void started(const image::Plant& plant) {
    initial_error_ = (plant.position() - target_.state.pose.head<3>()).norm();
  }
  bool passed(const image::Plant& plant) const {
    const double e = (plant.position() - target_.state.pose.head<3>()).norm();
    board::write("  tracking error ");
    board::write_fixed(initial_error_ * 1e3, 2);
    board::write(" mm -> ");
    board::write_fixed(e * 1e3, 2);
    board::write(" mm\n");
    return image::check(e < 1e-3, "tracking error below 1 mm at the end");
  }
};

image::ArmImage<ConsensusTest> arm_image;  // NOLINT: static storage, not the stack

}  // namespace

int main() {
  return arm_image.run();
}
