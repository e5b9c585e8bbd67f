// What a chapter-7 run is built from, by the scenario: the Omni rated for the slaves' drive
// limits, the cooperation the slaves share (grasp, bases, object, allocation), and the three
// firmware roles (firmware/node/roles/smms_*_role.hpp) with their laws. Errors name the key.
//
// World frame = the master's base. The slaves' bases are upright and unrotated (the Omni's
// gravity model), placed by SmmsSpec::placement_joints (scenario.hpp).
#pragma once

#include "firmware/control/smms/cooperation.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/node/roles/smms_follower_role.hpp"
#include "firmware/node/roles/smms_leader_role.hpp"
#include "firmware/node/roles/smms_master_role.hpp"
#include "sil/plant/arm_plant.hpp"
#include "sil/scenario/scenario.hpp"

#include <array>

namespace antsm::sil {

// The Omni's mechanism and dynamics (Table 3.3) with drives rated for other torque limits
// than Table 3.4's (SmmsSpec::slave_torque_limit_nm): the laws clip at the same limits.
class RatedOmni : public model::PhantomOmni {
 public:
  RatedOmni() : RatedOmni(PhantomOmni::limits().torque_max) {}
  explicit RatedOmni(const Vec3& torque_max)
      : torque_max_{torque_max(0), torque_max(1), torque_max(2)} {}
  model::JointLimits<3> limits() const {
    model::JointLimits<3> l = PhantomOmni::limits();
    l.torque_max = Vec3(torque_max_[0], torque_max_[1], torque_max_[2]);
    return l;
  }

 private:
  std::array<double, 3> torque_max_;  // plain doubles: the model stays trivially copyable
};

using SmmsNominal = model::ScaledArm<RatedOmni>;

// The agent indices of the three sites (their packets' sender fields).
inline constexpr std::uint8_t kSmmsMasterAgent = 1;
inline constexpr std::uint8_t kSmmsLeaderAgent = 2;
inline constexpr std::uint8_t kSmmsFollowerAgent = 3;

using SmmsMasterRole = node::SmmsMasterRole<SmmsNominal>;
using SmmsLeaderRole = node::SmmsLeaderRole<SmmsNominal>;
using SmmsFollowerRole = node::SmmsFollowerRole<SmmsNominal>;

control::smms::Cooperation cooperation_of(const Scenario& sc);
// The slaves' drive limit tau_max (Table 3.4, or slave_torque_limit_nm on every joint).
Vec3 slave_torque_max(const SmmsSpec& s);
// The laws' model of an arm: its torque limit and (1 - its uncertainty fractions) of Table 3.3.
SmmsNominal smms_nominal(const ArmSpec& arm, const Vec3& torque_max);
// The plant of an arm: Table 3.3 itself with the drive limit torque_max.
ArmPlant<RatedOmni>::Config smms_plant(const Scenario& sc, const ArmSpec& arm,
                                       const Vec3& torque_max);

SmmsMasterRole make_master_role(const Scenario& sc, const ArmSpec& arm);
SmmsLeaderRole make_leader_role(const Scenario& sc, const ArmSpec& arm,
                                const control::smms::Cooperation& c);
SmmsFollowerRole make_follower_role(const Scenario& sc, const ArmSpec& arm,
                                    const control::smms::Cooperation& c);

}  // namespace antsm::sil
