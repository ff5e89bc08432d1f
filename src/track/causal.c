/*
 * The causal layer: a support layer's hysteretic stiffness K (1 + i eta) replaced by a
 * generalised Maxwell (relaxation) model that dissipates about as much over the band of
 * interest and is causal and passive (wrsim/track.h, docs/track.md "Causal support damping",
 * issue 17).
 *
 * Model:  k(omega) = K [a0 + sum_j a_j i omega tau_j / (1 + i omega tau_j)],  a0, a_j >= 0,
 * a spring K a0 in parallel with n Maxwell branches (spring K a_j in series with a dashpot
 * K a_j tau_j). Each branch is causal (its relaxation decays as e^{-t/tau_j}) and passive
 * (Im k >= 0 at every omega > 0), so the layer is too. Symbols: K stiffness (N/m or N/m^2),
 * eta loss factor (1), tau_j relaxation times (s), omega (rad/s).
 *
 * Method: tau_j = 1 / (2 pi f_j), f_j log-spaced from fmin / 2 to 2 fmax (WR_CAUSAL_TERMS of
 * them); a0, a_j >= 0 by non-negative least squares (Lawson and Hanson, "Solving Least
 * Squares Problems", 1974, ch. 23; the passive-set subproblems by LAPACKE_dgels) on
 *     (Im k(omega_l) - eta Re k(omega_l)) / Re k_prev(omega_l) = 0   (the loss factor)
 *     RELAX_NORM (Re k(omega_ref) / K - 1) = 0                        (the stiffness)
 * at RELAX_POINTS log-spaced omega_l over [fmin, fmax], reweighted RELAX_PASSES times by the
 * previous Re k. The fit depends on eta and the band alone (k / K), so one serves every
 * layer of that loss factor.
 *
 * What it cannot do: a constant loss factor with a constant real part is not causal (the
 * Kramers-Kronig relations tie d Re k / d ln omega to Im k, about 2 eta K / pi), so the
 * causal layer stiffens with frequency across the band and its static stiffness K a0 is
 * below K; measured errors per loss factor are in docs/track.md. eta = 0 gives a0 = 1, no
 * branches (the layer is a spring, exactly).
 */
#include "wrsim/track.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#define RELAX_POINTS 64 /* log-spaced fit frequencies over the band */
#define RELAX_ITMAX 200 /* NNLS outer iterations (converges in a few for this problem) */
#define RELAX_NORM 100.0 /* weight of the row Re k(omega_ref) = K */
#define RELAX_PASSES 3   /* reweightings of the loss-factor rows by Re k */

/* min ||A x - b||, x >= 0 (Lawson-Hanson active set). A: m x n row-major (m <= 2 RELAX_POINTS,
 * n <= WR_CAUSAL_TERMS + 1). Returns 0, or -1 if a subproblem fails. */
static int nnls(int m, int n, const double *A, const double *b, double *x)
{
    enum { NMAX = WR_CAUSAL_TERMS + 1, MMAX = 2 * RELAX_POINTS };
    int P[NMAX] = {0}; /* 1: in the passive (free) set */
    double z[NMAX], As[MMAX * NMAX], bs[MMAX];
    for (int j = 0; j < n; j++) x[j] = 0.0;
    for (int it = 0; it < RELAX_ITMAX; it++) {
        int jmax = -1;
        double wmax = 0.0;
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int i = 0; i < m; i++) {
                double r = b[i];
                for (int k = 0; k < n; k++) r -= A[i * n + k] * x[k];
                s += A[i * n + j] * r;
            }
            if (!P[j] && s > wmax) wmax = s, jmax = j;
        }
        if (jmax < 0 || wmax <= 1e-13) return 0;
        P[jmax] = 1;
        for (;;) {
            int np = 0, idx[NMAX];
            for (int j = 0; j < n; j++)
                if (P[j]) idx[np++] = j;
            for (int i = 0; i < m; i++) {
                bs[i] = b[i];
                for (int k = 0; k < np; k++) As[i * np + k] = A[i * n + idx[k]];
            }
            if (LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', m, np, 1, As, np, bs, 1) != 0) return -1;
            for (int j = 0; j < n; j++) z[j] = 0.0;
            for (int k = 0; k < np; k++) z[idx[k]] = bs[k];
            int feasible = 1;
            for (int k = 0; k < np; k++)
                if (z[idx[k]] <= 0.0) feasible = 0;
            if (feasible) {
                memcpy(x, z, sizeof(double) * (size_t)n);
                break;
            }
            double alpha = 1.0;
            for (int k = 0; k < np; k++) {
                const int j = idx[k];
                if (z[j] <= 0.0) alpha = fmin(alpha, x[j] / (x[j] - z[j]));
            }
            for (int j = 0; j < n; j++) {
                x[j] += alpha * (z[j] - x[j]);
                if (P[j] && x[j] <= 1e-15) P[j] = 0, x[j] = 0.0;
            }
        }
    }
    return 0;
}

int wr_causal_layer_fit(double eta, double fmin_Hz, double fmax_Hz, double f_ref_Hz,
                        wr_causal_layer *cl, wr_error *err)
{
    int rc;
    if (!cl) return wr_error_set(err, WR_EINVAL, "causal layer: no output given");
    if ((rc = wr_check_nonnegative(err, "loss factor eta", eta, "(loss factor)")) ||
        (rc = wr_check_positive(err, "causal layer reference frequency", f_ref_Hz, "Hz")) ||
        (rc = wr_check_positive(err, "causal layer band fmin", fmin_Hz, "Hz")))
        return rc;
    if (!(fmax_Hz > 2.0 * fmin_Hz) || !isfinite(fmax_Hz))
        return wr_error_set(err, WR_EINVAL, "causal layer band %g-%g Hz: fmax must exceed "
                            "2 fmin", fmin_Hz, fmax_Hz);
    if (eta > 2.0)
        return wr_error_set(err, WR_EINVAL, "loss factor eta = %g: the causal layer model "
                            "takes 0..2", eta);
    memset(cl, 0, sizeof *cl);
    cl->eta = eta;
    cl->f_ref_Hz = f_ref_Hz;
    cl->a0 = 1.0;
    if (eta == 0.0) return WR_OK;
    const int n = WR_CAUSAL_TERMS;
    const double g1 = 0.5 * fmin_Hz, g2 = 2.0 * fmax_Hz;
    for (int j = 0; j < n; j++)
        cl->tau_s[j] = 1.0 / (2.0 * M_PI * g1 * pow(g2 / g1, (double)j / (n - 1)));
    enum { M = RELAX_POINTS + 1, N = WR_CAUSAL_TERMS + 1 };
    double A[M * N], b[M], x[N], re[RELAX_POINTS];
    for (int l = 0; l < RELAX_POINTS; l++) re[l] = 1.0;
    /* rows: (Im k - eta Re k) / Re k_prev = 0 at each fit frequency (the loss factor, relative
     * to the stiffness, linear in the unknowns), and RELAX_NORM (Re k(omega_ref) - 1) = 0;
     * RELAX_PASSES reweightings by the previous Re k. */
    for (int pass = 0; pass < RELAX_PASSES; pass++) {
        for (int l = 0; l <= RELAX_POINTS; l++) {
            const int norm = l == RELAX_POINTS;
            const double f = norm ? f_ref_Hz
                                  : fmin_Hz * pow(fmax_Hz / fmin_Hz, (double)l / (RELAX_POINTS - 1));
            const double w = 2.0 * M_PI * f, sc = norm ? RELAX_NORM : 1.0 / re[l];
            A[l * N] = sc * (norm ? 1.0 : -eta);
            for (int j = 0; j < n; j++) {
                const double u = w * cl->tau_s[j], d = 1.0 + u * u;
                A[l * N + 1 + j] = sc * (norm ? u * u / d : (u - eta * u * u) / d);
            }
            b[l] = norm ? RELAX_NORM : 0.0;
        }
        if (nnls(M, N, A, b, x))
            return wr_error_set(err, WR_ENUMERIC, "causal layer: the relaxation fit failed "
                                "(eta = %g)", eta);
        cl->n = n;
        cl->a0 = x[0];
        for (int j = 0; j < n; j++) cl->a[j] = x[1 + j];
        for (int l = 0; l < RELAX_POINTS; l++) {
            const double f = fmin_Hz * pow(fmax_Hz / fmin_Hz, (double)l / (RELAX_POINTS - 1));
            re[l] = fmax(creal(wr_causal_layer_eval(cl, 2.0 * M_PI * f)), 1e-3);
        }
    }
    if (!(cl->a0 > 0.0))
        return wr_error_set(err, WR_EINVAL, "loss factor eta = %g: no causal layer with a "
                            "positive static stiffness fits it over %g-%g Hz", eta, fmin_Hz,
                            fmax_Hz);
    return WR_OK;
}

int wr_causal_layer_default(int ballast, double eta, wr_causal_layer *cl, wr_error *err)
{
    return ballast ? wr_causal_layer_fit(eta, WR_CAUSAL_BALLAST_FMIN_HZ, WR_CAUSAL_BALLAST_FMAX_HZ,
                                         WR_CAUSAL_BALLAST_FREF_HZ, cl, err)
                   : wr_causal_layer_fit(eta, WR_CAUSAL_PAD_FMIN_HZ, WR_CAUSAL_PAD_FMAX_HZ,
                                         WR_CAUSAL_PAD_FREF_HZ, cl, err);
}

wr_complex wr_causal_layer_eval(const wr_causal_layer *cl, double omega_rad_s)
{
    double complex k = cl->a0;
    for (int j = 0; j < cl->n; j++) {
        const double complex s = CMPLX(0.0, omega_rad_s) * cl->tau_s[j];
        k += cl->a[j] * s / (1.0 + s);
    }
    return k;
}
