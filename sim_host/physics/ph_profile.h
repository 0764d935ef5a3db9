/* ph_profile: named physics settings. The profiles are data
 * (physics/profiles.yaml, compiled into the binary), read and checked once;
 * why each number is what it is: sim_host/README.md ("Physics profiles"). */
#ifndef PH_PROFILE_H
#define PH_PROFILE_H

#include "common/sh_err.h"
#include "module/mt_types.h"

/* The most contacts a profile may keep per geom pair (max_contacts; USSR
 * keeps 50): the size of the world's contact buffers. */
#define PH_CONTACT_CAP 64

/* The broad phase: one of ODE's spaces, or our bounding spheres (ph_broad.c)
 * (sim_host/README.md, "Speed": measured per robot). */
typedef enum { PH_SPACE_HASH, PH_SPACE_SAP, PH_SPACE_SIMPLE, PH_SPACE_SPHERES } ph_space_kind;

typedef struct {
    const char *name;
    int mtran;               /* 1: made for M-TRAN robots, 0: for ATRON ones */
    double dt;               /* s per physics step */
    double gravity;          /* m/s^2, along -y */
    double erp;              /* world and contact error reduction */
    double cfm;              /* constraint mixing of contacts, joint stops */
    double joint_cfm;        /* world CFM: every other joint row and motor */
    int exact_solver;        /* 1: dWorldStep (exact LCP), 0: quickstep */
    int dome_trimesh;        /* 1: ATRON hemispheres as ODE trimeshes
                                (USSR realisticCollision), 0: convex hulls */
    int fixed_joints;        /* 1: latches as ODE fixed joints (USSR);
                                0: latched parts merged into one body */
    int iterations;          /* quickstep iterations */
    double surface_layer;    /* m of allowed contact penetration */
    double linear_damping;   /* factor on every body's linear velocity after
                                each step: 1 = none, USSR hack 0.5 */
    double mu_ground[MT_COUNT]; /* module-ground Coulomb friction */
    double mu_module;        /* module-module friction */
    int max_contacts;        /* per colliding geom pair */
    int contact_spread;      /* 1: of all the pair's contacts (up to 16) keep
                                max_contacts spread over the patch; 0: ODE's
                                first max_contacts (its vertex order) */
    int space;               /* ph_space_kind; 0 = hash */
    double explode_speed;    /* m/s (and 10x rad/s) counted as exploded */
    /* USSR's quirks, each a switch (sim_host/README.md, "USSR as it ran"). */
    double guard_torque[MT_COUNT]; /* overshoot guard: when a hinge turns
                                faster than commanded or the wrong way, zero
                                speed at this torque (N m); 0 = off */
    int bang_bang;           /* limited joints' set-points: full speed toward
                                the target every step, no dead band */
    int box_inertia;         /* ATRON parts with USSR's inertia (mt_part) */
    int mtran_masses;        /* M-TRAN parts with USSR's masses and inertias */
} ph_profile;

#define PH_MAX_PROFILES 64
#define PH_PROFILE_NAME_MAX 48

/* A parsed profile file: its profiles in file order and the default of
 * each module type. */
typedef struct {
    int n;
    ph_profile prof[PH_MAX_PROFILES];
    char name[PH_MAX_PROFILES][PH_PROFILE_NAME_MAX];
    int def[MT_COUNT];                        /* index into prof */
    char names[PH_MAX_PROFILES * (PH_PROFILE_NAME_MAX + 2)]; /* "a, b, ..." */
} ph_profile_set;

/* Parses a profile file's text (physics/profiles.yaml's format); `file`
 * names it in messages. Every field of every profile must be set and in
 * range. */
int ph_profile_set_parse(ph_profile_set *set, const char *file, const char *text, sh_err *err);

/* The built-in profiles (physics/profiles.yaml), parsed on first use; a
 * file that does not parse is a broken build: the message and exit 70. */
/* Profile by name, or NULL. */
const ph_profile *ph_profile_find(const char *name);
const char *ph_profile_names(void);
/* The profile a robot of this module type uses unless told otherwise: the
 * as-ran profiles, ussr-asran and ussr-mtran-asran. */
const ph_profile *ph_profile_default(mt_id type);
/* 1 if the profile is made for robots of this module type (M-TRAN and
 * ATRON profiles differ in dt, friction and solver), else 0. */
int ph_profile_fits(const ph_profile *p, mt_id type);
/* The profile a robot of module type `type` runs with: the one named
 * (NULL or "": the type's default), which must exist and be made for that
 * type.  `key` is how the user named it ("profile" in an experiment file,
 * "--profile" on the command line), at file:line (0: no line); NULL with
 * the message in err otherwise.  One rule for every mode. */
const ph_profile *ph_profile_choose(const char *name, mt_id type, const char *robot,
                                    const char *key, const char *file, int line, sh_err *err);

#endif
