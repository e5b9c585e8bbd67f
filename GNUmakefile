# Thin front door; the scripts do the work (see README.md).
.PHONY: demo test bench package lint format bootstrap clean

demo:
	@scripts/demo.sh

test:
	@scripts/run_tests.sh

bench:
	@scripts/bootstrap.sh host
	@cmake --preset host-release >/dev/null
	@cmake --build --preset host-release --target antsm_bench_models antsm_bench_control antsm_bench_agent_link antsm_bench_sil antsm_bench_mujoco
	@build/host-release/tests/antsm_bench_models --benchmark_min_time=0.5
	@build/host-release/tests/antsm_bench_control --benchmark_min_time=0.5
	@build/host-release/tests/antsm_bench_agent_link --benchmark_min_time=0.5
	@build/host-release/tests/antsm_bench_sil
	@build/host-release/tests/antsm_bench_mujoco --benchmark_min_time=0.5

# The Debian package (CPack) into build/host-release/antsm_<version>_<arch>.deb.
package:
	@scripts/bootstrap.sh host
	@cmake --preset host-release >/dev/null
	@cmake --build --preset host-release --target package

lint:
	@scripts/lint.sh format
	@cmake --preset host-release >/dev/null
	@scripts/lint.sh tidy build/host-release

format:
	@git ls-files -co --exclude-standard -- '*.cpp' '*.hpp' '*.h' | xargs clang-format -i

bootstrap:
	@scripts/bootstrap.sh host

clean:
	rm -rf build out
