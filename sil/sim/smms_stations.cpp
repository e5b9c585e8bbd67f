#include "sil/sim/smms_stations.hpp"

#include "sil/common/random.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/arm_setup.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace antsm::sil {

using model::PhantomOmni;

namespace {

template <typename T>
T required(std::optional<T> v, const Scenario& sc, const std::string& what) {
  if (!v) {
    throw ScenarioError(sc.file + ": " + what);
  }
  return std::move(*v);
}

Vec3 joint_vector(const std::vector<double>& v) {
  return {v[0], v[1], v[2]};
}

void note(SmmsStep& s, control::StepStatus st) {
  s.saturated = st == control::StepStatus::kSaturated;
  s.rejected = st == control::StepStatus::kRejectedNonFinite;
}

TimeNs to_ns(double s) {
  return static_cast<TimeNs>(std::llround(s * 1e9));
}

// The sliding-mode gains every chapter-7 law takes from [smms] (§7.3: the same for all agents).
template <typename Config>
Config with_gains(const SmmsSpec& s) {
  Config c;
  c.alpha = *math::NtsmExponent::from_h(s.alpha_h);
  c.beta = s.beta;
  c.kappa = s.kappa;
  c.switching = s.switching;
  c.theta0 = s.theta0;
  c.theta_max = s.theta_max;
  return c;
}

// What the leader's and the follower's law did, for the time series and the metrics.
template <typename Output>
SmmsStep step_of(const Output& out) {
  SmmsStep st;
  st.tau = out.tau;
  st.e = out.e;
  st.theta_hat = out.theta_hat;
  st.self_delay_bound = out.bounds.self_delay;
  st.waiting = out.waiting;
  note(st, out.status);
  return st;
}

cs::MotionSample sample(const cs::TaskMotion& m, TimeNs sent) {
  cs::MotionSample s;
  s.weight = 1.0;
  s.motion = m;
  s.sent = sent;
  s.valid = true;
  return s;
}

}  // namespace

// ---- SmmsArm

SmmsArm::SmmsArm(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed, const Vec3& torque_max,
                 cs::BaseFrame base, double payload_kg)
    : nominal_(
          RatedOmni(torque_max),
          model::DynamicsScale{1.0 - arm.f_inertia, 1.0 - arm.f_coriolis, 1.0 - arm.f_gravity}),
      plant_([&] {
        auto c = plant_config<RatedOmni>(sc, arm);
        c.nominal = RatedOmni(torque_max);
        c.true_scale = model::DynamicsScale{};  // the device is Table 3.3 itself
        return c;
      }()),
      sensor_(sensor_spec<3>(arm), stream_seed(seed, 1)),
      disturbance_(disturbance_spec<3>(arm), stream_seed(seed, 2), sc.control_period_s),
      base_(std::move(base)),
      torque_max_(torque_max) {
  if (arm.differentiate_velocity) {
    differentiator_ = math::FilteredDifferentiator<double, 3>::make(arm.velocity_filter_tau_s,
                                                                    sc.control_period_s);
  }
  const double g = sc.smms ? sc.smms->gravity : 9.81;
  plant_.set_payload(payload_kg, base_.rotation().transpose() * Vec3(0.0, 0.0, -g));
}

void SmmsArm::measure(double t_s, Vec3& q, Vec3& qd) {
  q = sensor_.measure(plant_.q(), t_s);
  qd = plant_.qd();
  if (differentiator_) {
    differentiator_->step(q);
    qd = differentiator_->velocity();
  }
}

bool SmmsArm::advance(double t_s, double dt_s, const Vec3& tau, const Vec6& h_world) {
  const Vec6 h = base_.wrench_to_local(h_world);
  plant_.set_disturbance(disturbance_.sample(t_s));
  plant_.set_external_force(h.head<3>());
  plant_.set_external_torque(h.tail<3>());
  return plant_.advance(tau, dt_s);
}

cs::TaskMotion SmmsArm::true_motion() const {
  const PhantomOmni omni;
  cs::TaskMotion local;
  local.pose = omni.forward_kinematics(plant_.q()).stacked();
  local.twist = omni.geometric_jacobian(plant_.q()) * plant_.qd();
  local.accel = omni.geometric_jacobian(plant_.q()) * plant_.acceleration() +
                omni.geometric_jacobian_derivative(plant_.q(), plant_.qd()) * plant_.qd();
  return base_.to_world(local);
}

// ---- SmmsGeometry

SmmsGeometry SmmsGeometry::from(const Scenario& sc) {
  const SmmsSpec& s = *sc.smms;
  SmmsGeometry g;
  g.object.mass_kg = s.object_mass_kg;
  g.object.inertia_kgm2 = s.object_inertia.asDiagonal();
  g.object.gravity_mps2 = Vec3(0.0, 0.0, -s.gravity);
  g.object_torque = s.object_torque;
  g.allocation.zeta = {s.zeta[0], s.zeta[1]};
  g.allocation.lambda = {s.lambda[0], s.lambda[1]};
  if (s.slave_torque_limit_nm > 0.0) {
    g.slave_torque_max = Vec3::Constant(s.slave_torque_limit_nm);
  }
  // The offsets are given in world axes for the object at the placement pose, the master's end
  // effector at placement_joints (orientation xi_p): r_i = R(xi_p)^T r_i^W in the object frame.
  // Slave i's base sits at r_i^W from the master's: with the master's joint angles its end
  // effector is then exactly at its grasp point of the object at the master's pose.
  const Mat3 r = math::rotation_matrix<double>(
      PhantomOmni{}.forward_kinematics(s.placement_joints).stacked().tail<4>());
  const cs::PerArm<Vec3, kSmmsSlaves> world{s.leader_offset, s.follower_offset};
  for (std::size_t i = 0; i < world.size(); ++i) {
    g.grasp.offset_m[i] = r.transpose() * world[i];
    g.bases[i].origin_m = world[i];
  }
  return g;
}

Vec6 SmmsGeometry::object_wrench(const cs::TaskMotion& x_o) const {
  Vec6 h = cs::object_wrench(object, x_o);
  if (!object_torque) {
    h.tail<3>().setZero();
  }
  return h;
}

// ---- SmmsMaster

namespace {

cs::JointImpedanceConfig<3> impedance_config(const SmmsSpec& s) {
  cs::JointImpedanceConfig<3> c;
  c.rate_gain = s.rate_gain.asDiagonal();
  c.admittance = s.admittance.asDiagonal();
  return c;
}

}  // namespace

SmmsMaster::SmmsMaster(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed)
    : arm_(sc, arm, seed, PhantomOmni::limits().torque_max, cs::BaseFrame{}, 0.0),
      desired_(sc.smms->desired_joints),
      impedance_(required(cs::JointImpedance<SmmsNominal>::create(
                              arm_.nominal(), impedance_config(*sc.smms), joint_vector(arm.q0)),
                          sc, "smms.impedance: (7.3) was refused; expected positive gains")),
      law_(required(cs::MasterNtsm<SmmsNominal>::create(arm_.nominal(),
                                                        with_gains<cs::MasterNtsmConfig>(*sc.smms)),
                    sc, "smms: the master law (7.11) refused its gains")),
      accel_(required(math::FilteredDifferentiator<double, 6>::make(sc.smms->acceleration_filter_s,
                                                                    sc.control_period_s),
                      sc, "smms.acceleration_filter_s: expected a time constant above 0")) {}

void SmmsMaster::desired(double t, Vec3& q, Vec3& qd, Vec3& qdd) const {
  constexpr double kH = 1e-3;  // central differences of the smooth q_d(t) expressions
  for (int k = 0; k < 3; ++k) {
    const Expression& e = desired_[static_cast<std::size_t>(k)];
    const double a = e(t - kH);
    const double b = e(t);
    const double c = e(t + kH);
    q(k) = b;
    qd(k) = (c - a) / (2.0 * kH);
    qdd(k) = (c - 2.0 * b + a) / (kH * kH);
  }
}

void SmmsMaster::control(TimeNs now, const Vec6& h_h,
                         const HoldLastReceiver<cs::WrenchPacket>& from_leader) {
  Vec3 q;
  Vec3 qd;
  arm_.measure(to_seconds(now), q, qd);
  cs::TaskMotion self;
  self.pose = arm_.nominal().forward_kinematics(q).stacked();
  self.twist = arm_.nominal().geometric_jacobian(q) * qd;
  if (from_leader.has_value()) {
    predictor_.receive(from_leader.latest().payload);
  }
  const cs::WrenchPrediction p = cs::predict_wrench(predictor_, now, self);  // (7.7)
  prediction_valid_ = p.valid;
  prediction_ = p.valid ? p.predicted : Vec6::Zero();
  cs::JointImpedanceInput<3> ii;
  ii.now = now;
  desired(to_seconds(now), ii.q_d, ii.qd_d, ii.qdd_d);
  ii.h_h = h_h;
  ii.h_hat = prediction_;
  reference_ = impedance_.step(ii).reference;  // (7.3)
  cs::MasterNtsmInput<3> in;
  in.now = now;
  in.q = q;
  in.qd = qd;
  in.h_h = h_h;
  in.reference = reference_;
  const auto out = law_.step(in);  // (7.11)-(7.12)
  last_ = SmmsStep{};
  last_.tau = out.tau;
  last_.e = out.e;
  last_.theta_hat = out.theta_hat;
  note(last_, out.status);
  accel_.step(self.twist);
  packet_.motion = self;
  packet_.motion.accel = accel_.velocity();
}

// ---- SmmsLeader

namespace {

cs::LeaderNtsmConfig leader_config(const SmmsSpec& s) {
  auto c = with_gains<cs::LeaderNtsmConfig>(s);
  c.nominal_delay = to_ns(s.teleop_delay_s);
  c.delay_rate_bound = s.delay_rate_bound;
  return c;
}

cs::CooperativeNtsmConfig follower_config(const SmmsSpec& s) {
  auto c = with_gains<cs::CooperativeNtsmConfig>(s);
  c.neighbour_delay = to_ns(s.cooperation_delay_s);
  c.target_delay = to_ns(s.teleop_delay_s + s.cooperation_delay_s);
  c.delay_rate_bound = s.delay_rate_bound;
  return c;
}

}  // namespace

SmmsLeader::SmmsLeader(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed,
                       const SmmsGeometry& g)
    : geometry_(g),
      arm_(sc, arm, seed, g.slave_torque_max, g.bases[0], g.payload(0)),
      law_(required(cs::LeaderNtsm<SmmsNominal>::create(arm_.nominal(), leader_config(*sc.smms)),
                    sc, "smms: the leader law (7.30) refused its gains or delay")),
      allocator_(required(cs::WrenchAllocation<kSmmsSlaves>::create(g.allocation), sc,
                          "smms.allocation: Lemma 7.1 refused zeta and lambda")),
      estimator_(required(
          cs::WrenchEstimator::create(control::teleop::ForceEstimatorConfig{
              sc.smms->h0, sc.smms->forgetting_rate, std::numeric_limits<double>::quiet_NaN()}),
          sc, "smms.estimator: (7.6) refused h0")) {}

void SmmsLeader::control(TimeNs now, const HoldLastReceiver<SmmsMasterPacket>& from_master,
                         const Vec6& measured) {
  Vec3 q;
  Vec3 qd;
  arm_.measure(to_seconds(now), q, qd);
  cs::TaskMotion local;
  local.pose = arm_.nominal().forward_kinematics(q).stacked();
  local.twist = arm_.nominal().geometric_jacobian(q) * qd;
  const cs::TaskMotion self = arm_.base().to_world(local);
  cs::LeaderNtsmInput<3> in;
  in.now = now;
  in.q = q;
  in.qd = qd;
  TimeNs sent = now;
  if (from_master.has_value()) {
    object_target_ = from_master.latest().payload.motion;  // Remark 7.2: x_O = x_m(t - T_m0)
    sent = from_master.latest().sent;
  } else if (!has_target_) {
    // Until the master is heard from, the leader holds the object where it is, at rest.
    object_target_ = cs::object_motion_from_arm<kSmmsSlaves>(geometry_.grasp, 0, self);
    object_target_.twist.setZero();
    object_target_.accel.setZero();
  }
  has_target_ = true;
  object_wrench_ = geometry_.object_wrench(object_target_);  // (7.15)
  allocation_ = allocator_.allocate(
      cs::world_offsets<kSmmsSlaves>(geometry_.grasp, object_target_.orientation()),
      object_wrench_);  // Lemma 7.1
  const cs::TaskMotion target = cs::grasp_motion<kSmmsSlaves>(geometry_.grasp, 0, object_target_);
  in.target = sample(arm_.base().to_local(target), sent);
  in.wrench = arm_.base().wrench_to_local(allocation_.wrench[0]);
  forward_.target = cs::grasp_motion<kSmmsSlaves>(geometry_.grasp, 1, object_target_);
  forward_.wrench = allocation_.wrench[1];
  forward_.target_valid = true;
  const auto out = law_.step(in);  // (7.27)-(7.31)
  last_ = step_of(out);
  forward_.leader = self;
  cs::estimate_wrench(estimator_, now, self, measured);  // (7.4)-(7.6)
  wrench_packet_ = cs::wrench_packet(estimator_, now, self);
}

// ---- SmmsFollower

SmmsFollower::SmmsFollower(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed,
                           const SmmsGeometry& g)
    : geometry_(g),
      arm_(sc, arm, seed, g.slave_torque_max, g.bases[1], g.payload(1)),
      law_(required(
          cs::CooperativeNtsm<SmmsNominal>::create(arm_.nominal(), follower_config(*sc.smms)), sc,
          "smms: the follower law (7.35) refused its gains or delays")) {}

void SmmsFollower::control(TimeNs now, const HoldLastReceiver<SmmsLeaderPacket>& from_leader) {
  Vec3 q;
  Vec3 qd;
  arm_.measure(to_seconds(now), q, qd);
  cs::CooperativeNtsmInput<3> in;
  in.now = now;
  in.q = q;
  in.qd = qd;
  if (from_leader.has_value()) {
    const SmmsLeaderPacket& p = from_leader.latest().payload;
    const TimeNs sent = from_leader.latest().sent;
    const cs::TaskMotion mapped =
        cs::neighbour_motion<kSmmsSlaves>(geometry_.grasp, 1, 0, p.leader);  // (7.22)-(7.23)
    in.neighbours[0] = sample(arm_.base().to_local(mapped), sent);
    in.neighbour_count = 1;
    has_target_ = p.target_valid;
    if (p.target_valid) {
      target_ = p.target;
      in.target = sample(arm_.base().to_local(p.target), sent);
      in.wrench = arm_.base().wrench_to_local(p.wrench);
    }
  }
  const auto out = law_.step(in);  // (7.32)-(7.36)
  last_ = step_of(out);
}

}  // namespace antsm::sil
