// arm-controller-teleop-master.elf: the arm controller as the master of chapter 6's bilateral
// teleoperation, the adaptive NTSM (6.10)-(6.12) tracking the impedance reference (6.9) with
// the force prediction (6.8), in the teleop master role (firmware/node/roles/
// teleop_master_role.hpp). The operator pushes the handle with 0.02 N along x; the slave's
// packets (agent 2) carry an estimated environment of zero force. Passes if the reference
// has moved by f_h / K_r = 8 mm and the master follows it within 1 mm.
#include "arm_image.hpp"
#include "firmware/node/roles/teleop_master_role.hpp"

namespace {

using namespace antsm;
namespace ct = control::teleop;

using Law = ct::MasterAdaptiveNtsm<model::PhantomOmni>;
using Role = node::TeleopMasterRole<model::PhantomOmni, Law>;

const Vec3 kOperatorForce(0.02, 0.0, 0.0);  // N
const Vec3 kStiffness(2.5, 2.0, 1.6);       // K_r of §6.3, N/m

Law law() {
  ct::MasterAdaptiveNtsmConfig c;  // alpha = 7/5, beta = 1, kappa = 8 (§6.3)
  c.kappa.kappa0 = 8.0;
  c.switching.kind = control::SwitchingKind::kSaturation;
  c.switching.delta = 0.005;
  c.acceleration_filter_s = 0.02;
  return Law(model::PhantomOmni(), c);
}

// K_r of §6.3 about the start; a lighter M_r and more damping than §6.3's (2, 1.5 on x), so
// that the reference settles within the 3 s self-test: 0.2 s^2 + 2 s + 2.5 has its slower
// root at -1.46 1/s, 1 % of the step left after 3 s.
ct::ImpedanceReference<3> impedance(const Vec3& x0) {
  ct::ImpedanceConfig<3> c;
  c.inertia = Vec3(0.2, 0.2, 0.2).asDiagonal();
  c.damping = Vec3(2.0, 2.0, 2.0).asDiagonal();
  c.stiffness = kStiffness.asDiagonal();
  return *ct::ImpedanceReference<3>::create(c, x0);
}

Vec3 start() {
  return {0.0, 0.3, -0.8};
}

struct TeleopMasterTest {
  static constexpr const char* kName = "teleoperation master, adaptive NTSM (6.10)-(6.12)";
  Role role_{model::PhantomOmni(), law(),
             impedance(model::PhantomOmni().forward_kinematics(start()).p),
             node::ForceFeedback::kPredicted, 2};
  image::Arrival<Role::Inbox> arrival_{role_.inbox(), 1};
  protocol::AgentOutbox slave_{2};
  protocol::AgentOutbox self_{1};
  Vec3 x0_ = model::PhantomOmni().forward_kinematics(start()).p;

  static Vec3 q0() { return start(); }
  Role& role() { return role_; }
  void peers(TimeNs now, const image::Plant& plant) {
    protocol::TeleopSlaveMessage m;  // Theta_hat_e = 0: no environment force predicted
    m.environment.position = plant.position();
    m.environment.sent = now;
    m.environment.valid = true;
    arrival_.encode(slave_, now, m, now);
  }
  void receive() {
    arrival_.deliver();
    role_.set_operator_force(kOperatorForce);
  }
  bool publish(TimeNs now) { return image::publish(self_, now, role_.message(), 2); }
  static Vec3 force(const image::Plant& /*plant*/) { return kOperatorForce; }
  static void started(const image::Plant& /*plant*/) {}
  bool passed(const image::Plant& plant) const {
    const Vec3 moved = role_.reference().x - x0_;
    const double e = (plant.position() - role_.reference().x).norm();
    board::write("  reference moved ");
    board::write_fixed(moved.x() * 1e3, 2);
    board::write(" mm along x (f_h / K_r = 8 mm); master - reference ");
    board::write_fixed(e * 1e3, 3);
    board::write(" mm\n");
    bool ok = image::check(std::abs(moved.x() - kOperatorForce.x() / kStiffness.x()) < 0.5e-3,
                           "the impedance reference (6.9) settled at f_h / K_r");
    ok = image::check(e < 1e-3, "the master follows its reference within 1 mm") && ok;
    return image::check(role_.force_valid(), "the force prediction (6.8) is valid") && ok;
  }
};

image::ArmImage<TeleopMasterTest> arm_image;  // NOLINT: static storage, not the stack

}  // namespace

int main() {
  return arm_image.run();
}
