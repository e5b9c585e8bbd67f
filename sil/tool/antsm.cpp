// antsm: the SIL command-line tool.
//   antsm run SCENARIO [--set key=value ...] [--out DIR] [--no-plots]
//   antsm sweep SCENARIO --vary key=v1,v2,... [--repeat N] [--jobs N] [--shard K/N] [--out DIR]
//   antsm list
//   antsm check SCENARIO [--set key=value ...]
// SCENARIO is a path or the name of a bundled scenario (sil/scenarios/NAME.toml).
#include "sil/canopen/eds.hpp"
#include "sil/common/source_dir.hpp"
#include "sil/report/atomic_file.hpp"
#include "sil/report/can_capture.hpp"
#include "sil/report/case_report.hpp"
#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/simulation.hpp"
#include "sil/tool/batch.hpp"
#include "sil/tool/bus_load_report.hpp"
#include "sil/tool/progress.hpp"
#include "sil/tool/run_scenario.hpp"
#include "sil/tool/sweep.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

namespace {

namespace fs = std::filesystem;
using antsm::sil::Scenario;

fs::path bundled_dir() {
  return antsm::sil::source_dir() / "sil" / "scenarios";
}

std::string resolve_scenario(const std::string& arg) {
  if (fs::exists(arg)) {
    return arg;
  }
  const fs::path bundled = bundled_dir() / (arg + ".toml");
  if (fs::exists(bundled)) {
    return fs::proximate(bundled).string();  // relative to the working directory if possible
  }
  throw antsm::sil::ScenarioError("no scenario file '" + arg +
                                  "' and no bundled scenario of that name (see `antsm list`)");
}

// First comment block of a scenario file, for `antsm list`.
std::string header_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    if (line.starts_with("# ")) {
      return line.substr(2);
    }
  }
  return "";
}

// The EDS (CiA 306) or the Markdown table of a device, from its table of objects.
int cmd_eds(const std::string& device, const std::string& format, const fs::path& out) {
  const std::string text =
      format == "md" ? antsm::sil::device_markdown(device) : antsm::sil::device_eds(device);
  if (out.empty()) {
    std::cout << text;
  } else {
    antsm::sil::write_file_atomically(out, text);
  }
  return 0;
}

int cmd_list() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(bundled_dir())) {
    if (e.path().extension() == ".toml") {
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::cout << std::left << std::setw(26) << f.stem().string() << header_line(f) << "\n";
  }
  return 0;
}

int cmd_check(const std::string& scenario, const std::vector<std::string>& sets) {
  const Scenario sc = antsm::sil::load_scenario(resolve_scenario(scenario), sets);
  std::cout << sc.file << ": ok\n  " << sc.name << ": " << sc.arms.size() << " arm(s), "
            << sc.duration_s << " s at " << 1.0 / sc.control_period_s << " Hz control, "
            << 1.0 / sc.physics_step_s << " Hz physics\n";
  std::cout << "  " << antsm::sil::kind_of(sc).describe(sc) << "\n";
  return 0;
}

// Runs every [[case]] of a scenario (in parallel) and writes the combined report.
int run_cases(const Scenario& sc, const std::vector<std::string>& sets, const fs::path& out,
              bool plots, int jobs) {
  std::vector<antsm::sil::BatchJob> batch;
  std::vector<antsm::sil::CaseResult> results(sc.cases.size());
  for (std::size_t i = 0; i < sc.cases.size(); ++i) {
    std::ostringstream dir;
    dir << "case-" << std::setw(2) << std::setfill('0') << i + 1 << "-"
        << antsm::sil::slug(sc.cases[i].name);
    results[i].dir = dir.str();
    std::vector<std::string> case_sets = sets;
    case_sets.insert(case_sets.end(), sc.cases[i].sets.begin(), sc.cases[i].sets.end());
    batch.push_back({case_sets, out / results[i].dir});
  }
  const auto outcomes =
      antsm::sil::run_batch(sc.file, batch, jobs, plots, true, "cases " + sc.name);
  int failures = 0;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    results[i].ok = outcomes[i].ok;
    results[i].error = outcomes[i].error;
    results[i].metrics = outcomes[i].metrics;
    failures += outcomes[i].ok ? 0 : 1;
  }
  antsm::sil::write_case_report(sc, results, out);
  std::cout << sc.name << ": " << sc.cases.size() << " cases, " << failures << " failed\n"
            << "  report: " << (out / "report.md").string() << "\n";
  return failures > 0 ? 4 : 0;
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

int cmd_run(const std::string& scenario, const std::vector<std::string>& sets, fs::path out,
            bool plots, const std::string& only_case, int jobs, const fs::path& capture) {
  Scenario sc = antsm::sil::load_scenario(resolve_scenario(scenario), sets);
  if (out.empty()) {
    out = fs::path("out") / sc.name;
  }
  if (!capture.empty() && !sc.cases.empty() && only_case.empty()) {
    throw antsm::sil::ScenarioError("--capture " + capture.string() + ": " + sc.file + " has " +
                                    std::to_string(sc.cases.size()) +
                                    " cases; expected a single run (choose one with --case)");
  }
  if (!sc.cases.empty() && only_case.empty()) {
    return run_cases(sc, sets, out, plots, jobs);
  }
  if (!only_case.empty()) {
    const auto it = std::find_if(sc.cases.begin(), sc.cases.end(),
                                 [&](const auto& c) { return c.name == only_case; });
    if (it == sc.cases.end()) {
      throw antsm::sil::ScenarioError(sc.file + ": no [[case]] named \"" + only_case + "\"");
    }
    std::vector<std::string> case_sets = sets;
    case_sets.insert(case_sets.end(), it->sets.begin(), it->sets.end());
    sc = antsm::sil::load_scenario(sc.file, case_sets);
  }
  if (!capture.empty() && sc.wiring != antsm::sil::Wiring::kNodes) {
    throw antsm::sil::ScenarioError("--capture " + capture.string() + ": " + sc.file +
                                    " has scenario.wiring = \"direct\" (no CAN bus to capture); "
                                    "expected \"nodes\"");
  }
  std::vector<std::unique_ptr<antsm::sil::CanCapture>> captures;
  antsm::sil::BusTapFactory taps;
  if (!capture.empty()) {
    taps = [&](const std::string& arm) {
      captures.push_back(
          std::make_unique<antsm::sil::CanCapture>(capture_path(capture, sc, arm), arm));
      antsm::sil::CanCapture* c = captures.back().get();
      return [c](const antsm::hal::Frame& f) { c->write(f); };
    };
  }
  antsm::sil::RunResult r;
  {
    antsm::sil::Progress bar("run " + sc.name);
    r = antsm::sil::run_scenario(
        sc, out, plots && sc.plots,
        [&](double f) {
          std::ostringstream d;
          d << std::fixed << std::setprecision(1) << f * sc.duration_s << "/" << sc.duration_s
            << " s";
          bar.update(f, d.str());
        },
        taps);
  }
  for (auto& c : captures) {
    c->commit();
    std::cout << "  capture: " << c->path().string() << " (" << c->frames()
              << " CAN frames, LINKTYPE_CAN_SOCKETCAN; the nodes' clock: boot-up at 0, "
                 "scenario t = 0 after the enable sequence)\n";
  }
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
  bool diverged = false;
  for (const auto& a : r.agents) {
    diverged = diverged || a.diverged;
  }
  return diverged ? 3 : 0;
}

CLI::App* add_bus_load_command(CLI::App& app, antsm::protocol::BusConfig& bus, double& limit) {
  auto* c = app.add_subcommand("bus-load", "worst-case CAN bus load of one arm");
  c->add_option("--joints", bus.joints, "joint boards on the bus")->check(CLI::Range(1, 64));
  c->add_option("--rate", bus.control_rate_hz, "control rate, Hz")->check(CLI::Range(1.0, 1e5));
  c->add_option("--bitrate", bus.bitrate_bps, "bit/s")->check(CLI::Range(1e4, 1e6));
  c->add_option("--heartbeat-ms", bus.heartbeat_ms, "heartbeat period (0: none)");
  c->add_flag("!--separate-commands", bus.shared_command_pdo,
              "one command PDO per joint instead of the shared one");
  c->add_option("--limit", limit, "budget as a fraction")->check(CLI::Range(0.0, 1.0));
  return c;
}

CLI::App* add_check_command(CLI::App& app, std::string& scenario, std::vector<std::string>& sets) {
  auto* c = app.add_subcommand("check", "validate a scenario without running it");
  c->add_option("scenario", scenario, "scenario file or bundled name")->required();
  c->add_option("--set", sets, "override a key: dotted.key=value (repeatable)");
  return c;
}

struct EdsRequest {
  std::string device;
  std::string format = "eds";
  fs::path out;
};

CLI::App* add_eds_command(CLI::App& app, EdsRequest& r) {
  auto* c = app.add_subcommand("eds", "write a device's EDS (CiA 306) or its object table");
  c->add_option("device", r.device, "the device")
      ->required()
      ->check(CLI::IsMember(antsm::sil::eds_device_names()));
  c->add_option("--format", r.format, "eds (CiA 306) or md (the README's table)")
      ->check(CLI::IsMember({"eds", "md"}));
  c->add_option("--out", r.out, "file to write (default: standard output)");
  return c;
}

int dispatch(int argc, char** argv) {
  CLI::App app{"antsm: software-in-the-loop runs of the thesis's networked manipulators"};
  app.require_subcommand(1);
  std::string scenario;
  std::vector<std::string> sets;
  fs::path out;
  bool no_plots = false;

  auto* run = app.add_subcommand("run", "run one scenario and write its report");
  run->add_option("scenario", scenario, "scenario file or bundled name")->required();
  run->add_option("--set", sets, "override a key: dotted.key=value (repeatable)");
  run->add_option("--out", out, "output folder (default out/<scenario name>)");
  run->add_flag("--no-plots", no_plots, "skip the PNG plots");
  std::string only_case;
  int run_jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  run->add_option("--case", only_case, "run only the [[case]] of this name");
  std::string capture;
  run->add_option("--capture", capture,
                  "each arm's CAN traffic to this pcap file, or candump log if it ends in .log");
  run->add_option("--jobs", run_jobs, "cases run in parallel")->check(CLI::Range(1, 1024));
  antsm::sil::SweepOptions sw;
  std::vector<std::string> varies;
  std::string shard = "1/1";
  auto* sweep = app.add_subcommand("sweep", "run a scenario over a grid of values");
  sweep->add_option("scenario", sw.scenario, "scenario file or bundled name")->required();
  sweep->add_option("--vary", varies, "key=v1,v2,... (repeatable: Cartesian product)")->required();
  sweep->add_option("--set", sw.sets, "override a key for every run (repeatable)");
  sweep->add_option("--repeat", sw.repeat, "runs per grid point with seeds seed, seed+1, ...")
      ->check(CLI::Range(1, 100000));
  sweep->add_option("--jobs", sw.jobs, "parallel runs on this machine")
      ->check(CLI::Range(1, 1024))
      ->default_val(std::max(1U, std::thread::hardware_concurrency()));
  sweep->add_option("--shard", shard, "K/N: run only the K-th of N interleaved slices");
  sweep->add_option("--out", sw.out, "output folder (default out/<scenario name>-sweep)");
  sweep->add_flag("--plots", sw.plots, "write plots for every run");

  auto* list = app.add_subcommand("list", "list the bundled scenarios");
  antsm::protocol::BusConfig bus;
  double bus_limit = 0.70;
  auto* bus_cmd = add_bus_load_command(app, bus, bus_limit);
  EdsRequest eds_request;
  auto* eds = add_eds_command(app, eds_request);
  auto* check = add_check_command(app, scenario, sets);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (*list) {
    return cmd_list();
  }
  if (*bus_cmd) {
    return antsm::sil::print_bus_load(std::cout, bus, bus_limit);
  }
  if (*check) {
    return cmd_check(scenario, sets);
  }
  if (*eds) {
    return cmd_eds(eds_request.device, eds_request.format, eds_request.out);
  }
  if (*run) {
    return cmd_run(scenario, sets, out, !no_plots, only_case, run_jobs, capture);
  }
  sw.scenario = resolve_scenario(sw.scenario);
  for (const auto& v : varies) {
    sw.axes.push_back(antsm::sil::parse_vary(v));
  }
  antsm::sil::parse_shard(shard, sw.shard_index, sw.shard_count);
  if (sw.out.empty()) {
    const Scenario sc = antsm::sil::load_scenario(sw.scenario, sw.sets);
    sw.out = fs::path("out") / (sc.name + "-sweep" +
                                (sw.shard_count > 1 ? "-shard" + std::to_string(sw.shard_index) +
                                                          "of" + std::to_string(sw.shard_count)
                                                    : ""));
  }
  const int failures = antsm::sil::run_sweep(sw);
  std::cout << "sweep: " << (sw.out / "table.md").string()
            << (failures > 0 ? " (with failures)" : "") << "\n";
  return failures > 0 ? 4 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return dispatch(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "antsm: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "antsm: unknown error\n";
  }
  return 2;
}
