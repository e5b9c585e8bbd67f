// The subcommands of the antsm tool (sil/tool/antsm.cpp parses the command line). Each returns
// its exit code (exit_codes.hpp) and writes either text for a person or, with --json, one JSON
// object on standard output for scripts; --quiet leaves only errors.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace antsm::sil {

struct SweepOptions;

enum class OutputMode : std::uint8_t { kText, kQuiet, kJson };

struct RunRequest {
  std::string scenario;
  std::vector<std::string> sets;
  std::filesystem::path out;
  bool plots = true;
  std::string only_case;
  int jobs = 1;
  std::filesystem::path capture;
};

int cmd_list(OutputMode mode);
int cmd_check(const std::string& scenario, const std::vector<std::string>& sets, OutputMode mode);
int cmd_run(RunRequest rq, OutputMode mode);
int cmd_sweep(SweepOptions& sw, OutputMode mode);
int cmd_eds(const std::string& device, const std::string& format, const std::filesystem::path& out);

}  // namespace antsm::sil
