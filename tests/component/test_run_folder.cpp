// A run's output folder is complete or absent (sil/report/run_folder.hpp), a signal stops the
// work without leaving anything half-written (sil/common/interrupt.hpp), and the tool's checks
// before simulating (sil/tool/preflight.hpp, check_sweep) refuse bad output paths and --vary
// keys with the option and the reason.
#include "sil/common/interrupt.hpp"
#include "sil/report/plotter.hpp"
#include "sil/report/run_folder.hpp"
#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"
#include "sil/tool/batch.hpp"
#include "sil/tool/exit_codes.hpp"
#include "sil/tool/preflight.hpp"
#include "sil/tool/sweep.hpp"
#include "tests/support/scratch_path.hpp"
#include "tests/support/source_dir.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

// Its own namespace: the unity build of host-asan puts this file beside others with helpers of
// the same names.
namespace antsm::sil::run_folder_test {
namespace {

namespace fs = std::filesystem;

std::string scenario_file() {
  return (source_dir() / "sil" / "scenarios" / "omni-network-pd.toml").string();
}

std::vector<std::string> short_sets() {
  return {"scenario.duration_s=0.2", "output.metrics_from_s=0.1"};
}

const Simulation& short_run() {
  static Simulation sim(load_scenario(scenario_file(), short_sets()));
  static const bool ran = [] {
    sim.run();
    return true;
  }();
  (void)ran;
  return sim;
}

std::string read(const fs::path& p) {
  const std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// Every entry of dir's parent whose name holds ".tmp" or ".old": a temporary folder left.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir.parent_path())) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp") != std::string::npos || name.find(".old.") != std::string::npos) {
      out.push_back(e.path().string());
    }
  }
  return out;
}

// A folder that looks like an earlier run's: its summary.json and a file no run writes.
fs::path earlier_run(const std::string& name) {
  const fs::path root = test::scratch_path(name);
  fs::remove_all(root);
  const fs::path dir = root / "run";
  fs::create_directories(dir);
  write(dir / "summary.json", "old summary\n");
  write(dir / "stale.png", "old plot\n");
  return dir;
}

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    EXPECT_EQ(::setenv(name, value.c_str(), 1), 0);
  }
  ~ScopedEnv() { ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;
  ScopedEnv(ScopedEnv&&) = delete;
  ScopedEnv& operator=(ScopedEnv&&) = delete;

 private:
  const char* name_;
};

TEST(RunFolder, APlotFailureLeavesTheOldFolderAndNoTemporaryOne) {
  const fs::path dir = earlier_run("plotfail");
  const ScopedEnv python("ANTSM_PYTHON", "/bin/false");
  try {
    write_run_outputs(short_run(), dir, true);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string() + " (left as it was)"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(read(dir / "summary.json"), "old summary\n");
  EXPECT_EQ(read(dir / "stale.png"), "old plot\n");
  EXPECT_FALSE(fs::exists(dir / "timeseries.csv"));
  EXPECT_EQ(leftovers(dir), std::vector<std::string>{});
  fs::remove_all(dir.parent_path());
}

TEST(RunFolder, ARerunReplacesTheEarlierRunsFolderWhole) {
  const fs::path dir = earlier_run("rerun");
  write_run_outputs(short_run(), dir, false);
  EXPECT_FALSE(fs::exists(dir / "stale.png"));  // nothing of the old run mixes in
  EXPECT_NE(read(dir / "summary.json"), "old summary\n");
  for (const char* f : {"timeseries.csv", "timeseries.schema.json", "run.mat", "report.md"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  EXPECT_EQ(leftovers(dir), std::vector<std::string>{});
  fs::remove_all(dir.parent_path());
}

TEST(RunFolder, AFolderThatIsNotARunsIsRefusedAndKept) {
  const fs::path root = test::scratch_path("notrun");
  fs::remove_all(root);
  fs::create_directories(root / "home");
  write(root / "home" / "notes.txt", "mine\n");
  EXPECT_NE(run_folder_refusal(root / "home").find("not an earlier run's"), std::string::npos);
  EXPECT_THROW(write_run_outputs(short_run(), root / "home", false), std::runtime_error);
  EXPECT_EQ(read(root / "home" / "notes.txt"), "mine\n");
  write(root / "file", "x");
  EXPECT_EQ(run_folder_refusal(root / "file"), "is a file, not a folder");
  EXPECT_EQ(run_folder_refusal(root / "new"), "");
  fs::create_directories(root / "empty");
  EXPECT_EQ(run_folder_refusal(root / "empty"), "");
  EXPECT_EQ(leftovers(root / "home"), std::vector<std::string>{});
  fs::remove_all(root);
}

TEST(RunFolder, ATrailingSeparatorStagesBesideTheFolder) {
  const fs::path root = test::scratch_path("slash");
  fs::remove_all(root);
  {
    StagedFolder f(root / "run" / "");
    EXPECT_EQ(f.path().parent_path(), root);
    write(f.path() / "summary.json", "{}\n");
    f.commit();
  }
  EXPECT_EQ(read(root / "run" / "summary.json"), "{}\n");
  EXPECT_EQ(leftovers(root / "run"), std::vector<std::string>{});
  fs::remove_all(root);
}

TEST(Interrupt, ASignalBeforeTheFolderIsInPlaceAbandonsTheRun) {
  const fs::path dir = earlier_run("late");
  request_interrupt(SIGINT);
  try {
    write_run_outputs(short_run(), dir, false);
    ADD_FAILURE() << "no Interrupted";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.exit_code(), 130);
  }
  clear_interrupt();
  EXPECT_EQ(read(dir / "summary.json"), "old summary\n");
  EXPECT_EQ(leftovers(dir), std::vector<std::string>{});
  fs::remove_all(dir.parent_path());
}

TEST(Interrupt, ABatchStartsNoRunAfterASignal) {
  const fs::path root = test::scratch_path("batch");
  fs::remove_all(root);
  std::vector<BatchJob> jobs;
  for (int i = 0; i < 3; ++i) {
    jobs.push_back({short_sets(), root / std::to_string(i)});
  }
  request_interrupt(SIGTERM);
  const auto outcomes = run_batch(scenario_file(), jobs, 2, false, false, "test");
  clear_interrupt();
  ASSERT_EQ(outcomes.size(), 3U);
  for (const auto& o : outcomes) {
    EXPECT_TRUE(o.interrupted);
    EXPECT_FALSE(o.ok);
    EXPECT_EQ(o.error, "interrupted by SIGTERM");
  }
  EXPECT_FALSE(fs::exists(root));
}

TEST(Interrupt, ThePlotterIsEndedAndWaitedForAtOnce) {
  const fs::path root = test::scratch_path("plotter");
  fs::remove_all(root);
  fs::create_directories(root);
  // A "python" that never finishes drawing; it leaves its pid to check that it is gone.
  const fs::path fake = root / "python";
  write(fake, "#!/bin/sh\necho $$ > " + (root / "pid").string() + "\nexec sleep 30\n");
  fs::permissions(fake, fs::perms::owner_all);
  const ScopedEnv python("ANTSM_PYTHON", fake.string());
  std::thread signal([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    request_interrupt(SIGINT);
  });
  const auto start = std::chrono::steady_clock::now();
  const std::vector<PlotFigure> figures{{"a.png", "a", {{"x", {"F1_x"}}}}};
  EXPECT_THROW(draw_figures(root / "t.csv", root, figures, 0.0, 1.0), Interrupted);
  const auto took = std::chrono::steady_clock::now() - start;
  signal.join();
  clear_interrupt();
  EXPECT_LT(took, std::chrono::seconds(2));
  const int pid = std::stoi(read(root / "pid"));
  EXPECT_NE(::kill(pid, 0), 0);  // reaped, not a zombie nor running
  EXPECT_EQ(errno, ESRCH);
  for (const auto& e : fs::directory_iterator(root)) {
    EXPECT_EQ(e.path().filename().string().find(".plots."), std::string::npos) << e.path();
  }
  fs::remove_all(root);
}

TEST(Preflight, AnOutputUnderAFileIsRejectedNamingTheOptionAndThePath) {
  const fs::path root = test::scratch_path("under-file");
  fs::remove_all(root);
  fs::create_directories(root);
  write(root / "file", "x");
  try {
    check_output_folder("--out", root / "file" / "sweep");
    FAIL() << "not rejected";
  } catch (const Rejected& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("--out " + (root / "file" / "sweep").string() + ": ", 0), 0U) << m;
    EXPECT_NE(m.find((root / "file").string() + " is a file"), std::string::npos) << m;
  }
  EXPECT_THROW(check_run_folder("--out", root / "file"), Rejected);
  EXPECT_THROW(check_output_file("--capture", root), Rejected);
  EXPECT_NO_THROW(check_run_folder("--out", root / "new" / "run"));
  EXPECT_NO_THROW(check_output_folder("--out", root));
  EXPECT_FALSE(fs::exists(root / "new"));  // a check creates nothing
  fs::remove_all(root);
}

TEST(Preflight, AReadOnlyFolderIsRejectedUnlessRoot) {
  if (::geteuid() == 0) {
    GTEST_SKIP() << "root writes into read-only folders";
  }
  const fs::path root = test::scratch_path("read-only");
  fs::remove_all(root);
  fs::create_directories(root);
  fs::permissions(root, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(check_output_folder("--out", root / "x"), Rejected);
  fs::permissions(root, fs::perms::owner_all);
  fs::remove_all(root);
}

TEST(Preflight, EveryVaryValueLoadsBeforeAnyRun) {
  SweepOptions o;
  o.scenario = scenario_file();
  o.sets = short_sets();
  o.out = test::scratch_path("sweep");
  o.axes = {{"network.delay.mean_s", {"0.05", "0.1"}},
            {"network.delay.jitter_s", {"0.001", "0.002"}}};
  try {
    o.axes[0].key = "network.dealy.mean_s";
    check_sweep(o);
    FAIL() << "not rejected";
  } catch (const Rejected& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("--vary network.dealy.mean_s=0.05: ", 0), 0U) << m;
    EXPECT_NE(m.find("unknown key network.dealy"), std::string::npos) << m;
  }
  o.axes[0] = {"network.delay.mean_s", {"0.05", "-1"}};  // the second value is refused
  EXPECT_THROW(check_sweep(o), Rejected);
  EXPECT_FALSE(fs::exists(o.out));
}

}  // namespace
}  // namespace antsm::sil::run_folder_test
