/* ap_cosim: the command line of the co-simulation modes of sim_host.
 *
 *   sim_host --experiment E.yaml [--robot R.yaml] [--fmu F.fmu] [--seed N]
 *            [--iterations N | --duration S] [--out DIR [--overwrite]] [--quiet]
 *   sim_host --replay DIR/run.lcmlog [--fmu F.fmu] [--experiment E.yaml]
 *            [--set NAME=VALUE]...
 *   sim_host --check-fmu F.fmu...   (every archive check; nothing loaded)
 *
 * Parsed by ap_cli (app/ap_cli.h): --name=VALUE too, --help, --version.
 * Exit codes: 0 done (a replay: no divergence); 1 error or a replay that
 * diverged; 2 bad command line; 3 the trial ended early (the robot fell
 * over or the physics failed: the summary says which); 130 interrupted. */
#ifndef AP_COSIM_H
#define AP_COSIM_H

int ap_cosim_run(int argc, char **argv);
int ap_cosim_replay(int argc, char **argv);
int ap_cosim_check_fmu(int argc, char **argv);

#endif
