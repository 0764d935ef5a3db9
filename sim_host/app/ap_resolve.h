/* ap_resolve: the command line of `sim_host --resolve E.yaml [--robot
 * R.yaml]`: the experiment as the host runs it, as JSON on stdout
 * (cosim/cs_resolve.h). Exit 0; 1 on a bad file (the message names it and
 * the fix); 2 on a bad command line. */
#ifndef AP_RESOLVE_H
#define AP_RESOLVE_H

int ap_resolve(int argc, char **argv);

#endif
