/*
 * A wheel moving over the sleepers: bay receptances, the linear time-varying track and the
 * sleeper-passing harmonics (wrsim/moving.h, docs/multibody.md "Moving wheel").
 *
 * LTV track. Fitted point receptance at position xi in the bay (period d):
 *     alpha(xi; s) = sum_k [ r_k(xi)/(s - p_k) + conj(r_k(xi))/(s - conj(p_k)) ]  (pairs)
 *                  + sum_l r_l(xi)/(s - p_l)                                     (real poles)
 * One complex mode z_k per pair, z_k' = p_k z_k + b_k(xi(t)) f, y = sum_k 2 Re(c_k(xi(t)) z_k),
 * with b_k c_k = r_k. Real states z = x1 + i x2, p = sigma + i omega:
 *     x1' = sigma x1 - omega x2 + Re(b) f,   x2' = omega x1 + sigma x2 + Im(b) f,
 *     y  += 2 (Re(c) x1 - Im(c) x2).
 * A real pole: x' = p x + b f, y += c x (square-root split: b = sqrt|r|, c = sign(r) sqrt|r|).
 * Frozen (xi constant) the transfer function is sum b c/(s - p) = alpha(xi; s) for any split.
 * Static state under f at xi: z = -b f / p.
 *
 * Residues r_k(xi) are fitted at M grid points xi_i = i d/M with the common poles (linear
 * least squares, weight 1/|alpha|, scaled as src/fit: s = i omega/omega_ref, h/h_ref) and
 * interpolated by periodic cubic splines on the uniform grid (second derivatives by GSL's
 * cyclic tridiagonal solver, evaluation in place) of their real and imaginary parts; the square-root split tabulates sqrt(r_k) on the grid with the branch chosen
 * continuous from point to point and interpolates it likewise. The bay is symmetric about
 * mid-span (r(xi) = r(d - xi)), so r winds around 0 an even number of times and the branch is
 * periodic; create checks that it closes. Evaluation is always inside [0, d] (xi reduced).
 *
 * Sleeper passing: least squares of f(t) = a_0 + sum_h a_h cos(h w t) + b_h sin(h w t),
 * w = 2 pi V/d, over whole passing periods (LAPACKE dgels).
 *
 * Symbols: d bay length (m), V speed (m/s), p_k poles (rad/s), r_k residues (m N^-1 s^-1).
 */
#include "wrsim/moving.h"
#include "wrsim/fit_mimo.h"
#include "wrsim/track_transfer.h"
#include "fit/fit_internal.h"

#include <fftw3.h>
#include <gsl/gsl_linalg.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define WR_TWO_PI 6.283185307179586476925286766559
#define WR_MOV_MIN_M 4
#define WR_MOV_MAX_M 256
#define WR_MOV_F_STATIC 0.01 /* Hz: the static anchor point of the fit */
#define WR_MOV_A_HALF 80     /* method A sleepers either side for the anchor */
#define WR_MOV_W_STATIC 30.0 /* weight of the anchor row against one band point */

/* ---- 1. bay receptances ---------------------------------------------------------------- */

int wr_track_bay_receptances(const wr_track_model *tm, double period_m, int M, int K,
                             const double *f_Hz, int transfers, double complex *h,
                             wr_error *err)
{
    int rc;
    if ((rc = wr_track_model_check(tm, err)) ||
        (rc = wr_check_positive(err, "period_m", period_m, "m")))
        return rc;
    if (M < 1 || M > WR_MOV_MAX_M || K < 1 || !f_Hz || !h)
        return wr_error_set(err, WR_EINVAL, "bay receptances: M = %d positions (1..%d), K = %d",
                            M, WR_MOV_MAX_M, K);
    for (int k = 0; k < K; k++)
        for (int i = 0; i < M; i++) {
            const double xi = period_m * i / M;
            if (!transfers) {
                if ((rc = wr_track_transfer(tm, xi, xi, f_Hz[k], &h[(size_t)k * M + i], err)))
                    return rc;
                continue;
            }
            double complex *H = h + (size_t)k * M * M;
            for (int j = 0; j <= i; j++) {
                if ((rc = wr_track_transfer(tm, period_m * j / M, xi, f_Hz[k], &H[i * M + j],
                                            err)))
                    return rc;
                H[j * M + i] = H[i * M + j]; /* reciprocity */
            }
        }
    return WR_OK;
}

/* ---- 2. the fitted bay model ------------------------------------------------------------- */

/* A periodic cubic spline on the uniform grid xi_i = i h, h = d/M: values y_i and second
 * derivatives m_i from the cyclic system m_{i-1} + 4 m_i + m_{i+1} = 6 (y_{i+1} - 2 y_i +
 * y_{i-1}) / h^2 (GSL gsl_linalg_solve_symm_cyc_tridiag, real and imaginary parts); evaluated in
 * place (the index is floor(xi/h): no search). */
typedef struct spline2 {
    double complex *y, *m; /* M each */
} spline2;

struct wr_moving_track {
    double d;
    int M, n, ns;                 /* grid, every pole, distinct poles */
    int n_held;                   /* poles held at the fits' limit (conjugates counted) */
    wr_vf_pole P[WR_MIMO_MAX_POLES]; /* distinct poles (rad/s, unscaled) */
    double complex *r;            /* ns x M residues on the grid */
    double h;                     /* grid step d/M */
    spline2 *sr, *sq;             /* ns each: residue and its square root */
    double rms_dB, max_dB;
};

void wr_moving_fit_params_default(wr_moving_fit_params *p)
{
    p->n_positions = 8;
    p->n_poles = 20;
    p->fmin_Hz = 20.0;
    p->fmax_Hz = 5000.0;
    p->n_freq = 60;
}

static void spline_free(spline2 *s)
{
    if (s) free(s->y);
}

void wr_moving_track_destroy(wr_moving_track *mt)
{
    if (!mt) return;
    for (int i = 0; i < mt->ns; i++) {
        if (mt->sr) spline_free(&mt->sr[i]);
        if (mt->sq) spline_free(&mt->sq[i]);
    }
    free(mt->sr);
    free(mt->sq);
    free(mt->r);
    free(mt);
}

/* Periodic spline through v[0..M), grid step h. */
static int spline_make(double h, int M, const double complex *v, spline2 *s, wr_error *err)
{
    s->y = malloc(sizeof *s->y * (size_t)(2 * M));
    double *w = malloc(sizeof(double) * (size_t)(4 * M));
    if (!s->y || !w) {
        free(w);
        return wr_error_set(err, WR_ENOMEM, "out of memory");
    }
    s->m = s->y + M;
    double *dg = w, *off = w + M, *rhs = w + 2 * M, *sol = w + 3 * M;
    gsl_vector_view D = gsl_vector_view_array(dg, (size_t)M), E = gsl_vector_view_array(off, (size_t)M);
    gsl_vector_view B = gsl_vector_view_array(rhs, (size_t)M), X = gsl_vector_view_array(sol, (size_t)M);
    int bad = 0;
    for (int i = 0; i < M; i++) s->y[i] = v[i];
    for (int part = 0; part < 2 && !bad; part++) {
        for (int i = 0; i < M; i++) {
            double complex d2 = v[(i + 1) % M] - 2.0 * v[i] + v[(i + M - 1) % M];
            dg[i] = 4.0;
            off[i] = 1.0;
            rhs[i] = 6.0 * (part ? cimag(d2) : creal(d2)) / (h * h);
        }
        bad = gsl_linalg_solve_symm_cyc_tridiag(&D.vector, &E.vector, &B.vector, &X.vector);
        for (int i = 0; i < M && !bad; i++) s->m[i] = part ? s->m[i] + CMPLX(0.0, sol[i]) : sol[i];
    }
    free(w);
    return bad ? wr_error_set(err, WR_ENUMERIC, "moving track: spline set-up failed") : WR_OK;
}

/* The spline at xi in [0, d]. */
static double complex spline_eval(const spline2 *s, double h, int M, double xi)
{
    const double u = xi / h;
    int i = (int)u;
    if (i > M - 1) i = M - 1;
    const int i1 = i + 1 == M ? 0 : i + 1;
    const double t = u - i, c = 1.0 - t;
    return c * s->y[i] + t * s->y[i1] +
           h * h / 6.0 * ((c * c * c - c) * s->m[i] + (t * t * t - t) * s->m[i1]);
}

/* xi reduced into [0, d]. */
static double reduce(double d, double x)
{
    double xi = fmod(x, d);
    if (xi < 0.0) xi += d;
    return xi > d ? d : xi;
}

/* The static anchor: h[i] = Re alpha(xi_i <- xi_i) and h2[1] = Re alpha(d/2 <- 0) at
 * WR_MOV_F_STATIC. A hysteretic loss factor leaves Im alpha finite as omega -> 0, which no
 * causal real rational model can follow; the time-domain model takes the real part as its
 * static receptance. Method B needs ~1/f quadrature points there, so the discrete track uses
 * method A (wr_finite_track) over 2 WR_MOV_A_HALF + 1 sleepers, which agrees with method B to
 * 1e-7 at 1-50 Hz (the static deflection decays within a few metres). */
static int static_anchor(const wr_track_model *tm, double d, int M, double complex *h,
                         double complex *h2, wr_error *err)
{
    int rc = WR_OK;
    wr_finite_track *ft = NULL;
    wr_track_model a = *tm;
    if (tm->kind == WR_TRACK_DISCRETE) {
        double xs[2 * WR_MOV_A_HALF + 1];
        wr_finite_track_params fp = {0};
        fp.rail = tm->discrete.rail;
        fp.n_supports = 2 * WR_MOV_A_HALF + 1;
        fp.x_m = xs;
        fp.support = tm->discrete.support;
        if ((rc = wr_finite_track_regular(WR_MOV_A_HALF, tm->discrete.d_m, xs, err)) ||
            (rc = wr_finite_track_create(&fp, &ft, err)))
            return rc;
        a.kind = WR_TRACK_FINITE;
        a.finite = ft;
    }
    for (int i = 0; i < M && !rc; i++) {
        rc = wr_track_transfer(&a, d * i / M, d * i / M, WR_MOV_F_STATIC, &h[i], err);
        h[i] = creal(h[i]);
    }
    if (!rc) rc = wr_track_transfer(&a, 0.0, 0.5 * d, WR_MOV_F_STATIC, &h2[1], err);
    h2[1] = h2[2] = creal(h2[1]);
    wr_finite_track_destroy(ft);
    return rc;
}

int wr_moving_track_create(const wr_track_model *tm, double d, const wr_moving_fit_params *p,
                           wr_moving_track **out, wr_error *err)
{
    *out = NULL;
    int rc;
    if (!p) return wr_error_set(err, WR_EINVAL, "moving track: no fit parameters");
    if ((rc = wr_check_positive(err, "period_m", d, "m")) ||
        (rc = wr_check_positive(err, "fmin_Hz", p->fmin_Hz, "Hz")))
        return rc;
    const int M = p->n_positions, K = p->n_freq;
    if (M < WR_MOV_MIN_M || M > WR_MOV_MAX_M || M % 2)
        return wr_error_set(err, WR_EINVAL, "moving track: n_positions = %d: need an even "
                            "number in %d..%d", M, WR_MOV_MIN_M, WR_MOV_MAX_M);
    if (!(p->fmax_Hz > p->fmin_Hz) || K < p->n_poles + 1)
        return wr_error_set(err, WR_EINVAL, "moving track: band %g..%g Hz with %d points for %d "
                            "poles", p->fmin_Hz, p->fmax_Hz, K, p->n_poles);
    double *f = malloc(sizeof(double) * (size_t)K);
    double complex *h = malloc(sizeof *h * (size_t)K * (size_t)M);
    double complex *h2 = malloc(sizeof *h2 * (size_t)K * 4);
    wr_moving_track *mt = calloc(1, sizeof *mt);
    wr_mimo_fit *mf = NULL;
    wr_fit_data fd = {0};
    double *x = NULL;
    double complex *phi = NULL;
    if (!f || !h || !h2 || !mt) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory");
        goto done;
    }
    /* point 0: the static anchor (real part at WR_MOV_F_STATIC, method A for the discrete
     * track); points 1..K-1: log-spaced over the band */
    f[0] = WR_MOV_F_STATIC;
    for (int k = 1; k < K; k++)
        f[k] = p->fmin_Hz * pow(p->fmax_Hz / p->fmin_Hz, (double)(k - 1) / (K - 2));
    if ((rc = wr_track_bay_receptances(tm, d, M, K - 1, f + 1, 0, h + M, err)) ||
        (rc = static_anchor(tm, d, M, h, h2, err)))
        goto done;
    /* poles: the 2-port at xi = 0 and d/2 */
    for (int k = 0; k < K; k++) {
        h2[4 * k] = h[(size_t)k * M];
        h2[4 * k + 3] = h[(size_t)k * M + M / 2];
        if (k && (rc = wr_track_transfer(tm, 0.0, 0.5 * d, f[k], &h2[4 * k + 1], err)))
            goto done;
        h2[4 * k + 2] = h2[4 * k + 1];
    }
    wr_mimo_fit_params mp;
    wr_mimo_fit_params_default(&mp);
    mp.n_poles = p->n_poles;
    mp.pole_max_rad_s = 2.0 * M_PI * WR_FIT_POLE_MAX_FACTOR * p->fmax_Hz; /* as the track's fits */
    if ((rc = wr_mimo_fit_create(&mp, 2, K - 1, f + 1, h2 + 4, &mf, err))) goto done;
    mt->d = d;
    mt->M = M;
    mt->n = mf->n;
    mt->n_held = mf->n_poles_held;
    for (int j = 0; j < mf->n;) {
        mt->P[mt->ns].p = mf->poles[j];
        mt->P[mt->ns].pair = cimag(mf->poles[j]) > 0.0;
        j += mt->P[mt->ns++].pair ? 2 : 1;
    }
    /* residues per position, poles fixed (scaled problem as src/fit) */
    const int n = mt->n, ns = mt->ns;
    const double wref = WR_TWO_PI * sqrt(f[0] * f[K - 1]);
    wr_vf_pole Ps[WR_MIMO_MAX_POLES];
    for (int i = 0; i < ns; i++) Ps[i] = (wr_vf_pole){mt->P[i].p / wref, mt->P[i].pair};
    fd.K = K;
    fd.M = malloc(sizeof(double) * (size_t)(2 * K) * (size_t)n);
    fd.rhs = malloc(sizeof(double) * (size_t)(2 * K));
    fd.sv = malloc(sizeof(double) * (size_t)n);
    fd.colscale = malloc(sizeof(double) * (size_t)n);
    x = malloc(sizeof(double) * (size_t)n);
    phi = malloc(sizeof *phi * (size_t)K * (size_t)n);
    mt->r = malloc(sizeof *mt->r * (size_t)ns * (size_t)M);
    mt->h = d / M;
    mt->sr = calloc((size_t)ns, sizeof *mt->sr);
    mt->sq = calloc((size_t)ns, sizeof *mt->sq);
    if (!fd.M || !fd.rhs || !fd.sv || !fd.colscale || !x || !phi || !mt->r ||
        !mt->sr || !mt->sq) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory");
        goto done;
    }
    for (int k = 0; k < K; k++)
        wr_vf_basis(ns, Ps, CMPLX(0.0, WR_TWO_PI * f[k] / wref), phi + (size_t)k * n);
    double s2 = 0.0, mx = 0.0;
    for (int i = 0; i < M; i++) {
        double lg = 0.0;
        for (int k = 0; k < K; k++) lg += log(cabs(h[(size_t)k * M + i]));
        const double href = exp(lg / K);
        /* rows 2k, 2k+1: Re, Im at f[k]; the anchor (k = 0, s ~ 0) one real row of weight
         * WR_MOV_W_STATIC (phi(0) is real) */
        const int rows = 2 * K - 1;
        for (int k = 0; k < K; k++) {
            const double complex hk = h[(size_t)k * M + i] / href;
            const double w = (k ? 1.0 : WR_MOV_W_STATIC) / cabs(hk);
            for (int j = 0; j < n; j++) {
                const double complex ph = phi[(size_t)k * n + j];
                if (k) {
                    fd.M[(size_t)j * rows + 2 * k - 1] = w * creal(ph);
                    fd.M[(size_t)j * rows + 2 * k] = w * cimag(ph);
                } else {
                    fd.M[(size_t)j * rows] = w * creal(ph);
                }
            }
            if (k) {
                fd.rhs[2 * k - 1] = w * creal(hk);
                fd.rhs[2 * k] = w * cimag(hk);
            } else {
                fd.rhs[0] = w * creal(hk);
            }
        }
        if ((rc = wr_fit_lsq(&fd, rows, n, x, "moving track residues", err))) goto done;
        for (int q = 0, c = 0; q < ns; q++) {
            mt->r[(size_t)q * M + i] = mt->P[q].pair ? href * wref * CMPLX(x[c], x[c + 1])
                                                     : href * wref * x[c];
            c += mt->P[q].pair ? 2 : 1;
        }
    }
    for (int q = 0; q < ns; q++) {
        double complex *rq = mt->r + (size_t)q * M;
        if ((rc = spline_make(mt->h, M, rq, &mt->sr[q], err))) goto done;
        /* square root with a continuous branch */
        double complex sq[WR_MOV_MAX_M];
        for (int i = 0; i < M; i++) {
            double complex s = mt->P[q].pair ? csqrt(rq[i]) : sqrt(fabs(creal(rq[i])));
            if (i > 0 && cabs(s + sq[i - 1]) < cabs(s - sq[i - 1])) s = -s;
            sq[i] = s;
        }
        if (cabs(sq[0] + sq[M - 1]) < cabs(sq[0] - sq[M - 1])) {
            rc = wr_error_set(err, WR_ENUMERIC, "moving track: the square root of residue %d "
                              "does not close over the bay (residues not symmetric?)", q);
            goto done;
        }
        if ((rc = spline_make(mt->h, M, sq, &mt->sq[q], err))) goto done;
    }
    for (int i = 0; i < M; i++)
        for (int k = 0; k < K; k++) {
            double dB = 20.0 * log10(cabs(wr_moving_track_receptance(mt, d * i / M,
                                                                     WR_TWO_PI * f[k]) /
                                          h[(size_t)k * M + i]));
            s2 += dB * dB;
            mx = fmax(mx, fabs(dB));
        }
    mt->rms_dB = sqrt(s2 / ((double)M * K));
    mt->max_dB = mx;
done:
    wr_mimo_fit_destroy(mf);
    free(fd.M);
    free(fd.rhs);
    free(fd.sv);
    free(fd.colscale);
    free(x);
    free(phi);
    free(f);
    free(h);
    free(h2);
    if (rc)
        wr_moving_track_destroy(mt);
    else
        *out = mt;
    return rc;
}

double wr_moving_track_period(const wr_moving_track *mt) { return mt->d; }
int wr_moving_track_n_poles(const wr_moving_track *mt) { return mt->n; }
int wr_moving_track_n_poles_held(const wr_moving_track *mt) { return mt->n_held; }

void wr_moving_track_fit_error(const wr_moving_track *mt, double *rms_dB, double *max_dB)
{
    if (rms_dB) *rms_dB = mt->rms_dB;
    if (max_dB) *max_dB = mt->max_dB;
}

static double complex residue_at(const wr_moving_track *mt, int q, double xi)
{
    double complex r = spline_eval(&mt->sr[q], mt->h, mt->M, xi);
    return mt->P[q].pair ? r : creal(r);
}

double complex wr_moving_track_receptance(const wr_moving_track *mt, double xi_m, double omega)
{
    const double xi = reduce(mt->d, xi_m);
    const double complex s = CMPLX(0.0, omega);
    double complex a = 0.0;
    for (int q = 0; q < mt->ns; q++) {
        double complex r = residue_at(mt, q, xi), pk = mt->P[q].p;
        a += mt->P[q].pair ? r / (s - pk) + conj(r) / (s - conj(pk)) : r / (s - pk);
    }
    return a;
}

double wr_moving_track_static(const wr_moving_track *mt, double xi_m)
{
    return creal(wr_moving_track_receptance(mt, xi_m, 0.0));
}

/* ---- the LTV subsystem ------------------------------------------------------------------ */

typedef struct moving_sub {
    const wr_moving_track *mt;
    wr_moving_split split;
    double x0, V;
} moving_sub;

/* b_q and c_q at xi for the split. */
static void maps_at(const moving_sub *ms, int q, double xi, double complex *b, double complex *c)
{
    const wr_moving_track *mt = ms->mt;
    double complex r = residue_at(mt, q, xi);
    switch (ms->split) {
    case WR_MOVING_SPLIT_C:
        *b = 1.0;
        *c = r;
        break;
    case WR_MOVING_SPLIT_B:
        *b = r;
        *c = 1.0;
        break;
    default: {
        double complex s = spline_eval(&mt->sq[q], mt->h, mt->M, xi);
        if (!mt->P[q].pair) s = creal(s);
        *b = s;
        *c = r / s;
    }
    }
}

static void mov_deriv(const void *self, double t, const double *x, const double *u, double *dx)
{
    const moving_sub *ms = self;
    const wr_moving_track *mt = ms->mt;
    const double xi = reduce(mt->d, ms->x0 + ms->V * t), f = u[0];
    for (int q = 0, o = 0; q < mt->ns; q++) {
        double complex b = 1.0, c;
        if (ms->split != WR_MOVING_SPLIT_C) maps_at(ms, q, xi, &b, &c);
        const double sg = creal(mt->P[q].p);
        if (mt->P[q].pair) {
            const double om = cimag(mt->P[q].p);
            dx[o] = sg * x[o] - om * x[o + 1] + creal(b) * f;
            dx[o + 1] = om * x[o] + sg * x[o + 1] + cimag(b) * f;
            o += 2;
        } else {
            dx[o] = sg * x[o] + creal(b) * f;
            o++;
        }
    }
}

static void mov_output(const void *self, double t, const double *x, double *y)
{
    const moving_sub *ms = self;
    const wr_moving_track *mt = ms->mt;
    const double xi = reduce(mt->d, ms->x0 + ms->V * t);
    double s = 0.0;
    for (int q = 0, o = 0; q < mt->ns; q++) {
        double complex b, c = 1.0;
        if (ms->split != WR_MOVING_SPLIT_B) maps_at(ms, q, xi, &b, &c);
        if (mt->P[q].pair) {
            s += 2.0 * (creal(c) * x[o] - cimag(c) * x[o + 1]);
            o += 2;
        } else {
            s += creal(c) * x[o];
            o++;
        }
    }
    y[0] = s;
}

static int mov_equilibrium(const void *self, const double *u, const double *y, double *x,
                           wr_error *err)
{
    (void)y;
    (void)err;
    const moving_sub *ms = self;
    const wr_moving_track *mt = ms->mt;
    const double xi = reduce(mt->d, ms->x0);
    for (int q = 0, o = 0; q < mt->ns; q++) {
        double complex b, c;
        maps_at(ms, q, xi, &b, &c);
        double complex z = -b * u[0] / mt->P[q].p;
        x[o++] = creal(z);
        if (mt->P[q].pair) x[o++] = cimag(z);
    }
    return WR_OK;
}

static int mov_freqresp(const void *self, double omega, double complex *H, wr_error *err)
{
    (void)err;
    const moving_sub *ms = self;
    H[0] = wr_moving_track_receptance(ms->mt, ms->x0, omega);
    return WR_OK;
}

static void mov_free(void *self) { free(self); }

static const wr_subsys_ops moving_ops = {.deriv = mov_deriv,
                                         .output = mov_output,
                                         .equilibrium = mov_equilibrium,
                                         .freqresp = mov_freqresp,
                                         .destroy = mov_free};

int wr_subsys_track_moving(const wr_moving_track *mt, wr_moving_split split, double x0_m,
                           double speed_m_s, wr_subsys *out, wr_error *err)
{
    memset(out, 0, sizeof *out);
    int rc;
    if (!mt) return wr_error_set(err, WR_EINVAL, "moving track: no fitted model given");
    if ((rc = wr_check_finite(err, "x0_m", x0_m, "m")) ||
        (rc = wr_check_finite(err, "speed_m_s", speed_m_s, "m/s")))
        return rc;
    if (split < WR_MOVING_SPLIT_C || split > WR_MOVING_SPLIT_SQRT)
        return wr_error_set(err, WR_EINVAL, "moving track: split = %d: unknown", (int)split);
    for (int q = 0; q < mt->ns; q++)
        if (!(creal(mt->P[q].p) < 0.0))
            return wr_error_set(err, WR_EUNSTABLE, "moving track: pole %g%+gi rad/s is not "
                                "in the left half-plane", creal(mt->P[q].p), cimag(mt->P[q].p));
    moving_sub *ms = malloc(sizeof *ms);
    if (!ms) return wr_error_set(err, WR_ENOMEM, "out of memory");
    *ms = (moving_sub){mt, split, x0_m, speed_m_s};
    out->kind = (wr_subsys_kind)WR_SUBSYS_TRACK_MOVING;
    out->nstate = mt->n;
    out->nport = 1;
    out->ops = &moving_ops;
    out->self = ms;
    out->borrowed = mt;
    return WR_OK;
}

/* ---- 4. sleeper-passing harmonics --------------------------------------------------------- */

int wr_sleeper_passing(const double *f_N, size_t n, double dt_s, double V, double d,
                       double t_skip_s, int n_harm, double *sp_Hz, wr_harmonic_amplitude *harm,
                       wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "dt_s", dt_s, "s")) ||
        (rc = wr_check_positive(err, "speed_m_s", V, "m/s")) ||
        (rc = wr_check_positive(err, "d_m", d, "m")))
        return rc;
    if (!f_N || !harm || n_harm < 1 || n_harm > 64)
        return wr_error_set(err, WR_EINVAL, "sleeper passing: n_harm = %d: need 1..64", n_harm);
    const double fsp = V / d, T = (double)n * dt_s;
    const double periods = floor((T - fmax(t_skip_s, 0.0)) * fsp);
    if (periods < 1.0)
        return wr_error_set(err, WR_EINVAL, "sleeper passing: %g s after t_skip = %g s holds "
                            "no whole period of %g s", T - t_skip_s, t_skip_s, 1.0 / fsp);
    const size_t m = (size_t)floor(periods / fsp / dt_s + 0.5), i0 = n - m;
    const int cols = 2 * n_harm + 1;
    if (m < (size_t)(2 * cols))
        return wr_error_set(err, WR_EINVAL, "sleeper passing: %zu samples for %d harmonics",
                            m, n_harm);
    double *A = malloc(sizeof(double) * m * (size_t)cols), *b = malloc(sizeof(double) * m);
    if (!A || !b) {
        free(A);
        free(b);
        return wr_error_set(err, WR_ENOMEM, "out of memory");
    }
    const double w = WR_TWO_PI * fsp;
    for (size_t i = 0; i < m; i++) {
        const double t = (double)(i0 + i + 1) * dt_s;
        A[i * cols] = 1.0;
        for (int hh = 1; hh <= n_harm; hh++) {
            A[i * cols + 2 * hh - 1] = cos(hh * w * t);
            A[i * cols + 2 * hh] = sin(hh * w * t);
        }
        b[i] = f_N[i0 + i];
    }
    if (LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', (lapack_int)m, cols, 1, A, cols, b, 1) != 0)
        rc = wr_error_set(err, WR_ENUMERIC, "sleeper passing: least squares failed");
    for (int hh = 1; !rc && hh <= n_harm; hh++) {
        harm[hh - 1].f_Hz = hh * fsp;
        harm[hh - 1].amplitude_N = hypot(b[2 * hh - 1], b[2 * hh]);
    }
    if (!rc && sp_Hz) *sp_Hz = fsp;
    free(A);
    free(b);
    return rc;
}

/* ---- 3. the moving Green's function --------------------------------------------------------
 * g_n = (1/(N dt)) sum_{k=-N/2+1}^{N/2} alpha_k e^{2 pi i k n/N} (FFTW c2r, unnormalised), the
 * sampled inverse Fourier transform of the receptance, alpha(-f) = conj alpha(f); the Nyquist
 * term is taken real. Errors: band limit 1/(2 dt) (alpha ~ f^-1.5 above the pad resonance:
 * Gibbs ripple near t = 0), truncation at N dt / 2 (the response must have decayed), the DC
 * term, and the interpolation in xi and distance. */

struct wr_moving_green {
    double d, delta, dt;
    int Mg, L, Nt;
    double *g; /* [(j * L + l) * Nt + i] */
};

void wr_moving_green_params_default(wr_moving_green_params *p)
{
    p->n_positions = 8;
    p->n_dist = 16;
    p->dt_s = 1e-4;
    p->n_fft = 512;
}

void wr_moving_green_destroy(wr_moving_green *g)
{
    if (!g) return;
    free(g->g);
    free(g);
}

int wr_moving_green_create(const wr_track_model *tm, double d, const wr_moving_green_params *p,
                           wr_moving_green **out, wr_error *err)
{
    *out = NULL;
    int rc;
    if (!p) return wr_error_set(err, WR_EINVAL, "moving Green's function: no parameters");
    if ((rc = wr_check_positive(err, "period_m", d, "m")) ||
        (rc = wr_check_positive(err, "dt_s", p->dt_s, "s")))
        return rc;
    if (p->n_positions < 4 || p->n_positions > WR_MOV_MAX_M || p->n_dist < 2 ||
        p->n_dist > 4096 || p->n_fft < 16 || p->n_fft % 2 || p->n_fft > (1 << 20))
        return wr_error_set(err, WR_EINVAL, "moving Green's function: n_positions = %d (4..%d), "
                            "n_dist = %d (2..4096), n_fft = %d (even, 16..2^20)",
                            p->n_positions, WR_MOV_MAX_M, p->n_dist, p->n_fft);
    const int N = p->n_fft, Nf = N / 2 + 1, Mg = p->n_positions, L = p->n_dist;
    wr_moving_green *g = calloc(1, sizeof *g);
    fftw_complex *X = fftw_alloc_complex((size_t)Nf);
    double *y = fftw_alloc_real((size_t)N);
    fftw_plan plan = NULL;
    if (!g || !X || !y || !(g->g = malloc(sizeof(double) * (size_t)Mg * L * (N / 2)))) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory");
        goto done;
    }
    *g = (wr_moving_green){d, d / Mg, p->dt_s, Mg, L, N / 2, g->g};
    plan = fftw_plan_dft_c2r_1d(N, X, y, FFTW_ESTIMATE);
    if (!plan) {
        rc = wr_error_set(err, WR_ENUMERIC, "moving Green's function: no FFTW plan");
        goto done;
    }
    const double df = 1.0 / (N * p->dt_s);
    for (int j = 0; j < Mg; j++)
        for (int l = 0; l < L; l++) {
            const double xF = j * g->delta, xR = xF + l * g->delta;
            for (int k = 1; k < Nf; k++) {
                double complex a;
                if ((rc = wr_track_transfer(tm, xF, xR, k * df, &a, err))) goto done;
                X[k] = k == Nf - 1 ? creal(a) : a; /* complex.h first: fftw_complex is C99 */
            }
            X[0] = creal(X[1]);
            fftw_execute(plan);
            double *gi = g->g + ((size_t)j * L + l) * g->Nt;
            for (int i = 0; i < g->Nt; i++) gi[i] = y[i] * df;
        }
done:
    if (plan) fftw_destroy_plan(plan);
    fftw_free(X);
    fftw_free(y);
    if (rc)
        wr_moving_green_destroy(g);
    else
        *out = g;
    return rc;
}

/* g at lag i, force position xi (in [0, d)), distance dist (>= 0, within the table). */
static double green_at(const wr_moving_green *g, int i, double xi, double dist)
{
    const double u = dist / g->delta;
    int l = (int)floor(u);
    if (l >= g->L - 1) l = g->L - 2;
    const double wl = u - l, s = xi / g->delta;
    int j = (int)floor(s);
    const double t = s - j;
    /* Catmull-Rom weights over j-1, j, j+1, j+2 (periodic) */
    const double w[4] = {0.5 * (-t + 2 * t * t - t * t * t), 0.5 * (2 - 5 * t * t + 3 * t * t * t),
                         0.5 * (t + 4 * t * t - 3 * t * t * t), 0.5 * (-t * t + t * t * t)};
    double v = 0.0;
    for (int a = 0; a < 4; a++) {
        const int jj = ((j - 1 + a) % g->Mg + g->Mg) % g->Mg;
        const double *g0 = g->g + ((size_t)jj * g->L + l) * g->Nt;
        v += w[a] * ((1.0 - wl) * g0[i] + wl * g0[g->Nt + i]);
    }
    return v;
}

int wr_moving_green_run(const wr_moving_green *g, const wr_contact *law, double M_w, double W,
                        const wr_roughness_input *rough, double x0, double V, size_t n,
                        double *f_N, wr_error *err)
{
    int rc;
    if (!g || !law || !law->force || !rough || !f_N)
        return wr_error_set(err, WR_EINVAL, "moving Green's function run: missing argument");
    if ((rc = wr_check_positive(err, "mass_kg", M_w, "kg")) ||
        (rc = wr_check_positive(err, "load_N", W, "N")) ||
        (rc = wr_check_finite(err, "speed_m_s", V, "m/s")))
        return rc;
    const int Nt = g->Nt;
    const double h = g->dt;
    if (fabs(V) * Nt * h > (g->L - 1) * g->delta || V < 0.0)
        return wr_error_set(err, WR_EINVAL, "moving Green's function: V = %g m/s travels %g m "
                            "in the impulse response; the table reaches %g m (V >= 0)",
                            V, V * Nt * h, (g->L - 1) * g->delta);
    /* ring buffer of the last Nt forces and their positions (mod d) */
    double *fb = malloc(sizeof(double) * (size_t)(2 * Nt));
    if (!fb) return wr_error_set(err, WR_ENOMEM, "out of memory");
    double *xb = fb + Nt;
    for (int i = 0; i < Nt; i++) {
        fb[i] = W;
        xb[i] = reduce(g->d, x0 - V * h * (Nt - i)); /* slot i holds step i - Nt */
    }
    double u0, yw = 0.0, vw = 0.0;
    if ((rc = wr_contact_static(law, W, &u0, NULL, err))) goto done;
    for (size_t nn = 0; nn <= n; nn++) {
        /* y at t_n from forces at t_{n-1}, ..., t_{n-Nt+1} */
        double y = 0.0;
        for (int i = 1; i < Nt; i++) {
            const long m = (long)nn - i;
            const int slot = (int)(((m % Nt) + Nt) % Nt);
            y += green_at(g, i, xb[slot], V * i * h) * fb[slot];
        }
        y *= h;
        const double t = (double)nn * h;
        if (nn == 0) yw = y + u0 + wr_roughness_eval(rough, t);
        const double u = yw - y - wr_roughness_eval(rough, t);
        const double f = u > 0.0 ? law->force(law, u, NULL) : 0.0;
        if (nn > 0) f_N[nn - 1] = f;
        const int slot = (int)(nn % (size_t)Nt);
        fb[slot] = f;
        xb[slot] = reduce(g->d, x0 + V * t);
        vw += h * (W - f) / M_w;
        yw += h * vw;
    }
done:
    free(fb);
    return rc;
}
