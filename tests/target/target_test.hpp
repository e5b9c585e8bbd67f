// The on-target test harness: a minimal GoogleTest-like registry for Cortex-M under QEMU.
// Neither GoogleTest nor Catch2 runs there without exceptions, iostreams and a heap (both
// throw to abort a test and format with std::string); this one needs none of them: tests
// register into a fixed table from static constructors, a failed check prints file, line,
// the expression and the values over semihosting and the test goes on, and main() returns
// the number of failed tests as QEMU's exit code.
//
//   TARGET_TEST(quaternion, product_of_conjugate_is_identity) { ... }
//   EXPECT_TRUE(cond);  EXPECT_NEAR(a, b, tol);  EXPECT_EQ(a, b);
#pragma once

#include "board.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace antsm::target_test {

using TestFunction = void (*)();

struct Registry {
  static constexpr std::size_t kMaxTests = 64;
  struct Entry {
    const char* suite;
    const char* name;
    TestFunction fn;
  };
  Entry entries[kMaxTests]{};  // NOLINT: a plain table filled by static constructors
  std::size_t count = 0;
  bool overflow = false;
  int failures_in_current = 0;
  std::uint32_t checks = 0;
};

inline Registry& registry() {
  static Registry r;
  return r;
}

struct Registrar {
  Registrar(const char* suite, const char* name, TestFunction fn) {
    Registry& r = registry();
    if (r.count == Registry::kMaxTests) {
      r.overflow = true;
      return;
    }
    r.entries[r.count++] = {suite, name, fn};
  }
};

inline void fail_location(const char* file, int line, const char* expr) {
  ++registry().failures_in_current;
  board::write("    ");
  board::write(file);
  board::write(":");
  board::write_int(line);
  board::write(": failed: ");
  board::write(expr);
  board::write("\n");
}

inline void check_true(bool ok, const char* file, int line, const char* expr) {
  ++registry().checks;
  if (!ok) {
    fail_location(file, line, expr);
  }
}

inline void check_near(double a, double b, double tol, const char* file, int line,
                       const char* expr) {
  ++registry().checks;
  if (!(std::fabs(a - b) <= tol)) {
    fail_location(file, line, expr);
    board::write("      values: ");
    board::write_fixed(a, 15);
    board::write(" vs ");
    board::write_fixed(b, 15);
    board::write(", tolerance ");
    board::write_fixed(tol, 15);
    board::write("\n");
  }
}

inline void check_eq(std::int64_t a, std::int64_t b, const char* file, int line, const char* expr) {
  ++registry().checks;
  if (a != b) {
    fail_location(file, line, expr);
    board::write("      values: ");
    board::write_int(a);
    board::write(" vs ");
    board::write_int(b);
    board::write("\n");
  }
}

// Runs every registered test; returns the number that failed (or 100 on a full registry).
int run_all();

}  // namespace antsm::target_test

#define TARGET_TEST(suite, name)                                                  \
  static void target_test_##suite##_##name();                                     \
  static const ::antsm::target_test::Registrar target_registrar_##suite##_##name( \
      #suite, #name, &target_test_##suite##_##name);                              \
  static void target_test_##suite##_##name()

#define EXPECT_TRUE(...) \
  ::antsm::target_test::check_true((__VA_ARGS__), __FILE__, __LINE__, #__VA_ARGS__)
#define EXPECT_NEAR(a, b, tol)                                                     \
  ::antsm::target_test::check_near(static_cast<double>(a), static_cast<double>(b), \
                                   static_cast<double>(tol), __FILE__, __LINE__,   \
                                   #a " ~ " #b " within " #tol)
#define EXPECT_EQ(a, b)                                                                      \
  ::antsm::target_test::check_eq(static_cast<std::int64_t>(a), static_cast<std::int64_t>(b), \
                                 __FILE__, __LINE__, #a " == " #b)
