# `make mutate`: the mutation campaigns (tools/mutate/README.md); long, so
# neither in `make test` nor in .ci/run.  MUTATE_ALL=1 mutates every site
# instead of the seeded sample; MUTATE_ARGS passes options to the C driver
# (e.g. MUTATE_ARGS="-- --folder sim_host/cosim").
.PHONY: mutate
mutate: deps
	nice -n 15 $(PY) tools/mutate/mutate.py --build $(BUILD) $(if $(MUTATE_ALL),--all) $(MUTATE_ARGS)
