// antsm: the SIL command-line tool (README, "The antsm tool").
//   antsm run SCENARIO [--set key=value ...] [--out DIR] [--no-plots] [--case NAME]
//   antsm sweep SCENARIO --vary key=v1,v2,... [--repeat N] [--jobs N] [--shard K/N] [--out DIR]
//   antsm sweep-merge OUT SHARD_DIR... [--allow-missing]
//   antsm list | check SCENARIO | eds DEVICE | bus-load | keygen
//   antsm --version;  --quiet / --json before or after the subcommand
// SCENARIO is a path or the name of a bundled scenario (sil/common/data_dir.hpp). Exit codes:
// sil/tool/exit_codes.hpp.
#include "sil/canopen/eds.hpp"
#include "sil/common/interrupt.hpp"
#include "sil/tool/bus_load_report.hpp"
#include "sil/tool/commands.hpp"
#include "sil/tool/exit_codes.hpp"
#include "sil/tool/grid_size.hpp"
#include "sil/tool/keygen.hpp"
#include "sil/tool/sweep.hpp"
#include "sil/tool/sweep_merge_cli.hpp"
#include "sil/tool/version.hpp"

#include <toml++/toml.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <thread>

namespace {

namespace fs = std::filesystem;
using antsm::sil::OutputMode;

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

CLI::App* add_keygen_command(CLI::App& app, antsm::sil::KeygenRequest& r) {
  auto* c = app.add_subcommand("keygen", "write a new key file of the authenticated agent link");
  c->add_option("--agents", r.agents, "keys for every directed link among agents 0 to N-1")
      ->check(CLI::Range(2, 256));
  c->add_option("--scenario", r.scenario, "keys for every directed link of this scenario's run");
  c->add_option("--set", r.sets, "override a key of the scenario: dotted.key=value (repeatable)");
  c->add_option("--out", r.out, "the key file to write (mode 0600)")->required();
  c->add_flag("--force", r.force, "replace an existing key file");
  return c;
}

CLI::App* add_run_command(CLI::App& app, antsm::sil::RunRequest& rq, bool& no_plots) {
  auto* run = app.add_subcommand("run", "run one scenario and write its report");
  run->add_option("scenario", rq.scenario, "scenario file or bundled name")->required();
  run->add_option("--set", rq.sets, "override a key: dotted.key=value (repeatable)");
  run->add_option("--out", rq.out, "output folder (default out/<scenario name>)");
  run->add_flag("--no-plots", no_plots, "skip the PNG plots");
  rq.jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  run->add_option("--case", rq.only_case, "run only the [[case]] of this name");
  run->add_option("--capture", rq.capture,
                  "each arm's CAN traffic to this pcap file, or candump log if it ends in .log");
  run->add_option("--jobs", rq.jobs, "cases run in parallel")->check(CLI::Range(1, 1024));
  return run;
}

CLI::App* add_sweep_command(CLI::App& app, antsm::sil::SweepOptions& sw,
                            std::vector<std::string>& varies, std::string& shard) {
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
  return sweep;
}

std::string version_text() {
  return "antsm " + std::string(antsm::sil::antsm_version()) + " (git " +
         std::string(antsm::sil::antsm_revision()) + ")";
}

// --quiet and --json are accepted before the subcommand and after it.
void add_output_flags(CLI::App& app, bool& quiet, bool& json) {
  app.add_flag("-q,--quiet", quiet, "print nothing but errors")->configurable(false);
  app.add_flag("--json", json,
               "print one JSON object with the results (run, sweep, sweep-merge, check, list)")
      ->configurable(false);
}

int dispatch(int argc, char** argv, bool& json) {
  CLI::App app{"antsm: software-in-the-loop runs of the thesis's networked manipulators"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text());
  app.footer(
      "Exit codes: 0 done; 1 a run could not finish or went non-finite; 2 rejected command "
      "line or scenario (nothing run); 3 an agent diverged; 4 some cases or sweep runs failed; "
      "130, 143 stopped by SIGINT, SIGTERM (finished runs kept, the others removed).");
  bool quiet = false;
  add_output_flags(app, quiet, json);

  antsm::sil::RunRequest rq;
  bool no_plots = false;
  auto* run = add_run_command(app, rq, no_plots);
  antsm::sil::SweepOptions sw;
  std::vector<std::string> varies;
  std::string shard = "1/1";
  auto* sweep = add_sweep_command(app, sw, varies, shard);
  auto* list = app.add_subcommand("list", "list the bundled scenarios");
  antsm::protocol::BusConfig bus;
  double bus_limit = 0.70;
  auto* bus_cmd = add_bus_load_command(app, bus, bus_limit);
  EdsRequest eds_request;
  auto* eds = add_eds_command(app, eds_request);
  std::string scenario;
  std::vector<std::string> sets;
  auto* check = add_check_command(app, scenario, sets);
  antsm::sil::MergeRequest merge_request;
  auto* merge = antsm::sil::add_merge_command(app, merge_request);
  antsm::sil::KeygenRequest keygen_request;
  auto* keygen = add_keygen_command(app, keygen_request);
  for (CLI::App* sub : {run, sweep, list, check, merge, keygen}) {
    add_output_flags(*sub, quiet, json);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return antsm::sil::kExitRejected;
  }
  const OutputMode mode = json ? OutputMode::kJson : quiet ? OutputMode::kQuiet : OutputMode::kText;
  if (*list) {
    return antsm::sil::cmd_list(mode);
  }
  if (*bus_cmd) {
    return antsm::sil::print_bus_load(std::cout, bus, bus_limit);
  }
  if (*check) {
    return antsm::sil::cmd_check(scenario, sets, mode);
  }
  if (*merge) {
    return antsm::sil::run_merge_command(merge_request, mode);
  }
  if (*eds) {
    return antsm::sil::cmd_eds(eds_request.device, eds_request.format, eds_request.out);
  }
  if (*keygen) {
    return antsm::sil::cmd_keygen(keygen_request, mode);
  }
  if (*run) {
    rq.plots = !no_plots;
    return antsm::sil::cmd_run(rq, mode);
  }
  try {
    for (const auto& v : varies) {
      sw.axes.push_back(antsm::sil::parse_vary(v));
    }
    antsm::sil::parse_shard(shard, sw.shard_index, sw.shard_count);
  } catch (const std::exception& e) {
    throw antsm::sil::Rejected(e.what());
  }
  antsm::sil::check_sweep_size(sw.axes, sw.repeat);  // before the scenario is even read
  return antsm::sil::cmd_sweep(sw, mode);
}

// An error ends the tool with its message on standard error (and, with --json, as JSON on
// standard output, so a script reading it always gets an object).
int fail(const std::string& message, int code, bool json) {
  std::cerr << "antsm: " << message << "\n";
  if (json) {
    std::cout << toml::json_formatter{toml::table{{"error", message}, {"exit_code", code}}} << "\n";
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  // SIGINT, SIGTERM: the work stops cleanly (interrupt.hpp), the tool exits 128 + signal.
  antsm::sil::install_interrupt_handlers();
  try {
    const int code = dispatch(argc, argv, json);
    if (const int sig = antsm::sil::interrupt_signal(); sig != 0) {
      return fail(antsm::sil::signal_name(sig) + " after the work was done: everything is written",
                  128 + sig, json);
    }
    return code;
  } catch (const antsm::sil::Interrupted& e) {
    return fail(e.what(), e.exit_code(), json);
  } catch (const antsm::sil::Rejected& e) {
    return fail(e.what(), antsm::sil::kExitRejected, json);
  } catch (const std::exception& e) {
    return fail(e.what(), antsm::sil::kExitFailed, json);
  } catch (...) {
    return fail("unknown error", antsm::sil::kExitFailed, json);
  }
}
