/* AtronCpgLimited: a CPG with learned parameters on a joint-limited
 * (+-90 deg) ATRON module, position driven.  T 7 s as the paper's ATRON
 * gait tables (Table I); one oscillation per iteration, the fastest the
 * ATRON's 1.047 rad/s allows at 60 deg amplitude (2 pi f A = 1.1 rad/s). */
#ifndef CONFIG_H
#define CONFIG_H

#define MODEL_IDENTIFIER "atron_cpg_limited"
#define MODEL_NAME "AtronCpgLimited"
#define MODEL_DESCRIPTION "joint-limited ATRON module controller: a coupled CPG learned by hill climbing or SPSA"
#define MODULE_TYPES "atron-limited atron"
#define DEFAULT_ACTUATORS 1
#define DEFAULT_CONNECTORS 8
#define DEFAULT_DRIVE 1
#define DEFAULT_LOWER (-1.5707963267948966)
/* commands within pose +- 60 deg, the gait tables' set-points; offsets pose +- 30 deg */
#define DEFAULT_ENVELOPE (1.0471975511965976)
#define DEFAULT_OFFSET_RANGE 0.5
#define DEFAULT_UPPER 1.5707963267948966
#define DEFAULT_PERIOD 7.0
#define DEFAULT_FREQUENCY (1.0 / 7.0)
#define DEFAULT_COUPLING 1.0
#define DEFAULT_STEP 0.05

#endif
