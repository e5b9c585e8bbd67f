#include "sil/tool/sweep.hpp"

#include "sil/common/interrupt.hpp"
#include "sil/report/atomic_file.hpp"
#include "sil/report/run_folder.hpp"
#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/simulation.hpp"
#include "sil/tool/batch.hpp"
#include "sil/tool/exit_codes.hpp"
#include "sil/tool/sweep_table.hpp"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace antsm::sil {

namespace {

struct RunPlan {
  std::size_t index;
  std::vector<std::string> values;  // one per axis
  int repeat;
  std::uint64_t seed;
};

using RunOutcome = BatchOutcome;

std::string status_of(const RunOutcome& out) {
  if (out.ok) {
    return "ok";
  }
  return out.interrupted ? std::string("interrupted") : "failed: " + out.error;
}

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

}  // namespace

SweepAxis parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= text.size()) {
    throw std::invalid_argument("--vary " + text +
                                ": expected key=v1,v2,... e.g. network.delay.mean_s=0.05,0.1");
  }
  SweepAxis axis{text.substr(0, eq), {}};
  int depth = 0;
  bool quoted = false;
  std::string cur;
  for (const char c : text.substr(eq + 1)) {
    if (c == '"') {
      quoted = !quoted;
    } else if (!quoted && c == '[') {
      ++depth;
    } else if (!quoted && c == ']') {
      --depth;
    }
    if (c == ',' && depth == 0 && !quoted) {
      axis.values.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  axis.values.push_back(cur);
  for (const auto& v : axis.values) {
    if (v.empty()) {
      throw std::invalid_argument("--vary " + text + ": empty value in the list");
    }
  }
  return axis;
}

void parse_shard(const std::string& text, int& index, int& count) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) {
      throw std::invalid_argument("");
    }
    std::size_t used_k = 0;
    std::size_t used_n = 0;
    index = std::stoi(text.substr(0, slash), &used_k);
    count = std::stoi(text.substr(slash + 1), &used_n);
    if (used_k != slash || slash + 1 + used_n != text.size()) {
      throw std::invalid_argument("");
    }
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard " + text + ": expected K/N, e.g. 2/4");
  }
  if (count < 1 || index < 1 || index > count) {
    throw std::invalid_argument("--shard " + text + ": expected 1 <= K <= N");
  }
}

std::size_t sweep_run_count(const std::vector<SweepAxis>& axes, int repeat) {
  std::size_t total = static_cast<std::size_t>(std::max(repeat, 0));
  for (const auto& a : axes) {
    total *= a.values.size();
  }
  return total;
}

RunPoint sweep_run_point(const std::vector<SweepAxis>& axes, int repeat, std::uint64_t base_seed,
                         std::size_t index) {
  const auto repeats = static_cast<std::size_t>(std::max(repeat, 1));
  RunPoint p;
  p.repeat = static_cast<int>(index % repeats);
  p.seed = base_seed + static_cast<std::uint64_t>(p.repeat);
  p.values.resize(axes.size());
  std::size_t rest = index / repeats;
  for (std::size_t a = axes.size(); a-- > 0;) {
    p.values[a] = axes[a].values[rest % axes[a].values.size()];
    rest /= axes[a].values.size();
  }
  return p;
}

namespace {

// Every (grid point, repeat) pair in a fixed order; a shard keeps every N-th from K-1.
std::vector<RunPlan> plan_runs(const SweepOptions& o, std::uint64_t base_seed) {
  std::vector<RunPlan> plans;
  const std::size_t total = sweep_run_count(o.axes, o.repeat);
  const auto shards = static_cast<std::size_t>(o.shard_count);
  for (auto index = static_cast<std::size_t>(o.shard_index - 1); index < total; index += shards) {
    RunPoint p = sweep_run_point(o.axes, o.repeat, base_seed, index);
    plans.push_back({index, std::move(p.values), p.repeat, p.seed});
  }
  return plans;
}

std::vector<RunOutcome> execute_all(const SweepOptions& o, const std::vector<RunPlan>& plans) {
  std::vector<BatchJob> jobs;
  jobs.reserve(plans.size());
  for (const RunPlan& p : plans) {
    BatchJob job{o.sets, o.out / "runs" / std::to_string(p.index)};
    for (std::size_t a = 0; a < o.axes.size(); ++a) {
      job.sets.push_back(o.axes[a].key + "=" + p.values[a]);
    }
    job.sets.push_back("scenario.seed=" + std::to_string(p.seed));
    jobs.push_back(std::move(job));
  }
  return run_batch(o.scenario, jobs, o.jobs, o.plots, o.progress, "sweep");
}

// The runs as table rows. Metric columns: those of the first successful run (all runs share
// the scenario's layout); a failed run's metric cells are empty.
SweepTable sweep_table(const SweepOptions& o, const std::vector<RunPlan>& plans,
                       const std::vector<RunOutcome>& outcomes) {
  SweepTable t;
  t.axes = o.axes.size();
  t.header.emplace_back("run");
  for (const auto& a : o.axes) {
    t.header.push_back(a.key);
  }
  t.header.insert(t.header.end(), {"repeat", "seed", "status"});
  const auto first_ok =
      std::find_if(outcomes.begin(), outcomes.end(), [](const RunOutcome& out) { return out.ok; });
  std::vector<std::string> metric_keys;
  if (first_ok != outcomes.end()) {
    for (const auto& [key, value] : first_ok->metrics) {
      metric_keys.push_back(key);
    }
  }
  t.header.insert(t.header.end(), metric_keys.begin(), metric_keys.end());
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const RunPlan& p = plans[k];
    const RunOutcome& out = outcomes[k];
    std::vector<std::string> row{std::to_string(p.index)};
    row.insert(row.end(), p.values.begin(), p.values.end());
    row.insert(row.end(), {std::to_string(p.repeat), std::to_string(p.seed), status_of(out)});
    for (const auto& key : metric_keys) {
      const auto it = out.metrics.find(key);
      row.push_back(it != out.metrics.end() ? number(it->second) : "");
    }
    t.rows.push_back(std::move(row));
    t.folders.push_back(out.ok ? "runs/" + std::to_string(p.index) : "");  // none otherwise
  }
  return t;
}

// Writes table.csv, table.md and sweep.toml.
SweepCounts write_tables(const SweepOptions& o, const Scenario& base,
                         const std::vector<RunPlan>& plans,
                         const std::vector<RunOutcome>& outcomes) {
  SweepCounts n{plans.size(), 0, 0};
  for (std::size_t k = 0; k < plans.size(); ++k) {
    if (outcomes[k].interrupted) {
      ++n.interrupted;
    } else if (!outcomes[k].ok) {
      ++n.failed;
      std::cerr << "antsm sweep: run " << plans[k].index << " failed: " << outcomes[k].error
                << "\n";
    }
  }
  const SweepManifest manifest{base.name,     o.scenario,    o.sets,
                               o.axes,        o.repeat,      base.seed,
                               o.shard_index, o.shard_count, sweep_run_count(o.axes, o.repeat)};
  std::ostringstream preamble;
  preamble << "# Sweep of " << base.name << "\n\nScenario `" << o.scenario << "`";
  if (o.shard_count > 1) {
    preamble << ", shard " << o.shard_index << " of " << o.shard_count << " (runs i with i mod "
             << o.shard_count << " = " << o.shard_index - 1 << " of " << manifest.runs << ")";
  }
  preamble << "; " << plans.size() << " runs, " << n.failed << " failed.";
  if (n.interrupted > 0) {
    preamble << "\n\n**Incomplete:** the sweep was interrupted (" << signal_name(interrupt_signal())
             << "); " << n.interrupted << " of " << plans.size()
             << " runs did not finish (status `interrupted`, no folder).";
  }
  const SweepTable table = sweep_table(o, plans, outcomes);
  const std::string csv = sweep_csv(table);
  const std::string md = sweep_markdown(table, preamble.str());
  std::filesystem::create_directories(o.out);
  write_file_atomically(o.out / "table.csv", csv);
  write_file_atomically(o.out / "table.md", md);
  write_file_atomically(o.out / "sweep.toml", manifest_toml(manifest));
  return n;
}

// The overrides of a run with axis a at value v and every other axis at its first value.
std::vector<std::string> probe_sets(const SweepOptions& o, std::size_t a, const std::string& v) {
  std::vector<std::string> sets = o.sets;
  for (std::size_t b = 0; b < o.axes.size(); ++b) {
    sets.push_back(o.axes[b].key + "=" + (b == a ? v : o.axes[b].values.front()));
  }
  return sets;
}

}  // namespace

void check_sweep(const SweepOptions& o) {
  for (std::size_t a = 0; a < o.axes.size(); ++a) {
    for (const std::string& v : o.axes[a].values) {
      try {
        (void)load_scenario(o.scenario, probe_sets(o, a, v));
      } catch (const std::exception& e) {
        throw Rejected("--vary " + o.axes[a].key + "=" + v + ": " + e.what());
      }
    }
  }
  const std::size_t total = sweep_run_count(o.axes, o.repeat);
  for (auto i = static_cast<std::size_t>(o.shard_index - 1); i < total;
       i += static_cast<std::size_t>(o.shard_count)) {
    const std::filesystem::path dir = o.out / "runs" / std::to_string(i);
    if (const std::string why = run_folder_refusal(dir); !why.empty()) {
      throw Rejected("--out " + o.out.string() + ": the run folder " + dir.string() + " " + why);
    }
  }
}

SweepCounts run_sweep(const SweepOptions& o) {
  // Validate once up front so a typo fails before any run starts.
  const Scenario base = load_scenario(o.scenario, o.sets);
  check_sweep(o);
  const std::vector<RunPlan> plans = plan_runs(o, base.seed);
  return write_tables(o, base, plans, execute_all(o, plans));
}

}  // namespace antsm::sil
