// arm-controller-smms-leader.elf: the arm controller as the leader slave of chapter 7, the
// allocation of Lemma 7.1 with (7.27)-(7.31) and the wrench estimator (7.4)-(7.6), in the
// SMMS leader role (firmware/node/roles/smms_leader_role.hpp). The master's packets (agent 1)
// hold its placement pose, 50 ms old (T1 = 50 ms): the object's desired pose, whose grasp the
// leader reaches from a start 0.1 rad away; it carries its share of a 0.05 kg object and its
// wrist sensor measures that share. Passes if it ends within 2 mm of its grasp and sends the
// follower's target and the estimator's parameters.
#include "firmware/node/roles/smms_leader_role.hpp"
#include "smms_image.hpp"

namespace {

using namespace antsm;
namespace cs = control::smms;

using Role = node::SmmsLeaderRole<model::PhantomOmni>;
constexpr TimeNs kDelay = 50'000'000;

cs::LeaderNtsmConfig law_config() {
  auto c = image::smms_gains<cs::LeaderNtsmConfig>();
  c.nominal_delay = kDelay;
  return c;
}

Role leader(const cs::Cooperation& c) {
  return Role(model::PhantomOmni(), c,
              *cs::WrenchAllocation<cs::kCooperatingSlaves>::create(c.allocation),
              *cs::WrenchEstimator::create(control::teleop::ForceEstimatorConfig{10.0}), 1,
              std::in_place, model::PhantomOmni(), law_config());
}

struct SmmsLeaderTest {
  static constexpr const char* kName = "SMMS leader, Lemma 7.1 and (7.27)-(7.31)";
  cs::Cooperation cooperation_ = image::cooperation();
  Role role_ = leader(cooperation_);
  image::Arrival<Role::Inbox> arrival_{role_.inbox(), 2};
  protocol::AgentOutbox master_{1};
  protocol::AgentOutbox self_{2};

  static Vec3 q0() { return image::placement() + Vec3(0.1, 0.0, 0.0); }
  Role& role() { return role_; }
  void peers(TimeNs now, const image::Plant& /*plant*/) {
    protocol::SmmsMotionMessage m;  // the master at rest at the placement pose
    m.motion.pose = model::PhantomOmni().forward_kinematics(image::placement()).stacked();
    arrival_.encode(master_, now - kDelay, m, now);
  }
  void receive() {
    arrival_.deliver();
    role_.set_measured_wrench(image::weight_share(cooperation_, 0));
  }
  bool publish(TimeNs now) {
    return image::publish(self_, now, role_.forward(), 3) &&
           image::publish(self_, now, role_.wrench_message(), 1);
  }
  Vec3 force(const image::Plant& /*plant*/) const {
    return -image::weight_share(cooperation_, 0).head<3>();  // the object pulls the arm down
  }
  static void started(const image::Plant& /*plant*/) {}
  bool passed(const image::Plant& plant) const {
    const double e = image::grasp_error(plant);
    board::write("  leader - its grasp ");
    board::write_fixed(e * 1e3, 3);
    board::write(" mm\n");
    bool ok = image::check(e < 2e-3, "the leader ends within 2 mm of its grasp");
    ok = image::check(role_.forward().target_valid, "it forwards the follower's target") && ok;
    return image::check(role_.wrench_message().wrench.valid,
                        "it sends the estimator's parameters (7.4)-(7.6)") &&
           ok;
  }
};

image::ArmImage<SmmsLeaderTest> arm_image;  // NOLINT: static storage, not the stack

}  // namespace

int main() {
  return arm_image.run();
}
