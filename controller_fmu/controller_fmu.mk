# Controller FMUs: the learner core, the shared FMI layer and the models.
# Each FMU is staged in $(BUILD)/stage/<id>/ (sources/, binaries/linux64/,
# modelDescription.xml generated from the model's variable table), then
# zipped into $(BUILD)/fmus/<id>.fmu.

CF := controller_fmu
LEARNER_SRC := $(addprefix $(CF)/learner/,gl_rng.c gl_learner.c gl_gait_table.c gl_atron_actions.c gl_iteration.c \
                 gl_cpg.c gl_climb.c)
LEARNER_HDR := $(wildcard $(CF)/learner/*.h)
FMI_SRC     := $(CF)/fmi/fmi2_functions.c $(CF)/fmi/fmu_variables.c
FMI_HDR     := $(CF)/fmi/fmu_model.h $(CF)/models/model_common.h
CORE_CFLAGS  = $(ALL_CFLAGS) -Wpedantic -I$(CF)/learner -I$(CF)/fmi -I$(CF)/models
# fmpy ships the FMI 2.0 headers; found lazily, once the venv exists.
FMI_HEADERS  = $(shell $(PY) -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')

# The .so's debug information names its sources and headers: mapped to
# fixed names, so the archive's bytes do not depend on the checkout's path
# nor on the venv's.
FMU_PREFIX_MAP = -ffile-prefix-map=$(CURDIR)=. -ffile-prefix-map=$(FMI_HEADERS)=fmi2-headers

# The FMUs' version attribute: raise it when their behaviour changes (the
# GUID already changes with the interface).
FMU_VERSION := 1.2

FMU_IDS := atron_basic atron_gait_table mtran_gait_table atron_cpg_limited atron_cpg_continuous mtran_cpg
FMUS    := $(FMU_IDS:%=$(BUILD)/fmus/%.fmu)

MODEL_SRC_atron_basic      := $(CF)/models/atron_basic/atron_basic.c
MODEL_CFG_atron_basic      :=
MODEL_SRC_atron_gait_table := $(CF)/models/gait_table/gait_table.c
MODEL_CFG_atron_gait_table := $(CF)/models/atron_gait_table/config.h
MODEL_SRC_mtran_gait_table := $(CF)/models/gait_table/gait_table.c
MODEL_CFG_mtran_gait_table := $(CF)/models/mtran_gait_table/config.h
# The CPG family (issue 18): one model, a config per module type.
$(foreach f,atron_cpg_limited atron_cpg_continuous mtran_cpg,\
  $(eval MODEL_SRC_$(f) := $(CF)/models/cpg/cpg.c)$(eval MODEL_CFG_$(f) := $(CF)/models/$(f)/config.h))
# A controller that fails on purpose, for the host's tests (not shipped).
TEST_FMU_IDS := fault_injector
TEST_FMUS    := $(TEST_FMU_IDS:%=$(BUILD)/test-fmus/%.fmu)
MODEL_SRC_fault_injector   := tests/fmus/fault_injector/fault_injector.c
MODEL_CFG_fault_injector   :=

# A learner written in Python (controller_fmu/python), built by pythonfmu:
# atron_basic's variables and algorithm; `make run-python` runs the main
# job's trial with it (log in runs/crawler-python).
PY_FMU := $(BUILD)/python-fmus/atron_basic_py.fmu
.PHONY: python-fmu run-python
python-fmu: $(PY_FMU)
$(PY_FMU): $(wildcard $(CF)/python/*.py) LICENSE requirements.txt | $(PY)
	$(PY) $(CF)/python/build_fmu.py --out $@
PY_RUN_OUT ?= runs/crawler-python
run-python: $(PY_FMU) sim_host
	$(SH_BIN) --experiment tools/experiments/crawler-learning.yaml --fmu $(PY_FMU) --out $(PY_RUN_OUT) --overwrite

.PHONY: fmus embedded-size
fmus: $(FMUS)
	@for f in $(FMUS); do echo "fmu: $$f"; done

# $(1) = FMU id, $(2) = folder of the .fmu
define FMU_RULES
$(1)_STAGE := $(BUILD)/stage/$(1)
$(1)_SRCS  := $(LEARNER_SRC) $(FMI_SRC) $(MODEL_SRC_$(1))
$(1)_FILES := $$($(1)_SRCS) $(LEARNER_HDR) $(FMI_HDR) $(MODEL_CFG_$(1))

$$($(1)_STAGE)/sources.stamp: $$($(1)_FILES)
	@rm -rf $$($(1)_STAGE)/sources && mkdir -p $$($(1)_STAGE)/sources
	@cp $$^ $$($(1)_STAGE)/sources/
	@touch $$@

$$($(1)_STAGE)/binaries/linux64/$(1).so: $$($(1)_STAGE)/sources.stamp | $(PY)
	@mkdir -p $$(@D)
	@echo "CC   $$@"
	$(Q)$(CC) $(CSTD) $(WARN) -Wpedantic $(CFLAGS) $(SAN) $$(FMU_PREFIX_MAP) -fPIC -fvisibility=hidden -shared -static-libgcc \
	  -Wl,--no-undefined -Wl,-rpath,'$$$$ORIGIN' -I$$($(1)_STAGE)/sources -I$$(FMI_HEADERS) \
	  -o $$@ $$(addprefix $$($(1)_STAGE)/sources/,$$(notdir $$($(1)_SRCS))) -lm

$(BUILD)/tools/fmu_xml_$(1): $$($(1)_STAGE)/sources.stamp $(CF)/fmi/fmu_xml.c $(CF)/fmi/fmu_deps.c $(CF)/fmi/fmu_deps.h
	@mkdir -p $$(@D)
	@echo "CC   $$@"
	$(Q)$(CC) $(CSTD) $(WARN) $(CFLAGS) -DFMU_VERSION='"$(FMU_VERSION)"' -I$$($(1)_STAGE)/sources \
	  -I$(CF)/fmi -o $$@ $(CF)/fmi/fmu_xml.c $(CF)/fmi/fmu_deps.c \
	  $$(addprefix $$($(1)_STAGE)/sources/,$$(filter-out fmi2_functions.c,$$(notdir $$($(1)_SRCS)))) -lm

$$($(1)_STAGE)/modelDescription.xml: $(BUILD)/tools/fmu_xml_$(1)
	@echo "GEN  $$@"
	$(Q)$$< $$(notdir $$($(1)_SRCS)) > $$@.tmp && mv $$@.tmp $$@

$$($(1)_STAGE)/documentation/index.html: $(BUILD)/tools/fmu_xml_$(1)
	@mkdir -p $$(@D)
	$(Q)$$< --html > $$@.tmp && mv $$@.tmp $$@

# The project's licence travels with every FMU (modelDescription names it).
$$($(1)_STAGE)/documentation/LICENSE.txt: LICENSE
	@mkdir -p $$(@D) && cp $$< $$@

# Zipped from a copy with fixed timestamps and no extra attributes, so the
# same sources give the same .fmu bytes.
$(2)/$(1).fmu: $$($(1)_STAGE)/modelDescription.xml $$($(1)_STAGE)/binaries/linux64/$(1).so \
	  $$($(1)_STAGE)/documentation/index.html $$($(1)_STAGE)/documentation/LICENSE.txt
	@echo "ZIP  $$@"
	@mkdir -p $$(@D) && rm -rf $$@.tmp $(BUILD)/zip/$(1) && mkdir -p $(BUILD)/zip/$(1)
	$(Q)cp -r $$($(1)_STAGE)/modelDescription.xml $$($(1)_STAGE)/binaries $$($(1)_STAGE)/sources \
	  $$($(1)_STAGE)/documentation $(BUILD)/zip/$(1)/ && \
	  cd $(BUILD)/zip/$(1) && find . -exec touch -h -d '2000-01-01 00:00:00 UTC' {} + && \
	  TZ=UTC zip -q -X -r $$(abspath $$@.tmp) modelDescription.xml binaries sources documentation
	@mv $$@.tmp $$@
endef
$(foreach f,$(FMU_IDS),$(eval $(call FMU_RULES,$(f),$(BUILD)/fmus)))
$(foreach f,$(TEST_FMU_IDS),$(eval $(call FMU_RULES,$(f),$(BUILD)/test-fmus)))

# ---- C unit tests of the learner core and the FMI layer (Criterion) ----
UNIT_TESTS := $(patsubst tests/unit/%.c,$(BUILD)/tests/%,$(wildcard tests/unit/test_*.c))
C_TESTS += $(UNIT_TESTS)

# The suites that dlopen the built FMUs (test_fmi*.c), through one loader
# (tests/unit/fmu_harness.c).
FMU_HARNESS := tests/unit/fmu_harness.c tests/unit/fmu_harness.h
FMI_UNIT_TESTS := $(filter $(BUILD)/tests/test_fmi%,$(UNIT_TESTS))
$(FMI_UNIT_TESTS): $(BUILD)/tests/%: tests/unit/%.c $(FMU_HARNESS) $(FMUS) $(LEARNER_HDR)
	@mkdir -p $(@D)
	@echo "CC   $@"
	$(Q)$(CC) $(CORE_CFLAGS) -I$(FMI_HEADERS) -DBUILD_DIR='"$(abspath $(BUILD))"' -o $@ $< \
	  tests/unit/fmu_harness.c -ldl -lcriterion

# The tampered-state corpus, once per shipped FMU: linked with the FMU's
# variable table (to know where each variable sits in a state), it loads
# the FMU's own binary.
define STATE_CORPUS_RULE
C_TESTS += $(BUILD)/tests/test_state_corpus_$(1)
$(BUILD)/tests/test_state_corpus_$(1): tests/unit/fmu_state_corpus.c $(FMU_HARNESS) \
	  $$($(1)_STAGE)/sources.stamp $$($(1)_STAGE)/binaries/linux64/$(1).so $$($(1)_STAGE)/modelDescription.xml
	@mkdir -p $$(@D)
	@echo "CC   $$@"
	$(Q)$(CC) $(CORE_CFLAGS) -I$$($(1)_STAGE)/sources -I$$(FMI_HEADERS) -DFMU_ID='"$(1)"' \
	  -DBUILD_DIR='"$(abspath $(BUILD))"' -o $$@ $$< tests/unit/fmu_harness.c \
	  $$(addprefix $$($(1)_STAGE)/sources/,$$(filter-out fmi2_functions.c,$$(notdir $$($(1)_SRCS)))) \
	  -ldl -lcriterion -lm
endef
$(foreach f,$(FMU_IDS),$(eval $(call STATE_CORPUS_RULE,$(f))))

$(BUILD)/tests/test_%: tests/unit/test_%.c $(LEARNER_SRC) $(LEARNER_HDR)
	@mkdir -p $(@D)
	@echo "CC   $@"
	$(Q)$(CC) $(CORE_CFLAGS) -o $@ $< $(LEARNER_SRC) -lcriterion -lm

# ---- a robot's controller network as an SSP 1.0 package ----
# make ssp ROBOT=robots/atron-crawler.yaml [FMU=...] [SEED=7] [SSP_ARGS=...] [WITH_PHYSICS=1]
# writes $(BUILD)/ssp/<robot>.ssp (tools/ssp/make_ssp.py).
ROBOT ?= robots/atron-crawler.yaml
SEED  ?= 7
.PHONY: ssp
# WITH_PHYSICS=1: the whole robot, its physics FMU too (physics_fmu/), in
# $(BUILD)/ssp/<robot>-physics.ssp; it runs with no top-level input.
WITH_PHYSICS ?=
ssp: fmus sim_host $(if $(WITH_PHYSICS),physics-fmu) | $(PY)
	$(PY) tools/ssp/make_ssp.py --robot $(ROBOT) --seed $(SEED) $(if $(FMU),--fmu $(FMU)) \
	  $(if $(WITH_PHYSICS),--physics $(PF_FMU)) $(SSP_ARGS) \
	  --out $(BUILD)/ssp/$(basename $(notdir $(ROBOT)))$(if $(WITH_PHYSICS),-physics).ssp

# ---- the core on a module-class microcontroller ----
embedded-size:
	@tools/embedded_size.sh
