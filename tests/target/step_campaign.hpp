// The timing campaign of the control steps, shared by the Cortex-M7 timing image (run under
// QEMU with -icount shift=0, step_timing_main.cpp) and the host program counted by callgrind
// (host_step_counts.cpp), so both measure exactly the same work.
//
// Steps (the Omni, 1 kHz, the thesis's gains):
//   ntsm          NTSM (4.17)-(4.18), full pose (7-D), mixed-type feedback, saturation
//   adaptive_ntsm adaptive NTSM (5.15)-(5.17), position, logistic gain (5.19)
//   teleop_master master adaptive NTSM (6.10)-(6.12), Theorem 6.1
//   teleop_slave  slave adaptive NTSM (6.13)-(6.19), Theorem 6.2, mixed feedback
//   ukf           CD-UKF period of §4.3.1 (L = 6, one RK4 step), inverse-Wishart estimates
// Campaign: every input is drawn afresh each period from a xorshift64* stream with a fixed
// seed: joint angles uniform over q1 in [-1, 1], q2 in [-0.2, 1.5], q3 in [-1.5, 0.5] rad
// (the Omni's workspace, singular poses included), joint rates uniform in +-2 rad/s,
// neighbour, leader and master positions the arm's own end effector +-5 cm with rates
// +-0.2 m/s and accelerations +-2 m/s^2, ages uniform in [0, 60] ms (self-delay lookups over
// the whole history), human and environment forces +-5 N, UKF measurements and torques
// +-1 rad and +-0.5 N m. Each law first runs kWarmUp periods (its 1024-sample history
// filled; the UKF, which keeps no history, 10), then kMeasured periods are measured one by
// one.
#pragma once

#include "firmware/control/adaptive_ntsm.hpp"
#include "firmware/control/ntsm.hpp"
#include "firmware/control/teleop/master_adaptive_ntsm.hpp"
#include "firmware/control/teleop/slave_adaptive_ntsm.hpp"
#include "firmware/estimation/joint_state_estimator.hpp"
#include "firmware/model/phantom_omni.hpp"

#include <array>
#include <cstdint>

namespace antsm::campaign {

inline constexpr int kWarmUp = 1100;
inline constexpr int kMeasured = 4000;
inline constexpr std::uint64_t kSeed = 0x5EED'0A27'5111'0001ULL;
inline constexpr TimeNs kPeriod = 1'000'000;

enum class Step : std::uint8_t { kNtsm, kAdaptiveNtsm, kTeleopMaster, kTeleopSlave, kUkf };
inline constexpr std::array<Step, 5> kSteps = {Step::kNtsm, Step::kAdaptiveNtsm,
                                               Step::kTeleopMaster, Step::kTeleopSlave, Step::kUkf};
inline const char* name_of(Step s) {
  switch (s) {
    case Step::kNtsm:
      return "ntsm";
    case Step::kAdaptiveNtsm:
      return "adaptive_ntsm";
    case Step::kTeleopMaster:
      return "teleop_master";
    case Step::kTeleopSlave:
      return "teleop_slave";
    case Step::kUkf:
      return "ukf";
  }
  return "?";
}

// xorshift64* (Vigna 2016): small, fast, and the same stream on every target.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed == 0 ? 1 : seed) {}
  double uniform(double lo, double hi) {
    state_ ^= state_ >> 12U;
    state_ ^= state_ << 25U;
    state_ ^= state_ >> 27U;
    const std::uint64_t r = state_ * 0x2545'F491'4F6C'DD1DULL;
    return lo + (hi - lo) * (static_cast<double>(r >> 11U) * 0x1.0p-53);
  }
  Vec3 box(double half) {
    return Vec3(uniform(-half, half), uniform(-half, half), uniform(-half, half));
  }

 private:
  std::uint64_t state_;
};

// The laws and the estimator, configured as the thesis's scenarios do. Large (the histories):
// give it static storage.
struct Laws {
  static control::NtsmConfig ntsm_config() {
    control::NtsmConfig c;
    c.kappa.kappa0 = 10.0;
    c.switching.kind = control::SwitchingKind::kSaturation;
    return c;
  }
  static control::AdaptiveNtsmConfig adaptive_config() {
    control::AdaptiveNtsmConfig c;
    c.kappa.kind = control::GainKind::kFullLogistic;
    c.kappa.kappa0 = 1.1;
    c.kappa.l1 = 2.0;
    c.kappa.l2 = 18.0;
    c.nominal_delay = 6'300'000;
    return c;
  }
  static control::teleop::MasterAdaptiveNtsmConfig master_config() {
    control::teleop::MasterAdaptiveNtsmConfig c;
    c.kappa.kappa0 = 8.0;
    c.switching.kind = control::SwitchingKind::kSaturation;
    return c;
  }
  static control::teleop::SlaveAdaptiveNtsmConfig slave_config() {
    control::teleop::SlaveAdaptiveNtsmConfig c;
    c.kappa.kappa0 = 8.0;
    c.switching.kind = control::SwitchingKind::kSaturation;
    c.switching.delta = 0.08;
    c.nominal_delay = 30'000'000;
    return c;
  }
  static estimation::JointEstimatorConfig<3> ukf_config() {
    estimation::JointEstimatorConfig<3> c;
    c.substeps = 1;
    c.measurement_variance = Vec3(0.1257, 0.2, 0.32);
    c.process_intensity << 0.01, 0.01, 0.01, 0.0, 0.0, 0.0;
    c.initial_variance << 0.2, 0.2, 0.2, 1.0, 1.0, 1.0;
    return c;
  }

  control::Ntsm<model::PhantomOmni, 7> ntsm{model::PhantomOmni(), ntsm_config()};
  control::AdaptiveNtsm<model::PhantomOmni, 3> adaptive{model::PhantomOmni(), adaptive_config()};
  control::teleop::MasterAdaptiveNtsm<model::PhantomOmni> master{model::PhantomOmni(),
                                                                 master_config()};
  control::teleop::SlaveAdaptiveNtsm<model::PhantomOmni> slave{model::PhantomOmni(),
                                                               slave_config()};
  estimation::JointStateEstimator<model::PhantomOmni> ukf{model::PhantomOmni(), ukf_config()};
};

// One period's inputs, drawn for every law (the draw is outside the measured region).
struct Inputs {
  control::FollowerInput<3> follower{};
  control::teleop::MasterInput<3> master{};
  control::teleop::SlaveInput<3> slave{};
  Vec3 q_measured = Vec3::Zero();
  Vec3 tau_applied = Vec3::Zero();
};

inline void draw_sample(Random& r, const Vec3& p, TimeNs now, control::NeighbourSample& s) {
  s.weight = 1.0;
  s.valid = true;
  s.sent = now - static_cast<TimeNs>(r.uniform(0.0, 60e6));
  s.state.pose.head<3>() = p + r.box(0.05);
  s.state.pose_rate.head<3>() = r.box(0.2);
  s.state.pose_accel.head<3>() = r.box(2.0);
}

inline Inputs draw(Random& r, long period) {
  Inputs in;
  const TimeNs now = static_cast<TimeNs>(period) * kPeriod;
  const Vec3 q(r.uniform(-1.0, 1.0), r.uniform(-0.2, 1.5), r.uniform(-1.5, 0.5));
  const Vec3 qd = r.box(2.0);
  const Vec3 p = model::PhantomOmni().forward_kinematics(q).p;
  auto& f = in.follower;
  f.now = now;
  f.q = q;
  f.qd = qd;
  f.neighbour_count = 1;
  draw_sample(r, p, now, f.neighbours[0]);
  draw_sample(r, p, now, f.leader);
  auto& m = in.master;
  m.now = now;
  m.q = q;
  m.qd = qd;
  m.f_h = r.box(5.0);
  m.reference.x = p + r.box(0.05);
  m.reference.x_dot = r.box(0.2);
  m.reference.x_ddot = r.box(2.0);
  auto& s = in.slave;
  s.now = now;
  s.q = q;
  s.qd = qd;
  s.f_e = r.box(5.0);
  draw_sample(r, p, now, s.master);
  in.q_measured = q + r.box(0.01);
  in.tau_applied = r.box(0.5);
  return in;
}

// One period of `step`; returns a value derived from the output so nothing is optimised out.
inline double run_step(Laws& laws, Step step, const Inputs& in) {
  switch (step) {
    case Step::kNtsm:
      return laws.ntsm.step(in.follower).tau(0);
    case Step::kAdaptiveNtsm:
      return laws.adaptive.step(in.follower).tau(0);
    case Step::kTeleopMaster:
      return laws.master.step(in.master).tau(0);
    case Step::kTeleopSlave:
      return laws.slave.step(in.slave).tau(0);
    case Step::kUkf:
      return laws.ukf.step(in.q_measured, in.tau_applied) ? 1.0 : 0.0;
  }
  return 0.0;
}

}  // namespace antsm::campaign
