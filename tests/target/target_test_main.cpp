// Entry point of the on-target math tests (target_test.hpp): runs every test, prints one
// line per test and a summary, and returns the number of failed tests (QEMU's exit code).
#include "target_test.hpp"

namespace antsm::target_test {

int run_all() {
  Registry& r = registry();
  if (r.overflow) {
    board::write("target tests: more than Registry::kMaxTests tests registered\n");
    return 100;
  }
  int failed = 0;
  for (std::size_t k = 0; k < r.count; ++k) {
    const Registry::Entry& e = r.entries[k];
    r.failures_in_current = 0;
    e.fn();
    board::write(r.failures_in_current == 0 ? "[ pass ] " : "[ FAIL ] ");
    board::write(e.suite);
    board::write(".");
    board::write(e.name);
    board::write("\n");
    failed += r.failures_in_current == 0 ? 0 : 1;
  }
  board::write("target tests: ");
  board::write_uint(r.count);
  board::write(" tests, ");
  board::write_uint(r.checks);
  board::write(" checks, ");
  board::write_int(failed);
  board::write(" failed; stack high-water ");
  board::write_uint(board::stack_high_water_bytes());
  board::write(" bytes\n");
  return failed;
}

}  // namespace antsm::target_test

int main() {
  return antsm::target_test::run_all();
}
