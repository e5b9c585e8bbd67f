// The exit codes of the antsm tool (README, "The antsm tool"), one meaning each.
#pragma once

#include <stdexcept>

namespace antsm::sil {

// 0: done; every output written.
inline constexpr int kExitOk = 0;
// 1: a run started and could not finish: an output that could not be written, a data file that
// could not be read, the nodes not coming up; or it finished against the non-finite rule
// (sil/report/non_finite.hpp: a recorded value, the leader or a metric NaN or infinite).
inline constexpr int kExitFailed = 1;
// 2: the command line or the scenario was rejected, also for exceeding a limit (expressions,
// data files, the run's or the sweep's size: sil/scenarios/README.md, "Limits"); nothing was
// run.
inline constexpr int kExitRejected = 2;
// 3: the run finished and its outputs are written, but an agent diverged.
inline constexpr int kExitDiverged = 3;
// 4: some [[case]] or sweep runs failed; the others and the table are written.
inline constexpr int kExitSomeFailed = 4;

// 128 + the signal (130 SIGINT, 143 SIGTERM): stopped by a signal (sil/common/interrupt.hpp);
// the runs that had finished are kept (and a sweep's or case batch's tables list them), the
// runs in flight are removed, no temporary file is left.

// Thrown for what kExitRejected means: a scenario, an override or an option refused before
// anything runs.
class Rejected : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace antsm::sil
