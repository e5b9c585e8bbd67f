// Run-time proof that the firmware's model evaluations and math never allocate: built
// against the EIGEN_RUNTIME_NO_MALLOC twin of the firmware library, with Eigen's guard off
// (an Eigen allocation asserts) and every global operator new counted.
#include "firmware/control/adaptive_ntsm.hpp"
#include "firmware/control/joint_pd.hpp"
#include "firmware/control/neighbour_selection.hpp"
#include "firmware/control/ntsm.hpp"
#include "firmware/control/smms/cooperative_ntsm.hpp"
#include "firmware/control/smms/wrench_allocation.hpp"
#include "firmware/control/teleop/force_estimator.hpp"
#include "firmware/control/teleop/force_predictor.hpp"
#include "firmware/control/teleop/impedance_reference.hpp"
#include "firmware/control/teleop/master_adaptive_ntsm.hpp"
#include "firmware/control/teleop/slave_adaptive_ntsm.hpp"
#include "firmware/estimation/energy_index.hpp"
#include "firmware/estimation/joint_state_estimator.hpp"
#include "firmware/math/delay_line.hpp"
#include "firmware/math/filtered_differentiator.hpp"
#include "firmware/math/ntsm_power.hpp"
#include "firmware/math/quaternion.hpp"
#include "firmware/math/rk4.hpp"
#include "firmware/math/sign.hpp"
#include "firmware/model/analytic_jacobian.hpp"
#include "firmware/model/friction.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/task_space_dynamics.hpp"
#include "firmware/model/two_link_planar.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Replacement global allocation functions that count calls. GCC's -Wmismatched-new-delete
// cannot see that this operator new allocates with malloc, so it flags the matching free.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace antsm {
namespace {

class NoHeap : public ::testing::Test {
 protected:
  void SetUp() override {
    before_ = g_allocations.load();
    Eigen::internal::set_is_malloc_allowed(false);
  }
  void TearDown() override {
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(g_allocations.load() - before_, 0) << "operator new was called";
  }

 private:
  long before_ = 0;
};

TEST_F(NoHeap, GuardIsLive) {
  // The guard must really be armed, or the other tests prove nothing: a dynamic Eigen matrix
  // would assert here, so check the flag itself.
  EXPECT_FALSE(Eigen::internal::is_malloc_allowed());
}

TEST_F(NoHeap, OmniModelEvaluation) {
  const model::PhantomOmni omni;
  const Vec3 q(0.1, 0.8, -1.1);
  const Vec3 qd(0.3, -0.2, 0.4);
  double sink = 0.0;
  for (int k = 0; k < 100; ++k) {
    const model::Pose x = omni.forward_kinematics(q);
    const auto j = omni.geometric_jacobian(q);
    const auto jd = omni.geometric_jacobian_derivative(q, qd);
    const Mat3 m = omni.inertia(q);
    const Mat3 c = omni.coriolis(q, qd);
    const Vec3 g = omni.gravity(q);
    const auto ja = model::analytic_jacobian<3>(j, x.xi);
    const auto ts =
        model::task_space_dynamics<3, 3>(m, c, g, Mat3(j.topRows<3>()), Mat3(jd.topRows<3>()));
    const auto ts7 =
        model::task_space_dynamics<7, 3>(m, c, g, ja, Mat<double, 7, 3>::Zero().eval());
    const Vec3 qdd = model::forward_dynamics(omni, q, qd, Vec3(0.01, 0.0, -0.01));
    const Vec3 tf = model::friction_torque<3>(model::kThesisFriction, qd);
    sink += x.p.sum() + ts.inertia.sum() + ts7.gravity.sum() + qdd.sum() + tf.sum();
    sink += model::fk_quaternion<3>(omni.dh_table(), q).p.sum();
    sink += model::dh_geometric_jacobian<3>(omni.dh_table(), q).sum();
  }
  EXPECT_TRUE(std::isfinite(sink));
}

TEST_F(NoHeap, TwoLinkAndScaledModel) {
  const model::TwoLinkPlanar arm;
  const model::ScaledArm<model::TwoLinkPlanar> truth(arm, {2.0, 2.0, 2.0});
  using V2 = Vec<double, 2>;
  using S4 = Vec<double, 4>;
  S4 x(1.0, 1.0, 0.0, 0.0);
  for (int k = 0; k < 100; ++k) {
    x = math::rk4_step(
        [&](double, const S4& s) {
          S4 d;
          d << s.tail<2>(),
              model::forward_dynamics(truth, V2(s.head<2>()), V2(s.tail<2>()), V2::Zero().eval());
          return d;
        },
        k * 1e-3, x, 1e-3);
  }
  EXPECT_TRUE(x.allFinite());
}

TEST_F(NoHeap, MathBuildingBlocks) {
  const auto e = *math::NtsmExponent::from_ratio(7, 5);
  Vec7 s = Vec7::LinSpaced(-1.0, 1.0);
  s = e.pow_alpha(s) + e.pow_one_minus_alpha(s) + math::saturation<double, 7>(s, 0.08);
  auto diff = *math::FilteredDifferentiator<double, 3>::make(0.09, 1e-3);
  math::DelayLine<Vec7, 512> line;
  Vec7 out = Vec7::Zero();
  for (int k = 0; k < 1000; ++k) {
    diff.step(Vec3::Constant(0.001 * k));
    line.push(k * 1'000'000LL, s * k);
    line.interpolate(k * 1'000'000LL - 50'500'000LL, out);
  }
  const Quatd a(0.5, 0.5, 0.5, 0.5);
  const Quatd err = math::quaternion_error<double>(a, math::identity_quat<double>());
  EXPECT_TRUE((out + s).allFinite());
  EXPECT_TRUE(diff.velocity().allFinite());
  EXPECT_TRUE(math::rotation_matrix<double>(err).allFinite());
}

TEST_F(NoHeap, ControlStep) {
  control::JointPd<model::PhantomOmni>::Gains g;
  g.kp = Vec3::Constant(1.0);
  g.kd = Vec3::Constant(0.05);
  const control::JointPd<model::PhantomOmni> pd(model::PhantomOmni(), g);
  Vec3 tau;
  for (int k = 0; k < 100; ++k) {
    pd.step(Vec3(0.0, 0.5, -1.0), Vec3::Zero(), Vec3(0.1, 0.6, -1.1), Vec3::Zero(), tau);
  }
  EXPECT_TRUE(tau.allFinite());
}

TEST_F(NoHeap, SynchronisationControlSteps) {
  // Whole NTSM (full pose) and adaptive NTSM steps with a neighbour and the leader.
  static control::Ntsm<model::PhantomOmni, 7> ntsm(model::PhantomOmni(), control::NtsmConfig{});
  static control::AdaptiveNtsm<model::PhantomOmni, 3> antsm(model::PhantomOmni(),
                                                            control::AdaptiveNtsmConfig{});
  control::FollowerInput<3> in;
  in.q = Vec3(0.1, 0.8, -1.2);
  in.qd = Vec3(0.05, -0.02, 0.01);
  in.neighbour_count = 1;
  in.neighbours[0] = {1.0, control::AgentState{}, 0, true};
  in.leader = {1.0, control::AgentState{}, 0, true};
  double sink = 0.0;
  for (int k = 0; k < 200; ++k) {
    in.now = k * 1'000'000LL;
    in.neighbours[0].sent = in.now - 30'000'000LL;
    sink += ntsm.step(in).tau.sum() + antsm.step(in).tau.sum();
  }
  EXPECT_TRUE(std::isfinite(sink));
}

TEST_F(NoHeap, EstimationAndSelectionSteps) {
  // CD-UKF periods with noise estimation, the energy index, Theorem 4.2 and the NTSM of
  // (4.39) with its estimation-error term, as one arm controller of §4.3 runs them.
  estimation::JointEstimatorConfig<3> c;
  c.substeps = 2;
  c.process_intensity << 0.01, 0.01, 0.01, 0.0, 0.0, 0.0;
  c.adapt_process_noise = true;
  static estimation::JointStateEstimator<model::PhantomOmni> est(model::PhantomOmni(), c);
  static estimation::EnergyIndex<3> energy(estimation::EnergyIndexConfig<3>{});
  control::NtsmConfig nc;
  nc.feedback = control::FeedbackType::kNoSelfDelay;
  nc.velocity_error_bound = 0.01;
  static control::Ntsm<model::PhantomOmni, 3> ntsm(model::PhantomOmni(), nc);
  static control::NeighbourSelector sel(control::SelectionConfig{});
  control::FollowerInput<3> in;
  in.neighbour_count = 2;
  in.neighbours[0] = {1.0, control::AgentState{}, 0, true};
  in.neighbours[1] = {1.0, control::AgentState{}, 0, true};
  in.neighbours[1].state.energy_index = 0.2;
  in.leader = {1.0, control::AgentState{}, 0, true};
  Vec3 tau = Vec3::Zero();
  double sink = 0.0;
  for (int k = 0; k < 300; ++k) {
    in.now = k * 1'000'000LL;
    est.step(Vec3(0.1, 0.8, -1.2) + 1e-3 * Vec3(k % 7, k % 5, k % 3), tau);
    in.q = est.position();
    in.qd = est.velocity();
    energy.accumulate(in.now, in.qd, tau, 1e-3);
    control::FollowerInput<3> gated = in;
    sel.apply(gated);
    tau = ntsm.step(gated).tau;
    sink += tau.sum() + energy.index();
  }
  EXPECT_TRUE(std::isfinite(sink));
}

TEST_F(NoHeap, TeleoperationAndCooperationSteps) {
  // Chapter 6: the slave's estimator and law, the master's predictor, reference and law; chapter
  // 7: a follower's full-pose law and the wrench allocation of Lemma 7.1 for two arms.
  using namespace control;
  static auto estimator = *teleop::ForceEstimator<3>::create(teleop::ForceEstimatorConfig{});
  static auto reference =
      *teleop::ImpedanceReference<3>::create(teleop::ImpedanceConfig<3>{}, Vec3(0.2, 0.0, 0.0));
  teleop::MasterAdaptiveNtsmConfig mc;
  mc.acceleration_filter_s = 0.02;
  static teleop::MasterAdaptiveNtsm<model::PhantomOmni> master(model::PhantomOmni(), mc);
  static teleop::SlaveAdaptiveNtsm<model::PhantomOmni> slave(model::PhantomOmni(),
                                                             teleop::SlaveAdaptiveNtsmConfig{});
  static teleop::ForcePredictor<3> predictor;
  static auto follower =
      *smms::CooperativeNtsm<model::PhantomOmni>::create(model::PhantomOmni(), {});
  static auto allocation = *smms::WrenchAllocation<2>::create(smms::AllocationConfig<2>::equal());
  double sink = 0.0;
  for (int k = 0; k < 200; ++k) {
    const TimeNs now = k * 1'000'000LL;
    const Vec3 q(0.1, 0.8 + 1e-3 * (k % 5), -1.2);
    const Vec3 qd(0.05, -0.02, 0.01);
    const auto e = estimator.step(now, Vec3(0.2, 0.0, 0.05), Vec3::Zero(), Vec3(0.02, 0.0, 0.0));
    teleop::EnvironmentPacket<3> packet;
    packet.theta = e.theta;
    packet.sent = now;
    packet.valid = true;
    predictor.receive(packet);
    const auto f = predictor.step(now, Vec3(0.2, 0.0, 0.05), Vec3::Zero());
    const auto r = reference.step(now, Vec3(0.1, 0.0, 0.0), f.predicted);
    teleop::MasterInput<3> mi;
    mi.now = now;
    mi.q = q;
    mi.qd = qd;
    mi.reference = r.reference;
    const auto mo = master.step(mi);
    teleop::SlaveInput<3> si;
    si.now = now;
    si.q = q;
    si.qd = qd;
    si.master = {1.0, mo.published, now - 300'000'000LL, true};
    sink += mo.tau.sum() + slave.step(si).tau.sum();
    smms::CooperativeNtsmInput<3> ci;
    ci.now = now;
    ci.q = q;
    ci.qd = qd;
    ci.target.weight = 1.0;
    ci.target.valid = true;
    ci.target.motion.pose << 0.2, 0.0, 0.05, 1.0, 0.0, 0.0, 0.0;
    sink += follower.step(ci).tau.sum();
    const auto h = allocation.allocate({Vec3(0.05, 0.0, 0.0), Vec3(-0.05, 0.0, 0.0)},
                                       (Vec6() << 0.0, 0.0, 4.4, 0.0, 0.0, 0.0).finished());
    sink += h.wrench[0].sum();
  }
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace antsm
