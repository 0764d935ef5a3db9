/* The contract between the shared FMI 2.0 layer and one controller model.
 *
 * A model is described by a constant table of variable groups (a scalar or
 * an array of up to three dimensions) laid over its plain-old-data struct.
 * The FMI layer derives everything else from that table: value references,
 * structured names, range checks, get/set, modelDescription.xml and the
 * GUID.  Because the model data holds no pointers, an FMU state is a byte
 * copy of it that restores in any process. */
#ifndef FMU_MODEL_H
#define FMU_MODEL_H

#include <stddef.h>
#include <stdint.h>

typedef enum { FMU_REAL, FMU_INTEGER } fmu_type;
typedef enum { FMU_PARAMETER, FMU_INPUT, FMU_OUTPUT, FMU_LOCAL } fmu_causality;

/* An FMI Enumeration type: items 0..n_items-1 (values are the indices). */
typedef struct {
    const char *name;        /* SimpleType name in modelDescription.xml */
    const char *const *items;
    const char *const *item_descriptions;
    uint8_t n_items;
} fmu_enum;

typedef struct {
    const char *name;        /* arrays get structured names: q[2,1,3] */
    uint8_t dim[3];          /* extents; {0} for a scalar */
    fmu_type type;           /* double or int32_t elements, row-major */
    fmu_causality causality;
    size_t offset;           /* offsetof(model data, first element) */
    double start;            /* parameters and inputs */
    const double *starts;    /* optional per-element start values */
    double min, max;         /* inclusive, as in FMI: exactly what a set accepts,
                              * and what a restored FMU state must hold */
    const char *unit;        /* NULL, or a unit declared in fmu_xml.c */
    const char *description;
    const fmu_enum *enumeration; /* NULL, or the Integer is this Enumeration */
} fmu_var_group;

#define FMU_STEP_DISCARD 1

/* Optional: a part of an instance that lives outside the model data and
 * so outside its byte copies (the physics FMU's ODE world, physics_fmu/).
 * The controllers have none.  It is made once in fmi2Instantiate from the
 * FMU's resources folder and reached by the model through the pointer the
 * layer keeps at fmu_model.ext_offset in the model data (zero in every
 * serialised state).  An FMU state holds state_size(ext) bytes of it after
 * the model data. */
typedef struct {
    /* NULL with the reason in msg refuses the instantiation. */
    void *(*create)(const char *resources, char *msg, size_t len);
    void (*destroy)(void *ext);
    /* After the model's setup, when initialisation ends: (re)starts the
     * part from the parameters; 0, or -1 with the reason in msg. */
    int (*start)(void *ext, void *data, double start_time, char *msg, size_t len);
    size_t (*state_size)(const void *ext);
    void (*save)(const void *ext, void *buf);
    /* 0 if the bytes can be loaded, else -1 with the reason; load then
     * returns 0, or -1 with the reason (the instance is then broken). */
    int (*check)(const void *ext, const void *buf, size_t n, char *msg, size_t len);
    int (*load)(void *ext, const void *buf, size_t n, char *msg, size_t len);
} fmu_ext;

typedef struct {
    const char *identifier;  /* modelIdentifier and .so name */
    const char *name;
    const char *description;
    const fmu_var_group *groups;
    size_t n_groups;
    size_t data_size;
    double default_step;     /* preferred communication step, s */
    double default_stop;     /* DefaultExperiment stopTime, s */
    /* What the FMU drives, for hosts that check it against the robot: the
     * module types (space-separated names as in robot files) and the
     * number of joints it commands on each module. */
    const char *module_types;
    int actuators;
    /* Checks across variables once parameters are final; returns 0 or -1
     * with a message "variable = value: reason; allowed: ..." in msg. */
    int (*check)(const void *data, char *msg, size_t len);
    /* Initialise state and outputs at start_time from the parameters. */
    void (*setup)(void *data, double start_time);
    /* Advance from time to time + h using the current inputs; returns 0,
     * or -1 with the reason in msg (the step then fails with fmi2Error), or
     * FMU_STEP_DISCARD with the reason (fmi2Discard: the step was not
     * completed; the instance is then in state StepFailed). */
    int (*step)(void *data, double time, double h, char *msg, size_t len);
    /* Checks the internal state (everything outside the variable table) of
     * data that was set up, e.g. restored from a serialised FMU state;
     * returns 0, or -1 with the reason in msg.  Every variable of the
     * table has been checked against its range before. */
    int (*validate)(const void *data, char *msg, size_t len);
    /* Optional (NULL for the controllers): told the instance name at the
     * start of fmi2Instantiate, before anything is allocated; the fault
     * injector (tests/fmus) uses it to hang there on purpose. */
    void (*instantiating)(const char *instance_name);
    /* Optional (NULL for the controllers): the part outside the model
     * data, and where the model data holds the pointer to it. */
    const fmu_ext *ext;
    size_t ext_offset;
} fmu_model;

/* Each FMU defines exactly one model (a constant, not mutable state). */
extern const fmu_model fmu_the_model;

/* Variable lookup, shared by the FMI layer and the XML generator. */
typedef struct {
    const fmu_var_group *group;
    uint32_t index[3];       /* element position within the group */
    size_t offset;           /* of the element within model data */
} fmu_var;

size_t fmu_group_count(const fmu_var_group *g);
size_t fmu_var_count(const fmu_model *m);
/* Returns 0 and fills *v for a valid value reference, -1 otherwise. */
int    fmu_var_lookup(const fmu_model *m, uint32_t vr, fmu_var *v);
/* Structured name of a variable, e.g. "entry[3,1]" (1-based indices). */
void   fmu_var_name(const fmu_var *v, char *buf, size_t len);
double fmu_var_start(const fmu_var *v);
/* The value of a variable in model data, as a double (Integers exactly). */
double fmu_var_get(const fmu_var *v, const void *data);
void   fmu_var_put(const fmu_var *v, void *data, double x);
/* Zeroes data and writes every parameter's and input's start value. */
void   fmu_set_start_values(const fmu_model *m, void *data);
/* 0 if x is a finite value in the variable's [min, max] (and whole for an
 * Integer), -1 otherwise. */
int    fmu_var_check(const fmu_var *v, double x);
/* "{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}", a hash of the whole interface,
 * so any change of variables changes the GUID. buf needs 39 bytes. */
void   fmu_guid(const fmu_model *m, char *buf);

#endif
