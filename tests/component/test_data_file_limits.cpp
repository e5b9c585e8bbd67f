// The limits on what a scenario makes the tool read (sil/common/data_file.hpp;
// sil/scenarios/README.md, "Limits"): data files and scenario files are regular files of
// bounded size and line length, checked before they are read; --set keys and values are
// bounded. Each refusal names the key, the path, the value and the limit.
#include "sil/common/data_file.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "tests/support/limits_scenario.hpp"
#include "tests/support/scratch_path.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace antsm::sil {
namespace {
// Named for the unity build (host-asan), which joins test files into one unit.
namespace data_file_limits_test {

namespace fs = std::filesystem;
using test::chain;
using test::limits_scenario;
using test::load_error;

class DataFileLimits : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(dir_); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // The error of a scenario whose recorded leader is path (csv) or, with trace, whose delay
  // trace is path.
  static std::string error_for(const fs::path& path, bool trace = false) {
    const std::string p = path.string();
    if (trace) {
      return load_error(limits_scenario("kind = \"task\"\nposition = [\"0.1\", \"0\", \"0\"]") +
                        "[network.delay]\nkind = \"trace\"\nfile = \"" + p + "\"\n");
    }
    return load_error(limits_scenario("kind = \"csv\"\nfile = \"" + p + "\""));
  }
  fs::path dir_ = antsm::test::scratch_path("data");
};

TEST_F(DataFileLimits, DevZeroIsRefusedAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string leader = error_for("/dev/zero");
  const std::string trace = error_for("/dev/zero", true);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
  EXPECT_NE(leader.find("limits.toml:6: leader.file = \"/dev/zero\": /dev/zero is a character "
                        "device; expected a regular file"),
            std::string::npos)
      << leader;
  EXPECT_NE(trace.find("network.delay.file = \"/dev/zero\": /dev/zero is a character device"),
            std::string::npos)
      << trace;
}

TEST_F(DataFileLimits, ADirectoryAndAFifoAreRefused) {
  EXPECT_NE(error_for(dir_).find("is a directory; expected a regular file"), std::string::npos);
  const fs::path fifo = dir_ / "fifo.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO for reading would wait for a writer: it is refused without opening it.
  const std::string e = error_for(fifo);
  EXPECT_NE(e.find("is a FIFO (named pipe); expected a regular file"), std::string::npos) << e;
}

TEST_F(DataFileLimits, AFileLargerThan64MiBIsRefusedBeforeReading) {
  const fs::path big = file("big.csv", "t_s,x,y,z\n");
  fs::resize_file(big, kMaxDataFileBytes + 1);  // sparse: no disk space used
  const std::string e = error_for(big);
  EXPECT_NE(e.find("leader.file = \"" + big.string() + "\": " + big.string() +
                   ": 67108865 B; expected a file of at most 64 MiB (67108864 B)"),
            std::string::npos)
      << e;
  EXPECT_NE(error_for(big, true).find("network.delay.file"), std::string::npos);
}

TEST_F(DataFileLimits, ALineLongerThan4096CharactersIsRefused) {
  const fs::path p = file("long.csv", "t_s,x,y,z\n0,0,0,0\n" + std::string(5000, '1') + "\n");
  const std::string e = error_for(p);
  EXPECT_NE(e.find(p.string() + ":3: a line of 5000 characters; expected at most 4096"),
            std::string::npos)
      << e;
  const fs::path trace = file("long_trace.csv", "t_s,delay_s\n" + std::string(5000, '0') + "\n");
  EXPECT_NE(error_for(trace, true).find(":2: a line of 5000 characters"), std::string::npos);
}

TEST_F(DataFileLimits, AValidRecordedLeaderStillLoads) {
  const fs::path p =
      file("ok.csv", "t_s,x,y,z\r\n0,0.1,0,0\r\n1,0.1,0,0\r\n2,0.1,0,0\r\n3,0.1,0,0\n");
  EXPECT_EQ(error_for(p), "");
}

TEST_F(DataFileLimits, ScenarioFilesAreCheckedToo) {
  const std::string dev = [] {
    try {
      (void)load_scenario("/dev/zero");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(dev.find("/dev/zero is a character device; expected a regular file"), std::string::npos)
      << dev;
  const fs::path big = file("big.toml", "[scenario]\n");
  fs::resize_file(big, kMaxScenarioFileBytes + 1);
  try {
    (void)load_scenario(big.string());
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(": 1048577 B; expected a file of at most 1 MiB"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NE(load_error(std::string(kMaxScenarioFileBytes + 1, ' '))
                .find("limits.toml: 1048577 B of TOML; expected at most 1 MiB (1048576 B)"),
            std::string::npos);
}

TEST(OverrideLimits, LongSetValuesAndKeysAreRefused) {
  const std::string ok = limits_scenario("kind = \"task\"\nposition = [\"0.1\", \"0\", \"0\"]");
  const std::string value =
      load_error(ok, {"leader.position.0=\"" + std::string(kMaxOverrideValueChars, '1') + "\""});
  EXPECT_NE(value.find("--set leader.position.0: the value is 16386 characters long; expected at "
                       "most 16384"),
            std::string::npos)
      << value;
  const std::string key = load_error(ok, {chain("a", ".", 200) + "=1"});
  EXPECT_NE(key.find("the key is 399 characters long; expected at most 256"), std::string::npos)
      << key;
}

}  // namespace data_file_limits_test
}  // namespace
}  // namespace antsm::sil
