/* sh_fit: Horn's best-fit rotation recovers a known rotation of a point
 * set exactly, and of a noisy one closely; for a half turn (the upside-down
 * case) too. */
#include <criterion/criterion.h>
#include <math.h>

#include "common/sh_fit.h"
#include "common/sh_math.h"
#include "common/sh_rng.h"

static double uniform(sh_rng *r)
{
    return (double)(sh_rng_next(r) >> 11) * 0x1.0p-53;
}

static double angle_between(const double A[9], const double B[9])
{
    double tr = 0; /* trace(A^T B) = 1 + 2 cos(angle) */
    for (int i = 0; i < 9; i++)
        tr += A[i] * B[i];
    return acos(sh_clamp((tr - 1) / 2, -1, 1));
}

static void fit_points(const double R[9], double noise, double *err_deg)
{
    sh_rng rng;
    sh_rng_seed(&rng, 7);
    double a[20][3], b[20][3], S[9] = {0};
    for (int i = 0; i < 20; i++) {
        for (int k = 0; k < 3; k++)
            a[i][k] = uniform(&rng) - 0.5;
        sh_m3_mulv(b[i], R, a[i]);
        for (int k = 0; k < 3; k++)
            b[i][k] += noise * (uniform(&rng) - 0.5);
    }
    for (int i = 0; i < 20; i++)
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                S[3 * r + c] += a[i][r] * b[i][c];
    double got[9];
    sh_fit_rotation(S, got);
    *err_deg = angle_between(R, got) * 180 / SH_PI;
}

Test(fit, recovers_rotations)
{
    double Rx[9], Ry[9], R[9], err;
    sh_m3_axis(Rx, 0, 0.7);
    sh_m3_axis(Ry, 1, -2.1);
    sh_m3_mul(R, Ry, Rx);
    fit_points(R, 0, &err);
    cr_expect(err < 1e-6, "exact points: %.3g deg off", err);
    fit_points(R, 0.02, &err);
    cr_expect(err < 3, "noisy points: %.3g deg off", err);
    sh_m3_axis(R, 0, SH_PI);
    fit_points(R, 0, &err);
    cr_expect(err < 1e-6, "half turn: %.3g deg off", err);
    sh_m3_identity(R);
    fit_points(R, 0, &err);
    cr_expect(err < 1e-6, "identity: %.3g deg off", err);
}
