/*
 * Transfer receptances alpha(x_R <- x_F) of every track model (wrsim/track_transfer.h).
 *
 * Discrete periodic support, method B, generalised from the point formula of discrete.c
 * (model.md 3.2) to a response point in any bay. Supports at x_n = n d; w_n their deflections.
 * With the lattice transforms (g the free-rail receptance, even in x)
 *   g_hat_X(th) = sum_n g(n d - X) e^{-i n th},   G(th) = g_hat_0(th),
 * the support equations w_n = g(n d - x_F) F - K_s sum_m g((n - m) d) w_m give
 * W_hat(th) = g_hat_F(th) F / (1 + K_s G(th)), and the response at x_R is
 *   alpha = g(x_R - x_F) - K_s (1/2pi) int_{-pi}^{pi} g_hat_R(-th) g_hat_F(th) / (1 + K_s G) dth.
 * Writing X = p d + xi with 0 <= xi < d, g_hat_X(th) = e^{-i p th} Phi_xi(th), where Phi is the
 * closed-form sum of discrete.c:
 *   Phi_xi(th) = sum_j c_j [ e^{i k_j xi} z_j e^{-i th} / (1 - z_j e^{-i th})
 *                           + e^{-i k_j xi} / (1 - z_j e^{i th}) ],   z_j = e^{-i k_j d},
 * so the integrand is e^{i (p_R - p_F) th} Phi_R(-th) Phi_F(th) / (1 + K_s G(th)). It is not
 * even in th (unless x_R = x_F), so the trapezoid rule on [0, pi] is applied to its even part
 * (f(th) + f(-th))/2, which equals the trapezoid rule over the whole period. For x_R = x_F the
 * integrand is the point one and the result equals wr_track_discrete_receptance to rounding.
 *
 * Quadrature rule as discrete.c (start at WR_QT_MIN_INTERVALS, refine until the propagating
 * wave's peak of width |Im k| d is resolved by WR_QT_POINTS_PER_WIDTH points, then double until
 * two successive doublings agree to rel_tol), and in addition at least WR_QT_PER_BAY intervals
 * per bay of separation, for the oscillating factor e^{i (p_R - p_F) th}. Far from the force the
 * result is many orders below the terms that cancel to give it, so convergence is judged against
 * max(|alpha|, WR_QT_ABS_FLOOR |g(0)|): a far transfer receptance is accurate to about
 * rel_tol * 1e-3 of the free rail's point receptance, absolutely.
 *
 * Symbols: d sleeper spacing (m), K_s(omega) support stiffness (N/m), c_j (m/N), k_j (1/m).
 */
#include <math.h>

#include "wrsim/track_transfer.h"
#include "track/track_internal.h"

#define WR_TWO_PI 6.283185307179586476925286766559
#define WR_QT_MIN_INTERVALS 64     /* first trapezoid level on [0, pi], as discrete.c */
#define WR_QT_POINTS_PER_WIDTH 4.0 /* points per singularity distance |Im k| d */
#define WR_QT_PER_BAY 8            /* intervals on [0, pi] per bay of separation, at least */
#define WR_QT_ABS_FLOOR 1e-3       /* absolute tolerance scale, relative to |g(0)| (see below) */

typedef struct transfer_ctx {
    double complex c[2], z[2];
    double complex epF[2], emF[2], epR[2], emR[2];
    double complex Ks;
    double dp; /* p_R - p_F */
} transfer_ctx;

/* Phi_xi(th) and Phi_xi(-th) of one point from its e^{+-i k xi}. */
static void phi_pair(const transfer_ctx *p, const double complex *ep, const double complex *em,
                     double complex e, double complex *plus, double complex *minus)
{
    double complex ec = conj(e);
    *plus = 0.0;
    *minus = 0.0;
    for (int j = 0; j < 2; j++) {
        double complex z = p->z[j];
        double complex a = 1.0 - z * ec, b = 1.0 - z * e;
        *plus += p->c[j] * (ep[j] * z * ec / a + em[j] / b);
        *minus += p->c[j] * (ep[j] * z * e / b + em[j] / a);
    }
}

/* Even part of the integrand, (f(th) + f(-th))/2. */
static double complex integrand(const transfer_ctx *p, double theta)
{
    double complex e = cexp(WR_I * theta);
    double cth = cos(theta);
    double complex fp, fm, rp, rm, G = 0.0;
    phi_pair(p, p->epF, p->emF, e, &fp, &fm);
    phi_pair(p, p->epR, p->emR, e, &rp, &rm);
    for (int j = 0; j < 2; j++) {
        double complex z = p->z[j];
        G += p->c[j] * (1.0 - z * z) / (1.0 - 2.0 * z * cth + z * z);
    }
    double complex sh = cexp(WR_I * p->dp * theta);
    return 0.5 * (sh * rm * fp + conj(sh) * rp * fm) / (1.0 + p->Ks * G);
}

int wr_track_discrete_transfer(const wr_track_discrete *td, double x_force_m, double x_resp_m,
                               double f_Hz, double complex *alpha_m_N, int *q_points,
                               wr_error *err)
{
    int rc;
    if ((rc = wr_track_discrete_check(td, err)) ||
        (rc = wr_check_finite(err, "x_force_m", x_force_m, "m")) ||
        (rc = wr_check_finite(err, "x_resp_m", x_resp_m, "m")) ||
        (rc = wr_check_positive(err, "f_Hz", f_Hz, "Hz")))
        return rc;
    if (!alpha_m_N) return wr_error_set(err, WR_EINVAL, "alpha_m_N must not be NULL");
    const double d = td->d_m, omega = WR_TWO_PI * f_Hz;
    const double pF = floor(x_force_m / d), pR = floor(x_resp_m / d);
    const double xiF = x_force_m - pF * d, xiR = x_resp_m - pR * d;
    if (fabs(pR - pF) > 1e6)
        return wr_error_set(err, WR_EINVAL, "transfer distance %g m: more than 1e6 bays",
                            x_resp_m - x_force_m);

    wr_beam_coef bc;
    wr_rail_waves w;
    wr_beam_coef_from_rail(&td->rail, &bc);
    if ((rc = wr_rail_waves_compute(&bc, omega, 0.0, &w, err))) return rc;
    transfer_ctx p;
    p.Ks = wr_support_stiffness(&td->support, f_Hz);
    p.dp = pR - pF;
    long M = WR_QT_MIN_INTERVALS;
    while ((double)M < WR_QT_PER_BAY * fabs(p.dp) && M < td->max_q_points) M *= 2;
    for (int j = 0; j < 2; j++) {
        p.c[j] = w.c[j];
        p.z[j] = cexp(-WR_I * w.k[j] * d);
        p.epF[j] = cexp(WR_I * w.k[j] * xiF);
        p.emF[j] = cexp(-WR_I * w.k[j] * xiF);
        p.epR[j] = cexp(WR_I * w.k[j] * xiR);
        p.emR[j] = cexp(-WR_I * w.k[j] * xiR);
        double width = fabs(cimag(w.k[j])) * d;
        if (fabs(cimag(w.k[j])) < fabs(creal(w.k[j])) && width > 0.0) {
            while ((double)M * width < M_PI * WR_QT_POINTS_PER_WIDTH && M < td->max_q_points)
                M *= 2;
        }
    }
    if (M >= td->max_q_points)
        return wr_error_set(err, WR_ECONVERGE,
                            "discrete transfer receptance at %g Hz over %g m: needs more than "
                            "max_q_points = %d quadrature points",
                            f_Hz, x_resp_m - x_force_m, td->max_q_points);

    double complex ends = 0.5 * (integrand(&p, 0.0) + integrand(&p, M_PI));
    double complex inner = 0.0;
    for (long i = 1; i < M; i++) inner += integrand(&p, M_PI * (double)i / (double)M);
    double complex g0 = wr_rail_waves_eval(&w, x_resp_m - x_force_m);
    double complex alpha = g0 - p.Ks * (ends + inner) / (double)M;
    int agreed = 0;
    while (agreed < 2) {
        if (2 * M > td->max_q_points)
            return wr_error_set(err, WR_ECONVERGE,
                                "discrete transfer receptance at %g Hz over %g m: quadrature "
                                "not converged to rel_tol = %g within max_q_points = %d",
                                f_Hz, x_resp_m - x_force_m, td->rel_tol, td->max_q_points);
        for (long i = 0; i < M; i++)
            inner += integrand(&p, M_PI * (double)(2 * i + 1) / (double)(2 * M));
        M *= 2;
        double complex next = g0 - p.Ks * (ends + inner) / (double)M;
        if (!isfinite(creal(next)) || !isfinite(cimag(next)))
            return wr_error_set(err, WR_ENUMERIC,
                                "discrete transfer receptance at %g Hz: not finite", f_Hz);
        /* a far transfer receptance is tiny: converged to rel_tol of itself or of
         * WR_QT_ABS_FLOOR times the free rail's point receptance, whichever is larger */
        double scale = fmax(cabs(next), WR_QT_ABS_FLOOR * cabs(wr_rail_waves_eval(&w, 0.0)));
        agreed = cabs(next - alpha) <= td->rel_tol * scale ? agreed + 1 : 0;
        alpha = next;
    }
    *alpha_m_N = alpha;
    if (q_points) *q_points = (int)(M + 1);
    return WR_OK;
}

int wr_track_transfer(const wr_track_model *tm, double x_force_m, double x_resp_m, double f_Hz,
                      double complex *alpha_m_N, wr_error *err)
{
    int rc;
    if ((rc = wr_track_model_check(tm, err))) return rc;
    switch (tm->kind) {
    case WR_TRACK_CONTINUOUS:
        return wr_track_continuous_receptance(&tm->continuous, x_resp_m - x_force_m, f_Hz,
                                              alpha_m_N, err);
    case WR_TRACK_DISCRETE:
        /* zero distance: the point formula itself (the transfer integrand equals it there,
         * so the value agrees to rounding; this makes the limit exact) */
        if (x_force_m == x_resp_m)
            return wr_track_discrete_receptance(&tm->discrete, x_force_m, f_Hz, alpha_m_N, NULL,
                                                err);
        return wr_track_discrete_transfer(&tm->discrete, x_force_m, x_resp_m, f_Hz, alpha_m_N,
                                          NULL, err);
    case WR_TRACK_FINITE:
        return wr_finite_track_receptance(tm->finite, x_force_m, x_resp_m, f_Hz, alpha_m_N,
                                          err);
    case WR_TRACK_RATIONAL:
        if (x_force_m != x_resp_m)
            return wr_error_set(err, WR_EINVAL,
                                "a rational (fitted) track has a point receptance only: "
                                "transfer distance %g m must be 0",
                                x_resp_m - x_force_m);
        return wr_track_receptance(tm, f_Hz, alpha_m_N, err);
    }
    return wr_error_set(err, WR_EINVAL, "track kind = %d: unknown", (int)tm->kind);
}

int wr_track_transfer_sample(const wr_track_model *tm, double x_force_m, double x_resp_m, int n,
                             const double *f_Hz, double complex *alpha_m_N, wr_error *err)
{
    int rc;
    if (n < 1 || !f_Hz || !alpha_m_N)
        return wr_error_set(err, WR_EINVAL, "n = %d frequencies: must be >= 1, with arrays", n);
    for (int i = 0; i < n; i++)
        if ((rc = wr_track_transfer(tm, x_force_m, x_resp_m, f_Hz[i], &alpha_m_N[i], err)))
            return rc;
    return WR_OK;
}
