/*
 * Discretely supported rail, method A: a finite set of supports on an infinite free rail,
 * Green's-function (receptance) method of Heckl (1995) and Wu & Thompson (2000)
 * (model.md 3.1).
 *
 *   w_m = g(x_m - x_F) F - sum_n g(x_m - x_n) K_n w_n          (m = 1..N)
 *   =>  (I + G K) w = F g_F,  G_mn = g(x_m - x_n), K = diag(K_n), (g_F)_m = g(x_m - x_F)
 *   alpha(x_R, x_F) = g(x_R - x_F) - sum_n g(x_R - x_n) K_n w_n / F
 *
 * Symbols: g(x) free Timoshenko/Euler-Bernoulli rail receptance (m/N, track_internal.h),
 * x_n support positions (m), K_n(omega) support dynamic stiffness (N/m), w_n support
 * deflections (m). One dense complex LU (LAPACKE zgesv) per call, O(N^3); the matrix, the
 * right-hand side and the pivots are allocated once at create time. Irregular spacing and
 * per-support properties are handled unchanged. Truncation: with Table 1 damping N = 121
 * supports around the force converge to ~0.1 % up to 4 kHz (model.md 3.1).
 */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "track/track_internal.h"

#define WR_TWO_PI 6.283185307179586476925286766559

struct wr_finite_track {
    wr_rail rail;
    int n;
    double *x;              /* n positions */
    wr_support *sup;        /* n supports */
    int identical;          /* all supports equal: K_s computed once */
    double complex *K;      /* n */
    double complex *mat;    /* n*n, column-major */
    double complex *rhs;    /* n */
    lapack_int *ipiv;       /* n */
};

int wr_finite_track_regular(int n_half, double d_m, double *x_m, wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "d_m", d_m, "m")))
        return rc;
    if (n_half < 0 || n_half > 100000 || !x_m)
        return wr_error_set(err, WR_EINVAL, "n_half = %d: must be in 0..100000 with x_m non-NULL",
                            n_half);
    for (int i = 0; i <= 2 * n_half; i++)
        x_m[i] = (double)(i - n_half) * d_m;
    return WR_OK;
}

void wr_finite_track_destroy(wr_finite_track *ft)
{
    if (!ft)
        return;
    free(ft->x);
    free(ft->sup);
    free(ft->K);
    free(ft->mat);
    free(ft->rhs);
    free(ft->ipiv);
    free(ft);
}

int wr_finite_track_create(const wr_finite_track_params *p, wr_finite_track **out,
                           wr_error *err)
{
    int rc;
    wr_finite_track *ft = NULL;
    if (!p || !out)
        return wr_error_set(err, WR_EINVAL, "finite track: params and out must not be NULL");
    *out = NULL;
    if ((rc = wr_rail_check(&p->rail, err)))
        return rc;
    if (p->n_supports < 1 || p->n_supports > 20000 || !p->x_m)
        return wr_error_set(err, WR_EINVAL,
                            "n_supports = %d: must be in 1..20000 with x_m non-NULL",
                            p->n_supports);
    int n = p->n_supports;
    for (int i = 0; i < n; i++) {
        if ((rc = wr_check_finite(err, "support x_m", p->x_m[i], "m")))
            return rc;
        if (i > 0 && !(p->x_m[i] > p->x_m[i - 1]))
            return wr_error_set(err, WR_EINVAL,
                                "support x_m[%d] = %g m: positions must be strictly increasing "
                                "(previous %g m)", i, p->x_m[i], p->x_m[i - 1]);
        if ((rc = wr_support_check(p->supports ? &p->supports[i] : &p->support, err)))
            return rc;
    }
    ft = calloc(1, sizeof *ft);
    if (!ft)
        goto nomem;
    ft->rail = p->rail;
    ft->n = n;
    ft->identical = p->supports == NULL;
    ft->x = malloc((size_t)n * sizeof *ft->x);
    ft->sup = malloc((size_t)n * sizeof *ft->sup);
    ft->K = malloc((size_t)n * sizeof *ft->K);
    ft->mat = malloc((size_t)n * (size_t)n * sizeof *ft->mat);
    ft->rhs = malloc((size_t)n * sizeof *ft->rhs);
    ft->ipiv = malloc((size_t)n * sizeof *ft->ipiv);
    if (!ft->x || !ft->sup || !ft->K || !ft->mat || !ft->rhs || !ft->ipiv)
        goto nomem;
    memcpy(ft->x, p->x_m, (size_t)n * sizeof *ft->x);
    for (int i = 0; i < n; i++)
        ft->sup[i] = p->supports ? p->supports[i] : p->support;
    *out = ft;
    return WR_OK;
nomem:
    wr_finite_track_destroy(ft);
    return wr_error_set(err, WR_ENOMEM, "finite track: out of memory for %d supports", n);
}

int wr_finite_track_receptance(wr_finite_track *ft, double x_force_m, double x_resp_m,
                               double f_Hz, double complex *alpha_m_N, wr_error *err)
{
    int rc;
    if (!ft || !alpha_m_N)
        return wr_error_set(err, WR_EINVAL, "finite track: handle and alpha must not be NULL");
    if ((rc = wr_check_finite(err, "x_force_m", x_force_m, "m")) ||
        (rc = wr_check_finite(err, "x_resp_m", x_resp_m, "m")) ||
        (rc = wr_check_positive(err, "f_Hz", f_Hz, "Hz")))
        return rc;
    int n = ft->n;
    wr_beam_coef bc;
    wr_rail_waves w;
    wr_beam_coef_from_rail(&ft->rail, &bc);
    if ((rc = wr_rail_waves_compute(&bc, WR_TWO_PI * f_Hz, 0.0, &w, err)))
        return rc;
    for (int i = 0; i < n; i++)
        ft->K[i] = (ft->identical && i > 0) ? ft->K[0] : wr_support_stiffness(&ft->sup[i], f_Hz);
    for (int j = 0; j < n; j++) {
        for (int i = j; i < n; i++) { /* g is even: G_ij = G_ji */
            double complex g = wr_rail_waves_eval(&w, ft->x[i] - ft->x[j]);
            ft->mat[(size_t)j * (size_t)n + (size_t)i] = g * ft->K[j] + (i == j ? 1.0 : 0.0);
            ft->mat[(size_t)i * (size_t)n + (size_t)j] = g * ft->K[i] + (i == j ? 1.0 : 0.0);
        }
        ft->rhs[j] = wr_rail_waves_eval(&w, ft->x[j] - x_force_m);
    }
    lapack_int info = LAPACKE_zgesv(LAPACK_COL_MAJOR, n, 1, ft->mat, n, ft->ipiv, ft->rhs, n);
    if (info != 0)
        return wr_error_set(err, WR_ENUMERIC,
                            "finite track at %g Hz: zgesv failed (info = %d, singular system)",
                            f_Hz, (int)info);
    double complex alpha = wr_rail_waves_eval(&w, x_resp_m - x_force_m);
    for (int i = 0; i < n; i++)
        alpha -= wr_rail_waves_eval(&w, x_resp_m - ft->x[i]) * ft->K[i] * ft->rhs[i];
    if (!isfinite(creal(alpha)) || !isfinite(cimag(alpha)))
        return wr_error_set(err, WR_ENUMERIC, "finite track at %g Hz: receptance not finite",
                            f_Hz);
    *alpha_m_N = alpha;
    return WR_OK;
}

int wr_finite_track_as_discrete(const wr_finite_track *ft, wr_track_discrete *td, wr_error *err)
{
    if (!ft || !td) return wr_error_set(err, WR_EINVAL, "finite track: NULL argument");
    if (ft->n < 2)
        return wr_error_set(err, WR_EINVAL, "the finite track has %d support: no spacing", ft->n);
    if (!ft->identical)
        return wr_error_set(err, WR_EINVAL, "the finite track's supports differ from one another");
    const double d = (ft->x[ft->n - 1] - ft->x[0]) / (ft->n - 1);
    for (int i = 1; i < ft->n; i++)
        if (!(fabs(ft->x[i] - ft->x[i - 1] - d) <= 1e-9 * d))
            return wr_error_set(err, WR_EINVAL, "the finite track's supports are not equally "
                                "spaced (supports %d and %d are %g m apart, the mean spacing is "
                                "%g m)", i, i + 1, ft->x[i] - ft->x[i - 1], d);
    const double off = fmod(ft->x[0], d);
    if (!(fmin(fabs(off), d - fabs(off)) <= 1e-9 * d))
        return wr_error_set(err, WR_EINVAL, "the finite track's supports are not at whole "
                            "spacings from x = 0 (the first at %g m, spacing %g m): the ring "
                            "puts its sleepers at k d", ft->x[0], d);
    wr_track_discrete_default(td);
    td->rail = ft->rail;
    td->support = ft->sup[0];
    td->d_m = d;
    return WR_OK;
}

int wr_finite_track_n_supports(const wr_finite_track *ft) { return ft ? ft->n : 0; }
