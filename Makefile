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
all: fmus

help:
	@echo "make deps      install Debian packages and the Python venv (.venv)"
	@echo "make fmus      build, zip and list the controller FMUs in $(BUILD)/fmus"
	@echo "make run       main job: a real run of the default robot, with its output"
	@echo "make test      all tests (C unit tests with Criterion, Python tests with pytest)"
	@echo "make test-asan the C tests under AddressSanitizer + UndefinedBehaviorSanitizer"
	@echo "make embedded-size  flash and RAM of the learner core on a Cortex-M4"
	@echo "make clean     remove $(BUILD)"

deps:
	@tools/install_deps.sh

$(PY):
	@tools/install_deps.sh

include controller_fmu/controller_fmu.mk
-include sim_host/sim_host.mk

test: deps
	@$(MAKE) --no-print-directory test-c
	@$(MAKE) --no-print-directory test-py

test-c: $(C_TESTS)
	@set -e; for t in $(C_TESTS); do echo "== $$t"; $$t --jobs 1; done

test-py: fmus | $(PY)
	$(PY) -m pytest -q tests/python

# The C tests (and the FMU binaries they load) under AddressSanitizer and
# UndefinedBehaviorSanitizer, in a build folder of their own.
ASAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
test-asan: deps
	@$(MAKE) --no-print-directory BUILD=$(BUILD)/asan OPT=-O1 SAN="$(ASAN_FLAGS)" test-c

# Main job (until the co-simulation host lands): one standalone learning
# trial of AtronBasic FMUs on the synthetic millipede, printing its curve.
run: deps fmus
	$(PY) tools/synthetic_millipede.py --curve 12

# The full synthetic sweep: 4..36 legs, 10 trials each, table, fit and PNG.
synthetic: deps fmus
	$(PY) tools/synthetic_millipede.py --out $(BUILD)/synthetic

clean:
	rm -rf $(BUILD)
