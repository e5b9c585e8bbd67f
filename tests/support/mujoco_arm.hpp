// One of our arms against MuJoCo (Debian libmujoco-dev, 2.2): the MJCF model of
// sil/plant/mjcf/, its joint-space dynamics and its RK4 step, beside our rigid-body plant
// (sil/plant/arm_plant.hpp with friction, stiction and hard stops off). Used by the component
// test of the trajectory agreement and by the benchmark that times both steps.
#pragma once

#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "sil/plant/arm_plant.hpp"
#include "tests/support/source_dir.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace antsm::test {

inline std::filesystem::path mjcf_path(const std::string& file) {
  return antsm::sil::source_dir() / "sil" / "plant" / "mjcf" / file;
}

// The MJCF file of each of our arms.
template <typename A>
const char* mjcf_file();
template <>
inline const char* mjcf_file<model::PhantomOmni>() {
  return "phantom_omni.xml";
}
template <>
inline const char* mjcf_file<model::TwoLinkPlanar>() {
  return "two_link_planar.xml";
}

// The pose each arm is released from, at rest (the test and the benchmark use the same).
template <typename A>
typename A::JointVector release_pose();
template <>
inline model::PhantomOmni::JointVector release_pose<model::PhantomOmni>() {
  return {0.3, 0.6, -1.2};
}
template <>
inline model::TwoLinkPlanar::JointVector release_pose<model::TwoLinkPlanar>() {
  return {0.4, 0.8};
}

template <int N>
class MujocoArm {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;

  explicit MujocoArm(const std::filesystem::path& xml) {
    std::array<char, 1000> error{};
    model_ = mj_loadXML(xml.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
    if (model_ == nullptr) {
      throw std::runtime_error("MuJoCo cannot load " + xml.string() + ": " + error.data());
    }
    if (model_->nv != N || model_->nq != N) {
      const int nv = model_->nv;
      mj_deleteModel(model_);
      throw std::runtime_error(xml.string() + ": " + std::to_string(nv) +
                               " degrees of freedom; expected " + std::to_string(N));
    }
    data_ = mj_makeData(model_);
  }
  ~MujocoArm() {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  MujocoArm(const MujocoArm&) = delete;
  MujocoArm& operator=(const MujocoArm&) = delete;
  MujocoArm(MujocoArm&&) = delete;
  MujocoArm& operator=(MujocoArm&&) = delete;

  double timestep_s() const { return model_->opt.timestep; }
  bool uses_rk4() const { return model_->opt.integrator == mjINT_RK4; }

  void set_state(const Vector& q, const Vector& qd) {
    mj_resetData(model_, data_);
    for (int k = 0; k < N; ++k) {
      data_->qpos[k] = q(k);
      data_->qvel[k] = qd(k);
    }
    mj_forward(model_, data_);
  }
  void set_torque(const Vector& tau) {
    for (int k = 0; k < N; ++k) {
      data_->qfrc_applied[k] = tau(k);
    }
  }
  void step() { mj_step(model_, data_); }

  Vector q() const { return Eigen::Map<const Vector>(data_->qpos); }
  Vector qd() const { return Eigen::Map<const Vector>(data_->qvel); }
  // M(q) and C(q, qd) qd + G(q) at the state last set (mj_forward ran in set_state).
  Matrix inertia() const {
    std::array<mjtNum, static_cast<std::size_t>(N * N)> dense{};
    mj_fullM(model_, dense.data(), data_->qM);
    return Eigen::Map<const Eigen::Matrix<double, N, N, Eigen::RowMajor>>(dense.data());
  }
  Vector bias() const { return Eigen::Map<const Vector>(data_->qfrc_bias); }

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

// Our rigid-body plant of arm A: no friction, no stiction, no hard stops, step h.
template <typename A>
typename sil::ArmPlant<A>::Config rigid_plant_config(const typename A::JointVector& q0, double h) {
  typename sil::ArmPlant<A>::Config c;
  c.friction_mapping = sil::FrictionMapping::kNone;
  c.hard_stops.enabled = false;
  c.physics_step_s = h;
  c.q0 = q0;
  return c;
}

// What "the trajectories agree" means after a 2 s release: the same RK4 on the same equations
// leaves floating-point reordering only (measured: below 1e-14 rad).
constexpr double kReleaseAngleTolerance = 1e-10;  // rad
constexpr double kReleaseRateTolerance = 1e-9;    // rad/s

// The zero-torque release of both from q0 for duration_s: the largest joint-angle and
// joint-rate differences over the run.
struct ReleaseAgreement {
  double max_angle_difference_rad = 0.0;
  double max_rate_difference_radps = 0.0;
  double final_angle_travel_rad = 0.0;  // how far our arm moved: the run is not trivial
};

template <typename A>
ReleaseAgreement zero_torque_release(const typename A::JointVector& q0, double duration_s) {
  constexpr int n = A::kDof;
  MujocoArm<n> mj(mjcf_path(mjcf_file<A>()));
  const double h = mj.timestep_s();
  sil::ArmPlant<A> ours(rigid_plant_config<A>(q0, h));
  mj.set_state(q0, A::JointVector::Zero());
  mj.set_torque(A::JointVector::Zero());
  ReleaseAgreement r;
  const auto steps = std::lround(duration_s / h);
  for (long k = 0; k < steps; ++k) {
    ours.advance(A::JointVector::Zero(), h);
    mj.step();
    r.max_angle_difference_rad =
        std::max(r.max_angle_difference_rad, (ours.q() - mj.q()).cwiseAbs().maxCoeff());
    r.max_rate_difference_radps =
        std::max(r.max_rate_difference_radps, (ours.qd() - mj.qd()).cwiseAbs().maxCoeff());
  }
  r.final_angle_travel_rad = (ours.q() - q0).cwiseAbs().maxCoeff();
  return r;
}

}  // namespace antsm::test
