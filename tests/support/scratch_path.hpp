// A path in the temporary directory that no other test can be using at the same time: ctest
// runs the tests of one binary as parallel processes, and two builds may test side by side.
// The name carries the process id and the running test's suite and name.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace antsm::test {

inline std::filesystem::path scratch_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string stem = "antsm-" + std::to_string(::getpid());
  if (info != nullptr) {
    stem += std::string("-") + info->test_suite_name() + "." + info->name();
  }
  return std::filesystem::temp_directory_path() / (stem + "-" + name);
}

}  // namespace antsm::test
