#include "sil/kinds/teleop/teleop_sites.hpp"

#include "sil/common/time.hpp"
#include "sil/kinds/sliding_gains.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <optional>
#include <utility>

namespace antsm::sil {

namespace ct = control::teleop;
using model::PhantomOmni;

namespace {

ct::PLikeGains<3> p_like_gains(const TeleopSpec& t) {
  ct::PLikeGains<3> g;
  g.kp = t.kp;
  g.kd = t.kd;
  g.gravity_compensation = t.gravity_compensation;
  return g;
}

ct::MasterAdaptiveNtsmConfig master_config(const TeleopSpec& t) {
  // The sliding-mode gains are the same on both sides (§6.3: alpha = 7/5, beta = 1, kappa = 8).
  auto c = sliding_gains<ct::MasterAdaptiveNtsmConfig>(t);
  // The NTSM baseline is model-based without adaptation: Theta_hat frozen at zero.
  c.adapt = t.scheme == TeleopScheme::kAntsm;
  c.theta0 = c.adapt ? t.theta0 : 0.0;
  c.theta_max = t.theta_max;
  c.acceleration_filter_s = t.acceleration_filter_s;
  return c;
}

ct::ImpedanceReference<3> impedance(const Scenario& sc, const ArmSpec& arm, const Vec3& f_h0) {
  const auto& t = spec_of<TeleopSpec>(sc);
  ct::ImpedanceConfig<3> c;
  c.inertia = t.inertia.asDiagonal();
  c.damping = t.damping.asDiagonal();
  c.stiffness = t.stiffness.asDiagonal();
  c.bias = t.balance_initial_force ? Vec3(t.human_scale * f_h0) : t.bias;
  c.human_scale = t.human_scale;
  c.environment_scale = t.environment_scale;
  const Vec3 x0 = PhantomOmni{}.forward_kinematics(Vec3(arm.q0[0], arm.q0[1], arm.q0[2])).p;
  auto r = ct::ImpedanceReference<3>::create(c, x0);
  if (!r) {
    throw ScenarioError(sc.file +
                        ": teleop.impedance: the target impedance (6.9) was refused; "
                        "expected positive inertia and finite parameters");
  }
  return *r;
}

}  // namespace

TeleopNominal teleop_nominal(const ArmSpec& arm) {
  return TeleopNominal(
      PhantomOmni{},
      model::DynamicsScale{1.0 - arm.f_inertia, 1.0 - arm.f_coriolis, 1.0 - arm.f_gravity});
}

TeleopMasterSite::TeleopMasterSite(const Scenario& sc, const ArmSpec& arm, const Vec3& f_h0)
    : role_(make(sc, arm, f_h0)) {}

TeleopMasterSite::Role TeleopMasterSite::make(const Scenario& sc, const ArmSpec& arm,
                                              const Vec3& f_h0) {
  const auto& t = spec_of<TeleopSpec>(sc);
  const TeleopNominal nominal = teleop_nominal(arm);
  if (t.scheme == TeleopScheme::kPLike) {
    return Role(std::in_place_index<1>, nominal, PLike(nominal, p_like_gains(t)), std::nullopt,
                node::ForceFeedback::kNone, kTeleopSlaveAgent);
  }
  // Ours feeds (6.9) the prediction (6.8); the NTSM baseline the delayed measured force.
  const auto feedback = t.scheme == TeleopScheme::kAntsm ? node::ForceFeedback::kPredicted
                                                         : node::ForceFeedback::kDirect;
  return Role(std::in_place_index<0>, nominal, Ntsm(nominal, master_config(t)),
              impedance(sc, arm, f_h0), feedback, kTeleopSlaveAgent);
}

TeleopSlaveSite::TeleopSlaveSite(const Scenario& sc, const ArmSpec& arm) : role_(make(sc, arm)) {}

TeleopSlaveSite::Role TeleopSlaveSite::make(const Scenario& sc, const ArmSpec& arm) {
  const auto& t = spec_of<TeleopSpec>(sc);
  const TeleopNominal nominal = teleop_nominal(arm);
  if (t.scheme == TeleopScheme::kPLike) {
    return Role(std::in_place_index<2>, nominal, PLike(nominal, p_like_gains(t)), std::nullopt,
                false, kTeleopMasterAgent);
  }
  if (t.scheme == TeleopScheme::kNtsm) {
    auto c = sliding_gains<ct::NtsmNoSelfDelayConfig>(t);
    c.disturbance_bound = t.disturbance_bound;
    // Only the NTSM baseline transmits the force itself ("direct transmission", Table 6.1).
    return Role(std::in_place_index<1>, nominal, Ntsm(nominal, c), std::nullopt, true,
                kTeleopMasterAgent);
  }
  auto c = sliding_gains<ct::SlaveAdaptiveNtsmConfig>(t);
  c.feedback = t.slave_feedback;
  c.nominal_delay = to_ns(t.nominal_delay_s);
  c.delay_rate_bound = t.delay_rate_bound;
  c.theta0 = t.theta0;
  c.theta_max = t.theta_max;
  ct::ForceEstimatorConfig e;
  e.h0 = t.h0;
  e.forgetting_rate = t.forgetting_rate;
  auto estimator = ct::ForceEstimator<3>::create(e);
  if (!estimator) {
    throw ScenarioError(sc.file +
                        ": teleop.estimator: the force estimator (6.5)-(6.6) was refused; "
                        "expected h0 > 0 and a finite forgetting rate");
  }
  return Role(std::in_place_index<0>, nominal, Antsm(nominal, c), std::move(estimator), false,
              kTeleopMasterAgent);
}

}  // namespace antsm::sil
