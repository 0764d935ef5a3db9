# Self-reconfiguration sequences (robots/sequences/README.md): planned on the
# ATRON lattice by tools/reconf/plan.py.  `make sequences` rewrites them;
# `make check-sequences` fails if a committed one differs from the planner's
# output (about 2 s on an idle core: the authors' script is tried over the
# role assignments keeping most of its roles first, and the 965th of them
# reaches the target).  `make reconf-shapes` lists every shape the script
# reaches with every module free (all 53760 assignments x senses, minutes).
RECONF_PLAN := $(PY) tools/reconf/plan.py


.PHONY: sequences check-sequences reconf-shapes fig3-ablation fig3-stills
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

reconf-shapes: | $(PY)
	$(Q)$(RECONF_PLAN) robots/atron-crawler.yaml --enumerate

# The fault of Fig. 3 validated on frozen learned gaits (robots/sequences/README.md,
# "The frozen gait"): 6 learning runs to the fault, then 6 x (1 + 8 x 3) frozen runs.
fig3-ablation: $(RC_FROZEN) | $(PY)
	@$(MAKE) --no-print-directory fmus sim_host lcm-types
	$(PY) tools/reconf/ablation.py results/fig3/ablation.json --seeds 6 --angles 90,0,180

# One still per phase of Fig. 3's first learning trial (its log, kept beside the
# record by the sweep), small PNGs in results/fig3/stills.
FIG3_LOG ?= results/fig3/trials/learning/atron-crawler/00/run.lcmlog
fig3-stills: | $(PY)
	@$(MAKE) --no-print-directory viewer-page
	$(PY) viewer/convert_log.py $(FIG3_LOG) --out runs/fig3-stills/view
	$(PY) tools/reconf/stills.py runs/fig3-stills/view --page $(VIEWER_PAGE) --out results/fig3/stills \
	  --at crawler=1680 reconfiguration=1762 quadruped=3400 fault=3640 reactivated=6900
