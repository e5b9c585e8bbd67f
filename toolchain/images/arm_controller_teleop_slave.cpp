// arm-controller-teleop-slave.elf: the arm controller as the slave of chapter 6's bilateral
// teleoperation, the adaptive NTSM (6.13)-(6.19) with mixed-type feedback and the environment
// estimator (6.5)-(6.6), in the teleop slave role (firmware/node/roles/teleop_slave_role.hpp).
// The master's packets (agent 1) hold a point 2 cm from the start, 50 ms old (T_bar = 50 ms);
// the environment pushes the end effector with the static force of §6.3 and the slave's
// sensor measures it. Passes if the slave ends within 1 mm of the master's point and its
// packets carry the estimate.
#include "arm_image.hpp"
#include "firmware/node/roles/teleop_slave_role.hpp"

namespace {

using namespace antsm;
namespace ct = control::teleop;

using Law = ct::SlaveAdaptiveNtsm<model::PhantomOmni>;
using Role = node::TeleopSlaveRole<model::PhantomOmni, Law>;

constexpr TimeNs kDelay = 50'000'000;
const Vec3 kEnvironment(0.025, 0.04, 0.03);  // the static environment force of §6.3, N

ct::SlaveAdaptiveNtsmConfig law_config() {
  ct::SlaveAdaptiveNtsmConfig c;  // alpha = 7/5, beta = 1, kappa = 8 (§6.3)
  c.kappa.kappa0 = 8.0;
  c.switching.kind = control::SwitchingKind::kSaturation;
  c.switching.delta = 0.005;
  c.nominal_delay = kDelay;
  return c;
}

ct::ForceEstimator<3> estimator() {
  ct::ForceEstimatorConfig c;
  c.h0 = 10.0;
  return *ct::ForceEstimator<3>::create(c);
}

struct TeleopSlaveTest {
  static constexpr const char* kName = "teleoperation slave, adaptive NTSM (6.13)-(6.19)";
  Role role_{model::PhantomOmni(), estimator(),          false,       1,
             std::in_place,        model::PhantomOmni(), law_config()};
  image::Arrival<Role::Inbox> arrival_{role_.inbox(), 2};
  protocol::AgentOutbox master_{1};
  protocol::AgentOutbox self_{2};
  protocol::TeleopMasterMessage target_{};

  static Vec3 q0() { return {0.1, 0.5, -1.0}; }
  Role& role() { return role_; }
  void peers(TimeNs now, const image::Plant& plant) {
    if (target_.state.pose.head<3>().isZero()) {
      target_.state.pose.head<3>() = plant.arm.forward_kinematics(q0()).p + Vec3(0.0, 0.02, 0.0);
    }
    arrival_.encode(master_, now - kDelay, target_, now);
  }
  void receive() {
    arrival_.deliver();
    role_.set_environment_force(kEnvironment);
  }
  bool publish(TimeNs now) { return image::publish(self_, now, role_.message(), 1); }
  // The environment acts on the slave against its sensor's sign: f_e is what the slave
  // applies to it (the plant of sil/plant/arm_plant.hpp), so the arm feels -f_e.
  static Vec3 force(const image::Plant& /*plant*/) { return -kEnvironment; }
  static void started(const image::Plant& /*plant*/) {}
  bool passed(const image::Plant& plant) const {
    const double e = (plant.position() - target_.state.pose.head<3>()).norm();
    board::write("  slave - master ");
    board::write_fixed(e * 1e3, 3);
    board::write(" mm\n");
    bool ok = image::check(e < 1e-3, "the slave ends within 1 mm of the master's point");
    return image::check(role_.message().environment.valid,
                        "its packets carry the environment estimate (6.5)-(6.6)") &&
           ok;
  }
};

image::ArmImage<TeleopSlaveTest> arm_image;  // NOLINT: static storage, not the stack

}  // namespace

int main() {
  return arm_image.run();
}
