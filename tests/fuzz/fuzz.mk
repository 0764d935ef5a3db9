# tests/fuzz: libFuzzer targets for every reader of untrusted input.
# Included by the top Makefile (BUILD, CSTD, WARN, Q, SH_LIB_SRC, CO_SRC,
# LCM_C_SRC, FMI_HEADERS, SH_BIN, FMUS, PY come from it and its fragments).
#
#   make fuzz FUZZ_SECONDS=N   seeds the corpora from the project's files and
#                              runs each target N s (default 60), one at a time
#   make fuzz-regress          replays tests/fuzz/regressions/<target>/*
#
# The targets and every library object they test are built with clang,
# ASan + UBSan and libFuzzer coverage, in $(BUILD)/fuzz; corpora grow in
# $(BUILD)/fuzz/corpus/<target>, findings go to $(BUILD)/fuzz/crashes/<target>.

FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_DIR     := $(BUILD)/fuzz
FUZZ_TARGETS := fuzz_robot fuzz_robot_world fuzz_experiment fuzz_model_description fuzz_fmu_archive fuzz_lcm_log
FUZZ_BINS    := $(FUZZ_TARGETS:%=$(FUZZ_DIR)/bin/%)
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_PKGS    := libzip expat yaml-0.1 ode ccd glib-2.0 jansson zlib
FUZZ_CFLAGS   = $(CSTD) $(WARN) -O1 -g $(FUZZ_SAN) $(SH_INC) -I$(LCM_C) \
                -I$(FMI_HEADERS) -Itests/fuzz $(shell pkg-config --cflags $(FUZZ_PKGS))
FUZZ_LIBS    := $(shell pkg-config --libs $(FUZZ_PKGS)) -llcm -ldl -lm -pthread
FUZZ_SRC      = $(SH_LIB_SRC) $(CO_SRC) $(LCM_C_SRC) tests/fuzz/fz_file.c
FUZZ_OBJ      = $(patsubst %.c,$(FUZZ_DIR)/obj/%.o,$(FUZZ_SRC)) $(FUZZ_DIR)/obj/ph_profile_text.o
FUZZ_LIBA    := $(FUZZ_DIR)/libfuzzed.a
# Inputs as large as the largest real file of each kind, and more.
FUZZ_OPTS_fuzz_robot             := -max_len=65536
FUZZ_OPTS_fuzz_robot_world       := -max_len=65536
FUZZ_OPTS_fuzz_experiment        := -max_len=16384
FUZZ_OPTS_fuzz_model_description := -max_len=262144
FUZZ_OPTS_fuzz_fmu_archive       := -max_len=262144
FUZZ_OPTS_fuzz_lcm_log           := -max_len=131072

# (fuzz-run-% is not .PHONY: make skips pattern rules for phony targets.)
.PHONY: fuzz fuzz-build fuzz-regress
fuzz-build: $(FUZZ_BINS) $(FUZZ_DIR)/seeds/.stamp

$(FUZZ_DIR)/obj/%.o: %.c $(SH_HDRS) $(CO_HDR) $(LCM_C)/.stamp tests/fuzz/fuzz.mk
	@mkdir -p $(@D)
	@echo "CC   $@"
	$(Q)$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@

$(FUZZ_DIR)/obj/ph_profile_text.o: sim_host/physics/ph_profile_text.S $(SH_PROFILES)
	@mkdir -p $(@D)
	$(Q)$(FUZZ_CC) -Isim_host/physics -c $< -o $@

$(FUZZ_LIBA): $(FUZZ_OBJ)
	$(Q)rm -f $@ && ar rcs $@ $^

$(FUZZ_DIR)/bin/%: tests/fuzz/%.c $(FUZZ_LIBA)
	@mkdir -p $(@D)
	@echo "LD   $@"
	$(Q)$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer $< $(FUZZ_LIBA) $(FUZZ_LIBS) -o $@

# Seeds: the project's robot and experiment files, its FMUs, a real log.
$(FUZZ_DIR)/seeds/.stamp: tests/fuzz/make_seeds.py tests/fuzz/seed-run.yaml $(SH_BIN) $(FMUS) \
                          $(wildcard robots/*.yaml tests/bad_inputs/*/*.yaml) | $(PY)
	@rm -rf $(FUZZ_DIR)/seeds $(FUZZ_DIR)/seed-run
	$(Q)$(SH_BIN) --experiment tests/fuzz/seed-run.yaml --out $(FUZZ_DIR)/seed-run --quiet
	$(Q)$(PY) tests/fuzz/make_seeds.py $(FUZZ_DIR)/seeds $(FUZZ_DIR)/seed-run/run.lcmlog $(FMUS)
	@touch $@

fuzz-regress: $(FUZZ_BINS)
	@set -e; for t in $(FUZZ_TARGETS); do \
	  files=$$(find tests/fuzz/regressions/$$t -type f 2>/dev/null | sort); \
	  [ -z "$$files" ] || { echo "== $$t: regressions"; $(FUZZ_DIR)/bin/$$t $$files 2>&1 \
	    | grep -E '^Executed|ERROR|SUMMARY'; }; \
	done

fuzz: fuzz-build fuzz-regress
	@set -e; for t in $(FUZZ_TARGETS); do $(MAKE) --no-print-directory fuzz-run-$$t; done

# One target for FUZZ_SECONDS, niced; the last status line and the stats.
fuzz-run-%: $(FUZZ_DIR)/bin/% $(FUZZ_DIR)/seeds/.stamp
	@mkdir -p $(FUZZ_DIR)/corpus/$* $(FUZZ_DIR)/crashes/$*
	@echo "== $*: $(FUZZ_SECONDS) s"
	@nice $(FUZZ_DIR)/bin/$* -max_total_time=$(FUZZ_SECONDS) -timeout=10 -print_final_stats=1 \
	    $(FUZZ_OPTS_$*) -artifact_prefix=$(FUZZ_DIR)/crashes/$*/ \
	    $(FUZZ_DIR)/corpus/$* $(FUZZ_DIR)/seeds/$* > $(FUZZ_DIR)/$*.log 2>&1 \
	    || { tail -60 $(FUZZ_DIR)/$*.log; exit 1; }
	@grep -E '^#[0-9]+' $(FUZZ_DIR)/$*.log | tail -1
	@grep -E 'stat::(number_of_executed_units|average_exec_per_sec)' $(FUZZ_DIR)/$*.log
