# The paper's four experiments (issue 5): resumable sweeps on Dask
# distributed, figures and results/REPORT.md.  QUICK=1 shrinks trials and
# durations (outputs under results/<fig>-quick/, marked QUICK).
# SCHEDULER=tcp://host:port runs on an existing Dask cluster; WORKERS=N sets
# the local cluster's size (default: all cores).  The sweep tool is a package
# of the venv (pyproject.toml, installed by `make deps`).
SWEEP      := $(PY) -m sweep
SWEEP_ARGS := $(if $(QUICK),--quick) $(if $(WORKERS),--workers $(WORKERS))

.PHONY: fig3 fig3-rebuild fig4 fig5 fig6 fig-cpg fig-links cpg-tune reproduce report sweep-ready bench-sweep

sweep-ready: deps
	@$(MAKE) --no-print-directory fmus sim_host lcm-types

fig3 fig3-rebuild fig4 fig5 fig6: sweep-ready
	nice $(SWEEP) run $@ $(SWEEP_ARGS)

# Issue 18, beyond the paper: the CPG learners against the paper's strategy
# (which comes from fig3/fig5/fig6's results on disk), and both families
# under link faults.  Logs are deleted after each trial's analysis (a CPG
# module sends a message every step: a two-hour M-TRAN log is ~300 MB).
fig-cpg: sweep-ready
	nice $(SWEEP) run cpg $(SWEEP_ARGS) --no-logs

fig-links: sweep-ready
	nice $(SWEEP) run links $(SWEEP_ARGS) --no-logs

# Issue 29: the CPG learners' settings tuned on the crawler and millipede-2
# only (tools/experiments/tuning/cpg-tune.yaml), into results/cpg-tune/TUNING.md;
# the chosen settings are frozen in the cpg-*.yaml experiments.
cpg-tune: sweep-ready
	$(PY) tools/cpg_tune.py $(if $(WORKERS),--workers $(WORKERS))

# All four at the paper's trial counts and durations (hours on 2 cores;
# interrupt and rerun at will: finished trials are kept).
reproduce: sweep-ready
	nice $(SWEEP) run fig3 fig5 fig6 fig4 $(SWEEP_ARGS)

report: sweep-ready
	$(SWEEP) report $(if $(QUICK),--quick)

bench: bench-sweep
bench-sweep: sweep-ready
	nice $(SWEEP) bench
