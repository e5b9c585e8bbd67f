#include "sil/report/plotter.hpp"

#include "sil/common/data_dir.hpp"
#include "sil/common/interrupt.hpp"
#include "sil/report/atomic_file.hpp"

#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>  // environ (glibc, _GNU_SOURCE)

#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>  // kill (POSIX)
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace antsm::sil {

namespace {

std::filesystem::path script_path() {
  return antsm::sil::data_dir() / "plot_timeseries.py";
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

Plotter::Plotter() {
  const char* env = std::getenv("ANTSM_PYTHON");  // NOLINT(concurrency-mt-unsafe): set-up only
  python_ = env != nullptr ? env : "/usr/bin/python3";
  // A socket, not a pipe: a plotter that died early (matplotlib missing) makes send() fail
  // with EPIPE instead of raising SIGPIPE in this process.
  std::array<int, 2> fds{-1, -1};
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds.data()) != 0) {
    throw std::system_error(errno, std::generic_category(), "socketpair for the plotter");
  }
  posix_spawn_file_actions_t actions{};
  ::posix_spawn_file_actions_init(&actions);
  ::posix_spawn_file_actions_adddup2(&actions, fds[1], STDIN_FILENO);
  // Its own process group: a terminal's Ctrl-C reaches antsm only, which ends the plotter and
  // its forked workers together (kill of the group) and waits for them.
  posix_spawnattr_t attr{};
  ::posix_spawnattr_init(&attr);
  ::posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  ::posix_spawnattr_setpgroup(&attr, 0);
  std::vector<std::string> args{python_, script_path().string(), "--job-from-stdin"};
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, python_.c_str(), &actions, &attr, argv.data(), environ);
  ::posix_spawn_file_actions_destroy(&actions);
  ::posix_spawnattr_destroy(&attr);
  ::close(fds[1]);
  if (spawned != 0) {
    ::close(fds[0]);
    throw std::runtime_error("cannot start " + python_ + " to draw the plots (" +
                             std::strerror(spawned) + "; is python3-matplotlib installed?)");
  }
  pid_ = pid;
  channel_ = fds[0];
}

Plotter::~Plotter() {
  if (pid_ > 0) {
    ::kill(-pid_, SIGTERM);  // no job sent (the run failed): nothing to draw
    finish();
  }
}

int Plotter::finish() {
  if (channel_ >= 0) {
    ::close(channel_);
    channel_ = -1;
  }
  // Polled rather than blocking, so that a signal (interrupt.hpp) ends the plotter at once;
  // one that ignores SIGTERM for 2 s gets SIGKILL.
  using Clock = std::chrono::steady_clock;
  std::optional<Clock::time_point> terminated;
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      break;
    }
    if (done < 0 && errno != EINTR) {
      status = -1;
      break;
    }
    if (!terminated && interrupt_requested()) {
      ::kill(-pid_, SIGTERM);
      terminated = Clock::now();
    } else if (terminated && Clock::now() - *terminated > std::chrono::seconds(2)) {
      ::kill(-pid_, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  pid_ = -1;
  return status;
}

void Plotter::draw(const std::filesystem::path& csv, const std::filesystem::path& dir,
                   const std::vector<PlotFigure>& figures, double window_from_s,
                   double window_to_s) {
  if (pid_ <= 0) {
    throw std::logic_error("Plotter::draw called twice");
  }
  if (figures.empty()) {
    finish();
    return;
  }
  const std::filesystem::path job = dir / (".plots." + std::to_string(::getpid()) + ".json");
  write_file_atomically(job, job_json(csv, dir, figures, window_from_s, window_to_s));
  const std::string line = job.string() + "\n";
  const bool sent =
      ::send(channel_, line.data(), line.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(line.size());
  const int status = finish();
  std::error_code ignored;
  std::filesystem::remove(job, ignored);
  throw_if_interrupted();  // the plotter was ended for a signal: not a plotting failure
  if (!sent || status < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(
        "plotting into " + dir.string() + " with " + python_ + " failed (exit status " +
        std::to_string(status >= 0 && WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
        "; is python3-matplotlib installed?)");
  }
}

void draw_figures(const std::filesystem::path& csv, const std::filesystem::path& dir,
                  const std::vector<PlotFigure>& figures, double window_from_s,
                  double window_to_s) {
  if (figures.empty()) {
    return;
  }
  Plotter p;
  p.draw(csv, dir, figures, window_from_s, window_to_s);
}

}  // namespace antsm::sil
