/*
 * Discretely supported rail, method B: identical supports at x = n d for all n in Z, exact
 * periodic (Floquet / lattice-sum) formula (model.md 3.2).
 *
 *   g(x)     = sum_j c_j e^{-i k_j |x|}               free rail (s = 0), track_internal.h
 *   z_j      = e^{-i k_j d}  (|z_j| < 1),  theta = q d
 *   G(th)    = sum_j c_j (1 - z_j^2) / (1 - 2 z_j cos th + z_j^2)
 *   Phi(th)  = sum_j c_j [ e^{i k_j x_F} z_j e^{-i th} / (1 - z_j e^{-i th})
 *                          + e^{-i k_j x_F} / (1 - z_j e^{i th}) ]
 *   alpha    = g(0) - K_s (1/2pi) int_{-pi}^{pi} Phi(th) Phi(-th) / (1 + K_s G(th)) dth
 *
 * Symbols: d sleeper spacing (m), 0 <= x_F < d force position (m), K_s(omega) support
 * stiffness (N/m), c_j (m/N), k_j (1/m).
 *
 * Singularity subtraction: the integrand I(th) = Phi(th) Phi(-th) / (1 + K_s G(th)) has a
 * simple pole at each free-rail pole u = e^{i th} = z_j (and, I being even, at u = 1/z_j),
 * with residue c_j z_j / K_s in u whatever x_F (Phi and G have simple poles there with
 * residues c_j e^{+-i k_j x_F} z_j and c_j z_j). The periodic function
 *   S_j(th)  = (c_j / K_s) [1 / (1 - z_j e^{-i th}) + 1 / (1 - z_j e^{i th})]
 *            = (c_j + G_j(th)) / K_s,   G_j the j-th term of G,
 * has the same poles and residues, and its mean over a period is 2 c_j / K_s (|z_j| < 1;
 * also the limit |z_j| -> 1 from inside, which is the lossless rail's limit eta_r -> 0+).
 * With g(0) = sum_j c_j this gives
 *   alpha    = -g(0) - K_s (1/2pi) int_{-pi}^{pi} [I(th) - sum_j S_j(th)] dth,
 * whose integrand is analytic near the real axis even for a lossless rail (eta_r = 0, where
 * the free-rail poles lie on the axis and the unsubtracted integral has no convergent
 * quadrature). What remains is the pole of the supported rail's own Bloch wave, 1 + K_s G = 0,
 * whose distance from the axis is set by the support damping. Numerically, G_j and S_j are
 * formed from the same computed factors a = 1 - z_j e^{-i th}, b = 1 - z_j e^{i th}
 * (G_j = c_j (1 - z_j^2)/(a b), S_j = (c_j/K_s)(1/a + 1/b)), so that the rounding of the pole
 * position cancels between I and S_j; the Poisson-kernel form of G stalls near 1e-8.
 * Valid range: any damping of rail and supports with K_s(omega) != 0 and damped supports;
 * a lossless rail has an undamped pinned-pinned band edge (|alpha| ~ |f - f_pp|^-1/2 at
 * mid-span), resolved with more points as f approaches f_pp.
 *
 * Quadrature: the subtracted integrand is even and 2 pi-periodic, so the trapezoid rule on
 * [0, pi] converges geometrically, at a rate set by the distance of its nearest complex
 * singularity from the real axis. Rule:
 *   1. start with WR_Q_MIN_INTERVALS intervals on [0, pi];
 *   2. double M (reusing every earlier point) until two successive doublings both change
 *      alpha by at most rel_tol |alpha|;
 *   3. beyond max_q_points: WR_ECONVERGE (undamped supports, or a support resonance so
 *      sharp that the Bloch pole nearly touches the axis).
 * Special case: K_s = 0 (a support with no stiffness at this frequency) is the free rail,
 * alpha = g(0).
 */
#include <math.h>

#include "track/track_internal.h"

#define WR_TWO_PI 6.283185307179586476925286766559
#define WR_Q_MIN_INTERVALS 64 /* first trapezoid level on [0, pi] */

void wr_track_discrete_default(wr_track_discrete *td)
{
    wr_rail_default(&td->rail);
    wr_support_default(&td->support);
    td->d_m = 0.6;
    td->rel_tol = 1e-9;
    td->max_q_points = 1 << 21;
}

int wr_track_discrete_check(const wr_track_discrete *td, wr_error *err)
{
    int rc;
    if (!td)
        return wr_error_set(err, WR_EINVAL, "discrete track must not be NULL");
    if ((rc = wr_rail_check(&td->rail, err)) || (rc = wr_support_check(&td->support, err)) ||
        (rc = wr_check_positive(err, "d_m", td->d_m, "m")) ||
        (rc = wr_check_positive(err, "rel_tol", td->rel_tol, "(relative)")))
        return rc;
    if (td->max_q_points < 2 * WR_Q_MIN_INTERVALS)
        return wr_error_set(err, WR_EINVAL, "max_q_points = %d: must be at least %d",
                            td->max_q_points, 2 * WR_Q_MIN_INTERVALS);
    return WR_OK;
}

typedef struct periodic_ctx {
    double complex c[2], z[2], ep[2], em[2];
    double complex Ks;
} periodic_ctx;

/* I(th) - sum_j S_j(th) of the opening block. */
static double complex integrand(const periodic_ctx *p, double theta)
{
    double complex e = cexp(WR_I * theta), ec = conj(e);
    double complex phi_p = 0.0, phi_m = 0.0, G = 0.0, S = 0.0;
    for (int j = 0; j < 2; j++) {
        double complex z = p->z[j];
        double complex a = 1.0 - z * ec, b = 1.0 - z * e;
        phi_p += p->c[j] * (p->ep[j] * z * ec / a + p->em[j] / b);
        phi_m += p->c[j] * (p->ep[j] * z * e / b + p->em[j] / a);
        G += p->c[j] * (1.0 - z * z) / (a * b);
        S += p->c[j] * (1.0 / a + 1.0 / b);
    }
    return phi_p * phi_m / (1.0 + p->Ks * G) - S / p->Ks;
}

int wr_track_discrete_receptance(const wr_track_discrete *td, double x_m, double f_Hz,
                                 double complex *alpha_m_N, int *q_points, wr_error *err)
{
    int rc;
    if ((rc = wr_track_discrete_check(td, err)) || (rc = wr_check_finite(err, "x_m", x_m, "m")) ||
        (rc = wr_check_positive(err, "f_Hz", f_Hz, "Hz")))
        return rc;
    if (!alpha_m_N)
        return wr_error_set(err, WR_EINVAL, "alpha_m_N must not be NULL");
    double d = td->d_m, omega = WR_TWO_PI * f_Hz;
    double xF = fmod(x_m, d);
    if (xF < 0.0)
        xF += d;

    wr_beam_coef bc;
    wr_rail_waves w;
    wr_beam_coef_from_rail(&td->rail, &bc);
    if ((rc = wr_rail_waves_compute(&bc, omega, 0.0, &w, err)))
        return rc;
    periodic_ctx p;
    p.Ks = wr_support_stiffness(&td->support, f_Hz);
    double complex g0 = wr_rail_waves_eval(&w, 0.0);
    if (p.Ks == 0.0) { /* no support at this frequency: the free rail */
        *alpha_m_N = g0;
        if (q_points)
            *q_points = 0;
        return WR_OK;
    }
    for (int j = 0; j < 2; j++) {
        p.c[j] = w.c[j];
        p.z[j] = cexp(-WR_I * w.k[j] * d);
        p.ep[j] = cexp(WR_I * w.k[j] * xF);
        p.em[j] = cexp(-WR_I * w.k[j] * xF);
    }

    /* First level: M intervals on [0, pi]. */
    long M = WR_Q_MIN_INTERVALS;
    double complex ends = 0.5 * (integrand(&p, 0.0) + integrand(&p, M_PI));
    double complex inner = 0.0;
    for (long i = 1; i < M; i++)
        inner += integrand(&p, M_PI * (double)i / (double)M);
    double complex alpha = -g0 - p.Ks * (ends + inner) / (double)M;
    int agreed = 0;
    while (agreed < 2) {
        if (2 * M > td->max_q_points)
            return wr_error_set(err, WR_ECONVERGE,
                                "discrete track at %g Hz: quadrature not converged to rel_tol "
                                "= %g within max_q_points = %d (are the supports undamped?)",
                                f_Hz, td->rel_tol, td->max_q_points);
        for (long i = 0; i < M; i++)
            inner += integrand(&p, M_PI * (double)(2 * i + 1) / (double)(2 * M));
        M *= 2;
        double complex next = -g0 - p.Ks * (ends + inner) / (double)M;
        if (!isfinite(creal(next)) || !isfinite(cimag(next)))
            return wr_error_set(err, WR_ENUMERIC, "discrete track at %g Hz: receptance not "
                                "finite", f_Hz);
        agreed = cabs(next - alpha) <= td->rel_tol * cabs(next) ? agreed + 1 : 0;
        alpha = next;
    }
    *alpha_m_N = alpha;
    if (q_points)
        *q_points = (int)(M + 1);
    return WR_OK;
}
