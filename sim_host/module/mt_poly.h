/* mt_poly: convex polytopes (points, faces, face planes) for the module
 * shapes. They serve three users: ODE convex hulls for the ATRON hemispheres,
 * libccd overlap checks in validation, and the geometry dump for pictures.
 * Fixed capacity, so building one never allocates. */
#ifndef MT_POLY_H
#define MT_POLY_H

#include "module/mt_types.h"

#define MT_POLY_MAX_PTS 64
#define MT_POLY_MAX_FACES 64
#define MT_POLY_MAX_IDX 320
#define MT_POLY_MAX_TRI_IDX 512

typedef struct {
    int n_pts, n_faces;
    double pts[MT_POLY_MAX_PTS * 3];      /* part frame */
    double planes[MT_POLY_MAX_FACES * 4]; /* outward unit normal n and d: n.x = d */
    /* ODE dCreateConvex layout: per face its vertex count, then the indices,
     * counter-clockwise seen from outside. */
    unsigned polys[MT_POLY_MAX_IDX];
    int n_poly_words;
    /* The same faces as triangles (fans), for the trimesh alternative. */
    unsigned tris[MT_POLY_MAX_TRI_IDX];
    int n_tri_idx;
} mt_poly;

/* Azimuth and elevation resolution of the ATRON dome hull and cylinder prism
 * (see the hull-vs-trimesh note in sim_host/README.md). */
#define MG_DOME_AZIMUTH 16
#define MG_DOME_RINGS 3
#define MG_DOME_CAP 0.012 /* m, radius of the flat pole cap */
#define MG_CYL_SIDES 24

/* Builds the polytope of one shape, in the part frame. */
void mt_poly_build(const mt_shape *shape, mt_poly *out);

#endif
