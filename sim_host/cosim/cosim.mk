# sim_host/cosim: the co-simulation half of the host (FMU loading, the LCM
# bus and logs, the run loop). Included by the top Makefile.

# fmu/ (the FMU importer, fi_) and cosim/ (cs_) make one library.
CO_DIRS   := sim_host/fmu sim_host/cosim
CO_SRC    := $(foreach d,$(CO_DIRS),$(wildcard $(d)/*.c))
CO_HDR    := $(foreach d,$(CO_DIRS),$(wildcard $(d)/*.h))
# The run loop embeds structs of the other parts (rc_exec, ph_world): a
# change to any sim_host header rebuilds every cosim object.
CO_DEPS   := $(wildcard sim_host/*/*.h)
CO_OBJ    := $(patsubst sim_host/%.c,$(BUILD)/obj/%.o,$(CO_SRC))
CO_LIBA   := $(BUILD)/lib/libcosim.a

# LCM types: lcm-gen (the venv's, 1.5.3) writes C and Python at build time;
# nothing generated is committed.
LCM_TYPES := $(wildcard lcm_types/*.lcm)
LCM_GEN   := $(VENV)/bin/lcm-gen
LCM_C     := $(BUILD)/lcm_gen/c
LCM_PY    := $(BUILD)/lcm_gen/python
LCM_C_SRC := $(patsubst lcm_types/%.lcm,$(LCM_C)/gaitlearn_%.c,$(LCM_TYPES))
LCM_C_OBJ := $(patsubst $(LCM_C)/%.c,$(BUILD)/obj/lcm/%.o,$(LCM_C_SRC))

CO_CFLAGS  = $(ALL_CFLAGS) $(SH_INC) -I$(LCM_C) -I$(FMI_HEADERS) \
             $(shell pkg-config --cflags libzip expat yaml-0.1 ode glib-2.0 jansson zlib)
CO_LIBS   := $(shell pkg-config --libs libzip expat glib-2.0 jansson zlib) -llcm -ldl -pthread
CO_TESTS  := $(patsubst tests/cosim/%.c,$(BUILD)/tests/%,$(wildcard tests/cosim/test_*.c))
C_TESTS   += $(CO_TESTS)

.PHONY: lcm-types
lcm-types: $(LCM_C)/.stamp $(LCM_PY)/.stamp

$(LCM_C)/.stamp: $(LCM_TYPES) | $(PY)
	@rm -rf $(LCM_C) && mkdir -p $(LCM_C)
	@echo "GEN  $(LCM_C)"
	$(Q)$(LCM_GEN) -c --c-no-pubsub --c-cpath $(LCM_C) --c-hpath $(LCM_C) $(LCM_TYPES)
	@touch $@

$(LCM_PY)/.stamp: $(LCM_TYPES) | $(PY)
	@rm -rf $(LCM_PY) && mkdir -p $(LCM_PY)
	@echo "GEN  $(LCM_PY)"
	$(Q)$(LCM_GEN) -p --ppath $(LCM_PY) $(LCM_TYPES)
	@touch $@

$(LCM_C_SRC): $(LCM_C)/.stamp

$(BUILD)/obj/lcm/%.o: $(LCM_C)/%.c
	@mkdir -p $(@D)
	$(Q)$(CC) $(ALL_CFLAGS) -I$(LCM_C) -c $< -o $@

$(CO_OBJ): $(BUILD)/obj/%.o: sim_host/%.c $(CO_DEPS) $(LCM_C)/.stamp sim_host/cosim/cosim.mk | $(PY)
	@mkdir -p $(@D)
	@echo "CC   $@"
	$(Q)$(CC) $(CO_CFLAGS) -c $< -o $@

$(CO_LIBA): $(CO_OBJ) $(LCM_C_OBJ)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

# sh_err comes from the physics half's library (sim_host.mk).
$(BUILD)/tests/test_fmu_import: tests/cosim/test_fmu_import.c $(CO_LIBA) $(BUILD)/lib/libsimhost.a $(FMUS)
	@mkdir -p $(@D)
	@echo "CC   $@"
	$(Q)$(CC) $(CO_CFLAGS) -DBUILD_DIR='"$(abspath $(BUILD))"' -o $@ $< $(CO_LIBA) \
	  $(BUILD)/lib/libsimhost.a $(CO_LIBS) -lcriterion

# Java classes of the LCM types, for lcm-spy (put the jar on CLASSPATH) and
# for the Java decoding test.
LCM_JAR_LIB = $(shell $(PY) -c 'import lcm, os; print(os.path.join(os.path.dirname(lcm.__file__), "..", "share", "java", "lcm.jar"))')
LCM_JAVA    := $(BUILD)/lcm_gen/java
LCM_TYPES_JAR := $(BUILD)/lcm_gen/gaitlearn-types.jar

.PHONY: lcm-java spy
lcm-java: $(LCM_TYPES_JAR) $(LCM_JAVA)/classes/DecodeLog.class

# lcm-spy (the lcm wheel's, which runs on Java 17) reading a run log through
# LCM's file:// provider, so nothing goes to a network: make spy LOG=run.lcmlog
SPY_SPEED ?= 10
spy: $(LCM_TYPES_JAR)
	@test -f "$(LOG)" || { echo "spy: give a run log: make spy LOG=runs/crawler/run.lcmlog" >&2; exit 2; }
	CLASSPATH=$(LCM_TYPES_JAR) $(VENV)/bin/lcm-spy --lcm-url="file://$(abspath $(LOG))?speed=$(SPY_SPEED)"

$(LCM_TYPES_JAR): $(LCM_TYPES) | $(PY)
	@rm -rf $(LCM_JAVA) && mkdir -p $(LCM_JAVA)/src $(LCM_JAVA)/classes
	@echo "GEN  $@"
	$(Q)$(LCM_GEN) -j --jpath $(LCM_JAVA)/src $(LCM_TYPES)
	$(Q)javac -nowarn -cp $(LCM_JAR_LIB) -d $(LCM_JAVA)/classes $$(find $(LCM_JAVA)/src -name '*.java')
	$(Q)jar cf $@ -C $(LCM_JAVA)/classes gaitlearn

$(LCM_JAVA)/classes/DecodeLog.class: tests/lcm/DecodeLog.java $(LCM_TYPES_JAR)
	$(Q)javac -nowarn -cp $(LCM_JAR_LIB):$(LCM_TYPES_JAR) -d $(LCM_JAVA)/classes $<

# The cosim suites share tests/cosim/tc_util.c (a bus and its log's events).
TC_UTIL := tests/cosim/tc_util.c tests/cosim/tc_util.h

# The suites on real worlds (test_fall*.c, test_events.c) share the physics
# tests' helpers too.
CO_WORLD_TESTS := $(filter $(BUILD)/tests/test_fall% $(BUILD)/tests/test_events,$(CO_TESTS))
$(CO_WORLD_TESTS): $(BUILD)/tests/%: tests/cosim/%.c tests/physics/tp_util.c $(TC_UTIL) $(CO_LIBA) \
                           $(BUILD)/lib/libsimhost.a $(LCM_C_OBJ)
	@mkdir -p $(@D)
	@echo "CC   $@"
	$(Q)$(CC) $(CO_CFLAGS) -Itests/physics -o $@ $< tests/physics/tp_util.c tests/cosim/tc_util.c \
	  $(CO_LIBA) \
	  $(BUILD)/lib/libsimhost.a $(CO_LIBS) $(SH_LIBS) -lcriterion

# The other cosim suites test one part on its own (test_folder.c, test_bus.c,
# test_watchdog.c, ...).
CO_UNIT_TESTS := $(filter-out $(CO_WORLD_TESTS) $(BUILD)/tests/test_fmu_import,$(CO_TESTS))
$(CO_UNIT_TESTS): $(BUILD)/tests/%: tests/cosim/%.c $(TC_UTIL) $(CO_LIBA) $(BUILD)/lib/libsimhost.a
	@mkdir -p $(@D)
	@echo "CC   $@"
	$(Q)$(CC) $(CO_CFLAGS) -o $@ $< tests/cosim/tc_util.c $(CO_LIBA) $(BUILD)/lib/libsimhost.a \
	  $(CO_LIBS) $(SH_LIBS) -lcriterion
