// fuzz_scenario: the SIL scenario loader (load_scenario, sil/scenario/scenario.hpp) on
// arbitrary text, with arbitrary --set overrides, and a short run of what it loads. The
// loader's entry point reads a file, so each input is written once to a private directory on
// tmpfs ($ANTSM_FUZZ_TMPDIR, else /dev/shm, else $TMPDIR; a crash leaves it behind, hence the
// first); relative data-file names in the scenario resolve inside that directory. Data files
// under /dev/ or /proc/ are fuzzed like any other: the loader refuses what is not a regular
// file, or larger than its limits, before reading it (sil/common/data_file.hpp).
// Checks:
//  - the only exception that escapes the loader is ScenarioError, with a non-empty message
//    (toml++, expression, graph, data-file and standard-library errors must all arrive
//    translated);
//  - no crash, sanitizer report, hang or runaway allocation (libFuzzer's -timeout and
//    -rss_limit_mb), whatever the input's expressions (nesting, length, derivatives),
//    durations and data files;
//  - a scenario that loads satisfies the cross-checks the loader documents: at least one
//    arm, one leader weight per arm (consensus runs), a control period that is a whole
//    multiple of the physics step, a metrics window inside the run;
//  - and runs: the size check of its full length (sil/sim/run_size.hpp) either passes or
//    refuses it with RunTooLarge naming the key; then its first kSimulatedS seconds (at most;
//    physics as is) run through the engine with no exception, record exactly the rows
//    reserved for them, and the non-finite rule (sil/report/non_finite.hpp) judges them
//    without an exception.
// Known issues (ANTSM_FUZZ_KNOWN_ISSUES, see fuzz_support.hpp) skip the inputs that reach
// them: "case-grid-expansion" (inputs with [[case_grid]]), "alpha-ratio-overflow" (inputs
// with "alpha" and a number of 10 or more digits).
// Input: TOML text of at most kMaxInput bytes (run_fuzz.sh sets -max_len to it). Lines that
// start with "#!set " (TOML comments) are also passed to the loader as --set overrides, e.g.
// "#!set network.delay.mean_s=0.1".
#include "sil/report/non_finite.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/run_kind.hpp"
#include "sil/sim/run_size.hpp"
#include "sil/sim/simulation.hpp"
#include "tests/fuzz/fuzz_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <variant>
#include <vector>

namespace {

constexpr std::size_t kMaxInput = 20000;  // room for an expression beyond kMaxExpressionChars
constexpr double kSimulatedS = 0.01;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\nfuzz_scenario: invariant violated: %s\n", what.c_str());
  std::abort();
}

// A private directory, created at the first input and removed at exit.
const std::string& scenario_path() {
  static const std::string path = [] {
    const char* given = std::getenv("ANTSM_FUZZ_TMPDIR");  // run_fuzz.sh: removed at its end
    const char* tmp = std::getenv("TMPDIR");
    std::string base = given != nullptr                            ? given
                       : std::filesystem::is_directory("/dev/shm") ? "/dev/shm"
                       : tmp != nullptr                            ? tmp
                                                                   : "/tmp";
    std::string dir = base + "/antsm-fuzz-scenario-XXXXXX";
    if (mkdtemp(dir.data()) == nullptr) {
      fail("cannot create a directory under " + base);
    }
    static const std::string owned = dir;
    std::atexit([] { std::filesystem::remove_all(owned); });
    return dir + "/scenario.toml";
  }();
  return path;
}

std::vector<std::string> overrides(std::string_view text) {
  std::vector<std::string> out;
  constexpr std::string_view kTag = "#!set ";
  for (std::size_t at = 0; at < text.size();) {
    std::size_t end = text.find('\n', at);
    end = end == std::string_view::npos ? text.size() : end;
    const std::string_view line = text.substr(at, end - at);
    if (line.substr(0, kTag.size()) == kTag) {
      out.emplace_back(line.substr(kTag.size()));
    }
    at = end + 1;
  }
  return out;
}

bool has_long_number(std::string_view text) {
  std::size_t run = 0;
  for (char c : text) {
    run = c >= '0' && c <= '9' ? run + 1 : 0;
    if (run >= 10) {
      return true;
    }
  }
  return false;
}

bool skipped(std::string_view text) {
  using antsm::fuzz::known_issue;
  const bool grid = text.find("case_grid") != std::string_view::npos;
  const bool alpha = text.find("alpha") != std::string_view::npos && has_long_number(text);
  return (grid && known_issue("case-grid-expansion")) ||
         (alpha && known_issue("alpha-ratio-overflow"));
}

void check_loaded(const antsm::sil::Scenario& s) {
  const bool consensus = std::holds_alternative<antsm::sil::ConsensusSpec>(s.run);
  if (s.arms.empty() || (consensus && s.arms.size() != s.network.leader_weights.size())) {
    fail("loaded with " + std::to_string(s.arms.size()) + " arms and " +
         std::to_string(s.network.leader_weights.size()) + " leader weights");
  }
  const double ratio = s.control_period_s / s.physics_step_s;
  if (!(ratio >= 1.0) || std::fabs(ratio - std::round(ratio)) > 1e-9) {
    fail("control period " + std::to_string(s.control_period_s) + " is not a multiple of " +
         std::to_string(s.physics_step_s));
  }
  if (!(s.metrics_from_s < s.metrics_to_s) || s.metrics_to_s > s.duration_s) {
    fail("metrics window [" + std::to_string(s.metrics_from_s) + ", " +
         std::to_string(s.metrics_to_s) + "] in a run of " + std::to_string(s.duration_s));
  }
}

// The size check of the whole run, then its first kSimulatedS seconds.
void simulate_briefly(antsm::sil::Scenario s) {
  using namespace antsm::sil;
  try {
    check_run_size(s, std::nullopt, kind_of(s).window_values(s));
  } catch (const RunTooLarge& e) {
    if (std::string_view(e.what()).find("scenario.duration_s") == std::string_view::npos) {
      fail(std::string("RunTooLarge without the key: ") + e.what());
    }
  }
  s.duration_s = std::min(s.duration_s, kSimulatedS);
  s.metrics_from_s = 0.0;
  s.metrics_to_s = s.duration_s;
  try {
    Simulation sim(std::move(s));
    sim.run();
    if (sim.timeseries().row_count() != recorded_rows(sim.scenario())) {
      fail("recorded " + std::to_string(sim.timeseries().row_count()) + " rows, reserved " +
           std::to_string(recorded_rows(sim.scenario())));
    }
    const auto finding = non_finite_finding(sim.scenario(), sim.result(), sim.timeseries());
    if (finding && finding->empty()) {
      fail("a non-finite finding without a message");
    }
  } catch (const std::exception& e) {
    fail(std::string("the run of a loaded scenario threw ") + typeid(e).name() + ": " + e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) {
    return -1;
  }
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (skipped(text)) {
    return -1;
  }
  static const bool verbose = std::getenv("ANTSM_FUZZ_VERBOSE") != nullptr;
  const std::string& path = scenario_path();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) {
      fail("cannot write " + path);
    }
  }
  std::optional<antsm::sil::Scenario> loaded;
  try {
    loaded = antsm::sil::load_scenario(path, overrides(text));
    check_loaded(*loaded);
    if (verbose) {
      std::fprintf(stderr, "loaded\n");
    }
  } catch (const antsm::sil::ScenarioError& e) {
    if (verbose) {
      std::fprintf(stderr, "ScenarioError: %s\n", e.what());
    }
    if (std::string_view(e.what()).empty()) {
      fail("ScenarioError without a message");
    }
  } catch (const std::exception& e) {
    fail(std::string("an exception other than ScenarioError escaped: ") + typeid(e).name() + ": " +
         e.what());
  } catch (...) {
    fail("a non-standard exception escaped");
  }
  if (loaded) {
    simulate_briefly(std::move(*loaded));
  }
  return 0;
}
