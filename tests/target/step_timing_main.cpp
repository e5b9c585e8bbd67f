// The Cortex-M7 timing image: runs the campaign of step_campaign.hpp and reports, per step,
// the worst and the mean instruction count of one period, measured with SysTick under
// QEMU's -icount shift=0 (1 ns of virtual time per instruction, 40 instructions per SysTick
// count at the mps2's 25 MHz: the figures carry +-40 instructions of resolution; the two
// SysTick reads add a few instructions, below that). Output lines, parsed by
// toolchain/checks/wcet_campaign.py:
//   calibration <expected> measured <instructions>
//   step <name> worst <instructions> mean <instructions> periods <n>
// The calibration times a loop of exactly kCalibrationInstructions instructions (two per
// iteration) the same way, so the conversion from SysTick counts is checked on each run.
#include "board.hpp"
#include "step_campaign.hpp"

#include <cstdint>

namespace {

antsm::campaign::Laws laws;  // NOLINT: static storage for the histories
volatile double sink = 0.0;  // NOLINT: keeps the outputs alive

constexpr std::uint32_t kCalibrationInstructions = 100'000;

std::uint32_t calibration_loop() {
  std::uint32_t n = kCalibrationInstructions / 2;
  const std::uint32_t t0 = antsm::board::systick_now();
  asm volatile(
      "1: subs %0, %0, #1 \n"
      "   bne 1b          \n"
      : "+r"(n)
      :
      : "cc");
  const std::uint32_t t1 = antsm::board::systick_now();
  return antsm::board::systick_elapsed(t0, t1) * antsm::board::kInstructionsPerSystickCount;
}

}  // namespace

int main() {
  using namespace antsm;
  board::systick_start();
  board::write("step timing campaign: seed ");
  board::write_hex(static_cast<std::uint32_t>(campaign::kSeed >> 32U));
  board::write_hex(static_cast<std::uint32_t>(campaign::kSeed));
  board::write(", warm-up ");
  board::write_int(campaign::kWarmUp);
  board::write(", measured ");
  board::write_int(campaign::kMeasured);
  board::write(" periods per step\n");
  board::write("calibration ");
  board::write_uint(kCalibrationInstructions);
  board::write(" measured ");
  board::write_uint(calibration_loop());
  board::write("\n");
  for (const campaign::Step step : campaign::kSteps) {
    campaign::Random rng(campaign::kSeed);
    long period = 0;
    const int warm_up = step == campaign::Step::kUkf ? 10 : campaign::kWarmUp;
    for (int k = 0; k < warm_up; ++k) {
      sink = sink + campaign::run_step(laws, step, campaign::draw(rng, period++));
    }
    std::uint32_t worst = 0;
    std::uint64_t total = 0;
    for (int k = 0; k < campaign::kMeasured; ++k) {
      const campaign::Inputs in = campaign::draw(rng, period++);
      const std::uint32_t t0 = board::systick_now();
      sink = sink + campaign::run_step(laws, step, in);
      const std::uint32_t t1 = board::systick_now();
      const std::uint32_t n = board::systick_elapsed(t0, t1) * board::kInstructionsPerSystickCount;
      worst = n > worst ? n : worst;
      total += n;
    }
    board::write("step ");
    board::write(campaign::name_of(step));
    board::write(" worst ");
    board::write_uint(worst);
    board::write(" mean ");
    board::write_uint(total / static_cast<std::uint64_t>(campaign::kMeasured));
    board::write(" periods ");
    board::write_int(campaign::kMeasured);
    board::write("\n");
  }
  board::write("stack high-water ");
  board::write_uint(board::stack_high_water_bytes());
  board::write(" of ");
  board::write_uint(board::stack_reserved_bytes());
  board::write(" bytes\n");
  return 0;
}
