#include "sil/report/plotter.hpp"

#include "sil/report/atomic_file.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>  // environ (glibc, _GNU_SOURCE)

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace antsm::sil {

namespace {

std::filesystem::path script_path() {
  return std::filesystem::path(ANTSM_SOURCE_DIR) / "sil" / "report" / "plot_timeseries.py";
}

const char* kind_name(PanelKind k) {
  switch (k) {
    case PanelKind::kDistribution:
      return "distribution";
    case PanelKind::kEvents:
      return "events";
    case PanelKind::kLines:
      break;
  }
  return "lines";
}

// The plot job as JSON (toml++'s formatter escapes every string).
std::string job_json(const std::filesystem::path& csv, const std::filesystem::path& dir,
                     const std::vector<PlotFigure>& figures, double from_s, double to_s) {
  toml::array figs;
  for (const auto& f : figures) {
    toml::array panels;
    for (const auto& p : f.panels) {
      toml::array cols;
      for (const auto& c : p.columns) {
        cols.push_back(c);
      }
      toml::array limits;
      for (const double l : p.limits) {
        limits.push_back(l);
      }
      panels.push_back(toml::table{
          {"label", p.label}, {"columns", cols}, {"limits", limits}, {"kind", kind_name(p.kind)}});
    }
    figs.push_back(
        toml::table{{"out", (dir / f.file).string()}, {"title", f.title}, {"panels", panels}});
  }
  const toml::table root{
      {"csv", csv.string()}, {"window", toml::array{from_s, to_s}}, {"figures", figs}};
  std::ostringstream s;
  s << toml::json_formatter{root} << "\n";
  return s.str();
}

}  // namespace

void draw_figures(const std::filesystem::path& csv, const std::filesystem::path& dir,
                  const std::vector<PlotFigure>& figures, double window_from_s,
                  double window_to_s) {
  if (figures.empty()) {
    return;
  }
  const std::filesystem::path job = dir / (".plots." + std::to_string(::getpid()) + ".json");
  write_file_atomically(job, job_json(csv, dir, figures, window_from_s, window_to_s));
  const char* env = std::getenv("ANTSM_PYTHON");  // NOLINT(concurrency-mt-unsafe): set-up only
  const std::string python = env != nullptr ? env : "/usr/bin/python3";
  std::vector<std::string> args{python, script_path().string(), "--job", job.string()};
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  int status = 0;
  const bool waited = spawned == 0 && ::waitpid(pid, &status, 0) >= 0;
  std::error_code ignored;
  std::filesystem::remove(job, ignored);
  if (spawned != 0) {
    throw std::runtime_error("cannot start " + python + " to draw the plots of " + dir.string() +
                             " (is python3-matplotlib installed?)");
  }
  if (!waited || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("plotting into " + dir.string() + " failed (exit status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
}

}  // namespace antsm::sil
