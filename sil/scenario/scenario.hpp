// A SIL scenario as the simulation consumes it: everything validated and in SI units.
// Read from TOML by load_scenario() (scenario_loader.cpp); the bundled files live in
// sil/scenarios/ and each starts with a header naming its thesis section and assumptions.
#pragma once

#include "firmware/control/logistic_gain.hpp"
#include "firmware/control/mixed_feedback.hpp"
#include "firmware/control/switching.hpp"
#include "firmware/model/friction.hpp"
#include "sil/net/delay_model.hpp"
#include "sil/net/gilbert_elliott.hpp"
#include "sil/plant/arm_plant.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/environment.hpp"
#include "sil/plant/stiction.hpp"
#include "sil/scenario/expression.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace antsm::sil {

enum class ArmKind : std::uint8_t { kOmni, kTwoLink };

int dof_of(ArmKind k);
const char* name_of(ArmKind k);

enum class LeaderKind : std::uint8_t { kJoint, kTask, kCsv };

struct TrajectorySample {
  double t_s;
  Vec3 p;
};

struct LeaderSpec {
  LeaderKind kind = LeaderKind::kJoint;
  ArmKind arm = ArmKind::kTwoLink;        // kJoint: the model whose FK maps q0(t) to x0(t)
  std::vector<Expression> joint;          // kJoint: q0(t) per joint
  std::vector<Expression> position;       // kTask: x0(t), y0(t), z0(t)
  std::vector<TrajectorySample> samples;  // kCsv: recorded positions, increasing t
  std::string source;                     // kCsv: the file
};

struct ArmSpec {
  std::string name;
  ArmKind model = ArmKind::kOmni;
  std::vector<double> q0;
  std::vector<double> qd0;
  model::DynamicsScale true_scale{};
  double f_inertia = 0.0;
  double f_coriolis = 0.0;
  double f_gravity = 0.0;
  FrictionMapping friction_mapping = FrictionMapping::kNone;
  model::FrictionCoefficients friction{};
  std::vector<StictionJoint> stiction;  // one per joint (empty: none)
  HardStopSpec hard_stops{};
  DisturbanceKind disturbance = DisturbanceKind::kNone;
  std::vector<double> disturbance_amplitude;
  double disturbance_frequency_hz = 0.0;
  std::vector<double> disturbance_phase;
  double disturbance_bandwidth_hz = 1.0;
  double disturbance_from_s = 0.0;
  double disturbance_to_s = 1e300;
  double encoder_counts_per_rev = 0.0;
  std::vector<double> noise_std;
  double noise_burst_factor = 1.0;  // noise x factor inside [from, to)
  double noise_burst_from_s = 0.0;
  double noise_burst_to_s = 0.0;
  // Process noise of the simulated arm: a Brownian increment of the joint angles with this
  // intensity (rad^2/s per joint), the "Q on the positions" of §4.3.5 (empty: none).
  std::vector<double> position_diffusion;
  bool differentiate_velocity = false;  // false: the plant's velocity is measured directly
  int max_torque_permille = 0;          // [arm.drive] 0x6072 (0: the default below)
  double velocity_filter_tau_s = 0.09;
  EnvironmentSpec environment{};
  std::vector<Expression> human_force;  // empty or three expressions of t (N)
  // The joint boards' drive objects (node wiring): rated torque 0x6076 per joint and the
  // torque limit 0x6072 in per mille of it. Empty: Table 3.4's limits for the Omni, 100 N m
  // (limit 3000 per mille) for the unlimited two-link arm.
  std::vector<double> rated_torque_nm;
};

// The most torque each joint's board applies, rated torque x limit / 1000 (0x6076, 0x6072), N m.
inline std::vector<double> drive_torque_limits(const ArmSpec& a) {
  std::vector<double> out;
  out.reserve(a.rated_torque_nm.size());
  for (const double rated : a.rated_torque_nm) {
    out.push_back(rated * a.max_torque_permille / 1000.0);
  }
  return out;
}

// [network.auth] (sil/net/README.md "Authenticated link"): the agent link's keys and checks.
struct AuthSpec {
  std::string key_file;            // empty: keys derived from the seed (reproducible runs)
  double max_age_s = -1.0;         // < 0: the link's largest delay + max(0.1 s, 10 periods)
  double max_lead_s = 0.05;        // the clocks' largest skew
  double silence_timeout_s = 1.0;  // 0: a silent neighbour is never declared silent
  bool silence_drop = false;       // silence = "drop" (true) or "hold"
  double position_bound_m = 10.0, velocity_bound = 100.0, acceleration_bound = 1e4,
         force_bound = 1e4;  // plausibility, per component (m, m/s, m/s^2, N)
};

struct NetworkSpec {
  std::vector<std::vector<double>> adjacency;
  std::vector<double> leader_weights;
  double packet_period_s = 1e-3;
  DelaySpec delay{};
  GilbertElliottSpec loss = GilbertElliottSpec::none();
  AuthSpec auth{};
};

enum class ControllerKind : std::uint8_t { kJointPd, kConsensusPd, kNtsm, kAdaptiveNtsm };

// §4.3: the arm controller's CD-UKF with inverse-Wishart noise estimation, its energy index
// and the neighbour selection of Theorem 4.2. Vectors are per joint (n) or per state (2n)
// and checked against every arm.
struct EstimatorSpec {
  bool enabled = false;
  bool in_loop = true;  // false: the law uses the true state, the filter only observes (Case 1)
  int substeps = 1;
  double varkappa = 0.0;
  double mu = 1e-3;
  double varsigma = 2.0;
  std::vector<double> measurement_variance;  // R initial guess, rad^2 (n)
  std::vector<double> process_intensity;     // diag V (2n)
  std::vector<double> initial_variance;      // diag P(0) (2n)
  bool adapt_measurement_noise = true;
  bool adapt_process_noise = false;
  double prior_shape = 10.0;
  double wishart_p = 1.0;
};

struct EnergyIndexSpec {
  double window_s = 0.1;        // T_ns
  std::vector<double> damping;  // xi (n), N m s/rad
  double energy_min_j = 0.0;    // E_m
  double energy_max_j = 1.0;    // E_M
};

struct SelectionSpec {
  bool enabled = false;
  double desired_index = 0.85;
  std::vector<std::string> agents;  // the arms that select (default: all)
  bool full_weight_at_threshold = false;
};

struct ControllerSpec {
  ControllerKind kind = ControllerKind::kConsensusPd;
  // PD baselines
  std::vector<double> kp;
  std::vector<double> kd;
  bool gravity_compensation = true;
  // NTSM (§4.2) and adaptive NTSM (§5.2)
  int task_dim = 7;  // 7: full pose [p; xi], 3: position
  control::FeedbackType feedback = control::FeedbackType::kMixed;
  int alpha_h = 3;  // alpha = (2h+1)/(2h-1); 3 gives 7/5
  double beta = 1.0;
  control::SwitchingGain gain{};
  control::Switching switching{};
  double nominal_delay_s = 0.0;
  double theta0 = 0.0;
  double theta_max = 1e300;
  double velocity_error_bound = 0.0;  // L of (4.39), m/s
  EstimatorSpec estimator{};
  EnergyIndexSpec energy{};
  SelectionSpec selection{};
};

// Chapter 6: a master arm moved by the operator through the impedance reference (6.9) and a
// slave arm in contact with the environment, coupled by the delayed network in both
// directions (T1 master to slave, T2 slave to master; [network.delay] gives both). The
// scheme is ours (adaptive NTSM on both sides, force estimation (6.5)-(6.6) on the slave and
// prediction (6.8) on the master) or a baseline of Table 6.1: the model-based NTSM of [108]
// with feedback without self-delay and direct force transmission, or the P-like law of [88].
enum class TeleopScheme : std::uint8_t { kAntsm, kNtsm, kPLike };

const char* name_of(TeleopScheme s);

// The [[arm]] uncertainty of a teleoperation run is read with Table 3.3 as the truth (the
// device) and the laws' nominal model (1 - fraction) of it; the consensus runs scale the truth
// up from Table 3.3 instead. Both are Delta M = fraction M_true; only the device limits
// (Table 3.4) make the difference: a true Omni twice as heavy as Table 3.3 needs 0.26 of its
// 0.29 N m on joint 2 to hold itself up.
struct TeleopSpec {
  static constexpr const char* kKind = "teleop";
  std::string master;  // [[arm]] names
  std::string slave;
  // The target impedance (6.9), diagonal.
  Vec3 inertia = Vec3::Ones();    // M_r
  Vec3 damping = Vec3::Ones();    // C_r
  Vec3 stiffness = Vec3::Zero();  // K_r (0: (6.9) as printed)
  Vec3 bias = Vec3::Zero();       // g_r
  // The P-like baseline, per joint.
  Vec3 kp = Vec3::Zero();  // N m/rad
  Vec3 kd = Vec3::Zero();  // N m s/rad
  // The sliding-mode laws (ours and the NTSM baseline), the same gains on both sides (§6.3).
  double beta = 1.0;
  double theta0 = 0.0;
  double theta_max = 1e300;
  double nominal_delay_s = 0.3;    // T_bar of (6.13)
  double delay_rate_bound = 1.0;   // D >= |delta1_dot| of (6.15)-(6.16)
  double velocity_bound = 0.25;    // B_v of (6.21), m/s
  double disturbance_bound = 0.0;  // the NTSM baseline's known bound D_rho, m/s^2
  // The master's published acceleration: the filtered time derivative of x_m_dot with this
  // time constant (s), or the nominal-model estimate (5.8) for 0.
  double acceleration_filter_s = 0.02;
  double human_scale = 1.0;        // k_sc1
  double environment_scale = 1.0;  // k_sc2
  // The force estimator (6.5)-(6.6).
  double h0 = 1.0;
  double forgetting_rate = 0.0;  // 1/s
  control::SwitchingGain kappa{};
  control::Switching switching{};
  int alpha_h = 3;  // alpha = (2h+1)/(2h-1)
  TeleopScheme scheme = TeleopScheme::kAntsm;
  // The slave's feedback: mixed (6.13), or without self-delay (Fig. 6.2 Cases I and II).
  control::FeedbackType slave_feedback = control::FeedbackType::kMixedInexact;
  // g_r := k_sc1 f_h(0): the reference starts at rest where the operator holds the master.
  bool balance_initial_force = false;
  bool gravity_compensation = true;  // P-like
};

// Chapter 7: one master arm moved by the operator through the joint-space impedance (7.3) and
// two cooperating slaves, a leader and a follower, holding one object. The master's motion,
// delayed by T_m0, is the object's desired motion (Remark 7.2); the leader allocates the object
// wrench (7.15) by Lemma 7.1 and forwards the follower's target and wrench over T_i0; the
// leader's measured wrench is estimated (7.4)-(7.6) and predicted on the master (7.7) over
// T_0m. [network.delay] gives the teleoperation channels T_m0, T_0m; cooperation_delay the
// slave-side channels T_i0, T_ij. Vectors are world-frame unless stated.
struct SmmsSpec {
  static constexpr const char* kKind = "smms";
  std::string master;  // [[arm]] names
  std::string leader;
  std::string follower;
  std::vector<Expression> desired_joints;   // q_d(t) of (7.3), rad, three expressions
  Vec3 rate_gain = Vec3(15.0, 15.0, 21.0);  // M_r of (7.3), diagonal, 1/s
  Vec3 admittance = Vec3::Ones();           // C_r of (7.3), diagonal
  // The sliding-mode laws (7.11), (7.30), (7.35): the same gains for all agents (§7.3).
  int alpha_h = 3;  // alpha = (2h+1)/(2h-1)
  double beta = 1.0;
  control::SwitchingGain kappa{};
  control::Switching switching{};
  double theta0 = 0.0;
  double theta_max = 1e300;
  double delay_rate_bound = 1.0;      // D of the compensatory bounds
  double teleop_delay_s = 0.3;        // nominal T_m0 (the leader's self-delay T1)
  double cooperation_delay_s = 0.03;  // nominal T_i0 = T_ij (the follower's T2)
  DelaySpec cooperation_delay{};      // the slave-side channels
  // The master's published twist rate: the filtered derivative of its twist (time constant s).
  double acceleration_filter_s = 0.02;
  // The object (7.13)-(7.14).
  double object_mass_kg = 0.45;
  Vec3 object_inertia = Vec3::Constant(0.5);  // diagonal of I_O, object frame, kg m^2
  double gravity = 9.81;                      // m/s^2, along -z of the world
  bool object_torque = false;  // false: "no torque produced from the object dynamics" (§7.3)
  // The grasp: r_i from the object's centre of mass to grasp point i, m, in world axes for the
  // object at the placement pose (below); the object frame's are R(xi_p)^T r_i.
  Vec3 leader_offset = Vec3(0.0, -0.01, 0.0);
  Vec3 follower_offset = Vec3(0.0, 0.01, 0.0);
  // Lemma 7.1: distribution and torque compensation coefficients [leader, follower].
  std::vector<double> zeta{0.5, 0.5};
  std::vector<double> lambda{0.5, 0.5};
  // The point-contact-with-friction model of (7.37).
  double contact_force_stiffness = 150.0;  // K_stiff^f, N/m
  double contact_torque_stiffness = 10.0;  // K_stiff^t, N m/rad
  // The leader's wrench estimator (7.5)-(7.6).
  double h0 = 10.0;
  double forgetting_rate = 0.0;
  // The slaves' drives: |tau_k| <= this (N m); 0 keeps Table 3.4 (see the scenario header).
  double slave_torque_limit_nm = 0.0;
  // The placement pose: the master's joint angles (rad) at which each slave, with the same
  // angles, has its end effector exactly at its grasp point of the object at the master's pose;
  // slave i's base sits at r_i (world axes) from the master's, upright (the Omni's gravity
  // model) and unrotated.
  Vec3 placement_joints = Vec3(-0.3, 0.3, -0.8);
};

// Chapters 4-5: followers synchronising with a virtual leader over the directed graph of
// [network], all under the law of [controller].
struct ConsensusSpec {
  static constexpr const char* kKind = "consensus";
  LeaderSpec leader;
  ControllerSpec controller;
};

// The part of a scenario that only its kind of run reads (the kind table of sil/kinds runs
// it): [leader] with [controller], [teleop] or [smms].
using RunSpec = std::variant<ConsensusSpec, TeleopSpec, SmmsSpec>;

struct ThesisReference {
  std::string label;   // what the value is, e.g. "mean tracking error, T = 0.05 s"
  std::string metric;  // summary key it compares with, e.g. "agents.F1.error.mean"
  double value = 0.0;
  std::string unit;
};

// A named variant of the scenario (one row of a thesis table or one curve of a figure): the
// overrides applied on top of the file, and the thesis's numbers for that row.
struct CaseSpec {
  std::string name;
  std::string group;                        // the table the case belongs to in the combined report
  std::vector<std::string> sets;            // "dotted.key=value" overrides
  std::vector<ThesisReference> references;  // metric: a per-agent key such as "error.mean"
  std::vector<std::string> metrics;         // the group's table columns (default: report.metrics)
};

// What the combined report of the cases tabulates.
struct ReportSpec {
  std::vector<std::string> agents;   // default: every arm
  std::vector<std::string> metrics;  // per-agent keys, default error.mean/median/q1/q3/outliers
  std::string note;                  // a paragraph shown above the tables
};

// How the SIL runs each arm's controller: inside the CAN nodes of firmware/node over a
// loopback bus (the default, as on the robot), or by a direct call of the law (the
// reference the node results are checked against).
enum class Wiring : std::uint8_t { kNodes, kDirect };

struct Scenario {
  std::string name;
  std::string description;
  std::string thesis_section;
  std::string file;
  double duration_s = 10.0;
  std::uint64_t seed = 1;
  double control_period_s = 1e-3;
  double physics_step_s = 1e-4;
  Wiring wiring = Wiring::kNodes;
  double bus_bitrate_bps = 1e6;
  double record_period_s = 1e-3;
  double metrics_from_s = 0.0;
  double metrics_to_s = 0.0;
  double convergence_fraction = 0.02;  // converged once ||e|| stays below this share of ||e(0)||
  int transition_axis = -1;            // 0, 1, 2: waveform metrics (Appendix D) on x, y or z
  double transition_split_s = 0.0;     // pre/post aberration regions split here (0: none)
  bool plots = true;
  std::vector<ArmSpec> arms;
  NetworkSpec network;
  RunSpec run;
  std::vector<ThesisReference> references;
  std::vector<CaseSpec> cases;
  ReportSpec report;
  std::vector<std::string> overrides;  // --set assignments applied, for the report
};

// The kind of run the scenario is ("consensus", "teleop" or "smms").
const char* kind_name(const Scenario& sc);

// The scenario's kind-specific part; throws std::logic_error if it is of another kind.
template <typename Spec>
[[noreturn]] void wrong_kind(const Scenario& sc) {
  throw std::logic_error(std::string("scenario ") + sc.name + " is a " + kind_name(sc) +
                         " run, not a " + Spec::kKind + " run");
}
template <typename Spec>
const Spec& spec_of(const Scenario& sc) {
  if (const Spec* s = std::get_if<Spec>(&sc.run)) {
    return *s;
  }
  wrong_kind<Spec>(sc);
}
template <typename Spec>
Spec& spec_of(Scenario& sc) {
  if (Spec* s = std::get_if<Spec>(&sc.run)) {
    return *s;
  }
  wrong_kind<Spec>(sc);
}

// The [[arm]] called name; throws std::invalid_argument naming it when the scenario has none.
const ArmSpec& arm_named(const Scenario& sc, const std::string& name);

// Reads, overrides and validates a scenario file; throws ScenarioError naming the key.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

// The same for a scenario given as TOML text; name stands for its file in error messages
// and in Scenario::file, and relative paths in the text resolve against name's folder.
Scenario load_scenario_text(const std::string& text, const std::vector<std::string>& overrides = {},
                            const std::string& name = "<string>");

}  // namespace antsm::sil
