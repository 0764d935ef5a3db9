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
