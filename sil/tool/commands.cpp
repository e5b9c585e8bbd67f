#include "sil/tool/commands.hpp"

#include "sil/canopen/eds.hpp"
#include "sil/common/data_dir.hpp"
#include "sil/common/interrupt.hpp"
#include "sil/report/atomic_file.hpp"
#include "sil/report/can_capture.hpp"
#include "sil/report/case_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"
#include "sil/tool/batch.hpp"
#include "sil/tool/exit_codes.hpp"
#include "sil/tool/preflight.hpp"
#include "sil/tool/progress.hpp"
#include "sil/tool/run_scenario.hpp"
#include "sil/tool/scenario_list.hpp"
#include "sil/tool/sweep.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace antsm::sil {

namespace {

namespace fs = std::filesystem;

// Everything that goes wrong while reading the scenario is the user's input being refused.
Scenario load_or_reject(const std::string& arg, const std::vector<std::string>& sets) {
  try {
    return load_scenario(resolve_scenario(arg), sets);
  } catch (const std::exception& e) {
    throw Rejected(e.what());
  }
}

void print_json(const toml::table& t) {
  std::cout << toml::json_formatter{t} << "\n";
}

toml::table agent_json(const AgentResult& a) {
  return toml::table{
      {"name", a.name},
      {"diverged", a.diverged},
      {"error_m", toml::table{{"mean", a.error.mean},
                              {"median", a.error.median},
                              {"q1", a.error.q1},
                              {"q3", a.error.q3},
                              {"outliers", static_cast<int64_t>(a.error.outliers)}}}};
}

// The [[case]] batch before any case runs: every case's overrides load, the output folder can
// be written and no case folder is in the way.
std::vector<BatchJob> case_jobs(const Scenario& sc, const RunRequest& rq,
                                std::vector<CaseResult>& results) {
  check_output_folder("--out", rq.out);
  std::vector<BatchJob> batch;
  for (std::size_t i = 0; i < sc.cases.size(); ++i) {
    std::ostringstream dir;
    dir << "case-" << std::setw(2) << std::setfill('0') << i + 1 << "-" << slug(sc.cases[i].name);
    results[i].dir = dir.str();
    std::vector<std::string> case_sets = rq.sets;
    case_sets.insert(case_sets.end(), sc.cases[i].sets.begin(), sc.cases[i].sets.end());
    try {
      (void)load_scenario(sc.file, case_sets);
    } catch (const std::exception& e) {
      throw Rejected("[[case]] \"" + sc.cases[i].name + "\": " + e.what());
    }
    check_run_folder("--out", rq.out / results[i].dir);
    batch.push_back({case_sets, rq.out / results[i].dir});
  }
  return batch;
}

// Runs every [[case]] of a scenario (in parallel) and writes the combined report.
int run_cases(const Scenario& sc, const RunRequest& rq, OutputMode mode) {
  std::vector<CaseResult> results(sc.cases.size());
  const std::vector<BatchJob> batch = case_jobs(sc, rq, results);
  const auto outcomes =
      run_batch(sc.file, batch, rq.jobs, rq.plots, mode == OutputMode::kText, "cases " + sc.name);
  int failures = 0;
  toml::array cases;
  std::size_t interrupted = 0;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    results[i].ok = outcomes[i].ok;
    results[i].interrupted = outcomes[i].interrupted;
    results[i].error = outcomes[i].interrupted ? "interrupted" : outcomes[i].error;
    interrupted += outcomes[i].interrupted ? 1U : 0U;
    results[i].metrics = outcomes[i].metrics;
    failures += outcomes[i].ok || outcomes[i].interrupted ? 0 : 1;
    cases.push_back(toml::table{{"name", sc.cases[i].name},
                                {"dir", (rq.out / results[i].dir).string()},
                                {"ok", outcomes[i].ok},
                                {"error", outcomes[i].error}});
  }
  write_case_report(sc, results, rq.out);
  if (const int sig = interrupt_signal(); sig != 0) {
    throw Interrupted(sig, "cases of " + sc.name + " interrupted by " + signal_name(sig) + ": " +
                               std::to_string(outcomes.size() - interrupted) + " of " +
                               std::to_string(outcomes.size()) + " cases finished (" +
                               std::to_string(failures) + " failed), kept in " + rq.out.string() +
                               " with the combined report " + (rq.out / "report.md").string() +
                               "; " + std::to_string(interrupted) + " abandoned, no folder");
  }
  const int code = failures > 0 ? kExitSomeFailed : kExitOk;
  if (mode == OutputMode::kJson) {
    print_json(toml::table{{"command", "run"},
                           {"scenario", sc.name},
                           {"file", sc.file},
                           {"out", rq.out.string()},
                           {"report", (rq.out / "report.md").string()},
                           {"cases", cases},
                           {"failed", failures},
                           {"exit_code", code}});
  } else if (mode == OutputMode::kText) {
    std::cout << sc.name << ": " << sc.cases.size() << " cases, " << failures << " failed\n"
              << "  report: " << (rq.out / "report.md").string() << "\n";
  }
  return code;
}

// --capture FILE: one capture per arm bus (FILE itself for a single arm, else FILE's stem with
// "-<arm>" before the extension).
fs::path capture_path(const fs::path& file, const Scenario& sc, const std::string& arm) {
  if (sc.arms.size() == 1) {
    return file;
  }
  fs::path p = file;
  p.replace_filename(file.stem().string() + "-" + arm + file.extension().string());
  return p;
}

// The scenario of one run: the file, or one of its [[case]]s.
Scenario single_run_scenario(const Scenario& sc, const RunRequest& rq) {
  if (!rq.capture.empty() && !sc.cases.empty() && rq.only_case.empty()) {
    throw Rejected("--capture " + rq.capture.string() + ": " + sc.file + " has " +
                   std::to_string(sc.cases.size()) +
                   " cases; expected a single run (choose one with --case)");
  }
  Scenario one = sc;
  if (!rq.only_case.empty()) {
    const auto it = std::ranges::find(sc.cases, rq.only_case, &CaseSpec::name);
    if (it == sc.cases.end()) {
      throw Rejected(sc.file + ": no [[case]] named \"" + rq.only_case + "\"");
    }
    std::vector<std::string> case_sets = rq.sets;
    case_sets.insert(case_sets.end(), it->sets.begin(), it->sets.end());
    one = load_or_reject(sc.file, case_sets);
  }
  if (!rq.capture.empty() && one.wiring != Wiring::kNodes) {
    throw Rejected("--capture " + rq.capture.string() + ": " + one.file +
                   " has scenario.wiring = \"direct\" (no CAN bus to capture); expected "
                   "\"nodes\"");
  }
  return one;
}

void print_run_text(const Scenario& sc, const RunResult& r, const fs::path& out) {
  std::cout << sc.name << ": " << std::fixed << std::setprecision(2) << r.simulated_s
            << " s simulated in " << r.wall_s << " s (" << std::setprecision(0)
            << r.simulated_s / r.wall_s << "x real time)\n";
  for (const auto& a : r.agents) {
    std::cout << "  " << std::left << std::setw(8) << a.name << std::scientific
              << std::setprecision(3) << " error mean " << a.error.mean << " m, median "
              << a.error.median << " m, IQR [" << a.error.q1 << ", " << a.error.q3
              << "] m, outliers " << a.error.outliers << (a.diverged ? "  DIVERGED" : "") << "\n";
  }
  std::cout << "  report: " << (out / "report.md").string() << "\n";
}

void print_run_json(const Scenario& sc, const RunResult& r, const fs::path& out,
                    const std::vector<std::unique_ptr<CanCapture>>& captures, int code) {
  toml::array agents;
  for (const auto& a : r.agents) {
    agents.push_back(agent_json(a));
  }
  toml::array caps;
  for (const auto& c : captures) {
    caps.push_back(
        toml::table{{"file", c->path().string()}, {"frames", static_cast<int64_t>(c->frames())}});
  }
  print_json(toml::table{{"command", "run"},
                         {"scenario", sc.name},
                         {"file", sc.file},
                         {"out", out.string()},
                         {"report", (out / "report.md").string()},
                         {"simulated_s", r.simulated_s},
                         {"wall_s", r.wall_s},
                         {"agents", agents},
                         {"captures", caps},
                         {"exit_code", code}});
}

}  // namespace

int cmd_eds(const std::string& device, const std::string& format, const fs::path& out) {
  const std::string text = format == "md" ? device_markdown(device) : device_eds(device);
  if (out.empty()) {
    std::cout << text;
  } else {
    write_file_atomically(out, text);
  }
  return kExitOk;
}

int cmd_list(OutputMode mode) {
  const std::vector<ScenarioEntry> entries = bundled_scenarios();
  if (mode == OutputMode::kJson) {
    toml::array list;
    for (const auto& e : entries) {
      list.push_back(toml::table{{"name", e.name}, {"title", e.title}, {"file", e.file.string()}});
    }
    print_json(toml::table{{"command", "list"}, {"scenarios", list}});
  } else if (mode == OutputMode::kText) {
    print_scenario_list(std::cout, entries, output_width());
  }
  return kExitOk;
}

int cmd_check(const std::string& scenario, const std::vector<std::string>& sets, OutputMode mode) {
  const Scenario sc = load_or_reject(scenario, sets);
  const std::string description = kind_of(sc).describe(sc);
  if (mode == OutputMode::kJson) {
    print_json(toml::table{{"command", "check"},
                           {"file", sc.file},
                           {"scenario", sc.name},
                           {"arms", static_cast<int64_t>(sc.arms.size())},
                           {"cases", static_cast<int64_t>(sc.cases.size())},
                           {"duration_s", sc.duration_s},
                           {"control_hz", 1.0 / sc.control_period_s},
                           {"physics_hz", 1.0 / sc.physics_step_s},
                           {"description", description}});
  } else if (mode == OutputMode::kText) {
    std::cout << sc.file << ": ok\n  " << sc.name << ": " << sc.arms.size() << " arm(s), "
              << sc.duration_s << " s at " << 1.0 / sc.control_period_s << " Hz control, "
              << 1.0 / sc.physics_step_s << " Hz physics\n  " << description << "\n";
  }
  return kExitOk;
}

int cmd_run(RunRequest rq, OutputMode mode) {
  const Scenario file_sc = load_or_reject(rq.scenario, rq.sets);
  if (rq.out.empty()) {
    rq.out = fs::path("out") / file_sc.name;
  }
  if (!file_sc.cases.empty() && rq.only_case.empty() && rq.capture.empty()) {
    return run_cases(file_sc, rq, mode);
  }
  const Scenario sc = single_run_scenario(file_sc, rq);
  check_run_folder("--out", rq.out);
  if (!rq.capture.empty()) {
    check_output_file("--capture", rq.capture);
  }
  std::vector<std::unique_ptr<CanCapture>> captures;
  BusTapFactory taps;
  if (!rq.capture.empty()) {
    taps = [&](const std::string& arm) {
      captures.push_back(std::make_unique<CanCapture>(capture_path(rq.capture, sc, arm), arm));
      CanCapture* c = captures.back().get();
      return [c](const hal::Frame& f) { c->write(f); };
    };
  }
  const bool existed = fs::exists(rq.out);
  RunResult r;
  try {
    Progress bar("run " + sc.name, mode == OutputMode::kText);
    r = run_scenario(
        sc, rq.out, rq.plots && sc.plots,
        [&](double f) {
          std::ostringstream d;
          d << std::fixed << std::setprecision(1) << f * sc.duration_s << "/" << sc.duration_s
            << " s";
          bar.update(f, d.str());
        },
        taps);
  } catch (const Interrupted& e) {
    throw Interrupted(
        e.signal_number(),
        "run " + sc.name + " interrupted by " + signal_name(e.signal_number()) +
            ": abandoned, nothing written; " +
            (existed ? rq.out.string() + " is as it was" : "no " + rq.out.string() + " created"));
  }
  for (auto& c : captures) {
    c->commit();
    if (mode == OutputMode::kText) {
      std::cout << "  capture: " << c->path().string() << " (" << c->frames()
                << " CAN frames, LINKTYPE_CAN_SOCKETCAN; the nodes' clock: boot-up at 0, "
                   "scenario t = 0 after the enable sequence)\n";
    }
  }
  const bool diverged = std::ranges::any_of(r.agents, &AgentResult::diverged);
  const int code = diverged ? kExitDiverged : kExitOk;
  if (mode == OutputMode::kJson) {
    print_run_json(sc, r, rq.out, captures, code);
  } else if (mode == OutputMode::kText) {
    print_run_text(sc, r, rq.out);
  }
  return code;
}

int cmd_sweep(SweepOptions& sw, OutputMode mode) {
  Scenario sc;
  try {
    sw.scenario = resolve_scenario(sw.scenario);
    sc = load_scenario(sw.scenario, sw.sets);
  } catch (const std::exception& e) {
    throw Rejected(e.what());
  }
  if (sw.out.empty()) {
    const std::string shard = sw.shard_count > 1 ? "-shard" + std::to_string(sw.shard_index) +
                                                       "of" + std::to_string(sw.shard_count)
                                                 : "";
    sw.out = fs::path("out") / (sc.name + "-sweep" + shard);
  }
  sw.progress = mode == OutputMode::kText;
  check_output_folder("--out", sw.out);
  const SweepCounts n = run_sweep(sw);
  if (const int sig = interrupt_signal(); sig != 0) {
    throw Interrupted(sig, "sweep interrupted by " + signal_name(sig) + ": " +
                               std::to_string(n.runs - n.interrupted) + " of " +
                               std::to_string(n.runs) + " runs finished (" +
                               std::to_string(n.failed) + " failed), kept in " +
                               (sw.out / "runs").string() + "; " + std::to_string(n.interrupted) +
                               " abandoned (status interrupted, no folder); the tables " +
                               (sw.out / "table.csv").string() + " and table.md list them all");
  }
  const auto failures = static_cast<int64_t>(n.failed);
  const int code = failures > 0 ? kExitSomeFailed : kExitOk;
  if (mode == OutputMode::kJson) {
    print_json(toml::table{{"command", "sweep"},
                           {"scenario", sc.name},
                           {"file", sw.scenario},
                           {"out", sw.out.string()},
                           {"table_csv", (sw.out / "table.csv").string()},
                           {"table_md", (sw.out / "table.md").string()},
                           {"failed", failures},
                           {"exit_code", code}});
  } else if (mode == OutputMode::kText) {
    std::cout << "sweep: " << (sw.out / "table.md").string()
              << (failures > 0 ? " (with failures)" : "") << "\n";
  }
  return code;
}

}  // namespace antsm::sil
