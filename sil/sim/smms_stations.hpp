// The three sites of a chapter-7 run (smms_simulation.hpp): each a simulated Phantom Omni
// (plant, joint sensor, disturbance) with its firmware laws (firmware/control/smms/).
//   master:   the operator's wrench h_h and the leader's predicted wrench h_hat_0 (7.7) move
//             the joint-space impedance reference (7.3), which the master law (7.11)-(7.12)
//             tracks; it publishes its motion, the twist rate filtered from its twist.
//   leader:   takes the delayed master motion as the object's desired motion (Remark 7.2),
//             allocates the object wrench (7.15) by Lemma 7.1, tracks its grasp (7.16)-(7.18)
//             with (7.27)-(7.31) and the wrench h_0, estimates its measured wrench (7.4)-(7.6)
//             for the master, and forwards the follower's grasp target and wrench h_1.
//   follower: (7.32)-(7.36) on the leader's motion mapped to its grasp (7.22)-(7.23) (a_10 = 1)
//             and the forwarded target (b_1 = 1), with the wrench h_1.
// World frame = the master's base. The slaves' bases are upright and unrotated (the Omni's
// gravity model), placed by SmmsSpec::placement_joints (scenario.hpp). Only what the packets
// carry crosses the network.
#pragma once

#include "firmware/control/smms/base_frame.hpp"
#include "firmware/control/smms/cooperative_ntsm.hpp"
#include "firmware/control/smms/grasp.hpp"
#include "firmware/control/smms/joint_impedance.hpp"
#include "firmware/control/smms/leader_ntsm.hpp"
#include "firmware/control/smms/master_ntsm.hpp"
#include "firmware/control/smms/object_dynamics.hpp"
#include "firmware/control/smms/wrench_allocation.hpp"
#include "firmware/control/smms/wrench_estimation.hpp"
#include "firmware/math/filtered_differentiator.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "sil/net/channel.hpp"
#include "sil/plant/arm_plant.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/joint_sensor.hpp"
#include "sil/scenario/scenario.hpp"

#include <array>
#include <optional>
#include <vector>

namespace antsm::sil {

namespace cs = control::smms;
inline constexpr int kSmmsSlaves = 2;  // leader and follower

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

// Master to leader: the master's motion (world), Remark 7.2's x_O.
struct SmmsMasterPacket {
  cs::TaskMotion motion{};
};

// Leader to follower: the leader's own motion (the a_10 neighbour) and the follower's grasp
// target and allocated wrench h_1 (world).
struct SmmsLeaderPacket {
  cs::TaskMotion leader{};
  cs::TaskMotion target{};
  Vec6 wrench = Vec6::Zero();
  bool target_valid = false;
};

// One simulated Omni on its base.
class SmmsArm {
 public:
  // payload_kg: the point mass the arm carries at its end effector (its share of the object).
  SmmsArm(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed, const Vec3& torque_max,
          cs::BaseFrame base, double payload_kg);

  void measure(double t_s, Vec3& q, Vec3& qd);
  // Holds tau over [t, t + dt] with the external wrench h = [f; t] (world axes) on the end
  // effector (besides the payload).
  bool advance(double t_s, double dt_s, const Vec3& tau, const Vec6& h_world);

  const SmmsNominal& nominal() const { return nominal_; }
  const cs::BaseFrame& base() const { return base_; }
  // The true end-effector motion in the world, with its twist rate under the held inputs.
  cs::TaskMotion true_motion() const;
  Vec3 q() const { return plant_.q(); }
  const Vec3& applied_torque() const { return plant_.applied_torque(); }
  const Vec3& torque_max() const { return torque_max_; }

 private:
  SmmsNominal nominal_;
  ArmPlant<RatedOmni> plant_;
  JointSensor<3> sensor_;
  Disturbance<3> disturbance_;
  std::optional<math::FilteredDifferentiator<double, 3>> differentiator_;
  cs::BaseFrame base_;
  Vec3 torque_max_;
};

// What a site's law did this period.
struct SmmsStep {
  Vec3 tau = Vec3::Zero();
  Vec6 e = Vec6::Zero();
  double theta_hat = 0.0;
  double self_delay_bound = 0.0;
  bool saturated = false;
  bool rejected = false;
  bool waiting = false;
};

// The slaves' common set-up: grasp geometry, bases and limits from the scenario.
struct SmmsGeometry {
  cs::GraspGeometry<kSmmsSlaves> grasp{};
  cs::PerArm<cs::BaseFrame, kSmmsSlaves> bases{};
  cs::ObjectParameters object{};
  cs::AllocationConfig<kSmmsSlaves> allocation = cs::AllocationConfig<kSmmsSlaves>::equal();
  Vec3 slave_torque_max = model::PhantomOmni::limits().torque_max;
  bool object_torque = false;
  // The share of the object's mass slave i carries as a payload: zeta_i m_O, the force part of
  // its allocated wrench (Lemma 7.1; the lambda coupling term, below 1e-3 N here, is left out).
  double payload(int i) const {
    return allocation.zeta[static_cast<std::size_t>(i)] * object.mass_kg;
  }

  static SmmsGeometry from(const Scenario& sc);
  // (7.15) with the §7.3 assumption when object_torque is false: no torque from the object.
  Vec6 object_wrench(const cs::TaskMotion& x_o) const;
};

class SmmsMaster {
 public:
  SmmsMaster(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed);

  void control(TimeNs now, const Vec6& h_h, const HoldLastReceiver<cs::WrenchPacket>& from_leader);
  SmmsMasterPacket packet() const { return packet_; }

  SmmsArm& arm() { return arm_; }
  const SmmsArm& arm() const { return arm_; }
  const SmmsStep& last() const { return last_; }
  const cs::TaskMotion& reference() const { return reference_; }
  const Vec6& prediction() const { return prediction_; }
  bool prediction_valid() const { return prediction_valid_; }

 private:
  void desired(double t, Vec3& q, Vec3& qd, Vec3& qdd) const;

  SmmsArm arm_;
  std::vector<Expression> desired_;
  cs::JointImpedance<SmmsNominal> impedance_;
  cs::MasterNtsm<SmmsNominal> law_;
  cs::WrenchPredictor predictor_;
  math::FilteredDifferentiator<double, 6> accel_;
  cs::TaskMotion reference_{};
  SmmsMasterPacket packet_{};
  SmmsStep last_{};
  Vec6 prediction_ = Vec6::Zero();
  bool prediction_valid_ = false;
};

class SmmsLeader {
 public:
  SmmsLeader(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed, const SmmsGeometry& g);

  // measured: the wrench the leader applies to the object this period (its wrist sensor).
  void control(TimeNs now, const HoldLastReceiver<SmmsMasterPacket>& from_master,
               const Vec6& measured);
  SmmsLeaderPacket forward() const { return forward_; }
  cs::WrenchPacket wrench_packet() const { return wrench_packet_; }

  SmmsArm& arm() { return arm_; }
  const SmmsArm& arm() const { return arm_; }
  const SmmsStep& last() const { return last_; }
  bool has_target() const { return has_target_; }
  const cs::TaskMotion& object_target() const { return object_target_; }  // x_O^d, world
  const cs::AllocationOutput<kSmmsSlaves>& allocation() const { return allocation_; }
  const Vec6& object_wrench() const { return object_wrench_; }  // h_O of (7.15)

 private:
  const SmmsGeometry& geometry_;
  SmmsArm arm_;
  cs::LeaderNtsm<SmmsNominal> law_;
  cs::WrenchAllocation<kSmmsSlaves> allocator_;
  cs::WrenchEstimator estimator_;
  cs::TaskMotion object_target_{};
  cs::AllocationOutput<kSmmsSlaves> allocation_{};
  Vec6 object_wrench_ = Vec6::Zero();
  SmmsLeaderPacket forward_{};
  cs::WrenchPacket wrench_packet_{};
  SmmsStep last_{};
  bool has_target_ = false;
};

class SmmsFollower {
 public:
  SmmsFollower(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed, const SmmsGeometry& g);

  void control(TimeNs now, const HoldLastReceiver<SmmsLeaderPacket>& from_leader);

  SmmsArm& arm() { return arm_; }
  const SmmsArm& arm() const { return arm_; }
  const SmmsStep& last() const { return last_; }
  bool has_target() const { return has_target_; }
  const cs::TaskMotion& target() const { return target_; }  // x_1^d as received, world

 private:
  const SmmsGeometry& geometry_;
  SmmsArm arm_;
  cs::CooperativeNtsm<SmmsNominal> law_;
  cs::TaskMotion target_{};
  SmmsStep last_{};
  bool has_target_ = false;
};

}  // namespace antsm::sil
