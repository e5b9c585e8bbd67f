#include "sil/sim/teleop_stations.hpp"

#include "firmware/control/task_space_law.hpp"
#include "sil/common/random.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/arm_setup.hpp"

#include <cmath>
#include <limits>

namespace antsm::sil {

namespace ct = control::teleop;
using model::PhantomOmni;

namespace {

TimeNs to_ns(double s) {
  return static_cast<TimeNs>(std::llround(s * 1e9));
}

// The sliding-mode gains shared by both sides (§6.3: alpha = 7/5, beta = 1, kappa = 8).
math::NtsmExponent alpha_of(const TeleopSpec& t) {
  return *math::NtsmExponent::from_h(t.alpha_h);
}

ct::PLikeGains<3> p_like_gains(const TeleopSpec& t) {
  ct::PLikeGains<3> g;
  g.kp = t.kp;
  g.kd = t.kd;
  g.gravity_compensation = t.gravity_compensation;
  return g;
}

std::variant<ct::MasterAdaptiveNtsm<TeleopNominal>, ct::PLike<TeleopNominal>> master_law(
    const TeleopSpec& t, const TeleopNominal& nominal) {
  if (t.scheme == TeleopScheme::kPLike) {
    return ct::PLike<TeleopNominal>(nominal, p_like_gains(t));
  }
  ct::MasterAdaptiveNtsmConfig c;
  c.alpha = alpha_of(t);
  c.beta = t.beta;
  c.kappa = t.kappa;
  c.switching = t.switching;
  // The NTSM baseline is model-based without adaptation: Theta_hat frozen at zero.
  c.adapt = t.scheme == TeleopScheme::kAntsm;
  c.theta0 = c.adapt ? t.theta0 : 0.0;
  c.theta_max = t.theta_max;
  c.acceleration_filter_s = t.acceleration_filter_s;
  return ct::MasterAdaptiveNtsm<TeleopNominal>(nominal, c);
}

std::variant<ct::SlaveAdaptiveNtsm<TeleopNominal>, ct::NtsmNoSelfDelay<TeleopNominal>,
             ct::PLike<TeleopNominal>>
slave_law(const TeleopSpec& t, const TeleopNominal& nominal) {
  if (t.scheme == TeleopScheme::kPLike) {
    return ct::PLike<TeleopNominal>(nominal, p_like_gains(t));
  }
  if (t.scheme == TeleopScheme::kNtsm) {
    ct::NtsmNoSelfDelayConfig c;
    c.alpha = alpha_of(t);
    c.beta = t.beta;
    c.kappa = t.kappa;
    c.switching = t.switching;
    c.disturbance_bound = t.disturbance_bound;
    return ct::NtsmNoSelfDelay<TeleopNominal>(nominal, c);
  }
  ct::SlaveAdaptiveNtsmConfig c;
  c.alpha = alpha_of(t);
  c.beta = t.beta;
  c.kappa = t.kappa;
  c.switching = t.switching;
  c.feedback = t.slave_feedback;
  c.nominal_delay = to_ns(t.nominal_delay_s);
  c.delay_rate_bound = t.delay_rate_bound;
  c.theta0 = t.theta0;
  c.theta_max = t.theta_max;
  return ct::SlaveAdaptiveNtsm<TeleopNominal>(nominal, c);
}

Vec3 joint_vector(const std::vector<double>& v) {
  return {v[0], v[1], v[2]};
}

void note(SideStep& s, control::StepStatus st) {
  s.saturated = st == control::StepStatus::kSaturated;
  s.rejected = st == control::StepStatus::kRejectedNonFinite;
}

}  // namespace

// ---- TeleopArm

namespace {

// The device is Table 3.3 itself; the nominal model is (1 - fraction) of it (scenario.hpp).
ArmPlant<PhantomOmni>::Config device_config(const Scenario& sc, const ArmSpec& arm) {
  auto c = plant_config<PhantomOmni>(sc, arm);
  c.true_scale = model::DynamicsScale{};
  return c;
}

}  // namespace

TeleopArm::TeleopArm(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed)
    : nominal_(PhantomOmni{}, model::DynamicsScale{1.0 - arm.f_inertia, 1.0 - arm.f_coriolis,
                                                   1.0 - arm.f_gravity}),
      plant_(device_config(sc, arm)),
      sensor_(sensor_spec<3>(arm), stream_seed(seed, 1)),
      disturbance_(disturbance_spec<3>(arm), stream_seed(seed, 2), sc.control_period_s) {
  if (arm.differentiate_velocity) {
    differentiator_ = math::FilteredDifferentiator<double, 3>::make(arm.velocity_filter_tau_s,
                                                                    sc.control_period_s);
  }
}

void TeleopArm::measure(double t_s, Vec3& q, Vec3& qd) {
  q = sensor_.measure(plant_.q(), t_s);
  qd = plant_.qd();
  if (differentiator_) {
    differentiator_->step(q);
    qd = differentiator_->velocity();
  }
}

bool TeleopArm::advance(double t_s, double dt_s, const Vec3& tau, const Vec3& f_ext) {
  plant_.set_disturbance(disturbance_.sample(t_s));
  plant_.set_external_force(f_ext);
  return plant_.advance(tau, dt_s);
}

Vec3 TeleopArm::true_position() const {
  return plant_.true_model().forward_kinematics(plant_.q()).p;
}

// ---- MasterStation

MasterStation::MasterStation(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed,
                             const Vec3& f_h0)
    : scheme_(sc.teleop->scheme),
      arm_(sc, arm, seed),
      law_(master_law(*sc.teleop, arm_.nominal())) {
  const TeleopSpec& t = *sc.teleop;
  if (scheme_ != TeleopScheme::kPLike) {
    ct::ImpedanceConfig<3> c;
    c.inertia = t.inertia.asDiagonal();
    c.damping = t.damping.asDiagonal();
    c.stiffness = t.stiffness.asDiagonal();
    c.bias = t.balance_initial_force ? Vec3(t.human_scale * f_h0) : t.bias;
    c.human_scale = t.human_scale;
    c.environment_scale = t.environment_scale;
    const Vec3 x0 = PhantomOmni{}.forward_kinematics(joint_vector(arm.q0)).p;
    impedance_ = ct::ImpedanceReference<3>::create(c, x0);
    if (!impedance_) {
      throw ScenarioError(sc.file +
                          ": teleop.impedance: the target impedance (6.9) was refused; "
                          "expected positive inertia and finite parameters");
    }
    reference_.x = x0;
  }
  packet_.q = arm_.q();
}

void MasterStation::force_feedback(TimeNs now, const Vec3& x, const Vec3& xd,
                                   const HoldLastReceiver<SlavePacket>& from_slave) {
  force_valid_ = false;
  force_used_.setZero();
  if (!from_slave.has_value()) {
    return;
  }
  const SlavePacket& p = from_slave.latest().payload;
  if (scheme_ == TeleopScheme::kAntsm) {
    predictor_.receive(p.environment);
    const ct::ForcePrediction<3> f = predictor_.step(now, x, xd);  // (6.8)
    force_valid_ = f.valid;
    force_used_ = f.predicted;
  } else if (scheme_ == TeleopScheme::kNtsm) {  // direct transmission, delayed by T2
    force_valid_ = true;
    force_used_ = p.f_e;
  }
}

void MasterStation::control(TimeNs now, const Vec3& f_h,
                            const HoldLastReceiver<SlavePacket>& from_slave) {
  Vec3 q;
  Vec3 qd;
  arm_.measure(to_seconds(now), q, qd);
  packet_.q = q;
  last_ = SideStep{};
  if (auto* p = std::get_if<PLike>(&law_)) {
    ct::PLikeInput<3> in;
    in.now = now;
    in.q = q;
    in.qd = qd;
    in.remote_valid = from_slave.has_value();
    if (in.remote_valid) {
      in.q_remote = from_slave.latest().payload.q;
    }
    const auto out = p->step(in);
    last_.tau = out.tau;
    note(last_, out.status);
    const auto tj = control::task_jacobian<TeleopNominal, 7>(arm_.nominal(), q, qd);
    packet_.state.pose = tj.pose;
    packet_.state.pose_rate = tj.pose_rate;
    return;
  }
  auto& law = std::get<Ntsm>(law_);
  const PhantomOmni nominal{};
  const Vec3 x = nominal.forward_kinematics(q).p;
  const Vec3 xd = nominal.geometric_jacobian(q).topRows<3>() * qd;
  force_feedback(now, x, xd, from_slave);
  const ct::ImpedanceOutput<3> r = impedance_->step(now, f_h, force_used_);  // (6.9)
  reference_ = r.reference;
  ct::MasterInput<3> in;
  in.now = now;
  in.q = q;
  in.qd = qd;
  in.f_h = f_h;
  in.reference = reference_;
  const auto out = law.step(in);
  last_.tau = out.tau;
  last_.s = out.s;
  last_.theta_hat = out.theta_hat;
  last_.kappa = out.kappa;
  note(last_, out.status);
  packet_.state = out.published;
}

// ---- SlaveStation

SlaveStation::SlaveStation(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed)
    : scheme_(sc.teleop->scheme), arm_(sc, arm, seed), law_(slave_law(*sc.teleop, arm_.nominal())) {
  const TeleopSpec& t = *sc.teleop;
  if (t.scheme == TeleopScheme::kAntsm) {
    ct::ForceEstimatorConfig c;
    c.h0 = t.h0;
    c.forgetting_rate = t.forgetting_rate;
    estimator_ = ct::ForceEstimator<3>::create(c);
    if (!estimator_) {
      throw ScenarioError(sc.file +
                          ": teleop.estimator: the force estimator (6.5)-(6.6) was "
                          "refused; expected h0 > 0 and a finite forgetting rate");
    }
  }
  packet_.q = arm_.q();
}

template <typename Law>
void SlaveStation::run_sliding(Law& law, TimeNs now, const Vec3& q, const Vec3& qd,
                               const HoldLastReceiver<MasterPacket>& from_master) {
  ct::SlaveInput<3> in;
  in.now = now;
  in.q = q;
  in.qd = qd;
  in.f_e = f_e_;
  in.master.weight = 1.0;
  in.master.valid = from_master.has_value();
  if (in.master.valid) {
    in.master.state = from_master.latest().payload.state;
    in.master.sent = from_master.latest().sent;
  }
  const auto out = law.step(in);
  last_.tau = out.tau;
  last_.s = out.s;
  last_.kappa = out.kappa;
  note(last_, out.status);
  if constexpr (requires { out.bounds; }) {
    last_.theta_hat = out.theta_hat;
    bounds_ = out.bounds;
  }
}

void SlaveStation::control(TimeNs now, const HoldLastReceiver<MasterPacket>& from_master) {
  Vec3 q;
  Vec3 qd;
  arm_.measure(to_seconds(now), q, qd);
  f_e_ = arm_.environment_force();  // the slave's force sensor (§6.1: f_e measurable)
  packet_.q = q;
  // Only the NTSM baseline transmits the force itself ("direct transmission", Table 6.1).
  packet_.f_e = scheme_ == TeleopScheme::kNtsm ? f_e_ : Vec3::Zero();
  last_ = SideStep{};
  const PhantomOmni nominal{};
  const Vec3 x = nominal.forward_kinematics(q).p;
  const Vec3 xd = nominal.geometric_jacobian(q).topRows<3>() * qd;
  if (estimator_) {
    const ct::ForceEstimate<3> e = estimator_->step(now, x, xd, f_e_);  // (6.5)-(6.6)
    packet_.environment.theta = e.theta;
    packet_.environment.position = x;
    packet_.environment.velocity = xd;
    packet_.environment.sent = now;
    packet_.environment.valid = true;
  }
  if (auto* p = std::get_if<PLike>(&law_)) {
    ct::PLikeInput<3> in;
    in.now = now;
    in.q = q;
    in.qd = qd;
    in.remote_valid = from_master.has_value();
    if (in.remote_valid) {
      in.q_remote = from_master.latest().payload.q;
    }
    const auto out = p->step(in);
    last_.tau = out.tau;
    note(last_, out.status);
    return;
  }
  std::visit(
      [&](auto& law) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(law)>, PLike>) {
          run_sliding(law, now, q, qd, from_master);
        }
      },
      law_);
}

}  // namespace antsm::sil
