# sim_host: the C simulation host (ODE physics, robot models) and its tests.
# Included by the top Makefile, which provides BUILD, CC, ALL_CFLAGS, PY,
# C_TESTS. Targets: sim_host, test-physics, robot-images, bench-physics.

# One folder per part, one prefix per folder (sim_host/README.md, "Layout (a folder per part, a prefix per folder)"):
# common/ (sh_: errors, YAML, RNG, maths, version), module/ (mt_: module
# tables and shape polytopes), robot/ (rb_: the robot model and its checks),
# physics/ (ph_: the ODE world), gait/ (gt_: scripted gaits), reconf/ (rc_:
# self-reconfiguration). fmu/ and cosim/ are the co-simulation half
# (cosim.mk); app/ (ap_) holds the program's modes and main. sim_host/ is
# the one include root: sources include by folder ("physics/ph_world.h").
SH_DIRS    := $(addprefix sim_host/,common module robot physics gait reconf)
SH_INC     := -Isim_host
SH_LIB_SRC := $(foreach d,$(SH_DIRS),$(wildcard $(d)/*.c))
SH_HDRS    := $(wildcard sim_host/*/*.h)
SH_PKGS    := ode ccd yaml-0.1 jansson
SH_CFLAGS  := $(SH_INC) $(shell pkg-config --cflags $(SH_PKGS))
SH_LIBS    := $(shell pkg-config --libs $(SH_PKGS)) -lm
SH_OBJDIR  := $(BUILD)/obj/sim_host
SH_LIB_OBJ := $(patsubst sim_host/%.c,$(SH_OBJDIR)/%.o,$(SH_LIB_SRC))
# The physics profiles are data (physics/profiles.yaml), assembled into the
# library as a string by physics/ph_profile_text.S.
SH_PROFILES := sim_host/physics/profiles.yaml
SH_LIB_OBJ += $(SH_OBJDIR)/physics/ph_profile_text.o
SH_BIN     := $(BUILD)/bin/sim_host
SH_LIBA    := $(BUILD)/lib/libsimhost.a
SH_TEST    := $(BUILD)/tests/test_physics
SH_TEST_SRC := $(wildcard tests/physics/*.c)
SH_ROBOTS  := $(wildcard robots/*.yaml)

C_TESTS += $(SH_TEST)

.PHONY: sim_host test-physics robot-images bench-physics bench-speed check-robots
sim_host: $(SH_BIN)

$(SH_OBJDIR)/%.o: sim_host/%.c $(SH_HDRS) sim_host/sim_host.mk
	@mkdir -p $(@D)
	$(Q)$(CC) $(ALL_CFLAGS) $(SH_CFLAGS) -c $< -o $@

$(SH_OBJDIR)/physics/ph_profile_text.o: sim_host/physics/ph_profile_text.S $(SH_PROFILES)
	@mkdir -p $(@D)
	$(Q)$(CC) $(SAN) -Isim_host/physics -c $< -o $@

# --version tells the build's `git describe`.  The stamp is rewritten only
# when that changes, and only then is sh_version.o rebuilt.
SH_VERSION := $(or $(shell git describe --always --dirty 2>/dev/null),unknown)
SH_VSTAMP  := $(BUILD)/version-stamp
.PHONY: sh-version
sh-version:
$(SH_VSTAMP): sh-version
	@mkdir -p $(@D)
	@echo '$(SH_VERSION)' | cmp -s - $@ || echo '$(SH_VERSION)' > $@
$(SH_OBJDIR)/common/sh_version.o: $(SH_VSTAMP)
$(SH_OBJDIR)/common/sh_version.o: SH_CFLAGS += -DSH_VERSION='"$(SH_VERSION)"'

$(SH_LIBA): $(SH_LIB_OBJ)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

# The program's modes (app/) sit on both halves: physics (libsimhost) and
# co-simulation (libcosim, sim_host/cosim/cosim.mk).
APP_SRC := $(wildcard sim_host/app/*.c)
APP_OBJ := $(patsubst sim_host/%.c,$(BUILD)/obj/%.o,$(APP_SRC))
$(APP_OBJ): $(BUILD)/obj/%.o: sim_host/%.c $(SH_HDRS) $(LCM_C)/.stamp sim_host/sim_host.mk | $(PY)
	@mkdir -p $(@D)
	$(Q)$(CC) $(CO_CFLAGS) -c $< -o $@

$(SH_BIN): $(APP_OBJ) $(CO_LIBA) $(SH_LIBA)
	@mkdir -p $(@D)
	@echo "LD   $@"
	$(Q)$(CC) $(ALL_CFLAGS) $^ $(CO_LIBS) $(SH_LIBS) -o $@

# The physics tests also test the command line and the physics-only run.
SH_TEST_APP := $(BUILD)/obj/app/ap_cli.o $(BUILD)/obj/app/ap_run.o
$(SH_TEST): $(SH_TEST_SRC) $(SH_TEST_APP) $(SH_LIBA) $(SH_HDRS) tests/physics/*.h
	@mkdir -p $(@D)
	$(Q)$(CC) $(ALL_CFLAGS) $(SH_CFLAGS) $(SH_TEST_SRC) $(SH_TEST_APP) $(SH_LIBA) \
	    $(SH_LIBS) $(shell pkg-config --libs criterion) -o $@

# Robot files are generated; fail if they differ from the generator.
check-robots: $(SH_BIN)
	$(Q)python3 robots/gen_robots.py --check
	$(Q)$(SH_BIN) --check $(SH_ROBOTS)

test-physics: $(SH_TEST) $(SH_BIN) check-robots
	$(SH_TEST) --jobs 1

robot-images: $(SH_BIN) | $(PY)
	$(Q)$(PY) sim_host/render_robots.py --settled --host $(SH_BIN) --out $(BUILD)/robot-images $(SH_ROBOTS)

bench-physics: $(SH_BIN)
	$(Q)sim_host/bench_physics.sh $(SH_BIN)

# Only the before/after table of bench-physics (issue 14, ~1 min).
bench-speed: $(SH_BIN)
	$(Q)sim_host/bench_physics.sh $(SH_BIN) speed
