#include "sil/tool/sweep.hpp"

#include "sil/report/atomic_file.hpp"
#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/simulation.hpp"
#include "sil/tool/batch.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace antsm::sil {

namespace {

struct RunPlan {
  std::size_t index;
  std::vector<std::string> values;  // one per axis
  int repeat;
  std::uint64_t seed;
};

using RunOutcome = BatchOutcome;

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) {
    return s;
  }
  std::string out = "\"";
  for (const char c : s) {
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return out + "\"";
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
    index = std::stoi(text.substr(0, slash));
    count = std::stoi(text.substr(slash + 1));
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard " + text + ": expected K/N, e.g. 2/4");
  }
  if (count < 1 || index < 1 || index > count) {
    throw std::invalid_argument("--shard " + text + ": expected 1 <= K <= N");
  }
}

namespace {

// Every (grid point, repeat) pair in a fixed order; a shard keeps every N-th from K-1.
std::vector<RunPlan> plan_runs(const SweepOptions& o, std::uint64_t base_seed) {
  std::size_t total = 1;
  for (const auto& a : o.axes) {
    total *= a.values.size();
  }
  std::vector<RunPlan> plans;
  std::size_t index = 0;
  for (std::size_t combo = 0; combo < total; ++combo) {
    std::vector<std::string> values(o.axes.size());
    std::size_t rest = combo;
    for (std::size_t a = o.axes.size(); a-- > 0;) {
      values[a] = o.axes[a].values[rest % o.axes[a].values.size()];
      rest /= o.axes[a].values.size();
    }
    for (int r = 0; r < o.repeat; ++r, ++index) {
      if (static_cast<int>(index % static_cast<std::size_t>(o.shard_count)) == o.shard_index - 1) {
        plans.push_back({index, values, r, base_seed + static_cast<std::uint64_t>(r)});
      }
    }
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

bool in_markdown(const std::string& key) {
  constexpr std::array<const char*, 4> kShown{".error.mean", ".error.median", ".error.iqr",
                                              ".error.outliers"};
  return std::any_of(kShown.begin(), kShown.end(),
                     [&](const char* m) { return key.find(m) != std::string::npos; });
}

std::string lookup(const RunOutcome& out, const std::string& key, const char* missing) {
  const auto it = out.metrics.find(key);
  return it != out.metrics.end() ? number(it->second) : missing;
}

// Writes table.csv (every metric) and table.md (the headline error statistics); returns the
// number of failed runs.
int write_tables(const SweepOptions& o, const Scenario& base, const std::vector<RunPlan>& plans,
                 const std::vector<RunOutcome>& outcomes) {
  // Metric columns: those of the first successful run (all runs share the scenario layout).
  std::vector<std::string> metric_keys;
  for (const auto& out : outcomes) {
    if (out.ok) {
      for (const auto& [k, v] : out.metrics) {
        metric_keys.push_back(k);
      }
      break;
    }
  }
  std::ostringstream csv;
  std::ostringstream md;
  csv << "run";
  md << "| run |";
  for (const auto& a : o.axes) {
    csv << "," << csv_escape(a.key);
    md << " " << a.key << " |";
  }
  csv << ",repeat,seed,status";
  md << " repeat | seed |";
  std::vector<std::string> md_keys;
  for (const auto& k : metric_keys) {
    csv << "," << csv_escape(k);
    if (in_markdown(k)) {
      md_keys.push_back(k);
      md << " " << k << " |";
    }
  }
  csv << "\n";
  md << "\n|";
  for (std::size_t c = 0; c < 3 + o.axes.size() + md_keys.size(); ++c) {
    md << " --- |";
  }
  md << "\n";
  int failures = 0;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const auto& p = plans[k];
    const auto& out = outcomes[k];
    csv << p.index;
    md << "| " << p.index << " |";
    for (const auto& v : p.values) {
      csv << "," << csv_escape(v);
      md << " " << v << " |";
    }
    csv << "," << p.repeat << "," << p.seed << "," << csv_escape(out.ok ? "ok" : out.error);
    md << " " << p.repeat << " | " << p.seed << " |";
    for (const auto& key : metric_keys) {
      csv << "," << lookup(out, key, "");
    }
    for (const auto& key : md_keys) {
      md << " " << lookup(out, key, "failed") << " |";
    }
    csv << "\n";
    md << "\n";
    if (!out.ok) {
      ++failures;
      std::cerr << "antsm sweep: run " << p.index << " failed: " << out.error << "\n";
    }
  }
  std::ostringstream header;
  header << "# Sweep of " << base.name << "\n\nScenario `" << o.scenario << "`";
  if (o.shard_count > 1) {
    header << ", shard " << o.shard_index << " of " << o.shard_count;
  }
  header << "; " << plans.size() << " runs, " << failures << " failed. All metrics are in "
         << "`table.csv`; each run's outputs are in `runs/<run>/`.\n\n";
  std::filesystem::create_directories(o.out);
  write_file_atomically(o.out / "table.csv", csv.str());
  write_file_atomically(o.out / "table.md", header.str() + md.str());
  return failures;
}

}  // namespace

int run_sweep(const SweepOptions& o) {
  // Validate once up front so a typo fails before any run starts.
  const Scenario base = load_scenario(o.scenario, o.sets);
  const std::vector<RunPlan> plans = plan_runs(o, base.seed);
  return write_tables(o, base, plans, execute_all(o, plans));
}

}  // namespace antsm::sil
