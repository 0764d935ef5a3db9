# Self-reconfiguration sequences (robots/sequences/README.md): planned on the
# ATRON lattice by tools/reconf/plan.py.  `make sequences` rewrites them;
# `make check-sequences` fails if a committed one differs from the planner's
# output (about 2 minutes: the authors' script is tried over every role
# assignment first).
RECONF_PLAN := $(PY) tools/reconf/plan.py


.PHONY: sequences check-sequences
sequences: | $(PY)
	$(Q)$(RECONF_PLAN) robots/atron-crawler.yaml robots/sequences/crawler-to-quadruped.yaml

check-sequences: | $(PY)
	$(Q)$(RECONF_PLAN) robots/atron-crawler.yaml robots/sequences/crawler-to-quadruped.yaml --check

# The frozen-gait fault ablation (tools/reconf/ablation.py): the physics
# library, the sequence executor and the learner core's ATRON rhythm.
RC_FROZEN := $(BUILD)/bin/rc_frozen
$(RC_FROZEN): tools/reconf/rc_frozen.c controller_fmu/learner/gl_atron_actions.c $(SH_LIBA) $(SH_HDRS)
	@mkdir -p $(@D)
	$(Q)$(CC) $(ALL_CFLAGS) $(SH_CFLAGS) -Icontroller_fmu/learner tools/reconf/rc_frozen.c \
	    controller_fmu/learner/gl_atron_actions.c $(SH_LIBA) $(SH_LIBS) -o $@
