/* MtranGaitTable: gait-table learning on an M-TRAN III module, one table
 * column per actuator.  Defaults from the paper: Table I (alpha 0.0333,
 * 1 - epsilon 0.96, T 1.5 s) and section IV-C (2 actuators, 5 rows each,
 * set-points {-30, 0, 30} deg). */
#ifndef CONFIG_H
#define CONFIG_H

#define MODEL_IDENTIFIER "mtran_gait_table"
#define MODEL_NAME "MtranGaitTable"
#define MODEL_DESCRIPTION "M-TRAN III module controller: the paper's gait-table learning strategy"
/* Module types it drives (names as in robot files), DEFAULT_ACTUATORS joints each. */
#define MODULE_TYPES "mtran"
#define DEG(x) ((x) * 0.017453292519943295)
#define DEFAULT_SETPOINTS {DEG(-30), 0, DEG(30), 0, 0, 0, 0, 0}
#define DEFAULT_N_SETPOINTS 3
#define DEFAULT_ACTUATORS 2
#define DEFAULT_ROWS 5
#define DEFAULT_CONNECTORS 6
#define DEFAULT_ALPHA 0.0333
#define DEFAULT_EPSILON 0.04
#define DEFAULT_PERIOD 1.5
#define DEFAULT_STEP 0.01

#endif
