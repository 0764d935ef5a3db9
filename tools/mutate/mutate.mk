# `make mutate`: the mutation campaigns (tools/mutate/README.md); long, so
# neither in `make test` nor in .ci/run.  MUTATE_ALL=1 mutates every site
# instead of the seeded sample; MUTATE_ARGS passes options to the C driver
# (e.g. MUTATE_ARGS="-- --folder sim_host/cosim").  The LCM types are built
# here too: the scratch tree's tests import the tools from this tree's venv
# package (tools/lcm_log.py reads this tree's build/lcm_gen).
.PHONY: mutate
mutate: deps lcm-types
	nice -n 15 $(PY) tools/mutate/mutate.py --build $(BUILD) $(if $(MUTATE_ALL),--all) $(MUTATE_ARGS)
