/* sh_fit: Horn's quaternion method; the 4x4 eigenproblem by cyclic Jacobi
 * rotations (exact to rounding for a symmetric matrix, no allocation). */
#include "common/sh_fit.h"

#include <math.h>

/* One Jacobi rotation zeroing N[p][q]; V collects the eigenvectors. */
static void jacobi_rotate(double N[4][4], double V[4][4], int p, int q)
{
    double theta = (N[q][q] - N[p][p]) / (2 * N[p][q]);
    double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
    double c = 1 / sqrt(t * t + 1), s = t * c;
    for (int k = 0; k < 4; k++) {
        double kp = N[k][p], kq = N[k][q];
        N[k][p] = c * kp - s * kq;
        N[k][q] = s * kp + c * kq;
    }
    for (int k = 0; k < 4; k++) {
        double pk = N[p][k], qk = N[q][k];
        N[p][k] = c * pk - s * qk;
        N[q][k] = s * pk + c * qk;
    }
    for (int k = 0; k < 4; k++) {
        double vp = V[k][p], vq = V[k][q];
        V[k][p] = c * vp - s * vq;
        V[k][q] = s * vp + c * vq;
    }
}

/* The eigenvector of the largest eigenvalue of a symmetric 4x4 matrix. */
static void largest_eigenvector(double N[4][4], double v[4])
{
    double V[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    for (int sweep = 0; sweep < 50; sweep++) {
        double off = 0, all = 0;
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                *(i == j ? &all : &off) += N[i][j] * N[i][j];
        if (off <= 1e-30 * (all + off))
            break;
        for (int p = 0; p < 3; p++)
            for (int q = p + 1; q < 4; q++)
                if (N[p][q] != 0)
                    jacobi_rotate(N, V, p, q);
    }
    int best = 0;
    for (int i = 1; i < 4; i++)
        if (N[i][i] > N[best][best])
            best = i;
    for (int k = 0; k < 4; k++)
        v[k] = V[k][best];
}

void sh_fit_rotation(const double S[9], double R[9])
{
    double xx = S[0], xy = S[1], xz = S[2], yx = S[3], yy = S[4], yz = S[5], zx = S[6],
           zy = S[7], zz = S[8];
    double N[4][4] = {{xx + yy + zz, yz - zy, zx - xz, xy - yx},
                      {yz - zy, xx - yy - zz, xy + yx, zx + xz},
                      {zx - xz, xy + yx, -xx + yy - zz, yz + zy},
                      {xy - yx, zx + xz, yz + zy, -xx - yy + zz}};
    double q[4];
    largest_eigenvector(N, q);
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double n = w * w + x * x + y * y + z * z;
    w /= sqrt(n), x /= sqrt(n), y /= sqrt(n), z /= sqrt(n);
    R[0] = 1 - 2 * (y * y + z * z), R[1] = 2 * (x * y - z * w), R[2] = 2 * (x * z + y * w);
    R[3] = 2 * (x * y + z * w), R[4] = 1 - 2 * (x * x + z * z), R[5] = 2 * (y * z - x * w);
    R[6] = 2 * (x * z - y * w), R[7] = 2 * (y * z + x * w), R[8] = 1 - 2 * (x * x + y * y);
}
