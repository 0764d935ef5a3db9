/* AtronGaitTable: gait-table learning on a joint-limited (+-90 deg) ATRON
 * module.  Defaults from the paper: Table I (alpha 0.1, 1 - epsilon 0.96,
 * T 7 s) and section IV-C (5 rows, set-points {-60, -30, 0, 30, 60} deg). */
#ifndef CONFIG_H
#define CONFIG_H

#define MODEL_IDENTIFIER "atron_gait_table"
#define MODEL_NAME "AtronGaitTable"
#define MODEL_DESCRIPTION "joint-limited ATRON module controller: the paper's gait-table learning strategy"
/* Module types it drives (names as in robot files), DEFAULT_ACTUATORS joints each. */
#define MODULE_TYPES "atron-limited atron"
#define DEG(x) ((x) * 0.017453292519943295)
#define DEFAULT_SETPOINTS {DEG(-60), DEG(-30), 0, DEG(30), DEG(60), 0, 0, 0}
#define DEFAULT_N_SETPOINTS 5
#define DEFAULT_ACTUATORS 1
#define DEFAULT_ROWS 5
#define DEFAULT_CONNECTORS 8
#define DEFAULT_ALPHA 0.1
#define DEFAULT_EPSILON 0.04
#define DEFAULT_PERIOD 7.0
#define DEFAULT_STEP 0.05

#endif
