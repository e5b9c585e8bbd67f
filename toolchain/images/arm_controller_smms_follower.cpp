// arm-controller-smms-follower.elf: the arm controller as a cooperating follower slave of
// chapter 7, (7.32)-(7.36) on the leader's motion mapped by (7.22)-(7.23) and the forwarded
// target, in the SMMS follower role (firmware/node/roles/smms_follower_role.hpp). The
// leader's packets (agent 2), 10 ms old, hold the leader at its grasp and the follower's grasp
// target with its share of a 0.05 kg object, which the follower carries. Passes if it ends
// within 2 mm of its grasp from a start 0.1 rad away.
#include "firmware/node/roles/smms_follower_role.hpp"
#include "smms_image.hpp"

namespace {

using namespace antsm;
namespace cs = control::smms;

using Role = node::SmmsFollowerRole<model::PhantomOmni>;
constexpr TimeNs kDelay = 10'000'000;

cs::CooperativeNtsmConfig law_config() {
  auto c = image::smms_gains<cs::CooperativeNtsmConfig>();
  c.neighbour_delay = kDelay;
  c.target_delay = 60'000'000;  // T1 + T2
  return c;
}

Role follower(const cs::Cooperation& c) {
  return Role(c, 2, std::in_place, model::PhantomOmni(), law_config());
}

struct SmmsFollowerTest {
  static constexpr const char* kName = "SMMS follower, (7.32)-(7.36)";
  cs::Cooperation cooperation_ = image::cooperation();
  Role role_ = follower(cooperation_);
  image::Arrival<Role::Inbox> arrival_{role_.inbox(), 3};
  protocol::AgentOutbox leader_{2};

  static Vec3 q0() { return image::placement() + Vec3(0.1, 0.0, 0.0); }
  Role& role() { return role_; }
  void peers(TimeNs now, const image::Plant& /*plant*/) {
    cs::TaskMotion local;  // each slave at its grasp: the placement pose in its base
    local.pose = model::PhantomOmni().forward_kinematics(image::placement()).stacked();
    protocol::SmmsForwardMessage m;
    m.leader = cooperation_.bases[0].to_world(local);
    m.target = cooperation_.bases[1].to_world(local);
    m.wrench = image::weight_share(cooperation_, 1);
    m.target_valid = true;
    arrival_.encode(leader_, now - kDelay, m, now);
  }
  void receive() { arrival_.deliver(); }
  static bool publish(TimeNs /*now*/) { return true; }  // the follower sends nothing
  Vec3 force(const image::Plant& /*plant*/) const {
    return -image::weight_share(cooperation_, 1).head<3>();
  }
  static void started(const image::Plant& /*plant*/) {}
  bool passed(const image::Plant& plant) const {
    const double e = image::grasp_error(plant);
    board::write("  follower - its grasp ");
    board::write_fixed(e * 1e3, 3);
    board::write(" mm\n");
    bool ok = image::check(e < 2e-3, "the follower ends within 2 mm of its grasp");
    return image::check(role_.has_target(), "it holds the leader's target") && ok;
  }
};

image::ArmImage<SmmsFollowerTest> arm_image;  // NOLINT: static storage, not the stack

}  // namespace

int main() {
  return arm_image.run();
}
