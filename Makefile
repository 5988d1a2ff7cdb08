# The two commands of the README are `make demo` and `make test`; both install what is missing.
BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CDPM := $(BUILD_DIR)/bin/cdpm-design
DEMO_DIR ?= $(BUILD_DIR)/demo

DEBIAN_PACKAGES := g++ make cmake pkg-config libeigen3-dev coinor-libipopt-dev libnlopt-cxx-dev \
                   nlohmann-json3-dev libgtest-dev libbenchmark-dev \
                   libopenmpi-dev openmpi-bin
FUZZ_PACKAGES := clang libclang-rt-14-dev

.PHONY: all deps build test bench demo schedules fuzz sanitize clean fuzz-deps

all: build

# Installs the missing Debian packages (as root), or prints the exact command and stops.
deps:
	@./cmake/install-deps.sh $(DEBIAN_PACKAGES)

fuzz-deps:
	@./cmake/install-deps.sh $(FUZZ_PACKAGES)

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	@for b in $(BUILD_DIR)/bench/*_bench; do echo "== $$b"; $$b --benchmark_min_time=0.2 || exit 1; done

# The main job on the embedded default (the paper's robot and trajectory), then the stored
# workspace schedule driving a line across its region (cmake/demo.sh).
demo: build
	./cmake/demo.sh $(CDPM) $(DEMO_DIR)

# Regenerates the schedules stored in schedules/ from the current code.
# paper-circle.json is the default design (goal min-vibration), paper-circle-max-damping.json the
# earlier default. The example robots' schedules use the targets derived from each robot
# (docs/synthesis.md) and were designed with max-damping, pinned here since the default changed;
# paper-workspace.json is the paper case's default workspace (docs/synthesize-command.md).
schedules: build
	$(CDPM) synthesize --out schedules/paper-circle.json
	$(CDPM) synthesize --goal max-damping --out schedules/paper-circle-max-damping.json
# three-cable's circle ramps up over 2 s (a start at speed from rest slacked cable 2 whatever the
# gains: docs/example-robots.md); 61 samples keep the spline of L(s) within 1 mm at its open end.
	$(CDPM) synthesize --robot examples/robots/three-cable.json --goal max-damping \
	  --trajectory examples/trajectories/three-cable-circle.json --samples 61 --out schedules/three-cable.json
	$(CDPM) synthesize --robot examples/robots/redundant-eight.json --goal max-damping \
	  --trajectory examples/trajectories/redundant-eight-bounds.json --samples 16 --out schedules/redundant-eight.json
	$(CDPM) synthesize --workspace --goal max-damping --out schedules/paper-workspace.json
# The rigid platforms (issue 14 §7): cogiro's tour starts and stops at rest with zero acceleration
# ("rest" ends, docs/trajectory-format.md) and reaches the damping target 0.5 at every sample and
# between (measured best 0.646); 31 samples (every 2/3 s) put the tour's waypoints (t = 0, 6, 12,
# 20 s, where its jerk steps) on the sample grid and keep the interpolated lengths within 0.3 mm.
# The goal is pinned like the other example robots'.
	$(CDPM) synthesize --robot examples/robots/cogiro.json --trajectory examples/trajectories/cogiro-tour.json \
	  --samples 31 --damping-target 0.5 --goal max-damping --out schedules/cogiro.json
# fast-cabin: static EE-tension feedback damps its cabin modes (0.17-0.66 Hz, among 0.15-0.32 Hz rope
# swings) to zeta ~0.01-0.03 only, so the targets are capped at half of what it reaches (docs/synthesis.md,
# "Targets the winches can reach"). Diagonal K_T: full K_T cost 12x the CPU on 3 samples of the scan
# (86 vs 7 s) for zeta 0.036-0.040 vs 0.012-0.034, both short of their caps between samples. Along
# fast-cap-edge (200 s from the cap's edge, rest ends), not the 1800 s scan: 9 samples of the scan miss
# the IK's lengths by 0.6 m, and validating it simulates 2 x 1800 s (README "Beyond the seed").
# 17 samples keep the interpolated lengths within validate's 1 mm (0.79 mm). The goal is pinned.
	$(CDPM) synthesize --robot examples/robots/fast-cabin.json --trajectory examples/trajectories/fast-cap-edge.json \
	  --samples 17 --damping-target 0.5 --goal max-damping --structure diagonal --reach-margin 0.5 \
	  --out schedules/fast-cabin.json
# long-span: its 0.14-0.19 Hz cable swing is barely controllable from the winches, so the targets
# are capped at a quarter of what tension feedback reaches (docs/synthesis.md, "Targets the winches
# can reach"); diagonal K_T: the full K_T reaches more at the samples but its interpolated gains are
# unstable between them (README "Beyond the seed"). The goal is pinned (the default may change).
	$(CDPM) synthesize --robot examples/robots/long-span.json --trajectory examples/trajectories/long-span-line.json \
	  --samples 24 --goal max-damping --structure diagonal --reach-margin 0.25 --out schedules/long-span.json

# ASan + UBSan build in its own folder (-O1 -g, Eigen's own asserts on), running the whole test
# suite; the first UBSan report stops the test (halt_on_error). Suppressions, each with its reason:
# tests/sanitize/*.supp. Test timeouts are 4 times the normal ones (cmake/CdpmTest.cmake); the
# fuzz replays (tests/fuzz/) run the libFuzzer targets' checks on their seeds here too.
# SANITIZE_EXCLUDE: ctest -E regex of tests left out of this run, each with
# its reason below.
# - WorkspaceMpi.TwoRanksWriteTheSingleProcessFile: LeakSanitizer reports what Open MPI's MPI_Init
#   allocates in the plugins it dlopen()s and closes again; their frames show as "<unknown module>",
#   so no suppression can name them (the libraries' own leaks are in tests/sanitize/lsan.supp).
#   The other WorkspaceMpi tests run here and pass.
SANITIZE_DIR ?= $(BUILD_DIR)-sanitize
SANITIZE_FLAGS := -O1 -g
SANITIZE_EXCLUDE ?= WorkspaceMpi\.TwoRanksWriteTheSingleProcessFile
SANITIZE_ENV := ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=$(CURDIR)/tests/sanitize/ubsan.supp \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp:print_suppressions=0
sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=Debug -DCDPM_SANITIZE=ON -DCDPM_BUILD_BENCH=OFF \
	  -DCMAKE_CXX_FLAGS_DEBUG="$(SANITIZE_FLAGS)" -DCMAKE_C_FLAGS_DEBUG="$(SANITIZE_FLAGS)"
	cmake --build $(SANITIZE_DIR) -j $(JOBS)
	cd $(SANITIZE_DIR) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS) \
	  $(if $(SANITIZE_EXCLUDE),-E '$(SANITIZE_EXCLUDE)')

# libFuzzer on the schedule, robot and trajectory readers, each for a bounded time (not part of
# `make test`); seeds: the malformed corpora and the example files. FUZZ_RUNS=N stops each at N
# executions instead (-runs). FUZZ_FLAGS: further libFuzzer flags; by default inputs are mutated
# up to 16 KiB (the big seeds, a 10 000-waypoint trajectory and a deeply nested schedule, are
# still run whole when loaded, but mutating them would cut the executions per second ~100-fold),
# crashes go to $(BUILD_DIR)-fuzz/artifacts/, and each run ends with its execution count.
# A crash found here is fixed and its input kept under tests/fuzz/<reader>/ (tests/fuzz/README.md).
FUZZ_SECONDS ?= 60
FUZZ_LIMIT = $(if $(FUZZ_RUNS),-runs=$(FUZZ_RUNS),-max_total_time=$(FUZZ_SECONDS))
FUZZ_FLAGS ?= -max_len=16384 -timeout=120 -print_final_stats=1
FUZZ_RUN = -artifact_prefix=$(BUILD_DIR)-fuzz/artifacts/ $(FUZZ_LIMIT) $(FUZZ_FLAGS)
FUZZERS := schedule_loader_fuzzer robot_loader_fuzzer trajectory_loader_fuzzer
fuzz: deps fuzz-deps
	CC=clang CXX=clang++ cmake -S . -B $(BUILD_DIR)-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCDPM_FUZZ=ON \
	  -DCDPM_BUILD_TESTS=OFF -DCDPM_BUILD_BENCH=OFF
	cmake --build $(BUILD_DIR)-fuzz -j $(JOBS) --target $(FUZZERS)
	mkdir -p $(BUILD_DIR)-fuzz/corpus/schedule $(BUILD_DIR)-fuzz/corpus/robot $(BUILD_DIR)-fuzz/corpus/trajectory \
	  $(BUILD_DIR)-fuzz/artifacts
	$(BUILD_DIR)-fuzz/bin/schedule_loader_fuzzer $(FUZZ_RUN) \
	  $(BUILD_DIR)-fuzz/corpus/schedule tests/runtime/data examples/schedules $(wildcard tests/fuzz/schedule)
	$(BUILD_DIR)-fuzz/bin/robot_loader_fuzzer $(FUZZ_RUN) \
	  $(BUILD_DIR)-fuzz/corpus/robot tests/cli/hostile/robots examples/robots $(wildcard tests/fuzz/robot)
	$(BUILD_DIR)-fuzz/bin/trajectory_loader_fuzzer $(FUZZ_RUN) \
	  $(BUILD_DIR)-fuzz/corpus/trajectory tests/cli/hostile/trajectories examples/trajectories $(wildcard tests/fuzz/trajectory)

clean:
	rm -rf $(BUILD_DIR) $(BUILD_DIR)-sanitize $(BUILD_DIR)-fuzz
