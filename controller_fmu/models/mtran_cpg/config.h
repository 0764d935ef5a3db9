/* MtranCpg: a CPG with learned parameters on an M-TRAN III module, one
 * oscillator per actuator (both share the module's reference phase, each
 * has its own learned phase), position driven within +-90 deg.  T 1.5 s
 * as the paper's M-TRAN gait tables (Table I), one oscillation per T. */
#ifndef CONFIG_H
#define CONFIG_H

#define MODEL_IDENTIFIER "mtran_cpg"
#define MODEL_NAME "MtranCpg"
#define MODEL_DESCRIPTION "M-TRAN III module controller: coupled CPGs learned by hill climbing or SPSA"
#define MODULE_TYPES "mtran"
#define DEFAULT_ACTUATORS 2
#define DEFAULT_CONNECTORS 6
#define DEFAULT_DRIVE 1
#define DEFAULT_LOWER (-1.5707963267948966)
/* commands within pose +- 30 deg, the gait tables' set-points; offsets pose +- 15 deg */
#define DEFAULT_ENVELOPE (0.5235987755982988)
#define DEFAULT_OFFSET_RANGE 0.5
#define DEFAULT_UPPER 1.5707963267948966
#define DEFAULT_PERIOD 1.5
#define DEFAULT_FREQUENCY (1.0 / 1.5)
#define DEFAULT_COUPLING 2.0
#define DEFAULT_STEP 0.01

#endif
