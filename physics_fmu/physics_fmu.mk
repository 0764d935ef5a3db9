# The physics FMU: one robot's ODE world as an FMI 2.0 Co-Simulation FMU.
#   make physics-fmu ROBOT=robots/atron-crawler.yaml [PROFILE=ussr-asran]
# writes $(BUILD)/physics-fmus/<robot>.fmu. Built from sim_host's own
# physics, robot, module and common sources (compiled position-independent
# into libsimhost-pic.a, not copied) and controller_fmu's strict FMI layer;
# the robot file and the profile's name go into resources/ and are read at
# fmi2Instantiate. ODE, libccd and libyaml travel in binaries/linux64/
# (found through $ORIGIN), so the FMU runs wherever it is unpacked.
# Included by the top Makefile after sim_host/sim_host.mk.

PF       := physics_fmu
PROFILE  ?=
PF_VERSION := 1.0
PF_NAME  := $(basename $(notdir $(ROBOT)))
PF_ID    := physics_$(subst -,_,$(subst .,_,$(PF_NAME)))
PF_STAGE := $(BUILD)/stage/physics/$(PF_NAME)
PF_FMU   := $(BUILD)/physics-fmus/$(PF_NAME).fmu
PF_SRC   := $(PF)/pf_physics.c $(PF)/pf_ext.c $(CF)/fmi/fmu_variables.c
PF_HDR   := $(wildcard $(PF)/*.h) $(CF)/fmi/fmu_model.h $(SH_HDRS)
PF_INC    = -I$(PF_STAGE) -I$(PF) -I$(CF)/fmi $(SH_CFLAGS)
# The libraries the FMU carries (sonames as Debian ships them).
PF_BUNDLE := libode.so.8 libccd.so.2 libyaml-0.so.2

# sim_host's library again, position-independent, for shared objects.
SH_PIC_DIR := $(BUILD)/obj/sim_host-pic
SH_PIC_OBJ := $(patsubst sim_host/%.c,$(SH_PIC_DIR)/%.o,$(SH_LIB_SRC)) $(SH_PIC_DIR)/physics/ph_profile_text.o
SH_PIC_LIBA := $(BUILD)/lib/libsimhost-pic.a
$(SH_PIC_DIR)/%.o: sim_host/%.c $(SH_HDRS) sim_host/sim_host.mk
	@mkdir -p $(@D)
	$(Q)$(CC) $(ALL_CFLAGS) $(FMU_PREFIX_MAP) -fPIC -fvisibility=hidden $(SH_CFLAGS) -c $< -o $@
$(SH_PIC_DIR)/physics/ph_profile_text.o: sim_host/physics/ph_profile_text.S $(SH_PROFILES)
	@mkdir -p $(@D)
	$(Q)$(CC) $(SAN) -fPIC -Isim_host/physics -c $< -o $@
$(SH_PIC_LIBA): $(SH_PIC_OBJ)
	@mkdir -p $(@D)
	$(Q)rm -f $@ && ar rcs $@ $^

.PHONY: physics-fmu pf-profile
physics-fmu: $(PF_FMU)
	@echo "fmu: $(PF_FMU)"

$(BUILD)/tools/pf_config: $(PF)/pf_config.c $(SH_LIBA) $(SH_HDRS)
	@mkdir -p $(@D)
	$(Q)$(CC) $(ALL_CFLAGS) $(SH_CFLAGS) -o $@ $< $(SH_LIBA) $(SH_LIBS)

# The profile's name, rewritten only when it changes (PROFILE= on the
# command line picks another one).
$(PF_STAGE)/resources/profile: pf-profile
	@mkdir -p $(@D)
	$(Q)n=$$($(BUILD)/tools/pf_config --profile-name $(ROBOT) $(PROFILE)) && \
	  (echo "$$n" | cmp -s - $@ || echo "$$n" > $@)
pf-profile: $(BUILD)/tools/pf_config

$(PF_STAGE)/pf_config.h: $(BUILD)/tools/pf_config $(ROBOT)
	@mkdir -p $(@D)
	$(Q)$< $(ROBOT) > $@.tmp && mv $@.tmp $@

$(PF_STAGE)/resources/robot.yaml: $(ROBOT)
	@mkdir -p $(@D) && cp $< $@

PF_SO := $(PF_STAGE)/binaries/linux64/$(PF_ID).so
$(PF_SO): $(PF_SRC) $(CF)/fmi/fmi2_functions.c $(PF_HDR) $(PF_STAGE)/pf_config.h $(SH_PIC_LIBA) | $(PY)
	@mkdir -p $(@D)
	@echo "CC   $@"
	$(Q)$(CC) $(CSTD) $(WARN) $(CFLAGS) $(SAN) $(FMU_PREFIX_MAP) -fPIC -fvisibility=hidden -shared \
	  -static-libgcc -Wl,--no-undefined -Wl,--exclude-libs,ALL -Wl,--disable-new-dtags \
	  -Wl,-rpath,'$$ORIGIN' -DPF_IDENTIFIER='"$(PF_ID)"' $(PF_INC) -I$(FMI_HEADERS) \
	  -o $@ $(PF_SRC) $(CF)/fmi/fmi2_functions.c $(SH_PIC_LIBA) $(SH_LIBS)
	$(Q)for l in $(PF_BUNDLE); do p=$$($(CC) -print-file-name=$$l); \
	  test -f "$$p" || { echo "physics-fmu: $$l not found (fix: make deps)" >&2; exit 1; }; \
	  cp -L "$$p" $(@D)/$$l; done

$(BUILD)/tools/pf_xml_$(PF_NAME): $(CF)/fmi/fmu_xml.c $(CF)/fmi/fmu_deps.c $(CF)/fmi/fmu_deps.h $(PF_SRC) \
	  $(PF_HDR) $(PF_STAGE)/pf_config.h $(SH_LIBA)
	@mkdir -p $(@D)
	$(Q)$(CC) $(CSTD) $(WARN) $(CFLAGS) -DFMU_VERSION='"$(PF_VERSION)"' -DPF_IDENTIFIER='"$(PF_ID)"' $(PF_INC) -o $@ \
	  $(CF)/fmi/fmu_xml.c $(CF)/fmi/fmu_deps.c $(PF_SRC) $(SH_LIBA) $(SH_LIBS)

$(PF_STAGE)/modelDescription.xml: $(BUILD)/tools/pf_xml_$(PF_NAME)
	$(Q)$< > $@.tmp && mv $@.tmp $@
$(PF_STAGE)/documentation/index.html: $(BUILD)/tools/pf_xml_$(PF_NAME)
	@mkdir -p $(@D)
	$(Q)$< --html > $@.tmp && mv $@.tmp $@
$(PF_STAGE)/documentation/LICENSE.txt: LICENSE
	@mkdir -p $(@D) && cp $< $@

# Zipped like the controller FMUs: fixed timestamps, no extra attributes.
$(PF_FMU): $(PF_STAGE)/modelDescription.xml $(PF_SO) $(PF_STAGE)/resources/robot.yaml \
	  $(PF_STAGE)/resources/profile $(PF_STAGE)/documentation/index.html \
	  $(PF_STAGE)/documentation/LICENSE.txt
	@echo "ZIP  $@"
	@mkdir -p $(@D) && rm -rf $@.tmp $(BUILD)/zip/physics-$(PF_NAME) && mkdir -p $(BUILD)/zip/physics-$(PF_NAME)
	$(Q)cp -r $(PF_STAGE)/modelDescription.xml $(PF_STAGE)/binaries $(PF_STAGE)/resources \
	  $(PF_STAGE)/documentation $(BUILD)/zip/physics-$(PF_NAME)/ && \
	  cd $(BUILD)/zip/physics-$(PF_NAME) && find . -exec touch -h -d '2000-01-01 00:00:00 UTC' {} + && \
	  TZ=UTC zip -q -X -r $(abspath $@.tmp) modelDescription.xml binaries resources documentation
	@mv $@.tmp $@
