# Distributed gait learning for modular robots: top-level build.
# `make help` lists the targets.

BUILD   ?= build
VENV    ?= .venv
PY      := $(VENV)/bin/python
CC      ?= gcc
SAN     ?=
# `make Q=` shows every command.
Q       ?= @
OPT     ?= -O2
CFLAGS  ?= $(OPT) -g
WARN    := -Wall -Wextra -Werror
CSTD    := -std=c99 -D_POSIX_C_SOURCE=200809L
ALL_CFLAGS = $(CSTD) $(WARN) $(CFLAGS) $(SAN)

# Test binaries (Criterion) that `make test-c` runs; each fragment appends.
C_TESTS :=

.PHONY: all help deps fmus test test-c test-py test-asan run synthetic bench clean
# Everything the README's next commands need (tools/lcm_log.py reads the
# generated Python types).
all: fmus sim_host lcm-types

help:
	@echo "make deps      install Debian packages and the Python venv (.venv)"
	@echo "make fmus      build, zip and list the controller FMUs in $(BUILD)/fmus"
	@echo "make ssp ROBOT=robots/X.yaml  the robot's controller network as an SSP package in $(BUILD)/ssp"
	@echo "make physics-fmu ROBOT=robots/X.yaml [PROFILE=P]  the robot's ODE world as an FMU in $(BUILD)/physics-fmus"
	@echo "make run       main job: a learning trial of the ATRON crawler, log in runs/crawler"
	@echo "make python-fmu  the learner written in Python as an FMU (pythonfmu); run-python: the main job with it"
	@echo "make test      all tests (C unit tests with Criterion, Python tests with pytest)"
	@echo "make test-asan the C tests under AddressSanitizer + UndefinedBehaviorSanitizer"
	@echo "make test-leaks 1000 life cycles of every FMU under LeakSanitizer"
	@echo "make fuzz      every fuzz target for FUZZ_SECONDS (default 60) each"
	@echo "make synthetic the standalone FMU sweep on the synthetic millipede, with plot"
	@echo "make bench     physics and co-simulation timings, first us/step before (legacy) and after"
	@echo "make bench-speed  only the before/after table (8, 30, 50, 90 modules, M-TRAN walker)"
	@echo "make robot-images  a PNG of every robot in build/robot-images"
	@echo "make sequences  plan the self-reconfiguration sequences (robots/sequences); check-sequences: fail if stale"
	@echo "make lcm-java  Java classes of the LCM types, for lcm-spy"
	@echo "make embedded-size  flash and RAM of the learner core on a Cortex-M4"
	@echo "make fig3 ... fig6  one of the paper's experiments as a resumable sweep (QUICK=1, WORKERS=N,"
	@echo "               SCHEDULER=tcp://HOST:PORT: on a Dask cluster of your own, README)"
	@echo "make reproduce all four; make report: results/REPORT.md from the trials on disk"
	@echo "make fig-cpg, fig-links  beyond the paper: CPG learners, learning under link faults"
	@echo "make view LOG=F.lcmlog   the 3D viewer on a run log (make video LOG=...: an MP4)"
	@echo "make video-reconf  an MP4 of the crawler reconfiguring into the quadruped (runs/reconf)"
	@echo "make check-robots  fail if a robot file differs from its generator or does not pass --check"
	@echo "make spy LOG=F.lcmlog    lcm-spy on a run log"
	@echo "make clean     remove $(BUILD)"

deps:
	@tools/install_deps.sh

$(PY):
	@tools/install_deps.sh

# The tests import the tools as the venv's package (pyproject.toml): a
# changed pyproject.toml reinstalls it before they run.
$(VENV)/.pyproject.stamp: pyproject.toml | $(PY)
	@tools/install_deps.sh

include controller_fmu/controller_fmu.mk
# cosim.mk first: sim_host.mk links its library into the sim_host binary.
include sim_host/cosim/cosim.mk
include sim_host/sim_host.mk
include physics_fmu/physics_fmu.mk
include viewer/viewer.mk
include tests/fuzz/fuzz.mk
include tests/leak/leak.mk
include tests/importers/fmi4j/fmi4j.mk
include tools/experiments.mk
include tools/reconf/reconf.mk
include tools/mutate/mutate.mk

# TEST_JOBS processes (default: both cores) build what the tests need, run
# each Criterion suite's tests and pytest's (pytest-xdist). A third pytest
# worker is slower here (idle, 2026-12-22: pytest 517 s on 3 workers against
# 486 s on 2, with about 8 % more CPU time). The last line is make test's wall
# time, installing and building included.
TEST_JOBS ?= 2
PYTEST_WORKERS ?= $(TEST_JOBS)
TEST_PY_NEEDS = fmus $(TEST_FMUS) $(PY_FMU) sim_host physics-fmu lcm-types lcm-java fmi4j-harness \
  $(VENV)/.pyproject.stamp
.PHONY: test-build
test-build: $(C_TESTS) $(TEST_PY_NEEDS)

test:
	@start=$$(date +%s); tools/install_deps.sh && \
	  $(MAKE) --no-print-directory -j$(TEST_JOBS) test-build && \
	  $(MAKE) --no-print-directory test-c && $(MAKE) --no-print-directory test-py; \
	  rc=$$?; echo "make test: $$(( $$(date +%s) - start )) s wall, exit status $$rc"; exit $$rc

# Each Criterion suite is a target of its own, TEST_JOBS suites at once (each
# on TEST_JOBS processes) with its output kept together (-Otarget), so the
# physics suite's 15-s closed-loop test does not hold the other suites back.
C_TEST_RUNS = $(addsuffix .run,$(C_TESTS))
.PHONY: $(C_TEST_RUNS)
test-c: $(C_TESTS)
	@$(MAKE) --no-print-directory -j$(TEST_JOBS) -Otarget $(C_TEST_RUNS)
# Under the sanitisers a LeakSanitizer report fails the suite: Criterion
# counts a test that leaked as passed (the report comes after its result),
# so each suite's stderr is kept, shown, and searched.
$(C_TEST_RUNS): %.run: %
	@echo "== $<"; $(RUN_C_TEST)
ifneq ($(findstring address,$(SAN)),)
RUN_C_TEST = rc=0; $< --jobs $(TEST_JOBS) 2> $<.stderr || rc=$$?; cat $<.stderr >&2; \
  [ $$rc -eq 0 ] || exit $$rc; if grep -q "ERROR: LeakSanitizer" $<.stderr; then \
  echo "$<: LeakSanitizer reported a leak (above): the suite fails" >&2; exit 1; fi
else
RUN_C_TEST = $< --jobs $(TEST_JOBS)
endif

# pytest-xdist on PYTEST_WORKERS processes, a test file per worker (--dist
# loadfile: a file's module fixtures run once), the longest files first
# (tests/python/conftest.py); the ten slowest tests are listed at the end.
test-py: $(TEST_PY_NEEDS) | $(PY)
	$(PY) -m pytest -q -n $(PYTEST_WORKERS) --dist loadfile --durations=10 tests/python

# The C tests (and the FMU binaries they load) under AddressSanitizer and
# UndefinedBehaviorSanitizer, in a build folder of their own.
ASAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
test-asan: deps fmus $(TEST_FMUS) lcm-types
	@$(MAKE) --no-print-directory BUILD=$(BUILD)/asan OPT=-O1 SAN="$(ASAN_FLAGS)" test-c sim_host leak-check
	SIM_HOST=$(BUILD)/asan/bin/sim_host $(PY) -m pytest -q tests/python/cosim/test_cosim.py \
	  tests/python/cosim/test_faults.py tests/python/cosim/test_bad_inputs.py

# Main job: a real learning trial of the ATRON crawler (FMUs, ODE, LCM),
# printing its velocity as it learns; log and summary in runs/crawler/,
# replaced by each `make run` (RUN_OUT=DIR keeps them elsewhere).
RUN_OUT ?= runs/crawler
run: deps
	@$(MAKE) --no-print-directory all
	$(SH_BIN) --experiment tools/experiments/crawler-learning.yaml --out $(RUN_OUT) --overwrite

# The full synthetic sweep: 4..36 legs, 10 trials each, table, fit and PNG.
synthetic: deps fmus
	$(PY) tools/synthetic_millipede.py --out $(BUILD)/synthetic

# Timings: microseconds per step before (the -legacy profiles) and after,
# physics alone per robot and per module count, then the cost of the
# co-simulation against the physics in the same runs, then the physics FMU's
# cost per physics step against sim_host's (tools/physics_fmu/bench.py).
bench: deps
	@$(MAKE) --no-print-directory fmus sim_host physics-fmu
	@$(MAKE) --no-print-directory bench-physics
	@tools/bench_cosim.sh $(SH_BIN)
	@$(PY) tools/physics_fmu/bench.py

clean:
	rm -rf $(BUILD)
