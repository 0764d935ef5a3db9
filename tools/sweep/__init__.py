"""Distributed sweeps of the paper's experiments: specs, trials on Dask,
analysis, figures and the results report (README section "The paper's
experiments")."""
