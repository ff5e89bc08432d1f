/*
 * Broadband random roughness: the non-linear (Hertz) and linearised contact models driven by
 * the same roughness series (TM 852 section 4.2, Figs 12-15; model.md 8.3, 8.4).
 *
 * Symbols (SI): W static load (N), M_w wheel mass (kg), u0 = (W/C_H)^(2/3) static contact
 * deflection (m), K_t = f'(u0) tangent contact stiffness (N/m), T roughness period (s),
 * N_p RK4 steps per period, dt RK4 step (s), f contact force (N), r roughness (m).
 *
 * Method. Both models start from static equilibrium (wr_sim_reset) and run in lockstep, one
 * roughness period at a time, recording f and r at every step end (one sample per step,
 * fs_a = 1/dt). Periodic input -> periodic steady state (the system is dissipative): the
 * transient is over when the 1/3-octave levels of period p equal those of period p-1 within
 * transient_tol_dB for both models and the mean force of period p is W within 1e-3 of the
 * r.m.s. dynamic force (in periodic steady state mean f = W exactly: the wheel's mean
 * acceleration vanishes, model.md 8.3). Period p is then the first analysed period; the
 * analysed block of analysis_periods whole periods is transformed by ONE rectangular DFT
 * (exact: every line falls on a bin, no leakage). Non-periodic input: fixed discard, then
 * Welch/Hann (wr_analysis_*), which leaks (docs/random.md).
 *
 * Eq. (1) line sums (model.md 8.4): ms_b = sum_k |F/R(f_k)|^2 A_k^2/2 over the series' lines
 * with F/R from wr_eq1_eval(f, M_w, K_t, alpha_R(f)). The linear time-domain model reproduces
 * these to the RK4 truncation error (tested: < 0.05 dB in every band).
 *
 * Invariants: one allocation phase per run (sims, analysis plans, buffers); the step loop never
 * allocates. FFTW's planner is not thread-safe; wr_analysis_create/destroy and
 * wr_rough_synth serialise their planner calls (OpenMP critical wr_fftw_planner). Realisations and study cases write their own slots; the
 * statistics are formed afterwards in index order, so results do not depend on thread count.
 */
#include "wrsim/random.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Mean-force criterion of the transient: |mean f - W| <= MEAN_TOL rms(f - W) (+ W 1e-12). */
#define MEAN_TOL 1e-3
/* Bands whose level is below this are compared as equal (both effectively zero). */
#define LEVEL_FLOOR_DB (-300.0)
/* Step-count rounding tolerance (ratios of floating-point times). */
#define RATIO_TOL 1e-9

void wr_random_params_default(wr_random_params *p)
{
    memset(p, 0, sizeof *p);
    wr_sim_params_default(&p->sim);
    p->analysis_periods = 1.0;
    p->max_transient_periods = 20;
    p->transient_tol_dB = 0.01;
    p->welch_segment_s = 0.2;
    p->record_s = 0.0;
    p->nonperiodic_transient_s = 0.2;
    p->nbands = WR_TM852_NBANDS;
    wr_bands_tm852(p->bands);
}

int wr_random_params_check(const wr_random_params *p, wr_error *err)
{
    int rc;
    if ((rc = wr_sim_params_check(&p->sim, err))) return rc;
    if (!(p->analysis_periods >= 1.0) || p->analysis_periods != floor(p->analysis_periods) ||
        p->analysis_periods > 1e4)
        return wr_error_set(err, WR_EINVAL,
                            "analysis_periods = %g: must be a whole number of periods >= 1",
                            p->analysis_periods);
    if (p->max_transient_periods < 1)
        return wr_error_set(err, WR_EINVAL, "max_transient_periods = %d: must be >= 1",
                            p->max_transient_periods);
    if ((rc = wr_check_positive(err, "transient_tol_dB", p->transient_tol_dB, "dB"))) return rc;
    if ((rc = wr_check_positive(err, "welch_segment_s", p->welch_segment_s, "s"))) return rc;
    if ((rc = wr_check_nonnegative(err, "record_s", p->record_s, "s"))) return rc;
    if ((rc = wr_check_nonnegative(err, "nonperiodic_transient_s", p->nonperiodic_transient_s,
                                   "s")))
        return rc;
    if (p->nbands < 1 || p->nbands > WR_RANDOM_MAXBANDS)
        return wr_error_set(err, WR_EINVAL, "nbands = %d: must be 1..%d", p->nbands,
                            WR_RANDOM_MAXBANDS);
    return WR_OK;
}

/* ---- recording ------------------------------------------------------------------------- */

typedef struct recorder {
    double *f, *r;      /* per-step force and roughness */
    wr_sim_sample *s;   /* full samples (only if the caller observes) */
    size_t pos, cap;
} recorder;

static int record(void *ctx, const wr_sim_sample *s)
{
    recorder *rc = ctx;
    if (rc->pos >= rc->cap) return 1;
    rc->f[rc->pos] = s->force_N;
    rc->r[rc->pos] = s->roughness_m;
    if (rc->s) rc->s[rc->pos] = *s;
    rc->pos++;
    return 0;
}

static int run_into(wr_sim *sim, recorder *rec, size_t offset, size_t nsteps)
{
    rec->pos = offset;
    return wr_sim_run(sim, nsteps, record, rec);
}

/* Both models over the same nsteps, recorded from offset (rn/rl NULL: not recorded). */
static int run_pair(wr_sim *snl, recorder *rn, wr_sim *slin, recorder *rl, size_t offset,
                    size_t nsteps, wr_error *err)
{
    int a = rn ? run_into(snl, rn, offset, nsteps) : wr_sim_run(snl, nsteps, NULL, NULL);
    int b = a ? a : rl ? run_into(slin, rl, offset, nsteps) : wr_sim_run(slin, nsteps, NULL, NULL);
    if (a == WR_ENUMERIC) return wr_sim_error(snl, err);
    if (b == WR_ENUMERIC) return wr_sim_error(slin, err);
    if (a || b)
        return wr_error_set(err, WR_ENUMERIC, "random run: the simulation stopped (status %d)",
                            a ? a : b);
    return WR_OK;
}

/* ---- eq. (1) --------------------------------------------------------------------------- */

typedef struct eq1_ctx {
    double M_w, K_t;
    wr_receptance_fn alpha_R;
    const void *ctx;
} eq1_ctx;

static double _Complex eq1_F_over_R(const void *vctx, double f_Hz)
{
    const eq1_ctx *c = vctx;
    wr_eq1 q;
    if (wr_eq1_eval(f_Hz, c->M_w, c->K_t, c->alpha_R(c->ctx, f_Hz), &q, NULL)) return NAN;
    return q.F_over_R;
}

/* ---- helpers --------------------------------------------------------------------------- */

static void levels(const double *ms, int nb, double ref, double *L)
{
    for (int b = 0; b < nb; b++) L[b] = wr_level_dB(ms[b], ref);
}

static int levels_agree(const double *a, const double *b, int nb, double tol)
{
    for (int i = 0; i < nb; i++) {
        if (a[i] < LEVEL_FLOOR_DB && b[i] < LEVEL_FLOOR_DB) continue;
        if (!(fabs(a[i] - b[i]) <= tol)) return 0;
    }
    return 1;
}

/* Mean, rms about W, extremes, loss of contact over x[0..n-1]. */
static void force_stats(const double *f, size_t n, double W, int initially_in_contact,
                        wr_random_model_result *m)
{
    double sum = 0.0, ss = 0.0, mx = -INFINITY, mn = INFINITY;
    size_t out = 0, sep = 0;
    int in = initially_in_contact;
    for (size_t i = 0; i < n; i++) {
        double v = f[i];
        sum += v;
        ss += (v - W) * (v - W);
        if (v > mx) mx = v;
        if (v < mn) mn = v;
        int c = v > 0.0;
        if (!c) {
            out++;
            if (in) sep++;
        }
        in = c;
    }
    m->mean_force_N = sum / (double)n;
    m->rms_dynamic_force_N = sqrt(ss / (double)n);
    m->max_force_N = mx;
    m->min_force_N = mn;
    m->loss_of_contact_fraction = (double)out / (double)n;
    m->separations = sep;
}

static int mean_ok(const wr_random_model_result *m, double W)
{
    return fabs(m->mean_force_N - W) <= MEAN_TOL * m->rms_dynamic_force_N + 1e-12 * W;
}

/* The step: dt = 2 m sdt (stages on samples) or sdt/m. For periodic input also the steps per
 * period. */
static int choose_step(double dt_max, const wr_rough_series *s, double *dt, size_t *steps_per_T,
                       wr_error *err)
{
    double sdt = s->dt_s;
    double ratio = dt_max / (2.0 * sdt);
    if (ratio >= 1.0 - RATIO_TOL) {
        size_t m = (size_t)floor(ratio * (1.0 + RATIO_TOL));
        if (s->periodic)
            while (m > 1 && s->n % (2 * m) != 0) m--;
        if (!s->periodic || s->n % (2 * m) == 0) {
            *dt = 2.0 * (double)m * sdt;
            *steps_per_T = s->periodic ? s->n / (2 * m) : 0;
            return WR_OK;
        }
    }
    double q = sdt / dt_max;
    size_t m = (size_t)ceil(q * (1.0 - RATIO_TOL));
    if (m < 1) m = 1;
    if (m > 1000000)
        return wr_error_set(err, WR_EINVAL,
                            "roughness sample interval %g s is %g times the largest step %g s",
                            sdt, q, dt_max);
    *dt = sdt / (double)m;
    *steps_per_T = s->periodic ? s->n * m : 0;
    return WR_OK;
}

/* ---- one run --------------------------------------------------------------------------- */

int wr_random_run(const wr_random_params *p, const wr_contact *law_nl,
                  const wr_track_ops *track, const wr_rough_series *rough,
                  wr_receptance_fn alpha_R, const void *alpha_ctx, wr_random_observer obs,
                  void *obs_ctx, wr_random_result *res, wr_error *err)
{
    int rc;
    wr_sim *snl = NULL, *slin = NULL;
    wr_analysis *a1 = NULL, *aA = NULL;
    double *buf = NULL;
    wr_sim_sample *sbuf = NULL;
    memset(res, 0, sizeof *res);
    if ((rc = wr_random_params_check(p, err))) return rc;
    if (!law_nl || !track || !rough || !rough->r_m || rough->n < 2)
        return wr_error_set(err, WR_EINVAL, "random run: missing law, track or roughness "
                                            "(a series needs >= 2 samples)");
    if ((rc = wr_check_positive(err, "roughness sample interval", rough->dt_s, "s"))) return rc;
    const double W = p->sim.load_N, M_w = p->sim.wheel_mass_kg;
    const int nb = p->nbands;
    double u0, K_t;
    wr_contact lin;
    if ((rc = wr_contact_static(law_nl, W, &u0, &K_t, err))) return rc;
    if ((rc = wr_contact_linearise(law_nl, W, &lin, err))) return rc;

    double dt = 0.0;
    size_t NT = 0;
    if ((rc = choose_step(p->sim.dt_s, rough, &dt, &NT, err))) return rc;
    {
        /* the force is sampled every dt: its Nyquist frequency must clear the top band */
        double fu = p->bands[p->nbands - 1].upper_Hz;
        if (!(0.5 / dt > fu))
            return wr_error_set(err, WR_EINVAL,
                                "time step dt = %g s samples the force at %g Hz: too slow for the "
                                "top band %g Hz (upper edge %g Hz needs dt < %g s)",
                                dt, 1.0 / dt, p->bands[p->nbands - 1].nominal_Hz, fu,
                                0.5 / fu);
    }
    const int periodic = rough->periodic != 0;
    size_t L, nfft, n_transient = 0;
    if (periodic) {
        nfft = NT;
        L = NT * (size_t)p->analysis_periods;
    } else {
        double span = (double)rough->n * rough->dt_s;
        double rec = p->record_s > 0.0 ? p->record_s : span;
        if (rec > span * (1.0 + RATIO_TOL))
            return wr_error_set(err, WR_EINVAL, "record_s = %g s exceeds the roughness record "
                                "(%g s)", rec, span);
        size_t total = (size_t)floor(rec / dt * (1.0 + RATIO_TOL));
        n_transient = (size_t)ceil(p->nonperiodic_transient_s / dt * (1.0 - RATIO_TOL));
        nfft = (size_t)llround(p->welch_segment_s / dt);
        if (nfft < 16 || total < n_transient + nfft)
            return wr_error_set(err, WR_EINVAL,
                                "non-periodic roughness: record %g s minus transient %g s is "
                                "shorter than one Welch segment (%g s)", rec,
                                p->nonperiodic_transient_s, p->welch_segment_s);
        L = total - n_transient;
    }

    wr_roughness_input in;
    wr_rough_series_input(rough, &in);
    in.t0_s = 0.0; /* simulation time 0 = the first sample */
    wr_sim_params sp = p->sim;
    sp.dt_s = dt;
    if ((rc = wr_sim_create(&sp, law_nl, track, &in, &snl, err)) ||
        (rc = wr_sim_create(&sp, &lin, track, &in, &slin, err)))
        goto fail;
    buf = malloc(4 * L * sizeof *buf);
    if (!buf) goto nomem;
    recorder rn = {buf, buf + L, NULL, 0, L}, rl = {buf + 2 * L, buf + 3 * L, NULL, 0, L};
    if (obs) {
        sbuf = malloc(2 * L * sizeof *sbuf);
        if (!sbuf) goto nomem;
        rn.s = sbuf;
        rl.s = sbuf + L;
    }
    wr_analysis_params ap;
    wr_analysis_params_default(&ap, nfft, 1.0 / dt);
    ap.window = periodic ? WR_WINDOW_RECT : WR_WINDOW_HANN;
    ap.nbands = nb;
    memcpy(ap.bands, p->bands, sizeof(wr_band) * (size_t)nb);
    if ((rc = wr_analysis_create(&ap, &a1, err))) goto fail;
    wr_analysis *a = a1;
    if (periodic && L != nfft) {
        ap.nfft = L;
        if ((rc = wr_analysis_create(&ap, &aA, err))) goto fail;
        a = aA;
    }
    if ((rc = wr_sim_reset(snl, err)) || (rc = wr_sim_reset(slin, err))) goto fail;

    double ms[WR_RANDOM_MAXBANDS], Ln[WR_RANDOM_MAXBANDS], Ll[WR_RANDOM_MAXBANDS];
    double Ln0[WR_RANDOM_MAXBANDS], Ll0[WR_RANDOM_MAXBANDS];
    int in_nl = 1, in_lin = 1; /* contact state entering the analysed block */
    if (periodic) {
        int pcount = 0, conv_n = 0, conv_l = 0;
        for (;;) {
            wr_sim_sample cur;
            wr_sim_current(snl, &cur);
            in_nl = cur.force_N > 0.0;
            wr_sim_current(slin, &cur);
            in_lin = cur.force_N > 0.0;
            if ((rc = run_pair(snl, &rn, slin, &rl, 0, NT, err))) goto fail;
            pcount++;
            wr_random_model_result mn, ml;
            force_stats(rn.f, NT, W, in_nl, &mn);
            force_stats(rl.f, NT, W, in_lin, &ml);
            if ((rc = wr_analysis_execute(a1, rn.f, NT, ms, err))) goto fail;
            levels(ms, nb, 1.0, Ln);
            if ((rc = wr_analysis_execute(a1, rl.f, NT, ms, err))) goto fail;
            levels(ms, nb, 1.0, Ll);
            if (pcount >= 2) {
                conv_n = levels_agree(Ln, Ln0, nb, p->transient_tol_dB) && mean_ok(&mn, W);
                conv_l = levels_agree(Ll, Ll0, nb, p->transient_tol_dB) && mean_ok(&ml, W);
                if ((conv_n && conv_l) || pcount - 1 >= p->max_transient_periods) break;
            }
            memcpy(Ln0, Ln, sizeof(double) * (size_t)nb);
            memcpy(Ll0, Ll, sizeof(double) * (size_t)nb);
        }
        res->transient_periods = pcount - 1;
        res->nl.transient_converged = conv_n;
        res->lin.transient_converged = conv_l;
        res->nl.transient_s = res->lin.transient_s = (double)(pcount - 1) * (double)NT * dt;
        for (size_t k = 1; k < (size_t)p->analysis_periods; k++)
            if ((rc = run_pair(snl, &rn, slin, &rl, k * NT, NT, err))) goto fail;
    } else {
        if ((rc = run_pair(snl, NULL, slin, NULL, 0, n_transient, err))) goto fail;
        wr_sim_sample cur;
        wr_sim_current(snl, &cur);
        in_nl = cur.force_N > 0.0;
        wr_sim_current(slin, &cur);
        in_lin = cur.force_N > 0.0;
        if ((rc = run_pair(snl, &rn, slin, &rl, 0, L, err))) goto fail;
        res->nl.transient_converged = res->lin.transient_converged = 1;
        res->nl.transient_s = res->lin.transient_s = (double)n_transient * dt;
    }

    /* analysis of the block */
    force_stats(rn.f, L, W, in_nl, &res->nl);
    force_stats(rl.f, L, W, in_lin, &res->lin);
    if ((rc = wr_analysis_execute(a, rn.f, L, ms, err))) goto fail;
    levels(ms, nb, 1.0, res->nl.level_dB);
    res->welch_segments = wr_analysis_segments(a);
    if ((rc = wr_analysis_execute(a, rl.f, L, ms, err))) goto fail;
    levels(ms, nb, 1.0, res->lin.level_dB);
    if ((rc = wr_analysis_execute(a, rn.r, L, ms, err))) goto fail;
    levels(ms, nb, 1e-6, res->roughness_level_dB);
    double ms250 = 0.0;
    int n250 = 0;
    for (int b = 0; b < nb; b++)
        if (p->bands[b].nominal_Hz >= 250.0 * (1.0 - 1e-9)) {
            ms250 += ms[b];
            n250++;
        }
    res->rms_roughness_m = n250 ? sqrt(ms250) : (double)NAN;

    for (int b = 0; b < nb; b++) res->level_eq1_dB[b] = NAN;
    if (alpha_R && rough->nlines > 0) {
        eq1_ctx ec = {M_w, K_t, alpha_R, alpha_ctx};
        if ((rc = wr_lines_band_ms(rough->f_Hz, rough->amp_m, rough->nlines, eq1_F_over_R, &ec,
                                   p->bands, nb, ms, err)))
            goto fail;
        levels(ms, nb, 1.0, res->level_eq1_dB);
    }
    double sad = 0.0;
    for (int b = 0; b < nb; b++) {
        res->diff_dB[b] = res->nl.level_dB[b] - res->lin.level_dB[b];
        sad += fabs(res->diff_dB[b]);
    }
    res->nbands = nb;
    memcpy(res->bands, p->bands, sizeof(wr_band) * (size_t)nb);
    res->mean_abs_diff_dB = sad / nb;
    res->u0_m = u0;
    res->K_t_N_m = K_t;
    res->rms_over_u0 = res->rms_roughness_m / u0;
    res->max_force_over_load = res->nl.max_force_N / W;
    res->dt_s = dt;
    res->analysed_s = (double)L * dt;
    res->periodic = periodic;
    res->seed = rough->seed;
    if (!periodic) res->transient_periods = 0;

    if (obs)
        for (size_t i = 0; i < L; i++)
            if (obs(obs_ctx, &sbuf[i], &sbuf[L + i])) {
                rc = wr_error_set(err, WR_ESTOP, "random run: the observer stopped the run");
                goto fail;
            }
    rc = WR_OK;
    goto done;
nomem:
    rc = wr_error_set(err, WR_ENOMEM, "random run: out of memory");
fail:
done:
    wr_analysis_destroy(a1);
    wr_analysis_destroy(aA);
    wr_sim_destroy(snl);
    wr_sim_destroy(slin);
    free(buf);
    free(sbuf);
    return rc;
}
