/* sh_fit: the rotation that best maps reference vectors onto current ones
 * (weighted least squares; Horn, "Closed-form solution of absolute
 * orientation using unit quaternions", JOSA A 4(4), 1987). */
#ifndef SH_FIT_H
#define SH_FIT_H

/* S = sum of w_i a_i b_i^T (row-major: S[3*r + c] = sum w a_r b_c), with a
 * the reference and b the current vectors, centred if they are points.
 * R (row-major) maximises sum w_i b_i . (R a_i). */
void sh_fit_rotation(const double S[9], double R[9]);

#endif
