// arm-controller-consensus.elf: the arm controller as a consensus follower (chapters 4-5),
// the adaptive NTSM of (5.15)-(5.17) on the boards' joint samples (consensus_image.hpp).
#include "consensus_image.hpp"

namespace {

antsm::image::ArmImage<antsm::image::ConsensusTest<false>> arm_image;  // NOLINT: static storage

}  // namespace

int main() {
  return arm_image.run();
}
