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
#include "wrsim/sim_batch.h"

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
    wr_band_set_tm852(&p->bands);
}

int wr_random_params_check(const wr_random_params *p, wr_error *err)
{
    int rc;
    if ((rc = wr_sim_params_check(&p->sim, err))) return rc;
    if (!(p->analysis_periods >= 1.0) || p->analysis_periods != floor(p->analysis_periods) ||
        p->analysis_periods > WR_RANDOM_MAX_ANALYSIS_PERIODS)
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
    if (p->bands.n < 1 || p->bands.n > WR_MAX_BANDS)
        return wr_error_set(err, WR_EINVAL, "bands.n = %d: must be 1..%d", p->bands.n,
                            WR_MAX_BANDS);
    return WR_OK;
}

/* max(1, ceil(T_a / T - 1e-9)) (header). */
double wr_random_analysis_periods(double duration_s, double period_s)
{
    return fmax(1.0, ceil(duration_s / period_s - 1e-9));
}

/* max_b |diff_b| and its band (header). */
double wr_random_result_max_abs_diff(const wr_random_result *q, double *f_nominal_Hz)
{
    double worst = 0.0, fw = NAN;
    for (int b = 0; b < q->bands.n; b++)
        if (fabs(q->diff_dB[b]) > worst) {
            worst = fabs(q->diff_dB[b]);
            fw = q->bands.band[b].nominal_Hz;
        }
    if (f_nominal_Hz) *f_nominal_Hz = fw;
    return worst;
}

/* Finite levels; periodic: |mean f - W| <= 0.01 W (header). */
int wr_random_result_check(const wr_random_result *q, double load_N, wr_error *err)
{
    int bad = !isfinite(q->mean_abs_diff_dB) || !isfinite(q->max_force_over_load);
    for (int b = 0; b < q->bands.n; b++)
        bad |= !isfinite(q->nl.level_dB[b]) || !isfinite(q->lin.level_dB[b]);
    if (!bad && (!q->periodic || fabs(q->nl.mean_force_N - load_N) <= 0.01 * load_N)) return WR_OK;
    if (bad && !q->periodic)
        return wr_error_set(err, WR_ENUMERIC,
                            "a band level is not finite: a 1/3-octave band holds no line of the "
                            "Welch spectrum (its resolution is 1/welch_segment_s: lengthen it)");
    return wr_error_set(err, WR_ENUMERIC,
                        "no steady response to report (mean force %.4g N, loss of contact "
                        "%.1f %% of the time%s): the roughness is too large for this load "
                        "(rms %.3g um = %.3g u0)",
                        q->nl.mean_force_N, 100 * q->nl.loss_of_contact_fraction,
                        bad ? ", band levels not finite: the wheel never returns to the rail" : "",
                        1e6 * q->rms_roughness_m, q->rms_over_u0);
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

/* rms roughness in the bands of nominal centre >= 250 Hz (TM 852 section 4: the roughness
 * that matters for the contact), m, from the band mean squares ms (m^2); NAN if none. */
static double rms_roughness_250(const wr_random_params *p, const double *ms, int nb)
{
    double ms250 = 0.0;
    int n250 = 0;
    for (int b = 0; b < nb; b++)
        if (p->bands.band[b].nominal_Hz >= 250.0 * (1.0 - 1e-9)) {
            ms250 += ms[b];
            n250++;
        }
    return n250 ? sqrt(ms250) : (double)NAN;
}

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

/* ---- one run as a sequence of legs --------------------------------------------------------- */

/* A run is a sequence of legs, each a number of steps of both models in lockstep: periodic
 * input, transient periods until the criterion holds, then the extra analysed periods;
 * non-periodic input, the fixed transient then the analysed record. The legs of several runs
 * (realisations) are advanced together by one batched kernel (wrsim/sim_batch.h), two lanes
 * per run, which leaves every lane exactly as wr_sim_run() would (bit for bit), so a run's
 * result does not depend on the runs beside it. */
typedef enum leg_kind { LEG_PERIOD, LEG_EXTRA, LEG_NP_TRANSIENT, LEG_NP_RECORD, LEG_DONE } leg_kind;

typedef struct rrun {
    const wr_random_params *p;
    const wr_rough_series *rough;
    wr_random_result *res;
    int status;
    wr_error err;
    int periodic, nb;
    double W, M_w, u0, K_t, dt;
    size_t L, nfft, NT, n_transient;
    wr_contact lin;
    wr_roughness_input in;
    wr_sim *snl, *slin;
    wr_analysis *a1, *aA, *a;
    double *buf;
    wr_sim_sample *sbuf;
    recorder rn, rl;
    leg_kind leg;
    size_t extra_k;                  /* next extra analysed period */
    int pcount, conv_n, conv_l;
    int in_nl, in_lin;               /* contact state entering the analysed block */
    double Ln0[WR_MAX_BANDS], Ll0[WR_MAX_BANDS];
} rrun;

static void rrun_free(rrun *R)
{
    wr_analysis_destroy(R->a1);
    wr_analysis_destroy(R->aA);
    wr_sim_destroy(R->snl);
    wr_sim_destroy(R->slin);
    free(R->buf);
    free(R->sbuf);
    R->a1 = R->aA = NULL;
    R->snl = R->slin = NULL;
    R->buf = NULL;
    R->sbuf = NULL;
}

/* Checks, step, models, buffers and plans; both models at static equilibrium. */
static int rrun_setup(rrun *R, const wr_random_params *p, const wr_contact *law_nl,
                      const wr_track_ops *track, const wr_rough_series *rough, int samples,
                      wr_random_result *res, wr_error *err)
{
    int rc;
    memset(R, 0, sizeof *R);
    R->p = p;
    R->rough = rough;
    R->res = res;
    R->leg = LEG_DONE;
    memset(res, 0, sizeof *res);
    if ((rc = wr_random_params_check(p, err))) return rc;
    if (!law_nl || !track || !rough || !rough->r_m || rough->n < 2)
        return wr_error_set(err, WR_EINVAL, "random run: missing law, track or roughness "
                                            "(a series needs >= 2 samples)");
    if ((rc = wr_check_positive(err, "roughness sample interval", rough->dt_s, "s"))) return rc;
    R->W = p->sim.load_N;
    R->M_w = p->sim.wheel_mass_kg;
    R->nb = p->bands.n;
    if ((rc = wr_contact_static(law_nl, R->W, &R->u0, &R->K_t, err))) return rc;
    if ((rc = wr_contact_linearise(law_nl, R->W, &R->lin, err))) return rc;

    double dt = 0.0;
    size_t NT = 0;
    if ((rc = choose_step(p->sim.dt_s, rough, &dt, &NT, err))) return rc;
    {
        /* the force is sampled every dt: its Nyquist frequency must clear the top band */
        double fu = p->bands.band[p->bands.n - 1].upper_Hz;
        if (!(0.5 / dt > fu))
            return wr_error_set(err, WR_EINVAL,
                                "time step dt = %g s samples the force at %g Hz: too slow for the "
                                "top band %g Hz (upper edge %g Hz needs dt < %g s)",
                                dt, 1.0 / dt, p->bands.band[p->bands.n - 1].nominal_Hz, fu,
                                0.5 / fu);
    }
    R->dt = dt;
    R->NT = NT;
    R->periodic = rough->periodic != 0;
    size_t L, nfft, n_transient = 0;
    if (R->periodic) {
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
    R->L = L;
    R->nfft = nfft;
    R->n_transient = n_transient;

    wr_rough_series_input(rough, &R->in);
    R->in.t0_s = 0.0; /* simulation time 0 = the first sample */
    wr_sim_params sp = p->sim;
    sp.dt_s = dt;
    if ((rc = wr_sim_create(&sp, law_nl, track, &R->in, &R->snl, err)) ||
        (rc = wr_sim_create(&sp, &R->lin, track, &R->in, &R->slin, err)))
        goto fail;
    R->buf = malloc(4 * L * sizeof *R->buf);
    if (!R->buf) goto nomem;
    recorder rn = {R->buf, R->buf + L, NULL, 0, L}, rl = {R->buf + 2 * L, R->buf + 3 * L, NULL, 0, L};
    R->rn = rn;
    R->rl = rl;
    if (samples) {
        R->sbuf = malloc(2 * L * sizeof *R->sbuf);
        if (!R->sbuf) goto nomem;
        R->rn.s = R->sbuf;
        R->rl.s = R->sbuf + L;
    }
    wr_analysis_params ap;
    wr_analysis_params_default(&ap, nfft, 1.0 / dt);
    ap.window = R->periodic ? WR_WINDOW_RECT : WR_WINDOW_HANN;
    ap.bands = p->bands; /* R->nb = p->bands.n */
    if ((rc = wr_analysis_create(&ap, &R->a1, err))) goto fail;
    R->a = R->a1;
    if (R->periodic && L != nfft) {
        ap.nfft = L;
        if ((rc = wr_analysis_create(&ap, &R->aA, err))) goto fail;
        R->a = R->aA;
    }
    if ((rc = wr_sim_reset(R->snl, err)) || (rc = wr_sim_reset(R->slin, err))) goto fail;
    R->in_nl = R->in_lin = 1;
    R->leg = R->periodic ? LEG_PERIOD : LEG_NP_TRANSIENT;
    return WR_OK;
nomem:
    rc = wr_error_set(err, WR_ENOMEM, "random run: out of memory");
fail:
    rrun_free(R);
    return rc;
}

static void contact_states(rrun *R)
{
    wr_sim_sample cur;
    wr_sim_current(R->snl, &cur);
    R->in_nl = cur.force_N > 0.0;
    wr_sim_current(R->slin, &cur);
    R->in_lin = cur.force_N > 0.0;
}

/* The next leg: steps of both models, recorded (from R->rn.pos, R->rl.pos) or not. */
static size_t rrun_leg(rrun *R, int *recorded)
{
    *recorded = 1;
    switch (R->leg) {
    case LEG_PERIOD:
        contact_states(R);
        R->rn.pos = R->rl.pos = 0;
        return R->NT;
    case LEG_EXTRA:
        R->rn.pos = R->rl.pos = R->extra_k * R->NT;
        return R->NT;
    case LEG_NP_TRANSIENT:
        *recorded = 0;
        return R->n_transient;
    case LEG_NP_RECORD:
        contact_states(R);
        R->rn.pos = R->rl.pos = 0;
        return R->L;
    default:
        *recorded = 0;
        return 0;
    }
}

/* After a leg: the transient criterion (periodic), the next leg. */
static int rrun_after(rrun *R, wr_error *err)
{
    const wr_random_params *p = R->p;
    const int nb = R->nb;
    int rc;
    switch (R->leg) {
    case LEG_PERIOD: {
        double ms[WR_MAX_BANDS], Ln[WR_MAX_BANDS], Ll[WR_MAX_BANDS];
        R->pcount++;
        wr_random_model_result mn, ml;
        force_stats(R->rn.f, R->NT, R->W, R->in_nl, &mn);
        force_stats(R->rl.f, R->NT, R->W, R->in_lin, &ml);
        if ((rc = wr_analysis_execute(R->a1, R->rn.f, R->NT, ms, err))) return rc;
        levels(ms, nb, 1.0, Ln);
        if ((rc = wr_analysis_execute(R->a1, R->rl.f, R->NT, ms, err))) return rc;
        levels(ms, nb, 1.0, Ll);
        if (R->pcount >= 2) {
            R->conv_n = levels_agree(Ln, R->Ln0, nb, p->transient_tol_dB) && mean_ok(&mn, R->W);
            R->conv_l = levels_agree(Ll, R->Ll0, nb, p->transient_tol_dB) && mean_ok(&ml, R->W);
            if ((R->conv_n && R->conv_l) || R->pcount - 1 >= p->max_transient_periods) {
                wr_random_result *res = R->res;
                res->transient_periods = R->pcount - 1;
                res->nl.transient_converged = R->conv_n;
                res->lin.transient_converged = R->conv_l;
                res->nl.transient_s = res->lin.transient_s =
                    (double)(R->pcount - 1) * (double)R->NT * R->dt;
                R->extra_k = 1;
                R->leg = R->extra_k < (size_t)p->analysis_periods ? LEG_EXTRA : LEG_DONE;
                return WR_OK;
            }
        }
        memcpy(R->Ln0, Ln, sizeof(double) * (size_t)nb);
        memcpy(R->Ll0, Ll, sizeof(double) * (size_t)nb);
        return WR_OK;
    }
    case LEG_EXTRA:
        if (++R->extra_k >= (size_t)p->analysis_periods) R->leg = LEG_DONE;
        return WR_OK;
    case LEG_NP_TRANSIENT:
        R->leg = LEG_NP_RECORD;
        return WR_OK;
    case LEG_NP_RECORD:
        R->res->nl.transient_converged = R->res->lin.transient_converged = 1;
        R->res->nl.transient_s = R->res->lin.transient_s = (double)R->n_transient * R->dt;
        R->leg = LEG_DONE;
        return WR_OK;
    default:
        return WR_OK;
    }
}

/* Every leg of runs R[0..m-1] (set up, status WR_OK): both models of each run are two lanes
 * of one batch. A run that fails gets its status and stops; the others go on. */
static void rrun_drive(rrun *R, int m)
{
    wr_sim **sims = calloc(2 * (size_t)m, sizeof *sims);
    size_t *ns = malloc(2 * (size_t)m * sizeof *ns);
    wr_sim_observer *obs = malloc(2 * (size_t)m * sizeof *obs);
    void **ctx = malloc(2 * (size_t)m * sizeof *ctx);
    int *st = malloc(2 * (size_t)m * sizeof *st);
    wr_sim_batch *b = NULL;
    int rc = WR_ENOMEM;
    if (!sims || !ns || !obs || !ctx || !st) goto fail;
    for (int r = 0; r < m; r++) {
        sims[2 * r] = R[r].snl;
        sims[2 * r + 1] = R[r].slin;
        ctx[2 * r] = &R[r].rn;
        ctx[2 * r + 1] = &R[r].rl;
    }
    wr_error e = {0};
    if ((rc = wr_sim_batch_create(sims, 2 * m, &b, &e))) goto fail;
    for (;;) {
        int any = 0;
        for (int r = 0; r < m; r++) {
            int rec = 0;
            size_t n = 0;
            /* a leg of no steps (no transient) is passed at once */
            while (!R[r].status && R[r].leg != LEG_DONE && !(n = rrun_leg(&R[r], &rec)))
                R[r].status = rrun_after(&R[r], &R[r].err);
            ns[2 * r] = ns[2 * r + 1] = n;
            obs[2 * r] = obs[2 * r + 1] = rec ? record : NULL;
            if (n) any = 1;
        }
        if (!any) break;
        for (int r = 0; r < m; r++) {
            /* records without an observer call per step, unless full samples are wanted */
            recorder *q[2] = {&R[r].rn, &R[r].rl};
            for (int k = 0; k < 2; k++) {
                int fast = obs[2 * r + k] && !q[k]->s;
                if (fast) obs[2 * r + k] = NULL;
                wr_sim_batch_record(b, 2 * r + k, fast ? q[k]->f + q[k]->pos : NULL,
                                    fast ? q[k]->r + q[k]->pos : NULL, q[k]->cap - q[k]->pos,
                                    NULL);
            }
        }
        wr_sim_batch_run(b, ns, obs, ctx, st);
        for (int r = 0; r < m; r++) {
            if (!ns[2 * r]) continue;
            if (st[2 * r] == WR_ENUMERIC || st[2 * r + 1] == WR_ENUMERIC) {
                R[r].status = wr_sim_error(st[2 * r] == WR_ENUMERIC ? R[r].snl : R[r].slin,
                                           &R[r].err);
                continue;
            }
            if (st[2 * r] || st[2 * r + 1]) {
                R[r].status = wr_error_set(&R[r].err, WR_ENUMERIC,
                                           "random run: the simulation stopped (status %d)",
                                           st[2 * r] ? st[2 * r] : st[2 * r + 1]);
                continue;
            }
            R[r].status = rrun_after(&R[r], &R[r].err);
        }
    }
    rc = WR_OK;
fail:
    if (rc)
        for (int r = 0; r < m; r++)
            if (!R[r].status)
                R[r].status = wr_error_set(&R[r].err, rc, "random run: out of memory for the "
                                                          "batched kernel (%d runs)", m);
    wr_sim_batch_destroy(b);
    free(sims);
    free(ns);
    free(obs);
    free(ctx);
    free(st);
}

/* The analysis of the recorded block and the result. */
static int rrun_finish(rrun *R, wr_receptance_fn alpha_R, const void *alpha_ctx,
                       wr_random_observer obs, void *obs_ctx, wr_error *err)
{
    const wr_random_params *p = R->p;
    const wr_rough_series *rough = R->rough;
    wr_random_result *res = R->res;
    const int nb = R->nb;
    const size_t L = R->L;
    const double W = R->W;
    int rc;
    double ms[WR_MAX_BANDS];
    force_stats(R->rn.f, L, W, R->in_nl, &res->nl);
    force_stats(R->rl.f, L, W, R->in_lin, &res->lin);
    if ((rc = wr_analysis_execute(R->a, R->rn.f, L, ms, err))) return rc;
    levels(ms, nb, 1.0, res->nl.level_dB);
    res->welch_segments = wr_analysis_segments(R->a);
    if ((rc = wr_analysis_execute(R->a, R->rl.f, L, ms, err))) return rc;
    levels(ms, nb, 1.0, res->lin.level_dB);
    if ((rc = wr_analysis_execute(R->a, R->rn.r, L, ms, err))) return rc;
    levels(ms, nb, 1e-6, res->roughness_level_dB);
    res->rms_roughness_m = rms_roughness_250(p, ms, nb);

    for (int b = 0; b < nb; b++) res->level_eq1_dB[b] = NAN;
    if (alpha_R && rough->nlines > 0) {
        eq1_ctx ec = {R->M_w, R->K_t, alpha_R, alpha_ctx};
        if ((rc = wr_lines_band_ms(rough->f_Hz, rough->amp_m, rough->nlines, eq1_F_over_R, &ec,
                                   p->bands.band, nb, ms, err)))
            return rc;
        levels(ms, nb, 1.0, res->level_eq1_dB);
    }
    double sad = 0.0;
    for (int b = 0; b < nb; b++) {
        res->diff_dB[b] = res->nl.level_dB[b] - res->lin.level_dB[b];
        sad += fabs(res->diff_dB[b]);
    }
    res->bands = p->bands;
    res->mean_abs_diff_dB = sad / nb;
    res->u0_m = R->u0;
    res->K_t_N_m = R->K_t;
    res->rms_over_u0 = res->rms_roughness_m / R->u0;
    res->max_force_over_load = res->nl.max_force_N / W;
    res->dt_s = R->dt;
    res->analysed_s = (double)L * R->dt;
    res->periodic = R->periodic;
    res->seed = rough->seed;
    if (!R->periodic) res->transient_periods = 0;

    if (obs)
        for (size_t i = 0; i < L; i++)
            if (obs(obs_ctx, &R->sbuf[i], &R->sbuf[L + i]))
                return wr_error_set(err, WR_ESTOP, "random run: the observer stopped the run");
    return WR_OK;
}

int wr_random_run(const wr_random_params *p, const wr_contact *law_nl,
                  const wr_track_ops *track, const wr_rough_series *rough,
                  wr_receptance_fn alpha_R, const void *alpha_ctx, wr_random_observer obs,
                  void *obs_ctx, wr_random_result *res, wr_error *err)
{
    rrun R;
    int rc = rrun_setup(&R, p, law_nl, track, rough, obs != NULL, res, err);
    if (rc) return rc;
    rrun_drive(&R, 1);
    rc = R.status;
    if (rc) {
        if (err) *err = R.err;
    } else {
        rc = rrun_finish(&R, alpha_R, alpha_ctx, obs, obs_ctx, err);
    }
    rrun_free(&R);
    return rc;
}

/* ---- several runs side by side ------------------------------------------------------------ */

int wr_random_run_many(const wr_random_params *const *p, const wr_contact *law_nl,
                       const wr_track_ops *track, const wr_rough_series *const *rough, int m,
                       wr_receptance_fn alpha_R, const void *alpha_ctx, wr_random_result *res,
                       int *status, wr_error *err)
{
    if (m < 1) return wr_error_set(err, WR_EINVAL, "random runs: %d runs, need >= 1", m);
    rrun *R = malloc((size_t)m * sizeof *R);
    if (!R) return wr_error_set(err, WR_ENOMEM, "out of memory for %d random runs", m);
    int nset = 0, first_bad = -1;
    for (int r = 0; r < m; r++) {
        wr_error e = {0};
        status[r] = rrun_setup(&R[nset], p[r], law_nl, track, rough[r], 0, &res[r], &e);
        if (status[r]) {
            if (first_bad < 0) {
                first_bad = r;
                if (err) *err = e;
            }
            continue;
        }
        nset++;
    }
    if (nset) rrun_drive(R, nset);
    for (int r = 0, k = 0; r < m; r++) {
        if (status[r]) continue;
        rrun *Q = &R[k++];
        wr_error e = Q->err;
        status[r] = Q->status ? Q->status : rrun_finish(Q, alpha_R, alpha_ctx, NULL, NULL, &e);
        if (status[r] && (first_bad < 0 || r < first_bad)) {
            first_bad = r;
            if (err) *err = e;
        }
        rrun_free(Q);
    }
    free(R);
    return first_bad < 0 ? WR_OK : status[first_bad];
}

/* ---- shared with the N-wheel random run (study/random_internal.h) ---------------------------- */

#include "study/random_internal.h"

void wr_random_force_stats(const double *f, size_t n, double W, int initially_in_contact,
                           wr_random_model_result *m)
{
    force_stats(f, n, W, initially_in_contact, m);
}

void wr_random_levels(const double *ms, int nb, double ref, double *L) { levels(ms, nb, ref, L); }

double wr_random_rms_roughness_250(const wr_random_params *p, const double *ms, int nb)
{
    return rms_roughness_250(p, ms, nb);
}

int wr_random_levels_agree(const double *a, const double *b, int nb, double tol)
{
    return levels_agree(a, b, nb, tol);
}

int wr_random_mean_ok(const wr_random_model_result *m, double W) { return mean_ok(m, W); }

int wr_random_choose_step(double dt_max, const wr_rough_series *s, double *dt,
                          size_t *steps_per_T, wr_error *err)
{
    return choose_step(dt_max, s, dt, steps_per_T, err);
}
