#include "sil/kinds/smms/smms_run.hpp"

#include "sil/common/random.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace antsm::sil {

namespace cs = control::smms;
using model::PhantomOmni;

namespace {

std::size_t capacity(const DelaySpec& d, double packet_period_s) {
  return static_cast<std::size_t>(std::ceil(d.max_delay_s() / packet_period_s)) + 8U;
}

// The boards of a slave are rated for its drive limit when the scenario lifts it.
std::vector<double> slave_rating(const SmmsSpec& s) {
  if (s.slave_torque_limit_nm <= 0.0) {
    return {};
  }
  std::vector<double> rating(3, s.slave_torque_limit_nm);  // one per joint board
  return rating;
}

// What the object applies to a slave besides its payload: minus the torque part of its share.
Vec6 torque_load(const Vec6& share) {
  Vec6 h = Vec6::Zero();
  h.tail<3>() = -share.tail<3>();
  return h;
}

}  // namespace

SmmsRun::SmmsRun(const Scenario& sc, const BusTapFactory& taps)
    : sc_(sc),
      spec_(spec_of<SmmsSpec>(sc)),
      cooperation_(cooperation_of(sc)),
      master_arm_(sc, arm_named(sc, spec_.master), stream_seed(sc.seed, 100),
                  smms_plant(sc, arm_named(sc, spec_.master), PhantomOmni::limits().torque_max),
                  tap_of(taps, spec_.master)),
      leader_arm_(sc, arm_named(sc, spec_.leader), stream_seed(sc.seed, 101),
                  smms_plant(sc, arm_named(sc, spec_.leader), slave_torque_max(spec_)),
                  tap_of(taps, spec_.leader), slave_rating(spec_)),
      follower_arm_(sc, arm_named(sc, spec_.follower), stream_seed(sc.seed, 102),
                    smms_plant(sc, arm_named(sc, spec_.follower), slave_torque_max(spec_)),
                    tap_of(taps, spec_.follower), slave_rating(spec_)),
      master_(make_master_role(sc, arm_named(sc, spec_.master))),
      leader_(make_leader_role(sc, arm_named(sc, spec_.leader), cooperation_)),
      follower_(make_follower_role(sc, arm_named(sc, spec_.follower), cooperation_)),
      to_leader_(sc.network.delay, sc.network.loss, stream_seed(sc.seed, 1000),
                 capacity(sc.network.delay, sc.network.packet_period_s)),
      to_master_(sc.network.delay, sc.network.loss, stream_seed(sc.seed, 1001),
                 capacity(sc.network.delay, sc.network.packet_period_s)),
      to_follower_(spec_.cooperation_delay, sc.network.loss, stream_seed(sc.seed, 1002),
                   capacity(spec_.cooperation_delay, sc.network.packet_period_s)),
      physical_(cs::WrenchAllocation<kSlaves>::create(cooperation_.allocation).value()),
      human_(arm_named(sc, spec_.master).human_force),
      desired_(spec_.desired_joints),
      stiffness_{spec_.contact_force_stiffness, spec_.contact_torque_stiffness},
      window_(sc),
      auth_(sc, {kSmmsMasterAgent, kSmmsLeaderAgent, kSmmsFollowerAgent}),
      master_to_leader_(auth_.out(kSmmsMasterAgent, kSmmsLeaderAgent)),
      leader_to_master_(auth_.out(kSmmsLeaderAgent, kSmmsMasterAgent)),
      leader_to_follower_(auth_.out(kSmmsLeaderAgent, kSmmsFollowerAgent)) {
  leader_.inbox().set_policy(auth_.inbox(kSmmsMasterAgent, kSmmsLeaderAgent, sc.network.delay));
  master_.inbox().set_policy(auth_.inbox(kSmmsLeaderAgent, kSmmsMasterAgent, sc.network.delay));
  follower_.inbox().set_policy(
      auth_.inbox(kSmmsLeaderAgent, kSmmsFollowerAgent, spec_.cooperation_delay));
  // Each slave carries its share zeta_i m_O of the object inside its integrator.
  const Vec3 g(0.0, 0.0, -spec_.gravity);
  leader_arm_.set_payload(cooperation_.payload(0),
                          cooperation_.bases[0].rotation().transpose() * g);
  follower_arm_.set_payload(cooperation_.payload(1),
                            cooperation_.bases[1].rotation().transpose() * g);
}

cs::TaskMotion SmmsRun::true_motion(const Arm& arm, int base) const {
  const PhantomOmni omni;
  const Vec3 q = arm.q();
  const Vec3 qd = arm.qd();
  cs::TaskMotion local;
  local.pose = omni.forward_kinematics(q).stacked();
  local.twist = omni.geometric_jacobian(q) * qd;
  local.accel = omni.geometric_jacobian(q) * arm.plant().acceleration() +
                omni.geometric_jacobian_derivative(q, qd) * qd;
  return base < 0 ? local : cooperation_.bases[static_cast<std::size_t>(base)].to_world(local);
}

// The physical load: the object's wrench (7.13) at its actual motion (the pose of the
// leader's grasp (7.20)-(7.21)), shared as allocated; the force parts act as the slaves'
// payloads inside their integrators, the torque parts as held external torques.
void SmmsRun::share_load() {
  object_ = cs::object_motion_from_arm<kSlaves>(cooperation_.grasp, 0, true_motion(leader_arm_, 0));
  load_ = physical_
              .allocate(cs::world_offsets<kSlaves>(cooperation_.grasp, object_.orientation()),
                        cooperation_.object_wrench(object_))
              .wrench;
}

// The operator at t: the wrench on the master's handle and q_d(t) of (7.3) with its
// derivatives (central differences of the smooth expressions).
void SmmsRun::operator_input(double t) {
  h_h_ << human_[0](t), human_[1](t), human_[2](t), Vec3::Zero();
  constexpr double kH = 1e-3;
  Vec3 q;
  Vec3 qd;
  Vec3 qdd;
  for (int k = 0; k < 3; ++k) {
    const Expression& e = desired_[static_cast<std::size_t>(k)];
    const double a = e(t - kH);
    const double b = e(t);
    const double c = e(t + kH);
    q(k) = b;
    qd(k) = (c - a) / (2.0 * kH);
    qdd(k) = (c - 2.0 * b + a) / (kH * kH);
  }
  master_.set_operator(h_h_, q, qd, qdd);
}

void SmmsRun::control(const PeriodTick& tick, std::span<double> row) {
  now_ = tick.now;
  InboxDelivery<protocol::SmmsMotionMessage> at_leader(leader_.inbox(), tick.now);
  InboxDelivery<protocol::SmmsWrenchMessage> at_master(master_.inbox(), tick.now);
  InboxDelivery<protocol::SmmsForwardMessage> at_follower(follower_.inbox(), tick.now);
  to_leader_.deliver(tick.now, at_leader);
  to_master_.deliver(tick.now, at_master);
  to_follower_.deliver(tick.now, at_follower);
  silence_[0].observe(leader_.inbox(), tick.now);
  silence_[1].observe(master_.inbox(), tick.now);
  silence_[2].observe(follower_.inbox(), tick.now);
  share_load();
  operator_input(tick.t_s);
  master_arm_.control(tick.now, master_);
  leader_.set_measured_wrench(load_[0]);
  leader_arm_.control(tick.now, leader_);
  if (tick.now == 0) {
    // The run starts in a static hold: the follower is given the leader's grasp before it.
    follower_.inbox().accept(
        encode_for_wire(leader_out_, 0, leader_.forward(), leader_to_follower_).view(), 0);
  }
  follower_arm_.control(tick.now, follower_);
  if (tick.send) {
    to_leader_.send(tick.now,
                    encode_for_wire(master_out_, tick.now, master_.message(), master_to_leader_));
    to_master_.send(tick.now, encode_for_wire(leader_out_, tick.now, leader_.wrench_message(),
                                              leader_to_master_));
    to_follower_.send(
        tick.now, encode_for_wire(leader_out_, tick.now, leader_.forward(), leader_to_follower_));
  }
  accumulate(tick.in_window);
  if (!row.empty()) {
    record(row);
  }
}

void SmmsRun::advance(const PeriodTick& tick) {
  SmmsWindow& w = window_;
  const double dt = sc_.control_period_s;
  master_arm_.set_external_wrench(h_h_.head<3>(), h_h_.tail<3>());
  const Vec6 l = cooperation_.bases[0].wrench_to_local(torque_load(load_[0]));
  const Vec6 f = cooperation_.bases[1].wrench_to_local(torque_load(load_[1]));
  leader_arm_.set_external_wrench(l.head<3>(), l.tail<3>());
  follower_arm_.set_external_wrench(f.head<3>(), f.tail<3>());
  const std::array<Arm*, 3> arms{&master_arm_, &leader_arm_, &follower_arm_};
  for (std::size_t i = 0; i < arms.size(); ++i) {
    w.diverged[i] = !arms[i]->advance(tick.t_s, dt) || w.diverged[i];
    w.tau_max[i] = w.tau_max[i].cwiseMax(arms[i]->applied_torque().cwiseAbs());
  }
}

}  // namespace antsm::sil
