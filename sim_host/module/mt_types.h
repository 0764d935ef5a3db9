/* mt_types: the module types (ATRON, joint-limited ATRON, M-TRAN III) as
 * constant tables: rigid parts, their collision shapes, mass, hinge joints
 * and connectors, all in the module frame. Every number and its source is
 * listed in sim_host/README.md ("Module models"). */
#ifndef MT_TYPES_H
#define MT_TYPES_H

#define MT_MAX_PARTS 3
#define MT_MAX_SHAPES 2
#define MT_MAX_JOINTS 2
#define MT_MAX_CONNECTORS 8

typedef enum { MT_ATRON, MT_ATRON_LIMITED, MT_MTRAN, MT_COUNT } mt_id;

typedef enum {
    MT_SHAPE_DOME_NORTH, /* ATRON hemisphere, dome towards -z */
    MT_SHAPE_DOME_SOUTH, /* ATRON hemisphere, dome towards +z */
    MT_SHAPE_BOX,        /* size = half extents */
    MT_SHAPE_CYLINDER    /* size[0] radius, size[1] half length, axis local y */
} mt_shape_kind;

typedef struct {
    mt_shape_kind kind;
    double pos[3];  /* centre in the part frame */
    double size[3];
} mt_shape;

typedef struct {
    double pos[3];     /* part frame origin (= centre of mass) in the module frame */
    double mass;       /* kg */
    double inertia[3]; /* principal moments about the part axes, kg m^2 */
    /* As USSR's code left them (profile switches box_inertia, mtran_masses):
     * odejava's setMass only rescales its default 1 m box (I = m/6), and a
     * body whose mass is never set keeps ODE's default, 1 kg and 1 kg m^2. */
    double ussr_mass;
    double ussr_inertia[3];
    int n_shape;
    mt_shape shape[MT_MAX_SHAPES];
} mt_part;

typedef struct {
    int parent, child;  /* part indices; the angle is child relative to parent
                           (M-TRAN: each block relative to the link, USSR's
                           convention) */
    double anchor[3];   /* module frame */
    double axis[3];     /* module frame, unit */
    int limited;        /* 0 = endless rotation */
    double lo, hi;      /* rad, only if limited */
    double max_vel;     /* rad/s */
    double max_torque;  /* N m */
    double kp;          /* position mode gain, (rad/s) per rad of error */
    double brake_band;  /* rad: inside it the motor brakes at zero velocity */
} mt_joint;

typedef struct {
    int part;
    double pos[3];    /* connection point, module frame */
    double normal[3]; /* outward unit normal, module frame */
    int male;
} mt_connector;

typedef struct {
    const char *name;   /* as written in robot files */
    double lattice;     /* default metres per lattice unit */
    int n_part, n_joint, n_conn;
    mt_part part[MT_MAX_PARTS];
    mt_joint joint[MT_MAX_JOINTS];
    mt_connector conn[MT_MAX_CONNECTORS];
} mt_type;

const mt_type *mt_get(mt_id id);
/* Returns the id for a type name or -1. */
int mt_find(const char *name);
/* "atron, atron-limited, mtran" for error messages. */
const char *mt_names(void);

/* Connection timing and range of the rigid mechanical connector (USSR
 * JMEMechanicalConnector / ATRON.java), shared by both module types. */
#define MT_CONNECT_TIME 3.0      /* s of alignment before latching */
#define MT_DISCONNECT_TIME 2.0   /* s until the latch is open */
#define MT_CONNECT_RANGE 0.03    /* m between connection points */
#define MT_ALIGN_RANGE 0.02      /* m: alignment force acts inside this */
#define MT_ALIGN_FORCE 10.0      /* N, maximum alignment force per point */
#define MT_ALIGN_MAX_ANGLE 0.2618 /* rad (15 deg) between normals to latch */

#endif
