/*
 * The vehicle-track model (wrsim/model.h): N wheel assemblies on one track subsystem.
 *
 * Track for N > 1 (docs/multibody.md "MIMO fitting"): the exact matrix
 *   h_k[i][j] = alpha(x_i <- x_j; f_k),  x_i = x_1 + (p_i - p_1),  x_1 = exact->x_m,
 * at fit_points log-spaced f_k over fit_fmin..fit_fmax (wr_track_transfer, reciprocal so
 * only i <= j is computed), fitted with fit_poles common poles (wr_mimo_fit_create), made
 * passive on pass_fmin..pass_fmax (wr_mimo_fit_enforce_passivity: residue perturbation, or
 * WR_ECONVERGE: the order is refused) and realised as one real state space (N inputs, N
 * outputs; wr_mimo_fit_realise -> wr_subsys_track_lss).
 * Moving (N = 1): wr_moving_track_create over one bay (period d for the discrete track, 1 m for
 * the continuous one, where every position is alike), split spec->moving_split (default B,
 * docs/multibody.md: closest to the moving Green's function on the Table 1 track),
 * x(t) = x_1 + V t. Sleeper passing: wr_sleeper_passing of each wheel's force history
 * (wr_model_sp_update), V/d with d the support spacing (none on the continuous track).
 * Eq. (1): wr_system_eq1 of a system with the tangent contact laws and no roughness.
 */
#include "wrsim/model.h"
#include "wrsim/moving.h"
#include "wrsim/track_transfer.h"
#include "model/model_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double zero_roughness(const void *ctx, double t_s)
{
    (void)ctx;
    (void)t_s;
    return 0.0;
}

void wr_model_spec_default(wr_model_spec *s)
{
    memset(s, 0, sizeof *s);
    wr_wheel_params_default(&s->wheel);
    s->n_wheels = 1;
    s->load_N[0] = s->wheel.load_N;
    wr_contact_hertz(WR_TABLE1_C_H, &s->law, NULL);
    s->fit_poles = 0; /* 0: wr_model_fit_band (from the track) */
    s->fit_fmin_Hz = 0.0;
    s->fit_fmax_Hz = 0.0;
    s->fit_points = 80;
    s->pass_fmin_Hz = 20.0;
    s->pass_fmax_Hz = 20000.0;
    s->pass_points = 400;
    s->decouple_tol = 1e-2;
    s->speed_m_s = NAN;
    s->moving_split = WR_MOVING_SPLIT_B;
    s->moving_t_skip_s = 0.1;
    s->moving_t_analyse_s = 0.0;
    s->sleeper_harmonics = 3;
    s->time_track = WR_TIME_TRACK_AUTO;
    s->integrator = WR_INTEGRATOR_AUTO;
    wr_ring_track_params_default(&s->ring);
}

/* The ring track carries the exact continuous and discrete tracks, and a finite track of
 * identical, equally spaced supports as its infinite discrete track (make_ring checks the
 * truncation). */
static int ring_carries(const wr_model_spec *s)
{
    wr_track_discrete td;
    return s->exact && (s->exact->kind == WR_TRACK_CONTINUOUS || s->exact->kind == WR_TRACK_DISCRETE ||
                        (s->exact->kind == WR_TRACK_FINITE &&
                         !wr_finite_track_as_discrete(s->exact->finite, &td, NULL)));
}

static int check_spec(const wr_model_spec *s, wr_error *err)
{
    int rc;
    if (s->n_wheels < 1 || s->n_wheels > WR_MODEL_MAX_WHEELS)
        return wr_error_set(err, WR_EINVAL, "number of wheels = %d: must be 1..%d", s->n_wheels,
                            WR_MODEL_MAX_WHEELS);
    for (int j = 0; j < s->n_wheels; j++) {
        if ((rc = wr_check_positive(err, "wheel load", s->load_N[j], "N"))) return rc;
        if ((rc = wr_check_finite(err, "wheel position", s->position_m[j], "m"))) return rc;
        if (fabs(s->position_m[j]) > WR_MODEL_MAX_POSITION_M)
            return wr_error_set(err, WR_EINVAL, "wheel position %d = %g m: within %g m of "
                                "wheel 1's", j + 1, s->position_m[j], WR_MODEL_MAX_POSITION_M);
        for (int i = 0; i < j; i++) {
            if (s->position_m[i] == s->position_m[j])
                return wr_error_set(err, WR_EINVAL,
                                    "wheel positions %d and %d are both %g m: two wheels cannot "
                                    "stand on one point", i + 1, j + 1, s->position_m[j]);
            if (fabs(s->position_m[i] - s->position_m[j]) < WR_MODEL_MIN_SPACING_M)
                return wr_error_set(err, WR_EINVAL,
                                    "wheels %d and %d are %g m apart: at least %g m (a wheel is "
                                    "about 0.9 m across)", i + 1, j + 1,
                                    fabs(s->position_m[i] - s->position_m[j]),
                                    WR_MODEL_MIN_SPACING_M);
        }
    }
    if (!isnan(s->speed_m_s) && (rc = wr_check_positive(err, "speed", s->speed_m_s, "m/s")))
        return rc;
    if (s->moving) {
        if (isnan(s->speed_m_s))
            return wr_error_set(err, WR_EINVAL, "a moving contact needs a speed (m/s)");
        if (s->n_wheels > 1 && s->time_track == WR_TIME_TRACK_FIT)
            return wr_error_set(err, WR_EINVAL,
                                "a moving contact with %d wheels: the fitted moving track model "
                                "carries one wheel (the ring track carries any number: time "
                                "track ring or auto)", s->n_wheels);
        if (s->moving_split < WR_MOVING_SPLIT_C || s->moving_split > WR_MOVING_SPLIT_SQRT)
            return wr_error_set(err, WR_EINVAL, "moving split = %d: must be 0 (C), 1 (B) or 2 "
                                "(SQRT)", s->moving_split);
        if (!(s->moving_t_skip_s >= 0 && isfinite(s->moving_t_skip_s)) ||
            !(s->moving_t_analyse_s >= 0 && isfinite(s->moving_t_analyse_s)))
            return wr_error_set(err, WR_EINVAL, "moving run: skipped time %g s and analysed time "
                                "%g s must be non-negative", s->moving_t_skip_s,
                                s->moving_t_analyse_s);
        if (s->sleeper_harmonics < 1 || s->sleeper_harmonics > WR_MODEL_SP_MAX_HARM)
            return wr_error_set(err, WR_EINVAL, "sleeper-passing harmonics = %d: must be 1..%d",
                                s->sleeper_harmonics, WR_MODEL_SP_MAX_HARM);
        if (!s->exact || (s->exact->kind != WR_TRACK_DISCRETE &&
                          s->exact->kind != WR_TRACK_CONTINUOUS && !ring_carries(s)))
            return wr_error_set(err, WR_EINVAL, "a moving contact needs the exact continuous, "
                                                "discrete or regular finite track");
        if (s->exact->kind == WR_TRACK_FINITE && s->time_track == WR_TIME_TRACK_FIT)
            return wr_error_set(err, WR_EINVAL, "a moving contact on the finite track runs on the "
                                "ring (time_track RING or AUTO): the fitted moving track needs "
                                "the discrete track");
    }
    if (s->time_track != WR_TIME_TRACK_RING && s->time_track != WR_TIME_TRACK_FIT &&
        s->time_track != WR_TIME_TRACK_AUTO)
        return wr_error_set(err, WR_EINVAL, "time-domain track = %d: must be 0 (fit), 1 "
                            "(ring) or 2 (auto)", s->time_track);
    if (s->integrator != WR_INTEGRATOR_AUTO && s->integrator != WR_INTEGRATOR_RK4 &&
        s->integrator != WR_INTEGRATOR_EXP)
        return wr_error_set(err, WR_EINVAL, "integrator = %d: must be 0 (auto), 1 (rk4) or 2 "
                            "(exponential)", s->integrator);
    if (s->time_track != WR_TIME_TRACK_FIT && (rc = wr_ring_track_params_check(&s->ring, err)))
        return rc;
    if (s->n_wheels > 1 && !s->exact)
        return wr_error_set(err, WR_EINVAL,
                            "%d wheels need an exact track model with transfer receptances "
                            "(continuous, discrete or finite)", s->n_wheels);
    if (s->n_wheels > 1 && s->exact->kind == WR_TRACK_RATIONAL)
        return wr_error_set(err, WR_EINVAL, "%d wheels: a rational track model has no transfer "
                                            "receptances", s->n_wheels);
    const int ring = s->time_track == WR_TIME_TRACK_RING && ring_carries(s);
    if (s->time_track == WR_TIME_TRACK_RING && !ring) {
        wr_error why = {0};
        if (s->exact && s->exact->kind == WR_TRACK_FINITE)
            wr_finite_track_as_discrete(s->exact->finite, &(wr_track_discrete){0}, &why);
        return wr_error_set(err, WR_EINVAL, "the ring track (time_track RING) needs the exact "
                            "continuous, discrete or regular finite track model%s%s",
                            why.msg[0] ? ": " : "", why.msg);
    }
    if (s->n_wheels == 1 && !s->moving && !s->ss && !ring)
        return wr_error_set(err, WR_EINVAL, "one wheel: the rational track state space is missing");
    if (s->fit_points < 8 || !(s->fit_fmin_Hz > 0 && s->fit_fmax_Hz > s->fit_fmin_Hz) ||
        s->pass_points < 2 || !(s->pass_fmin_Hz > 0 && s->pass_fmax_Hz > s->pass_fmin_Hz))
        return wr_error_set(err, WR_EINVAL,
                            "fit band %g..%g Hz (%d points), passivity band %g..%g Hz (%d "
                            "points): need 0 < fmin < fmax and >= 8 / 2 points", s->fit_fmin_Hz,
                            s->fit_fmax_Hz, s->fit_points, s->pass_fmin_Hz, s->pass_fmax_Hz,
                            s->pass_points);
    if (!(s->decouple_tol >= 0 && s->decouple_tol < 1))
        return wr_error_set(err, WR_EINVAL, "decoupling tolerance = %g: must be in [0, 1)",
                            s->decouple_tol);
    if (s->n_wheels > 1 && (s->fit_poles < 2 || s->fit_poles > WR_MIMO_MAX_POLES))
        return wr_error_set(err, WR_EINVAL, "common poles = %d: must be 2..%d", s->fit_poles,
                            WR_MIMO_MAX_POLES);
    wr_wheel_params wp = s->wheel;
    wp.load_N = s->load_N[0];
    return wr_wheel_params_check(&wp, err);
}

/* Fit, make passive and realise the n x n sub-matrix of wheels idx[0..n) (the block `blk` of
 * nblk): h holds the full K x N x N data. The fit is destroyed after its realisation. */
static int fit_block(wr_model *m, int n, const int *idx, int blk, int nblk, int K,
                     const double *f, const wr_complex *h, wr_lss **lss,
                     wr_passivity_report *pr, double *rms, double *mx, int *npoles, wr_error *err)
{
    const wr_model_spec *s = &m->spec;
    const int N = s->n_wheels;
    wr_complex *hb = malloc(sizeof(wr_complex) * (size_t)K * (size_t)(n * n));
    wr_mimo_fit *fit = NULL;
    char which[64] = "";
    if (nblk > 1) snprintf(which, sizeof which, " (block %d of %d, %d wheel%s)", blk + 1, nblk, n,
                           n > 1 ? "s" : "");
    if (!hb) return wr_error_set(err, WR_ENOMEM, "out of memory for the %d x %d track fit", n, n);
    for (int k = 0; k < K; k++)
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                hb[(size_t)k * n * n + (size_t)i * n + j] =
                    h[(size_t)k * N * N + (size_t)idx[i] * N + idx[j]];
    wr_mimo_fit_params fp;
    wr_mimo_fit_params_default(&fp);
    fp.n_poles = s->fit_poles;
    fp.pole_max_rad_s = 2.0 * M_PI * WR_FIT_POLE_MAX_FACTOR * f[K - 1]; /* as the SISO fit */
    int rc = wr_mimo_fit_create(&fp, n, K, f, hb, &fit, err);
    if (rc) goto done;
    *npoles = fit->n;
    m->rep.n_poles_held += fit->n_poles_held;
    rc = wr_mimo_fit_enforce_passivity(fit, K, f, hb, s->pass_fmin_Hz, s->pass_fmax_Hz,
                                       s->pass_points, 20, pr, err);
    if (rc == WR_ECONVERGE) {
        rc = wr_error_set(err, WR_ECONVERGE,
                          "the %d x %d track fit%s with %d common poles is not passive on %g..%g "
                          "Hz (smallest eigenvalue %.3g at %g Hz) and residue perturbation did not "
                          "make it passive: the order is refused (change the number of poles or "
                          "the fit band)", N, N, which, fit->n, s->pass_fmin_Hz, s->pass_fmax_Hz,
                          pr->min_eig, pr->f_worst_Hz);
        goto done;
    }
    if (rc) goto done;
    if ((rc = wr_mimo_fit_assess(fit, K, f, hb, err))) goto done;
    *rms = fit->rms_dB;
    *mx = fit->max_dB;
    rc = wr_mimo_fit_realise(fit, lss, err);
done:
    wr_mimo_fit_destroy(fit);
    free(hb);
    return rc;
}


/* A fit this far from the exact receptances is not used (issue 17: 3 wheels at 2.5 m fit to
 * rms 5.6-6.8 dB, max 28-33 dB, and gave forces 11 dB off): WR_EINVAL naming the fit, its
 * errors, the limits and what to do instead (ring: the track is one the ring carries). */
static int fit_limits(const wr_model_spec *s, const char *what, double rms_dB, double max_dB,
                      int ring, wr_error *err)
{
    if (s->fit_any || (rms_dB <= WR_MODEL_FIT_RMS_LIMIT_DB && max_dB <= WR_MODEL_FIT_MAX_LIMIT_DB))
        return WR_OK;
    return wr_error_set(err, WR_EINVAL,
                        "%s is not accurate enough: rms %.3g dB, max %.3g dB against the exact "
                        "receptances (limits %g dB rms, %g dB max); %s", what, rms_dB, max_dB,
                        WR_MODEL_FIT_RMS_LIMIT_DB, WR_MODEL_FIT_MAX_LIMIT_DB,
                        ring ? "use the exact ring track (--time-track ring, "
                               "wr_model_spec.time_track = WR_TIME_TRACK_RING)"
                             : "raise the fit's order (--fit-den) or narrow its band "
                               "(--fit-fmin, --fit-fmax); the exact ring track carries the "
                               "continuous, discrete and regular finite tracks only");
}

/* Groups of coupled wheels: i and j are coupled when at some fit frequency
 *   |alpha_ij| >= decouple_tol sqrt(|D_i D_j|),  D_i = alpha_W,i + 1/K_t,i + alpha_ii,
 * the diagonal of A_W + A_C + A_R that eq. (1) inverts (then the neglected transfer would move
 * F_i by about that fraction of F_j); groups are the connected components. grp[i] = group,
 * returns the number of groups; *worst = the largest ratio between different groups. */
static int coupling_groups(const wr_model *m, int K, const double *f, const wr_complex *h,
                           int *grp, double *worst, wr_error *err)
{
    const wr_model_spec *s = &m->spec;
    const int N = s->n_wheels;
    double Kt[WR_MODEL_MAX_WHEELS], ratio[WR_MODEL_MAX_WHEELS][WR_MODEL_MAX_WHEELS];
    for (int j = 0; j < N; j++) {
        double u0;
        int rc = wr_contact_static(&s->law, s->load_N[j], &u0, &Kt[j], err);
        if (rc) return -rc;
        grp[j] = j;
    }
    memset(ratio, 0, sizeof ratio);
    for (int k = 0; k < K; k++) {
        wr_complex D[WR_MODEL_MAX_WHEELS];
        for (int j = 0; j < N; j++)
            D[j] = wr_model_wheel_receptance(m, j, f[k]) + 1.0 / Kt[j] +
                   h[(size_t)k * N * N + (size_t)j * N + j];
        for (int i = 0; i < N; i++)
            for (int j = i + 1; j < N; j++)
                ratio[i][j] = fmax(ratio[i][j], cabs(h[(size_t)k * N * N + (size_t)i * N + j]) /
                                                    sqrt(cabs(D[i]) * cabs(D[j])));
    }
    for (int pass = 0; pass < N; pass++) /* label propagation: smallest index of the component */
        for (int i = 0; i < N; i++)
            for (int j = i + 1; j < N; j++)
                if (ratio[i][j] >= s->decouple_tol) {
                    int g = grp[i] < grp[j] ? grp[i] : grp[j];
                    grp[i] = grp[j] = g;
                }
    int ng = 0, map[WR_MODEL_MAX_WHEELS];
    for (int j = 0; j < N; j++) map[j] = -1;
    for (int j = 0; j < N; j++) {
        if (map[grp[j]] < 0) map[grp[j]] = ng++;
        grp[j] = map[grp[j]];
    }
    *worst = 0.0;
    for (int i = 0; i < N; i++)
        for (int j = i + 1; j < N; j++)
            if (grp[i] != grp[j]) *worst = fmax(*worst, ratio[i][j]);
    return ng;
}

static int fit_mimo(wr_model *m, wr_error *err)
{
    const wr_model_spec *s = &m->spec;
    const int N = s->n_wheels, K = s->fit_points;
    double *f = malloc(sizeof(double) * (size_t)K);
    wr_complex *h = malloc(sizeof(wr_complex) * (size_t)K * (size_t)(N * N));
    double x[WR_MODEL_MAX_WHEELS];
    wr_lss *blk[WR_MODEL_MAX_WHEELS] = {0};
    int grp[WR_MODEL_MAX_WHEELS], ng = 0, rc = WR_OK;
    if (!f || !h) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory for the %d x %d track fit", N, N);
        goto done;
    }
    for (int j = 0; j < N; j++) x[j] = s->exact->x_m + s->position_m[j] - s->position_m[0];
    for (int k = 0; k < K; k++)
        f[k] = s->fit_fmin_Hz * pow(s->fit_fmax_Hz / s->fit_fmin_Hz, (double)k / (K - 1));
    for (int k = 0; k < K && !rc; k++)
        for (int i = 0; i < N && !rc; i++)
            for (int j = i; j < N && !rc; j++) {
                wr_complex a;
                rc = wr_track_transfer(s->exact, x[j], x[i], f[k], &a, err);
                h[(size_t)k * N * N + (size_t)i * N + j] = a;
                h[(size_t)k * N * N + (size_t)j * N + i] = a;
            }
    if (rc) goto done;
    ng = coupling_groups(m, K, f, h, grp, &m->rep.decoupled_max_ratio, err);
    if (ng < 0) {
        rc = -ng;
        goto done;
    }
    m->rep.fitted = 1;
    m->rep.n_blocks = ng;
    int nst = 0, off[WR_MODEL_MAX_WHEELS + 1], bn[WR_MODEL_MAX_WHEELS],
        bidx[WR_MODEL_MAX_WHEELS][WR_MODEL_MAX_WHEELS];
    double ss2 = 0.0, wsum = 0.0;
    for (int g = 0; g < ng && !rc; g++) {
        bn[g] = 0;
        for (int j = 0; j < N; j++)
            if (grp[j] == g) bidx[g][bn[g]++] = j;
        wr_passivity_report pr;
        double rms = 0.0, mx = 0.0;
        int np = 0;
        rc = fit_block(m, bn[g], bidx[g], g, ng, K, f, h, &blk[g], &pr, &rms, &mx, &np, err);
        if (rc) break;
        /* the report: every block's worst, the rms over every fitted entry */
        wr_passivity_report *P = &m->rep.passivity;
        if (g == 0) {
            *P = pr;
            m->rep.max_dB = mx;
            m->rep.n_poles = np;
        } else {
            if (pr.min_eig < P->min_eig) {
                P->min_eig = pr.min_eig;
                P->f_worst_Hz = pr.f_worst_Hz;
            }
            P->min_eig_after = fmin(P->min_eig_after, pr.min_eig_after);
            P->passive &= pr.passive;
            P->enforced |= pr.enforced;
            P->refused |= pr.refused;
            P->n_violations += pr.n_violations;
            P->iterations += pr.iterations;
            m->rep.max_dB = fmax(m->rep.max_dB, mx);
            m->rep.n_poles = np > m->rep.n_poles ? np : m->rep.n_poles;
        }
        ss2 += rms * rms * bn[g] * bn[g];
        wsum += bn[g] * bn[g];
        off[g] = nst;
        nst += blk[g]->n;
    }
    if (rc) goto done;
    m->rep.rms_dB = sqrt(ss2 / wsum);
    /* a fit this far from the exact matrix is not used (issue 17: 3 wheels at 2.5 m fit to
     * rms 5.6-6.8 dB, max 28-33 dB, and gave forces 11 dB off); the ring track is exact */
    {
        char what[48];
        snprintf(what, sizeof what, "the %d x %d track fit", N, N);
        if ((rc = fit_limits(&m->spec, what, m->rep.rms_dB, m->rep.max_dB, ring_carries(&m->spec),
                             err)))
            goto done;
    }
    if (ng == 1) {
        m->lss = blk[0];
        blk[0] = NULL;
    } else { /* block-diagonal: block g's states, its wheels' ports */
        if ((rc = wr_lss_create(nst, N, &m->lss, err))) goto done;
        for (int g = 0; g < ng; g++) {
            const wr_lss *b = blk[g];
            for (int r = 0; r < b->n; r++) {
                for (int c = 0; c < b->n; c++)
                    m->lss->A[(size_t)(off[g] + r) * nst + off[g] + c] = b->A[(size_t)r * b->n + c];
                for (int q = 0; q < bn[g]; q++) {
                    m->lss->B[(size_t)(off[g] + r) * N + bidx[g][q]] = b->B[(size_t)r * b->p + q];
                    m->lss->C[(size_t)bidx[g][q] * nst + off[g] + r] = b->C[(size_t)q * b->n + r];
                }
            }
        }
    }
    m->rep.n_states = m->lss->n;
    rc = wr_subsys_track_lss(m->lss, &m->track, err);
done:
    for (int g = 0; g < WR_MODEL_MAX_WHEELS; g++) wr_lss_destroy(blk[g]);
    free(f);
    free(h);
    return rc;
}

static int make_moving(wr_model *m, wr_error *err)
{
    const wr_model_spec *s = &m->spec;
    double d = s->exact->kind == WR_TRACK_DISCRETE ? s->exact->discrete.d_m : 1.0;
    m->sp_period_m = d;
    wr_moving_fit_params fp;
    wr_moving_fit_params_default(&fp);
    int rc = wr_moving_track_create(s->exact, d, &fp, &m->mt, err);
    if (rc) return rc;
    double rms, mx;
    wr_moving_track_fit_error(m->mt, &rms, &mx);
    m->rep.fitted = 1;
    m->rep.n_poles = wr_moving_track_n_poles(m->mt);
    m->rep.n_poles_held = wr_moving_track_n_poles_held(m->mt);
    m->rep.n_states = m->rep.n_poles;
    m->rep.rms_dB = rms;
    m->rep.max_dB = mx;
    m->rep.passivity.passive = -1; /* not checked for the time-varying model */
    if ((rc = fit_limits(s, "the moving track's fit over the bay", rms, mx, ring_carries(s), err)))
        return rc;
    return wr_subsys_track_moving(m->mt, (wr_moving_split)s->moving_split, s->exact->x_m, s->speed_m_s,
                                  &m->track, err);
}

/* The ring's point receptance at x against the exact one on the 1/3-octave centres
 * 100 Hz - 3.15 kHz: the sum of squared dB errors, the largest, the count. */
static int ring_error(const wr_model *m, double x, double *e2, double *emax, int *n,
                      wr_error *err)
{
    for (int b = 20; b <= 35; b++) {
        const double f = pow(10.0, b / 10.0);
        wr_complex ex, rg;
        int rc = wr_track_transfer(m->spec.exact, x, x, f, &ex, err);
        if (!rc) rc = wr_ring_track_receptance(m->ring, x, x, 2.0 * M_PI * f, &rg, err);
        if (rc) return rc;
        const double e = 20.0 * log10(cabs(rg) / cabs(ex));
        *e2 += e * e;
        *emax = fmax(*emax, fabs(e));
        (*n)++;
    }
    return WR_OK;
}

/* A regular finite track on the ring is its infinite discrete track: accepted when the two point
 * receptances differ by at most WR_MODEL_FINITE_RING_MAX_DB at every wheel, at 1/3-octave
 * centres 20 Hz - 5 kHz, where it stands and (moving) where it is after
 * WR_MODEL_FINITE_RING_CHECK_S of travel; the largest difference is reported
 * (rep.finite_truncation_dB). */
static int finite_truncation(wr_model *m, const double *x0, wr_error *err)
{
    const wr_model_spec *s = &m->spec;
    double worst = 0.0, wx = 0.0, wf = 0.0;
    int wj = 0;
    /* a rolling wheel: where it stands, half-way and at the end of the harmonic run's window
     * (skip + analysed time, at least WR_MODEL_FINITE_RING_CHECK_S) */
    double T = 0.0;
    if (s->moving) {
        const double d = m->ring_tm.discrete.d_m;
        const double ta = s->moving_t_analyse_s > 0 ? s->moving_t_analyse_s
                                                    : fmax(0.25, 4.0 * d / s->speed_m_s);
        T = fmax(WR_MODEL_FINITE_RING_CHECK_S, s->moving_t_skip_s + ta);
    }
    for (int j = 0; j < s->n_wheels; j++)
        for (int k = 0; k < (s->moving ? 3 : 1); k++) {
            const double x = x0[j] + (k ? s->speed_m_s * T * k / 2.0 : 0.0);
            for (int b = 13; b <= 37; b++) {
                const double f = pow(10.0, b / 10.0);
                wr_complex af, ad;
                int rc = wr_track_transfer(s->exact, x, x, f, &af, err);
                if (!rc) rc = wr_track_transfer(&m->ring_tm, x, x, f, &ad, err);
                if (rc) return rc;
                const double e = fabs(20.0 * log10(cabs(af) / cabs(ad)));
                if (e > worst) worst = e, wx = x, wf = f, wj = j;
            }
        }
    m->rep.finite_truncation_dB = worst;
    if (worst > WR_MODEL_FINITE_RING_MAX_DB)
        return wr_error_set(err, WR_EINVAL, "the finite track of %d supports differs from the "
                            "infinite track of the same supports by %.3g dB at wheel %d (x = %g m, "
                            "%.0f Hz): the ring carries it as that infinite track only within %g "
                            "dB; give more supports (--n-supports)%s",
                            s->exact->finite ? wr_finite_track_n_supports(s->exact->finite) : 0,
                            worst, wj + 1, wx, wf, WR_MODEL_FINITE_RING_MAX_DB,
                            s->moving ? " or the discrete track" : " or the fit (--time-track fit)");
    return WR_OK;
}

/* The exact ring track (wrsim/ring.h) for N wheels, fixed or moving: contact j at
 * x_m + position_m[j] (+ V t). */
static int make_ring(wr_model *m, wr_error *err)
{
    const wr_model_spec *s = &m->spec;
    const int N = s->n_wheels;
    double lo = s->position_m[0], hi = lo, x0[WR_MODEL_MAX_WHEELS];
    for (int j = 1; j < N; j++) {
        lo = fmin(lo, s->position_m[j]);
        hi = fmax(hi, s->position_m[j]);
    }
    m->ring_tm = *s->exact;
    if (s->exact->kind == WR_TRACK_FINITE) {
        m->ring_tm.kind = WR_TRACK_DISCRETE;
        m->ring_tm.finite = NULL;
        int rc = wr_finite_track_as_discrete(s->exact->finite, &m->ring_tm.discrete, err);
        if (rc) return rc;
    }
    const wr_track_model *rtm = &m->ring_tm;
    const double xa = rtm->kind == WR_TRACK_DISCRETE ? s->exact->x_m : 0.0;
    /* relative to wheel 1, as the fits place them (position_m is relative) */
    for (int j = 0; j < N; j++) x0[j] = xa + s->position_m[j] - s->position_m[0];
    if (s->exact->kind == WR_TRACK_FINITE) {
        int rc = finite_truncation(m, x0, err);
        if (rc) return rc;
    }
    int rc = wr_ring_track_create(rtm, hi - lo, &s->ring, &m->ring, err);
    if (rc) return rc;
    wr_ring_track_info info;
    wr_ring_track_get_info(m->ring, &info);
    m->rep.ring = 1;
    m->rep.ring_length_m = info.length_m;
    m->rep.n_poles = info.n_modes;
    m->rep.n_states = info.n_states + N;
    m->rep.n_blocks = 1;
    m->rep.passivity.passive = -1;
    double e2 = 0.0, emax = 0.0;
    int ne = 0;
    if (s->moving && rtm->kind == WR_TRACK_DISCRETE) {
        const double d = rtm->discrete.d_m;
        for (int i = 0; i < 4 && !rc; i++) rc = ring_error(m, i * d / 8.0, &e2, &emax, &ne, err);
    } else {
        rc = ring_error(m, x0[0], &e2, &emax, &ne, err);
    }
    if (rc) return rc;
    m->rep.rms_dB = sqrt(e2 / ne);
    m->rep.max_dB = emax;
    m->sp_period_m = rtm->kind == WR_TRACK_DISCRETE ? rtm->discrete.d_m : 1.0;
    return wr_subsys_track_ring(m->ring, N, x0, s->moving ? s->speed_m_s : 0.0, &m->track, err);
}

/* The spec's notice of a long step (wr_model_spec.notice), if any. */
static void notice(const wr_model *m, const char *what)
{
    if (m->spec.notice) m->spec.notice(m->spec.notice_ctx, what);
}

/* make_ring, and if auto chose it (rep.ring_reason) and it fails, both reasons in err. */
static int make_ring_why(wr_model *m, wr_error *err)
{
    notice(m, "building the ring track (finite elements, Bloch modes)");
    int rc = make_ring(m, err);
    if (rc && err && m->rep.ring_reason[0]) {
        char ring_msg[sizeof err->msg];
        snprintf(ring_msg, sizeof ring_msg, "%s", err->msg);
        wr_error_set(err, rc, "%s; the exact ring track instead: %s", m->rep.ring_reason,
                     ring_msg);
    }
    return rc;
}

/* A fitted time-domain track (made or half-made) dropped for the ring (time_track AUTO). */
static void drop_fit(wr_model *m)
{
    wr_subsys_destroy(&m->track);
    wr_lss_destroy(m->lss);
    wr_moving_track_destroy(m->mt);
    m->lss = NULL;
    m->mt = NULL;
    memset(&m->rep, 0, sizeof m->rep);
}

/* Auto's reasons to take the ring before any fit (several rolling wheels; a wheel rolling
 * over the sleepers): 1 with m->rep.ring_reason set, else 0. */
static int ring_first(wr_model *m, int aut)
{
    const wr_model_spec *spec = &m->spec;
    const int N = spec->n_wheels;
    if (aut && spec->moving && N > 1) {
        snprintf(m->rep.ring_reason, sizeof m->rep.ring_reason, "%d wheels rolling: the "
                 "fitted moving track carries one wheel", N);
        return 1;
    }
    if (aut && spec->moving && wr_track_model_sleeper_spacing_m(spec->exact) > 0) {
        /* issue 17: the fitted moving track passes its receptance limits (rms 0.8 dB) and still
         * misses the sleeper-passing force by 20-57 % (the split of a point receptance has no
         * transfer between where the force acted and where the wheel is now) */
        snprintf(m->rep.ring_reason, sizeof m->rep.ring_reason, "a wheel rolling over the "
                 "sleepers: the fitted moving track's sleeper-passing force is 20-57 %% off "
                 "(docs/multibody.md)");
        return 1;
    }
    return 0;
}

/* The fitted track of several or rolling wheels (the N x N fit, the moving bay model); under
 * auto a refused fit sets *ring with the fit's message as the reason. */
static int fit_wheels(wr_model *m, int aut, int *ring, wr_error *err)
{
    const wr_model_spec *spec = &m->spec;
    const int N = spec->n_wheels;
    wr_error fe = {0}; /* auto: the fit's refusal is the reason, not the caller's error */
    wr_error *fit_err = aut ? &fe : err;
    char what[160];
    if (spec->moving)
        snprintf(what, sizeof what, "fitting the moving track over the bay");
    else
        snprintf(what, sizeof what, "fitting the %d x %d track receptance (%d common poles, "
                 "%g-%g Hz)", N, N, spec->fit_poles, spec->fit_fmin_Hz, spec->fit_fmax_Hz);
    notice(m, what);
    int rc = spec->moving ? make_moving(m, fit_err) : fit_mimo(m, fit_err);
    if (rc == WR_ENOMEM && aut && err) *err = fe;
    if (rc && rc != WR_ENOMEM && aut) {
        /* the fit is refused (its limits, passivity, a failed fit): the exact ring instead,
         * the fit's own message as the reason */
        drop_fit(m);
        snprintf(m->rep.ring_reason, sizeof m->rep.ring_reason, "%s", fe.msg);
        char *adv = strstr(m->rep.ring_reason, "; use the exact ring track");
        if (adv) *adv = '\0';
        *ring = 1;
        rc = WR_OK;
    }
    return rc;
}

/* A fit the default step (the paper's, 0.2 s / 20480) cannot integrate - a fitted pole far
 * above the fitted band, coupled with the contact spring - is not used under auto; nor is an
 * N x N fit that makes the coupled system unstable (a passive fit over its band need not be
 * passive outside it: 2 wheels at 2.5 m on the discrete track diverged, issue 17), refused
 * under fit. Auto takes the exact ring instead (no pole above f_cut, every mode damped). */
static int check_fit(wr_model *m, int aut, int can_ring, wr_error *err)
{
    const wr_model_spec *spec = &m->spec;
    const int N = spec->n_wheels;
    wr_system *ts = NULL;
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    double lmax = 0.0, grow = -INFINITY;
    wr_error e2 = {0};
    char why[sizeof m->rep.ring_reason] = "";
    int rc = wr_model_eq1_system(m, &ts, err);
    if (!rc && aut && wr_system_check_step(ts, dp.h_s, &lmax, &e2) == WR_EINVAL && lmax > 0)
        snprintf(why, sizeof why, "the fitted %s track needs dt <= %.3g s (the coupled "
                 "system has a pole at |lambda| = %.4g 1/s, far above the fitted band), "
                 "below the default step %.4g s", spec->moving ? "moving" : "N x N",
                 WR_SYS_RK4_STABLE_Z / lmax, lmax, dp.h_s);
    if (!rc && !why[0] && !spec->moving && (rc = wr_system_growth_rate(ts, &grow, err)) == 0 &&
        grow > 0.0)
        snprintf(why, sizeof why, "the fitted %d x %d track makes the coupled wheel/track "
                 "system unstable (an eigenvalue with Re lambda = %+.4g 1/s)", N, N, grow);
    wr_system_destroy(ts);
    if (rc || !why[0]) return rc;
    if (aut) {
        drop_fit(m);
        snprintf(m->rep.ring_reason, sizeof m->rep.ring_reason, "%s", why);
        m->spec.time_track = WR_TIME_TRACK_RING;
        return make_ring_why(m, err);
    }
    if (can_ring)
        return wr_error_set(err, WR_EUNSTABLE, "%s; use the exact ring track (--time-track "
                            "ring or auto, wr_model_spec.time_track = WR_TIME_TRACK_RING)", why);
    return wr_error_set(err, WR_EUNSTABLE, "%s; the exact ring track carries the continuous "
                        "and discrete tracks only: change the fit (--fit-den, --fit-fmin, "
                        "--fit-fmax) or use the discrete track", why);
}

/* After the track: the sleeper spacing, the finite track's work space freed, the eq. (1)
 * system built once as a check, the integrator as used. */
static int finish(wr_model *m, wr_error *err)
{
    /* while a finite track's work space exists (wr_model_sleeper_spacing_m) */
    m->sleeper_d_m = m->rep.ring ? (m->ring_tm.kind == WR_TRACK_DISCRETE
                                        ? m->ring_tm.discrete.d_m : 0.0)
                                 : wr_track_model_sleeper_spacing_m(m->spec.exact);
    /* The finite track's solver work space served the fit only (fit_mimo writes to it): free
     * it, and show the track's own exact model, the same model, in the spec from now on. */
    if (m->live.finite) {
        wr_finite_track_destroy(m->live.finite);
        memset(&m->live, 0, sizeof m->live);
        m->spec.exact = wr_track_exact(m->spec.track);
    }
    wr_system *sys = NULL; /* the eq. (1) system must build (each run makes its own) */
    int rc = wr_model_eq1_system(m, &sys, err);
    wr_system_destroy(sys);
    if (!rc && m->spec.integrator == WR_INTEGRATOR_AUTO)
        m->spec.integrator = m->rep.ring ? WR_INTEGRATOR_EXP : WR_INTEGRATOR_RK4; /* as used */
    if (!rc && m->spec.integrator == WR_INTEGRATOR_EXP && m->spec.moving && !m->rep.ring)
        rc = wr_error_set(err, WR_EINVAL, "integrator exponential: the fitted moving track "
                          "varies in time; use the ring track (--time-track ring, time_track "
                          "RING) or RK4 (--integrator rk4)");
    return rc;
}

int wr_model_create(const wr_model_spec *spec, wr_model **out, wr_error *err)
{
    *out = NULL;
    wr_model *m = calloc(1, sizeof *m);
    if (!m) return wr_error_set(err, WR_ENOMEM, "out of memory");
    int rc = wr_model_resolve_track(m, spec, err);
    if (!rc) rc = check_spec(&m->spec, err);
    if (rc) {
        wr_model_destroy(m);
        return rc;
    }
    spec = &m->spec;
    m->zero.fn = zero_roughness;
    const int N = spec->n_wheels;
    /* the ring carries any model on the continuous, discrete or regular finite track, one
     * fixed wheel too */
    const int can_ring = ring_carries(spec);
    const int aut = spec->time_track == WR_TIME_TRACK_AUTO && can_ring;
    int ring = (spec->time_track == WR_TIME_TRACK_RING && can_ring) || ring_first(m, aut);
    if (!ring && (spec->moving || N > 1)) rc = fit_wheels(m, aut, &ring, err);
    if (spec->time_track == WR_TIME_TRACK_AUTO)
        m->spec.time_track = ring ? WR_TIME_TRACK_RING : WR_TIME_TRACK_FIT; /* as used */
    if (rc) {
        /* the fit failed, nothing more to build */
    } else if (ring) {
        rc = make_ring_why(m, err);
    } else if (!(spec->moving || N > 1)) {
        /* one fixed wheel on a fitted track (the paper's Table 2 track is given, not fitted) */
        const wr_track_fit_report *fr = spec->track ? wr_track_fit_get(spec->track) : NULL;
        if (fr && fr->fitted)
            rc = fit_limits(spec, "the track's rational fit", fr->fit.rms_dB, fr->fit.max_dB,
                            can_ring, err);
        if (!rc) rc = wr_subsys_track_ss(spec->ss, &m->track, err);
    }
    for (int j = 0; j < N && !rc; j++) {
        wr_wheel_params wp = spec->wheel;
        wp.load_N = spec->load_N[j];
        rc = wr_subsys_wheel(&wp, &m->wheel[j], err);
        if (!rc) rc = wr_contact_static(&spec->law, spec->load_N[j], &m->u0[j], &m->K_t[j], err);
    }
    if (!rc && !ring && (spec->moving || N > 1) && (aut || !spec->moving))
        rc = check_fit(m, aut, can_ring, err);
    if (!rc) rc = finish(m, err);
    if (rc) {
        wr_model_destroy(m);
        return rc;
    }
    *out = m;
    return WR_OK;
}

void wr_model_destroy(wr_model *m)
{
    if (!m) return;
    for (int j = 0; j < WR_MODEL_MAX_WHEELS; j++) wr_subsys_destroy(&m->wheel[j]); /* zero: none */
    wr_subsys_destroy(&m->track);
    wr_lss_destroy(m->lss);
    wr_moving_track_destroy(m->mt);
    wr_ring_track_destroy(m->ring);
    wr_finite_track_destroy(m->live.finite);
    wr_track_destroy(m->own_track);
    free(m);
}

const wr_model_spec *wr_model_get_spec(const wr_model *m) { return &m->spec; }

void wr_model_fit_report_get(const wr_model *m, wr_model_fit_report *rep) { *rep = m->rep; }

int wr_model_law(const wr_model *m, int j, int linear, wr_contact *law, wr_error *err)
{
    if (!linear) {
        *law = m->spec.law;
        return WR_OK;
    }
    return wr_contact_linearise(&m->spec.law, m->spec.load_N[j], law, err);
}

void wr_model_contact_static(const wr_model *m, int j, double *u0_m, double *K_t_N_m)
{
    if (u0_m) *u0_m = m->u0[j];
    if (K_t_N_m) *K_t_N_m = m->K_t[j];
}

/* |U_j/R| = |F_j| / (K_t,j R) (header). */
double wr_model_eq1_deflection_ratio(const wr_model *m, int j, double f_eq1_N, double amplitude_m)
{
    if (j < 0 || j >= m->spec.n_wheels) return (double)NAN;
    return amplitude_m > 0 ? f_eq1_N / (m->K_t[j] * amplitude_m) : (double)NAN;
}

/* A new static load W_j: the wheel subsystem (its static preload), u0_j and K_t_j of the law
 * at W_j (wr_contact_static), and the eq. (1) system over the tangent laws, built before the
 * old ones are released so that a failure leaves the model as it was. */
int wr_model_set_load(wr_model *m, int j, double load_N, wr_error *err)
{
    if (j < 0 || j >= m->spec.n_wheels)
        return wr_error_set(err, WR_EINVAL, "wheel %d: the model has wheels 0..%d", j,
                            m->spec.n_wheels - 1);
    double u0, K_t;
    int rc = wr_check_positive(err, "wheel load", load_N, "N");
    if (!rc) rc = wr_contact_static(&m->spec.law, load_N, &u0, &K_t, err);
    if (rc) return rc;
    wr_wheel_params wp = m->spec.wheel;
    wp.load_N = load_N;
    wr_subsys wheel;
    if ((rc = wr_subsys_wheel(&wp, &wheel, err))) return rc;
    const double old_load = m->spec.load_N[j];
    const wr_subsys old_wheel = m->wheel[j];
    m->spec.load_N[j] = load_N;
    m->wheel[j] = wheel;
    wr_system *sys = NULL;
    if ((rc = wr_model_eq1_system(m, &sys, err))) {
        m->spec.load_N[j] = old_load;
        m->wheel[j] = old_wheel;
        wr_subsys_destroy(&wheel);
        return rc;
    }
    wr_system_destroy(sys);
    wr_subsys old = old_wheel;
    wr_subsys_destroy(&old);
    m->u0[j] = u0;
    m->K_t[j] = K_t;
    return WR_OK;
}

/* Subsystems: 0 the track, 1..N the wheels; contact j joins wheel j+1 port 0 to track port j. */
int wr_model_system_create(const wr_model *m, int linear, const wr_roughness_input *const *rough,
                           wr_system **out, wr_error *err)
{
    const int N = m->spec.n_wheels;
    wr_subsys subs[WR_MODEL_MAX_WHEELS + 1];
    wr_system_contact c[WR_MODEL_MAX_WHEELS];
    subs[0] = m->track;
    for (int j = 0; j < N; j++) {
        subs[j + 1] = m->wheel[j];
        c[j].wheel = j + 1;
        c[j].wheel_port = 0;
        c[j].track = 0;
        c[j].track_port = j;
        c[j].roughness = rough[j];
        int rc = wr_model_law(m, j, linear, &c[j].law, err);
        if (rc) return rc;
    }
    return wr_system_create(N + 1, subs, N, c, out, err);
}

int wr_model_eq1_system(const wr_model *m, wr_system **out, wr_error *err)
{
    const wr_roughness_input *zero[WR_MODEL_MAX_WHEELS];
    for (int j = 0; j < m->spec.n_wheels; j++) zero[j] = &m->zero;
    return wr_model_system_create(m, 1, zero, out, err);
}

int wr_model_eq1(const wr_model *m, double f_Hz, const wr_complex *R, wr_complex *F,
                 wr_error *err)
{
    wr_system *sys = NULL;
    int rc = wr_model_eq1_system(m, &sys, err);
    if (!rc) rc = wr_system_eq1(sys, f_Hz, R, F, NULL, NULL, NULL, err);
    wr_system_destroy(sys);
    return rc;
}

wr_complex wr_model_wheel_receptance(const wr_model *m, int j, double f_Hz)
{
    wr_wheel_params wp = m->spec.wheel;
    wp.load_N = m->spec.load_N[j];
    return wr_wheel_receptance(&wp, 2.0 * M_PI * f_Hz);
}

double wr_model_delay_s(const wr_model *m, int j)
{
    const wr_model_spec *s = &m->spec;
    if (j == 0 || isnan(s->speed_m_s)) return 0.0;
    return (s->position_m[j] - s->position_m[0]) / s->speed_m_s;
}

/* ---- driving a system and recording one sample per wheel ------------------------------------ */

int wr_model_samples(const wr_driver *drv, const wr_roughness_input *const *rough, int N,
                     double t, const double *f, wr_sim_sample *s)
{
    for (int j = 0; j < N; j++) {
        double yw, yt;
        wr_driver_contact_outputs(drv, j, &yw, &yt);
        s[j].t_s = t;
        s[j].roughness_m = wr_roughness_eval(rough[j], t);
        s[j].wheel_m = yw;
        s[j].rail_m = yt;
        s[j].deflection_m = yw - yt - s[j].roughness_m;
        s[j].force_N = f[j];
    }
    return 0;
}

/* ---- sleeper passing of a moving run ------------------------------------------------------ */

void wr_model_sp_reset(const wr_model *m, wr_model_sleeper_passing *sp)
{
    if (sp) memset(sp, 0, sizeof *sp * (size_t)m->spec.n_wheels);
}

double wr_model_sleeper_spacing_m(const wr_model *m)
{
    return m->sleeper_d_m; /* at creation (a finite track's work space is gone after it) */
}

int wr_model_sp_update(const wr_model *m, const double *f_N, size_t n, size_t stride,
                       double dt_s, double t_skip_s, wr_model_sleeper_passing *sp, wr_error *err)
{
    const wr_model_spec *s = &m->spec;
    if (!sp) return WR_OK;
    memset(sp, 0, sizeof *sp);
    const double d = wr_model_sleeper_spacing_m(m), V = s->speed_m_s;
    if (!s->moving || !(d > 0)) return WR_OK;
    if (((double)n * dt_s - t_skip_s) * V / d < 1.0) return WR_OK; /* no whole period: invalid */
    double *f = malloc(sizeof(double) * (n ? n : 1));
    if (!f) return wr_error_set(err, WR_ENOMEM, "sleeper passing: out of memory");
    for (size_t i = 0; i < n; i++) f[i] = f_N[i * stride];
    int rc = wr_sleeper_passing(f, n, dt_s, V, d, t_skip_s, s->sleeper_harmonics,
                                &sp->sleeper_passing_Hz, sp->harm, err);
    free(f);
    if (rc) return rc;
    sp->valid = 1;
    sp->n_harm = s->sleeper_harmonics;
    sp->window_s = floor(((double)n * dt_s - t_skip_s) * V / d) * d / V;
    return WR_OK;
}

void wr_model_driver_params(const wr_model *m, double dt_s, wr_driver_params *dp)
{
    wr_driver_params_default(dp);
    dp->h_s = dt_s;
    if (m->spec.integrator == WR_INTEGRATOR_EXP) dp->method = &wr_step_exp;
}
