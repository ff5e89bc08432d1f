/*
 * Harmonic roughness and wheel-flat runs of the N-wheel model (wrsim/model.h).
 *
 * Harmonic: r_j(t) = R sin(2 pi f (t - tau_j)) (excite = 0; tau_j = (x_j - x_1)/V) or R sin(2 pi
 * f t) at wheel `excite` only, tabulated at dt/2 over one period (exact at every RK4 stage,
 * as wr_harmonic_run). Step dt = T/N, N = max(min_steps_per_period, ceil(T/dt_max)). The system
 * starts from static equilibrium (wr_driver_reset) and runs period by period; every wheel has
 * its own steady-state detector (the criterion of src/study/harmonic.c, with its load W_j);
 * steady when every wheel is, over q = lcm of their multiples. Eq. (1): |F_j| of
 * F = -(A_W + A_C + A_R)^-1 R with R_j = R e^{-i omega tau_j} (or R at the excited wheel only).
 * One rigid fixed wheel on its SISO rational track under RK4 (wr_model_is_siso_) is handed
 * to the one-wheel fast path (wr_harmonic_run, the sweep's SIMD lanes, wr_flat_run): the
 * result is theirs bit for bit, the paper's numbers.
 *
 * Flat: the roughness wr_flat_roughness under wheel 1, none elsewhere; the step and length of
 * wr_flat_run; per wheel the peak (step ends), its time, the minimum, the time with f <= 0
 * (steps x dt, as wr_sim's statistics) and the separations. Moving: the force history is kept
 * and the sleeper passing fitted over the whole passage (the V/d content, impacts included).
 */
#include "model/model_internal.h"
#include "study/harmonic_internal.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int gcd(int a, int b) { return b ? gcd(b, a % b) : a; }

typedef struct hrun {
    wr_system *sys;
    wr_driver *drv;
    const wr_roughness_input *const *rough;
    int N;
    wr_hring rg;       /* stride N */
    wr_sim_sample *tmp;
} hrun;

static int hobs(void *ctx, double t, const double *x, const double *f)
{
    hrun *h = ctx;
    wr_sim_sample *s = &h->rg.s[(h->rg.pos % h->rg.len) * (size_t)h->N];
    (void)x;
    wr_model_samples(h->drv, h->rough, h->N, t, f, s);
    h->rg.pos++;
    return 0;
}

int wr_model_harmonic_run(const wr_model *m, const wr_harmonic_params *p, int linear,
                          int excite, wr_harmonic_result *res, double *f_eq1_N,
                          wr_model_sleeper_passing *sp, wr_model_observer obs, void *ctx,
                          wr_error *err)
{
    const int N = m->spec.n_wheels;
    wr_harmonic_params pj = *p;
    pj.sim.wheel_mass_kg = m->spec.wheel.mass_kg;
    pj.sim.load_N = m->spec.load_N[0];
    int rc = wr_harmonic_check_params(&pj, err);
    if (rc) return rc;
    if (excite < 0 || excite > N)
        return wr_error_set(err, WR_EINVAL, "excited wheel = %d: must be 1..%d (0: all, "
                                            "through the rail)", excite, N);
    if (excite == 0 && N > 1 && isnan(m->spec.speed_m_s))
        return wr_error_set(err, WR_EINVAL, "rail roughness reaches the %d wheels one after the "
                                            "other: it needs a speed (or excite one wheel)", N);
    if (wr_model_is_siso_(m)) { /* the paper's path: wr_harmonic_run's fused kernel */
        wr_model_sp_reset(m, sp);
        return wr_model_siso_harmonic_(m, p, linear, res, f_eq1_N, obs, ctx, err);
    }
    const double T = 1.0 / p->freq_Hz;
    int NS = (int)ceil(T / p->sim.dt_s - 1e-9);
    if (NS < p->min_steps_per_period) NS = p->min_steps_per_period;
    const double dt = T / NS;
    int ring_periods = 2 * p->max_multiple;
    if (ring_periods < 24) ring_periods = 24; /* lcm of multiples up to 4 is at most 12 */
    if (p->history_periods * 12 > ring_periods) ring_periods = p->history_periods * 12;
    /* moving: skipped and analysed periods (no steady state: the track varies at V/d) */
    const int moving = m->spec.moving;
    long mv_skip = 0, mv_Q = 0;
    if (moving) {
        double V = m->spec.speed_m_s, d = m->sp_period_m;
        double t_an = m->spec.moving_t_analyse_s > 0 ? m->spec.moving_t_analyse_s
                                                     : fmax(0.25, 4.0 * d / V);
        mv_skip = (long)ceil(m->spec.moving_t_skip_s / T - 1e-9);
        mv_Q = (long)ceil(t_an / T - 1e-9);
        if (mv_Q < 1) mv_Q = 1;
        if ((double)(mv_skip + mv_Q) * NS > 1e8)
            return wr_error_set(err, WR_EINVAL, "moving harmonic run: %.3g s skipped and %.3g s "
                                "analysed at %d steps per %g s period: more than 1e8 steps",
                                m->spec.moving_t_skip_s, t_an, NS, T);
        if (mv_Q > ring_periods) ring_periods = (int)mv_Q;
    }
    wr_model_sp_reset(m, sp);
    double *rtab = malloc(sizeof(double) * (size_t)(2 * NS) * (size_t)N);
    wr_roughness_input in[WR_MODEL_MAX_WHEELS];
    const wr_roughness_input *rin[WR_MODEL_MAX_WHEELS];
    hrun h = {NULL, NULL, rin, N, {NULL, (size_t)ring_periods * (size_t)NS, 0, (size_t)N, 0, NULL, 0}, NULL};
    h.rg.s = calloc(h.rg.len * (size_t)N, sizeof(wr_sim_sample));
    wr_driver *drv = NULL;
    if (!rtab || !h.rg.s) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory for %d steps per period", NS);
        goto done;
    }
    for (int j = 0; j < N; j++) {
        double *tab = rtab + (size_t)j * 2 * NS;
        double tau = wr_model_delay_s(m, j);
        int on = excite == 0 || excite == j + 1;
        for (int k = 0; k < 2 * NS; k++)
            tab[k] = !on ? 0.0
                     : tau == 0.0 ? p->amplitude_m * sin(M_PI * k / NS)
                                  : p->amplitude_m * sin(M_PI * k / NS - 2.0 * M_PI * p->freq_Hz * tau);
        memset(&in[j], 0, sizeof in[j]);
        in[j].samples_m = tab;
        in[j].n_samples = (size_t)(2 * NS);
        in[j].sample_dt_s = 0.5 * dt;
        in[j].periodic = 1;
        rin[j] = &in[j];
    }
    if ((rc = wr_model_system_create(m, linear, rin, &h.sys, err))) goto done;
    wr_driver_params dp;
    wr_model_driver_params(m, dt, &dp);
    if ((rc = wr_driver_create(h.sys, &dp, &drv, err))) goto done;
    h.drv = drv;
    wr_hsteady hs[WR_MODEL_MAX_WHEELS];
    wr_harmonic_params pw[WR_MODEL_MAX_WHEELS];
    for (int j = 0; j < N; j++) {
        wr_hsteady_init(&hs[j]);
        pw[j] = pj;
        pw[j].sim.load_N = m->spec.load_N[j];
    }
    long max_periods = moving ? mv_skip + mv_Q : (long)ceil(p->t_max_s / T);
    int all = 0;
    for (long period = 1; period <= max_periods && !all; period++) {
        if ((rc = wr_driver_run(drv, (size_t)NS, hobs, &h))) {
            rc = wr_error_set(err, rc, "harmonic run: the integration stopped at t = %g s (status "
                              "%d): non-finite state?", wr_driver_time(drv), rc);
            goto done;
        }
        if (moving) continue;
        all = 1;
        for (int j = 0; j < N; j++) {
            h.rg.off = (size_t)j;
            if (!hs[j].q_found) wr_hsteady_period(&hs[j], &h.rg, (size_t)NS, &pw[j]);
            all &= hs[j].q_found > 0;
        }
    }
    int q = 1;
    if (moving) {
        all = 1;
        q = (int)mv_Q;
        for (int j = 0; j < N; j++) hs[j].q_found = q;
    }
    for (int j = 0; j < N && !moving; j++) {
        h.rg.off = (size_t)j;
        int qj = wr_hsteady_refine(&h.rg, hs[j].q_found, (size_t)NS, &pw[j]);
        if (qj > 0) q = q / gcd(q, qj) * qj;
        hs[j].q_found = qj;
    }
    for (int j = 0; j < N; j++) {
        wr_harmonic_result *r = &res[j];
        memset(r, 0, sizeof *r);
        r->freq_Hz = p->freq_Hz;
        r->amplitude_m = excite == 0 || excite == j + 1 ? p->amplitude_m : 0.0;
        r->dt_s = dt;
        r->steps_per_period = NS;
        r->converged = all;
        r->period_multiple = all ? (N == 1 ? hs[0].q_found : q) : 1;
        r->t_steady_s = wr_driver_time(drv);
        r->residual = moving ? (double)NAN : hs[j].resid;
        h.rg.off = (size_t)j;
        wr_harmonic_analyse(&h.rg, (size_t)r->period_multiple * (size_t)NS, r->period_multiple,
                            m->spec.load_N[j], p->amplitude_m, r);
        if (r->amplitude_m == 0.0) r->deflection_over_roughness = NAN;
        if (moving) {
            r->t_steady_s = (double)mv_skip * T;
            size_t nb = (size_t)mv_Q * (size_t)NS, k0 = h.rg.pos - nb;
            double *fw = malloc(sizeof(double) * nb);
            if (!fw) {
                rc = wr_error_set(err, WR_ENOMEM, "out of memory for the sleeper passing");
                goto done;
            }
            for (size_t i = 0; i < nb; i++)
                fw[i] = h.rg.s[((k0 + i) % h.rg.len) * (size_t)N + (size_t)j].force_N;
            rc = wr_model_sp_update(m, fw, nb, 1, dt, 0.0, sp ? &sp[j] : NULL, err);
            free(fw);
            if (rc) goto done;
        }
    }
    if (f_eq1_N) {
        wr_complex R[WR_MODEL_MAX_WHEELS], F[WR_MODEL_MAX_WHEELS];
        double w = 2.0 * M_PI * p->freq_Hz;
        for (int j = 0; j < N; j++) {
            int on = excite == 0 || excite == j + 1;
            double tau = wr_model_delay_s(m, j);
            R[j] = on ? p->amplitude_m * cexp(CMPLX(0.0, -w * tau)) : 0.0;
        }
        if ((rc = wr_model_eq1(m, p->freq_Hz, R, F, err))) goto done;
        for (int j = 0; j < N; j++) f_eq1_N[j] = cabs(F[j]);
    }
    if (obs && p->history_periods > 0) {
        size_t nh = (size_t)(moving ? 1 : p->history_periods) * (size_t)res[0].period_multiple *
                    (size_t)NS;
        if (nh > h.rg.pos) nh = h.rg.pos;
        for (size_t i = 0; i < nh; i++) {
            size_t k = h.rg.pos - nh + i;
            if (obs(ctx, N, &h.rg.s[(k % h.rg.len) * (size_t)N])) {
                rc = WR_ESTOP;
                break;
            }
        }
    }
done:
    wr_driver_destroy(drv);
    wr_system_destroy(h.sys);
    free(rtab);
    free(h.rg.s);
    return rc;
}

/* Row i: R_i = amplitude_m(f_i), the non-linear then the linear wr_model_harmonic_run at f_i
 * (header). */
int wr_model_harmonic_sweep(const wr_model *m, const wr_harmonic_params *base, int excite,
                            const double *f_Hz, int nf, wr_amplitude_fn amplitude_m,
                            void *amp_ctx, wr_sweep_row *rows, wr_model_sleeper_passing *sp,
                            wr_error *err)
{
    if (!amplitude_m) return wr_error_set(err, WR_EINVAL, "sweep: the amplitude function is NULL");
    const int N = m->spec.n_wheels;
    if (excite < 0 || excite > N)
        return wr_error_set(err, WR_EINVAL, "excited wheel = %d: must be 1..%d (0: all, "
                                            "through the rail)", excite, N);
    if (wr_model_is_siso_(m)) { /* one wheel: the rows side by side in SIMD lanes */
        for (int i = 0; sp && i < nf; i++) wr_model_sp_reset(m, &sp[i]);
        return wr_harmonic_sweep_model(m, base, f_Hz, nf, amplitude_m, amp_ctx, rows, err);
    }
    wr_harmonic_result nl[WR_MODEL_MAX_WHEELS], lin[WR_MODEL_MAX_WHEELS];
    double feq[WR_MODEL_MAX_WHEELS];
    for (int i = 0; i < nf; i++) {
        wr_harmonic_params hp = *base;
        hp.freq_Hz = f_Hz[i];
        hp.amplitude_m = amplitude_m(amp_ctx, f_Hz[i]);
        hp.history_periods = 0;
        if (!(hp.amplitude_m >= 0 && isfinite(hp.amplitude_m)))
            return wr_error_set(err, WR_EINVAL, "sweep: roughness amplitude %g m at %g Hz: must "
                                "be finite and >= 0", hp.amplitude_m, f_Hz[i]);
        int rc = wr_model_harmonic_run(m, &hp, 0, excite, nl, feq, sp ? sp + (size_t)i * N : NULL,
                                       NULL, NULL, err);
        if (!rc) rc = wr_model_harmonic_run(m, &hp, 1, excite, lin, NULL, NULL, NULL, NULL, err);
        if (rc) return rc;
        for (int j = 0; j < N; j++) {
            wr_sweep_row *r = &rows[(size_t)i * N + j];
            r->f_Hz = f_Hz[i];
            r->amplitude_m = hp.amplitude_m;
            r->nl = nl[j];
            r->lin = lin[j];
            r->max_force_eq1_N = feq[j];
            r->deflection_ratio_eq1 = wr_model_eq1_deflection_ratio(m, j, feq[j], hp.amplitude_m);
            r->status = WR_OK;
        }
    }
    return WR_OK;
}

/* ---- wheel flat ---------------------------------------------------------------------------- */

typedef struct frun {
    wr_system *sys;
    wr_driver *drv;
    const wr_roughness_input *const *rough;
    int N;
    double dt;
    wr_flat_result *res;
    int in[WR_MODEL_MAX_WHEELS];
    size_t out[WR_MODEL_MAX_WHEELS]; /* steps with f <= 0 */
    wr_sim_sample s[WR_MODEL_MAX_WHEELS];
    double *fh;      /* moving: force history [step * N + j] */
    size_t nfh;
    wr_model_observer obs;
    void *ctx;
} frun;

static int fobs(void *ctx, double t, const double *x, const double *f)
{
    frun *r = ctx;
    for (int j = 0; j < r->N; j++) {
        wr_flat_result *q = &r->res[j];
        q->steps++;
        if (f[j] > q->max_force_N) {
            q->max_force_N = f[j];
            q->t_max_force_s = t;
        }
        if (f[j] < q->min_force_N) q->min_force_N = f[j];
        int c = f[j] > 0.0;
        if (!c) {
            r->out[j]++;
            if (r->in[j]) q->separations++;
        }
        r->in[j] = c;
        if (r->fh) r->fh[r->nfh * (size_t)r->N + (size_t)j] = f[j];
    }
    if (r->fh) r->nfh++;
    if (!r->obs) return 0;
    (void)x;
    wr_model_samples(r->drv, r->rough, r->N, t, f, r->s);
    return r->obs(r->ctx, r->N, r->s);
}

int wr_model_flat_run(const wr_model *m, double dt_max_s, const wr_flat *flat, double tail_s,
                      int linear, wr_flat_result *res, wr_model_sleeper_passing *sp,
                      wr_model_observer obs, void *ctx, wr_error *err)
{
    const int N = m->spec.n_wheels;
    int rc = wr_flat_check(flat, err);
    if (rc) return rc;
    if ((rc = wr_check_positive(err, "time step", dt_max_s, "s"))) return rc;
    if ((rc = wr_check_nonnegative(err, "time after the flat", tail_s, "s"))) return rc;
    if (wr_model_is_siso_(m)) { /* the paper's path: wr_flat_run */
        wr_model_sp_reset(m, sp);
        return wr_model_siso_flat_(m, dt_max_s, flat, tail_s, linear, res, obs, ctx, err);
    }
    double t_end = flat->t_centre_s + tail_s;
    if (flat->t_centre_s - 0.5 * flat->length_m / flat->speed_m_s < 0.0)
        return wr_error_set(err, WR_EINVAL, "flat centre time = %g s: the flat must not already "
                            "be under the wheel at t = 0", flat->t_centre_s);
    double dt = wr_flat_step_s(flat, dt_max_s);
    if (t_end / dt > WR_FLAT_MAX_STEPS)
        return wr_error_set(err, WR_EINVAL, "time after the flat = %g s: %.3g RK4 steps of %g s, "
                            "more than 1e8", tail_s, t_end / dt, dt);
    size_t n = (size_t)ceil(t_end / dt);
    wr_roughness_input fin = {0};
    fin.fn = wr_flat_roughness;
    fin.ctx = flat;
    const wr_roughness_input *rin[WR_MODEL_MAX_WHEELS];
    for (int j = 0; j < N; j++) rin[j] = j == 0 ? &fin : &m->zero;
    frun fr;
    memset(&fr, 0, sizeof fr);
    fr.rough = rin;
    fr.N = N;
    fr.dt = dt;
    fr.res = res;
    fr.obs = obs;
    fr.ctx = ctx;
    wr_driver *drv = NULL;
    wr_model_sp_reset(m, sp);
    if (m->spec.moving && sp && !(fr.fh = malloc(sizeof(double) * n * (size_t)N)))
        return wr_error_set(err, WR_ENOMEM, "flat run: out of memory for the %zu-step force "
                            "history of the sleeper passing", n);
    if ((rc = wr_model_system_create(m, linear, rin, &fr.sys, err))) goto done;
    wr_driver_params dp;
    wr_model_driver_params(m, dt, &dp);
    if ((rc = wr_driver_create(fr.sys, &dp, &drv, err))) goto done;
    fr.drv = drv;
    for (int j = 0; j < N; j++) {
        memset(&res[j], 0, sizeof res[j]);
        res[j].max_force_N = -INFINITY;
        res[j].min_force_N = INFINITY;
        fr.in[j] = 1;
    }
    rc = wr_driver_run(drv, n, fobs, &fr);
    if (rc == WR_ESTOP) rc = wr_error_set(err, rc, "stopped by the observer");
    else if (rc) rc = wr_error_set(err, rc, "flat run: the integration stopped at t = %g s",
                                   wr_driver_time(drv));
    for (int j = 0; j < N; j++) {
        res[j].speed_m_s = flat->speed_m_s;
        res[j].depth_m = j == 0 ? wr_flat_effective_depth_m(flat) : 0.0;
        res[j].critical_speed_m_s = wr_flat_critical_speed_m_s(
            flat->wheel_radius_m, m->spec.load_N[j], m->spec.wheel.mass_kg);
        res[j].max_force_over_load = res[j].max_force_N / m->spec.load_N[j];
        res[j].dt_s = dt;
        res[j].loss_of_contact_s = (double)fr.out[j] * dt;
        if (!rc && fr.fh)
            rc = wr_model_sp_update(m, fr.fh + j, fr.nfh, (size_t)N, dt, 0.0, &sp[j], err);
    }
done:
    free(fr.fh);
    wr_driver_destroy(drv);
    wr_system_destroy(fr.sys);
    return rc;
}
