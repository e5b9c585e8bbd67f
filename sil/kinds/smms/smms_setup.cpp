#include "sil/kinds/smms/smms_setup.hpp"

#include "sil/common/time.hpp"
#include "sil/kinds/sliding_gains.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/arm_setup.hpp"

#include <limits>
#include <optional>
#include <string>
#include <utility>

namespace antsm::sil {

namespace cs = control::smms;
using model::PhantomOmni;

namespace {

template <typename T>
T required(std::optional<T> v, const Scenario& sc, const std::string& what) {
  if (!v) {
    throw ScenarioError(sc.file + ": " + what);
  }
  return std::move(*v);
}

// The sliding-mode gains every chapter-7 law takes from [smms] (§7.3: the same for all agents).
template <typename Config>
Config with_gains(const SmmsSpec& s) {
  auto c = sliding_gains<Config>(s);
  c.theta0 = s.theta0;
  c.theta_max = s.theta_max;
  return c;
}

}  // namespace

Vec3 slave_torque_max(const SmmsSpec& s) {
  return s.slave_torque_limit_nm > 0.0 ? Vec3::Constant(s.slave_torque_limit_nm)
                                       : PhantomOmni::limits().torque_max;
}

cs::Cooperation cooperation_of(const Scenario& sc) {
  const auto& s = spec_of<SmmsSpec>(sc);
  cs::Cooperation g;
  g.object.mass_kg = s.object_mass_kg;
  g.object.inertia_kgm2 = s.object_inertia.asDiagonal();
  g.object.gravity_mps2 = Vec3(0.0, 0.0, -s.gravity);
  g.object_torque = s.object_torque;
  g.allocation.zeta = {s.zeta[0], s.zeta[1]};
  g.allocation.lambda = {s.lambda[0], s.lambda[1]};
  g.place(PhantomOmni{}.forward_kinematics(s.placement_joints).stacked().tail<4>(),
          {s.leader_offset, s.follower_offset});
  return g;
}

SmmsNominal smms_nominal(const ArmSpec& arm, const Vec3& torque_max) {
  return SmmsNominal(
      RatedOmni(torque_max),
      model::DynamicsScale{1.0 - arm.f_inertia, 1.0 - arm.f_coriolis, 1.0 - arm.f_gravity});
}

ArmPlant<RatedOmni>::Config smms_plant(const Scenario& sc, const ArmSpec& arm,
                                       const Vec3& torque_max) {
  auto c = plant_config<RatedOmni>(sc, arm);
  c.nominal = RatedOmni(torque_max);
  c.true_scale = model::DynamicsScale{};  // the device is Table 3.3 itself
  return c;
}

SmmsMasterRole make_master_role(const Scenario& sc, const ArmSpec& arm) {
  const auto& s = spec_of<SmmsSpec>(sc);
  const SmmsNominal nominal = smms_nominal(arm, PhantomOmni::limits().torque_max);
  cs::JointImpedanceConfig<3> ic;
  ic.rate_gain = s.rate_gain.asDiagonal();
  ic.admittance = s.admittance.asDiagonal();
  const Vec3 q0(arm.q0[0], arm.q0[1], arm.q0[2]);
  return {
      nominal,
      required(cs::JointImpedance<SmmsNominal>::create(nominal, ic, q0), sc,
               "smms.impedance: (7.3) was refused; expected positive gains"),
      required(cs::MasterNtsm<SmmsNominal>::create(nominal, with_gains<cs::MasterNtsmConfig>(s)),
               sc, "smms: the master law (7.11) refused its gains"),
      required(math::FilteredDifferentiator<double, 6>::make(s.acceleration_filter_s,
                                                             sc.control_period_s),
               sc, "smms.acceleration_filter_s: expected a time constant above 0"),
      kSmmsLeaderAgent};
}

SmmsLeaderRole make_leader_role(const Scenario& sc, const ArmSpec& arm, const cs::Cooperation& c) {
  const auto& s = spec_of<SmmsSpec>(sc);
  const SmmsNominal nominal = smms_nominal(arm, slave_torque_max(s));
  auto lc = with_gains<cs::LeaderNtsmConfig>(s);
  lc.nominal_delay = to_ns(s.teleop_delay_s);
  lc.delay_rate_bound = s.delay_rate_bound;
  return SmmsLeaderRole(
      nominal, c,
      required(cs::LeaderNtsm<SmmsNominal>::create(nominal, lc), sc,
               "smms: the leader law (7.30) refused its gains or delay"),
      required(cs::WrenchAllocation<cs::kCooperatingSlaves>::create(c.allocation), sc,
               "smms.allocation: Lemma 7.1 refused zeta and lambda"),
      required(cs::WrenchEstimator::create(control::teleop::ForceEstimatorConfig{
                   s.h0, s.forgetting_rate, std::numeric_limits<double>::quiet_NaN()}),
               sc, "smms.estimator: (7.6) refused h0"),
      kSmmsMasterAgent);
}

SmmsFollowerRole make_follower_role(const Scenario& sc, const ArmSpec& arm,
                                    const cs::Cooperation& c) {
  const auto& s = spec_of<SmmsSpec>(sc);
  const SmmsNominal nominal = smms_nominal(arm, slave_torque_max(s));
  auto fc = with_gains<cs::CooperativeNtsmConfig>(s);
  fc.neighbour_delay = to_ns(s.cooperation_delay_s);
  fc.target_delay = to_ns(s.teleop_delay_s + s.cooperation_delay_s);
  fc.delay_rate_bound = s.delay_rate_bound;
  return {c,
          required(cs::CooperativeNtsm<SmmsNominal>::create(nominal, fc), sc,
                   "smms: the follower law (7.35) refused its gains or delays"),
          kSmmsLeaderAgent};
}

}  // namespace antsm::sil
