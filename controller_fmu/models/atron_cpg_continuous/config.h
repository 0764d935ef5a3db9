/* AtronCpgContinuous: a CPG with learned parameters on an ATRON module with
 * an endless centre joint, velocity driven: the command is a joint speed
 * within the motor's +-1.047 rad/s, so a learned offset turns the joint
 * round continuously (as the basic strategy's rotations do) and the
 * oscillation rides on it.  T 7 s (Table I), one oscillation per T. */
#ifndef CONFIG_H
#define CONFIG_H

#define MODEL_IDENTIFIER "atron_cpg_continuous"
#define MODEL_NAME "AtronCpgContinuous"
#define MODEL_DESCRIPTION "ATRON module controller (endless joint): a coupled CPG of joint speed learned by hill climbing or SPSA"
#define MODULE_TYPES "atron"
#define DEFAULT_ACTUATORS 1
#define DEFAULT_CONNECTORS 8
#define DEFAULT_DRIVE 0
#define DEFAULT_LOWER (-1.047)
/* the whole speed range: a learned offset turns the joint round */
#define DEFAULT_ENVELOPE 1.047
#define DEFAULT_OFFSET_RANGE 1.0
#define DEFAULT_UPPER 1.047
#define DEFAULT_PERIOD 7.0
#define DEFAULT_FREQUENCY (1.0 / 7.0)
#define DEFAULT_COUPLING 1.0
#define DEFAULT_STEP 0.05

#endif
