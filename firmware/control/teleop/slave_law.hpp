// What both chapter-6 slave laws (slave_adaptive_ntsm.hpp and its NTSM baseline,
// ntsm_no_self_delay.hpp) do with their SlaveInput, between the law core and their own terms:
// a non-finite input is rejected (finite_slave_input), the measured environment force enters
// u when the law compensates it (the + f_e of (6.18) and (3.37)), and the published
// acceleration (5.8) is that of the torque left acting on the arm by the environment's
// reaction -f_e.
#pragma once

#include "firmware/control/sliding_law_core.hpp"
#include "firmware/control/teleop/slave_input.hpp"
#include "firmware/control/teleop/sliding_law.hpp"

#include <cstddef>
#include <utility>

namespace antsm::control::teleop {

template <typename Impl, model::ArmModel A, typename Config, typename Output,
          std::size_t HistoryCapacity = 0>
class SlaveLaw : public SlidingLawCore<Impl, TeleopSpace<A>, Config, SlaveInput<A::kDof>, Output,
                                       HistoryCapacity> {
 public:
  // Public for the same reason as SlidingLawCore's: the slave laws inherit it.
  // NOLINTNEXTLINE(bugprone-crtp-constructor-accessibility)
  SlaveLaw(A nominal, const Config& config)
      : SlaveLaw::SlidingLawCore(std::move(nominal), config) {}

 protected:
  using Step = typename SlaveLaw::Step;

  static bool finite_input(const SlaveInput<A::kDof>& in) {
    return finite_slave_input<A::kDof>(in);
  }

  Vec3 wrench(const SlaveInput<A::kDof>& in) const {
    return this->config().environment_compensation ? in.f_e : Vec3::Zero();
  }

  static typename A::JointVector acting_torque(const Step& st, const typename A::JointVector& tau) {
    return tau - st.jac.j.transpose() * st.in.f_e;
  }
};

}  // namespace antsm::control::teleop
