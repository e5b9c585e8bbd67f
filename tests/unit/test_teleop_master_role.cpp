// The teleop master role (firmware/node/roles/teleop_master_role.hpp) when it is built wrong:
// a sliding-mode master without its impedance reference (6.9) commands no torque.
#include "firmware/node/roles/teleop_master_role.hpp"

#include "firmware/model/phantom_omni.hpp"

#include <gtest/gtest.h>

#include <optional>

namespace antsm::node {
namespace test_teleop_master_role_local {

using Law = control::teleop::MasterAdaptiveNtsm<model::PhantomOmni>;

TEST(TeleopMasterRole, WithoutAReferenceGeneratorItCommandsNoTorque) {
  control::teleop::MasterAdaptiveNtsmConfig c;
  c.kappa.kappa0 = 8.0;
  TeleopMasterRole<model::PhantomOmni, Law> role(model::PhantomOmni(), Law(model::PhantomOmni(), c),
                                                 std::nullopt, ForceFeedback::kPredicted, 2);
  EXPECT_FALSE(role.has_reference());
  role.set_operator_force(Vec3(0.5, 0.0, 0.0));
  for (int k = 0; k < 3; ++k) {
    const Vec3 tau = role.step(JointSample<3>{k * 1'000'000, Vec3(0.0, 0.3, -0.8), Vec3::Zero()});
    EXPECT_EQ(tau, Vec3::Zero()) << k;
  }
}

}  // namespace test_teleop_master_role_local
}  // namespace antsm::node
