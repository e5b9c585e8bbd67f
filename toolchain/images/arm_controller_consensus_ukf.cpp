// arm-controller-consensus-ukf.elf: the consensus follower of arm-controller-consensus.elf
// with the CD-UKF joint-state estimator of §4.3.1 in the loop (consensus_image.hpp): the
// whole period of a §4.3 arm controller, the boards' samples in, the estimator, the law and
// the command PDO out, against its own budget (toolchain/checks/budgets.toml).
#include "consensus_image.hpp"

namespace {

antsm::image::ArmImage<antsm::image::ConsensusTest<true>> arm_image;  // NOLINT: static storage

}  // namespace

int main() {
  return arm_image.run();
}
