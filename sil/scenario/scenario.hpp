// A SIL scenario as the simulation consumes it: everything validated and in SI units.
// Read from TOML by load_scenario() (scenario_loader.cpp); the bundled files live in
// sil/scenarios/ and each starts with a header naming its thesis section and assumptions.
#pragma once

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
#include <string>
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
  double encoder_counts_per_rev = 0.0;
  std::vector<double> noise_std;
  bool differentiate_velocity = false;  // false: the plant's velocity is measured directly
  double velocity_filter_tau_s = 0.09;
  EnvironmentSpec environment{};
  std::vector<Expression> human_force;  // empty or three expressions of t (N)
};

struct NetworkSpec {
  std::vector<std::vector<double>> adjacency;
  std::vector<double> leader_weights;
  double packet_period_s = 1e-3;
  DelaySpec delay{};
  GilbertElliottSpec loss = GilbertElliottSpec::none();
};

enum class ControllerKind : std::uint8_t { kJointPd, kConsensusPd };

struct ControllerSpec {
  ControllerKind kind = ControllerKind::kConsensusPd;
  std::vector<double> kp;
  std::vector<double> kd;
  bool gravity_compensation = true;
};

struct ThesisReference {
  std::string label;   // what the value is, e.g. "mean tracking error, T = 0.05 s"
  std::string metric;  // summary key it compares with, e.g. "agents.F1.error.mean"
  double value = 0.0;
  std::string unit;
};

struct Scenario {
  std::string name;
  std::string description;
  std::string thesis_section;
  std::string file;
  double duration_s = 10.0;
  std::uint64_t seed = 1;
  double control_period_s = 1e-3;
  double physics_step_s = 1e-4;
  double record_period_s = 1e-3;
  double metrics_from_s = 0.0;
  double metrics_to_s = 0.0;
  bool plots = true;
  LeaderSpec leader;
  std::vector<ArmSpec> arms;
  NetworkSpec network;
  ControllerSpec controller;
  std::vector<ThesisReference> references;
  std::vector<std::string> overrides;  // --set assignments applied, for the report
};

// Reads, overrides and validates a scenario file; throws ScenarioError naming the key.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace antsm::sil
