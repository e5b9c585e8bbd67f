#include "sil/sim/leader.hpp"

#include "firmware/model/analytic_jacobian.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"

namespace antsm::sil {

namespace {

template <typename A>
control::AgentState joint_state(const A& arm, const typename A::JointVector& q,
                                const typename A::JointVector& qd,
                                const typename A::JointVector& qdd) {
  constexpr int kDof = A::kDof;
  const model::Pose x = arm.forward_kinematics(q);
  const auto j = arm.geometric_jacobian(q);
  const auto ja = model::analytic_jacobian<kDof>(j, x.xi);
  const Vec7 xd = ja * qd;
  const Quatd xi_dot = xd.tail<4>();
  const auto ja_dot = model::analytic_jacobian_derivative<kDof>(
      j, arm.geometric_jacobian_derivative(q, qd), x.xi, xi_dot);
  control::AgentState s;
  s.pose = x.stacked();
  s.pose_rate = xd;
  s.pose_accel = ja * qdd + ja_dot * qd;
  return s;
}

}  // namespace

LeaderTrajectory::LeaderTrajectory(LeaderSpec spec) : spec_(std::move(spec)) {
  const auto& src = spec_.kind == LeaderKind::kJoint ? spec_.joint : spec_.position;
  for (const auto& e : src) {
    d1_.push_back(e.derivative());
    d2_.push_back(d1_.back().derivative());
  }
  if (spec_.kind == LeaderKind::kCsv) {
    const auto& s = spec_.samples;
    tangents_.resize(s.size());
    for (std::size_t k = 0; k < s.size(); ++k) {
      const std::size_t a = k == 0 ? 0 : k - 1;
      const std::size_t b = k + 1 == s.size() ? k : k + 1;
      tangents_[k] = (s[b].p - s[a].p) / (s[b].t_s - s[a].t_s);
    }
  }
}

void LeaderTrajectory::joints(double t, Vec3& q, Vec3& qd) const {
  q.setZero();
  qd.setZero();
  for (std::size_t k = 0; k < spec_.joint.size(); ++k) {
    q(static_cast<int>(k)) = spec_.joint[k](t);
    qd(static_cast<int>(k)) = d1_[k](t);
  }
}

control::AgentState LeaderTrajectory::from_joints(double t) const {
  Vec3 q;
  Vec3 qd;
  joints(t, q, qd);
  Vec3 qdd = Vec3::Zero();
  for (std::size_t k = 0; k < spec_.joint.size(); ++k) {
    qdd(static_cast<int>(k)) = d2_[k](t);
  }
  if (spec_.arm == ArmKind::kOmni) {
    return joint_state(model::PhantomOmni(), q, qd, qdd);
  }
  using V2 = Vec<double, 2>;
  return joint_state(model::TwoLinkPlanar(), V2(q.head<2>()), V2(qd.head<2>()), V2(qdd.head<2>()));
}

control::AgentState LeaderTrajectory::from_task(double t) const {
  control::AgentState s;
  for (int k = 0; k < 3; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    s.pose(k) = spec_.position[uk](t);
    s.pose_rate(k) = d1_[uk](t);
    s.pose_accel(k) = d2_[uk](t);
  }
  return s;
}

control::AgentState LeaderTrajectory::from_samples(double t) const {
  const auto& s = spec_.samples;
  control::AgentState out;
  if (t <= s.front().t_s || t >= s.back().t_s) {
    out.pose.head<3>() = t <= s.front().t_s ? s.front().p : s.back().p;
    return out;
  }
  std::size_t k = 0;
  std::size_t hi = s.size() - 1;
  while (hi - k > 1) {  // bisection for the interval [t_k, t_k+1] holding t
    const std::size_t mid = (k + hi) / 2;
    (s[mid].t_s <= t ? k : hi) = mid;
  }
  const double h = s[k + 1].t_s - s[k].t_s;
  const double u = (t - s[k].t_s) / h;
  const double u2 = u * u;
  const double u3 = u2 * u;
  const Vec3& p0 = s[k].p;
  const Vec3& p1 = s[k + 1].p;
  const Vec3 m0 = tangents_[k] * h;
  const Vec3 m1 = tangents_[k + 1] * h;
  out.pose.head<3>() = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 +
                       (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
  out.pose_rate.head<3>() = ((6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * m0 +
                             (-6 * u2 + 6 * u) * p1 + (3 * u2 - 2 * u) * m1) /
                            h;
  out.pose_accel.head<3>() =
      ((12 * u - 6) * p0 + (6 * u - 4) * m0 + (-12 * u + 6) * p1 + (6 * u - 2) * m1) / (h * h);
  return out;
}

control::AgentState LeaderTrajectory::at(double t) const {
  switch (spec_.kind) {
    case LeaderKind::kJoint:
      return from_joints(t);
    case LeaderKind::kTask:
      return from_task(t);
    case LeaderKind::kCsv:
      return from_samples(t);
  }
  return {};
}

}  // namespace antsm::sil
