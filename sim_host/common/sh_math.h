/* sh_math: the few 3-vector and 3x3 rotation helpers the host needs.
 * Matrices are row-major double[9]; v' = R v. Header-only because these are
 * tiny and sit in per-step code. */
#ifndef SH_MATH_H
#define SH_MATH_H

#include <math.h>

#define SH_PI 3.14159265358979323846

static inline void sh_v3_set(double o[3], double x, double y, double z)
{
    o[0] = x; o[1] = y; o[2] = z;
}
static inline void sh_v3_add(double o[3], const double a[3], const double b[3])
{
    o[0] = a[0] + b[0]; o[1] = a[1] + b[1]; o[2] = a[2] + b[2];
}
static inline void sh_v3_sub(double o[3], const double a[3], const double b[3])
{
    o[0] = a[0] - b[0]; o[1] = a[1] - b[1]; o[2] = a[2] - b[2];
}
static inline double sh_v3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline double sh_v3_norm(const double a[3])
{
    return sqrt(sh_v3_dot(a, a));
}
static inline double sh_v3_dist(const double a[3], const double b[3])
{
    double d[3];
    sh_v3_sub(d, a, b);
    return sh_v3_norm(d);
}
static inline void sh_v3_cross(double o[3], const double a[3], const double b[3])
{
    double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                   a[0] * b[1] - a[1] * b[0]};
    o[0] = t[0]; o[1] = t[1]; o[2] = t[2];
}
/* o = R v */
static inline void sh_m3_mulv(double o[3], const double R[9], const double v[3])
{
    double t[3] = {R[0] * v[0] + R[1] * v[1] + R[2] * v[2],
                   R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
                   R[6] * v[0] + R[7] * v[1] + R[8] * v[2]};
    o[0] = t[0]; o[1] = t[1]; o[2] = t[2];
}
/* o = A B */
static inline void sh_m3_mul(double o[9], const double A[9], const double B[9])
{
    double t[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            t[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] +
                           A[3 * i + 2] * B[6 + j];
    for (int k = 0; k < 9; k++)
        o[k] = t[k];
}
static inline void sh_m3_identity(double o[9])
{
    for (int k = 0; k < 9; k++)
        o[k] = (k % 4 == 0) ? 1.0 : 0.0;
}
/* Rotation by angle (rad) about world axis 0=x, 1=y, 2=z. */
static inline void sh_m3_axis(double o[9], int axis, double angle)
{
    double c = cos(angle), s = sin(angle);
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    sh_m3_identity(o);
    o[3 * i + i] = c; o[3 * i + j] = -s;
    o[3 * j + i] = s; o[3 * j + j] = c;
}
/* Wraps an angle to (-pi, pi]. */
static inline double sh_wrap_pi(double a)
{
    a = fmod(a + SH_PI, 2.0 * SH_PI);
    if (a <= 0.0)
        a += 2.0 * SH_PI;
    return a - SH_PI;
}
static inline double sh_clamp(double v, double lo, double hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

#endif
