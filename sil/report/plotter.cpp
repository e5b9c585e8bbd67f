#include "sil/report/plotter.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>  // environ (glibc, _GNU_SOURCE)

#include <cstdlib>
#include <stdexcept>

namespace antsm::sil {

namespace {

std::filesystem::path script_path() {
  return std::filesystem::path(ANTSM_SOURCE_DIR) / "sil" / "report" / "plot_timeseries.py";
}

}  // namespace

void plot_timeseries(const std::filesystem::path& csv, const std::filesystem::path& png,
                     const std::string& title, const std::vector<PlotPanel>& panels) {
  const char* env = std::getenv("ANTSM_PYTHON");  // NOLINT(concurrency-mt-unsafe): set-up only
  const std::string python = env != nullptr ? env : "/usr/bin/python3";
  std::vector<std::string> args{
      python, script_path().string(), csv.string(), png.string(), "--title", title};
  for (const auto& p : panels) {
    std::string spec = p.label + ":";
    for (std::size_t i = 0; i < p.columns.size(); ++i) {
      spec += (i > 0 ? "," : "") + p.columns[i];
    }
    args.emplace_back("--panel");
    args.push_back(spec);
  }
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error("cannot start " + python + " to plot " + png.string() +
                             " (is python3-matplotlib installed?)");
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("plotting " + png.string() + " failed (exit status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
}

}  // namespace antsm::sil
