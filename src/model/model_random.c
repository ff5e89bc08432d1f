/*
 * Random roughness on the N-wheel model (wrsim/model.h): the non-linear contacts and their
 * tangent linearisations driven by the same roughness, per wheel, as wr_random_run does for
 * one wheel (src/study/random.c states the method; its helpers are shared).
 *
 * Roughness at wheel j: r_j[i] = rail[(i - s_j) mod n] + wheel_j[i], s_j = round(tau_j / dt_r)
 * (tau_j = (x_j - x_1)/V, dt_r the sample interval: the delay is rounded to whole samples so
 * that every RK4 stage still falls on a sample; the delay used is returned). Periodic series
 * only (synthesised, same fs and period).
 * Transient: whole periods until, for every wheel and both models, the band levels of two
 * successive periods agree within transient_tol_dB and the mean force is W_j (the single-wheel
 * criterion applied at every wheel; a band 150 dB below the strongest counts as agreeing); then analysis_periods periods by one rectangular DFT.
 * Eq. (1) line sums of the coupled system: at each line f_k the complex roughness amplitudes
 * R_jk = A e^{i(phi - omega s_j dt_r)} (rail) + A_j e^{i phi_j} (wheel) give
 * F_k = -(A_W + A_C + A_R)^-1 R_k, and ms_b,j = sum_{f_k in b} |F_jk|^2 / 2.
 * Moving: the sleeper passing of the non-linear force over the analysed periods.
 */
#include "model/model_internal.h"
#include "study/random_internal.h"
#include "wrsim/spectrum.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct rec {
    wr_system *sys;
    wr_driver *drv;
    const wr_roughness_input *const *rough;
    int N;
    size_t L, pos;
    double *f, *r;       /* [j * L + i] */
    wr_sim_sample *s;    /* [i * N + j], may be NULL */
} rec;

static int robs(void *ctx, double t, const double *x, const double *f)
{
    rec *R = ctx;
    if (R->pos >= R->L) return 1;
    for (int j = 0; j < R->N; j++) {
        R->f[(size_t)j * R->L + R->pos] = f[j];
        R->r[(size_t)j * R->L + R->pos] = wr_roughness_eval(R->rough[j], t);
    }
    (void)x;
    if (R->s) wr_model_samples(R->drv, R->rough, R->N, t, f, &R->s[R->pos * (size_t)R->N]);
    R->pos++;
    return 0;
}

/* The transient criterion of successive band levels (wr_random_levels_agree), except that a
 * band more than 150 dB below the strongest band of both periods counts as agreeing: it holds
 * rounding only (no roughness, e.g. a moving wheel on a smooth rail, whose force is at the
 * harmonics of V/d; otherwise no band is that far down and this is wr_random_levels_agree). */
static int levels_agree_floor(const double *a, const double *b, int nb, double tol)
{
    double top = -HUGE_VAL, x[WR_MAX_BANDS], y[WR_MAX_BANDS];
    for (int k = 0; k < nb; k++) top = fmax(top, fmax(a[k], b[k]));
    for (int k = 0; k < nb; k++) {
        int quiet = a[k] < top - 150.0 && b[k] < top - 150.0;
        x[k] = quiet ? 0.0 : a[k];
        y[k] = quiet ? 0.0 : b[k];
    }
    return wr_random_levels_agree(x, y, nb, tol);
}

/* Add the phasors of series s (delayed by `shift` samples) into Z[bin]. */
static void add_lines(const wr_rough_series *s, size_t shift, double complex *Z, size_t nbins)
{
    for (size_t k = 0; k < s->nlines; k++) {
        size_t b = s->bin[k];
        if (b >= nbins) continue;
        double ph = s->phase_rad[k] - 2.0 * M_PI * (double)b * (double)shift / (double)s->n;
        Z[b] += s->amp_m[k] * CMPLX(cos(ph), sin(ph));
    }
}

int wr_model_random_run(const wr_model *m, const wr_random_params *p,
                        const wr_rough_series *rail, const wr_rough_series *const *wheel,
                        wr_random_result *res, double *delay_s, wr_model_sleeper_passing *sp,
                        wr_model_random_obs *obs, wr_error *err)
{
    const int N = m->spec.n_wheels;
    int rc = wr_random_params_check(p, err);
    if (rc) return rc;
    const wr_rough_series *ref = rail;
    for (int j = 0; !ref && wheel && j < N; j++) ref = wheel[j];
    if (!ref) return wr_error_set(err, WR_EINVAL, "random run: no roughness series");
    if (wr_model_is_siso_(m) && !(rail && wheel && wheel[0])) {
        /* the paper's path: wr_random_run on the one series (any series, periodic or not) */
        wr_model_sp_reset(m, sp);
        if (delay_s) delay_s[0] = 0.0;
        return wr_model_siso_random_(m, p, ref, res, obs, err);
    }
    for (int j = -1; j < N; j++) {
        const wr_rough_series *s = j < 0 ? rail : (wheel ? wheel[j] : NULL);
        if (!s) continue;
        if (!s->periodic || s->n != ref->n || s->dt_s != ref->dt_s || !s->bin)
            return wr_error_set(err, WR_EINVAL,
                                "random run with %d wheels: every roughness series must be "
                                "synthesised (periodic) with the same fs and period", N);
    }
    if (rail && N > 1 && isnan(m->spec.speed_m_s))
        return wr_error_set(err, WR_EINVAL, "rail roughness reaches the %d wheels one after the "
                                            "other: it needs a speed", N);
    const size_t n = ref->n, nbins = n / 2 + 1;
    double dt;
    size_t NT;
    if ((rc = wr_random_choose_step(p->sim.dt_s, ref, &dt, &NT, err))) return rc;
    if (!(0.5 / dt > p->bands.band[p->bands.n - 1].upper_Hz))
        return wr_error_set(err, WR_EINVAL, "time step dt = %g s: too slow for the top band %g Hz",
                            dt, p->bands.band[p->bands.n - 1].nominal_Hz);
    const size_t L = NT * (size_t)p->analysis_periods;
    const int nb = p->bands.n;
    size_t shift[WR_MODEL_MAX_WHEELS];
    double *rtab = calloc(n * (size_t)N, sizeof(double));
    double complex *Z = calloc(nbins * (size_t)N, sizeof(double complex));
    rec rn = {NULL, NULL, NULL, N, L, 0, NULL, NULL, NULL}, rl = rn;
    double *buf = malloc(sizeof(double) * 4 * L * (size_t)N);
    wr_analysis *a1 = NULL, *aA = NULL;
    wr_driver *dn = NULL, *dl = NULL;
    wr_roughness_input in[WR_MODEL_MAX_WHEELS];
    const wr_roughness_input *rin[WR_MODEL_MAX_WHEELS];
    if (!rtab || !Z || !buf) goto nomem;
    rn.f = buf;
    rn.r = buf + L * (size_t)N;
    rl.f = buf + 2 * L * (size_t)N;
    rl.r = buf + 3 * L * (size_t)N;
    if (obs && obs->fn && !(rn.s = malloc(sizeof(wr_sim_sample) * L * (size_t)N))) goto nomem;
    for (int j = 0; j < N; j++) {
        double tau = rail ? wr_model_delay_s(m, j) : 0.0;
        long sh = lround(tau / ref->dt_s);
        shift[j] = (size_t)(((sh % (long)n) + (long)n) % (long)n);
        if (delay_s) delay_s[j] = (double)sh * ref->dt_s;
        double *t = rtab + (size_t)j * n;
        if (rail) {
            for (size_t i = 0; i < n; i++) t[i] = rail->r_m[(i + n - shift[j]) % n];
            add_lines(rail, shift[j], Z + (size_t)j * nbins, nbins);
        }
        if (wheel && wheel[j]) {
            for (size_t i = 0; i < n; i++) t[i] += wheel[j]->r_m[i];
            add_lines(wheel[j], 0, Z + (size_t)j * nbins, nbins);
        }
        memset(&in[j], 0, sizeof in[j]);
        in[j].samples_m = t;
        in[j].n_samples = n;
        in[j].sample_dt_s = ref->dt_s;
        in[j].periodic = 1;
        rin[j] = &in[j];
    }
    rn.rough = rl.rough = rin;
    if ((rc = wr_model_system_create(m, 0, rin, &rn.sys, err)) ||
        (rc = wr_model_system_create(m, 1, rin, &rl.sys, err)))
        goto done;
    wr_driver_params dp;
    wr_model_driver_params(m, dt, &dp);
    if ((rc = wr_driver_create(rn.sys, &dp, &dn, err)) ||
        (rc = wr_driver_create(rl.sys, &dp, &dl, err)))
        goto done;
    rn.drv = dn;
    rl.drv = dl;
    wr_analysis_params ap;
    wr_analysis_params_default(&ap, NT, 1.0 / dt);
    ap.bands = p->bands;
    if ((rc = wr_analysis_create(&ap, &a1, err))) goto done;
    wr_analysis *a = a1;
    if (L != NT) {
        ap.nfft = L;
        if ((rc = wr_analysis_create(&ap, &aA, err))) goto done;
        a = aA;
    }

    /* transient: whole periods until every wheel of both models is steady */
    double L0[2][WR_MODEL_MAX_WHEELS][WR_MAX_BANDS];
    int in_n[WR_MODEL_MAX_WHEELS], in_l[WR_MODEL_MAX_WHEELS];
    int pcount = 0, conv_n = 0, conv_l = 0;
    for (;;) {
        double f0n[WR_MODEL_MAX_WHEELS], f0l[WR_MODEL_MAX_WHEELS];
        wr_system_contact_state(rn.sys, wr_driver_time(dn), wr_driver_state(dn), f0n, NULL);
        wr_system_contact_state(rl.sys, wr_driver_time(dl), wr_driver_state(dl), f0l, NULL);
        for (int j = 0; j < N; j++) { /* contact state entering the period */
            in_n[j] = f0n[j] > 0.0;
            in_l[j] = f0l[j] > 0.0;
        }
        rn.pos = rl.pos = 0; /* each period recorded at the front of the wheel's buffer */
        if ((rc = wr_driver_run(dn, NT, robs, &rn)) || (rc = wr_driver_run(dl, NT, robs, &rl))) {
            rc = wr_error_set(err, rc, "random run: the integration stopped at t = %g s",
                              wr_driver_time(dn));
            goto done;
        }
        pcount++;
        int cn = 1, cl = 1;
        for (int j = 0; j < N; j++) {
            double ms[WR_MAX_BANDS], Ln[WR_MAX_BANDS], Ll[WR_MAX_BANDS];
            wr_random_model_result qn, ql;
            const double W = m->spec.load_N[j];
            wr_random_force_stats(rn.f + (size_t)j * L, NT, W, in_n[j], &qn);
            wr_random_force_stats(rl.f + (size_t)j * L, NT, W, in_l[j], &ql);
            if ((rc = wr_analysis_execute(a1, rn.f + (size_t)j * L, NT, ms, err))) goto done;
            wr_random_levels(ms, nb, 1.0, Ln);
            if ((rc = wr_analysis_execute(a1, rl.f + (size_t)j * L, NT, ms, err))) goto done;
            wr_random_levels(ms, nb, 1.0, Ll);
            if (pcount >= 2) {
                cn &= levels_agree_floor(Ln, L0[0][j], nb, p->transient_tol_dB) &&
                      wr_random_mean_ok(&qn, W);
                cl &= levels_agree_floor(Ll, L0[1][j], nb, p->transient_tol_dB) &&
                      wr_random_mean_ok(&ql, W);
            }
            memcpy(L0[0][j], Ln, sizeof(double) * (size_t)nb);
            memcpy(L0[1][j], Ll, sizeof(double) * (size_t)nb);
        }
        if (pcount >= 2 && ((cn && cl) || pcount - 1 >= p->max_transient_periods)) {
            conv_n = cn;
            conv_l = cl;
            break;
        }
    }
    for (size_t k = 1; k < (size_t)p->analysis_periods; k++) {
        rn.pos = rl.pos = k * NT;
        if ((rc = wr_driver_run(dn, NT, robs, &rn)) || (rc = wr_driver_run(dl, NT, robs, &rl))) {
            rc = wr_error_set(err, rc, "random run: the integration stopped at t = %g s",
                              wr_driver_time(dn));
            goto done;
        }
    }

    /* results per wheel */
    for (int j = 0; j < N; j++) {
        wr_random_result *q = &res[j];
        const double W = m->spec.load_N[j];
        double ms[WR_MAX_BANDS];
        memset(q, 0, sizeof *q);
        q->transient_periods = pcount - 1;
        q->nl.transient_converged = conv_n;
        q->lin.transient_converged = conv_l;
        q->nl.transient_s = q->lin.transient_s = (double)(pcount - 1) * (double)NT * dt;
        wr_random_force_stats(rn.f + (size_t)j * L, L, W, in_n[j], &q->nl);
        wr_random_force_stats(rl.f + (size_t)j * L, L, W, in_l[j], &q->lin);
        if ((rc = wr_analysis_execute(a, rn.f + (size_t)j * L, L, ms, err))) goto done;
        wr_random_levels(ms, nb, 1.0, q->nl.level_dB);
        q->welch_segments = wr_analysis_segments(a);
        if ((rc = wr_analysis_execute(a, rl.f + (size_t)j * L, L, ms, err))) goto done;
        wr_random_levels(ms, nb, 1.0, q->lin.level_dB);
        if ((rc = wr_analysis_execute(a, rn.r + (size_t)j * L, L, ms, err))) goto done;
        wr_random_levels(ms, nb, 1e-6, q->roughness_level_dB);
        q->rms_roughness_m = wr_random_rms_roughness_250(p, ms, nb);
        double sad = 0.0;
        for (int b = 0; b < nb; b++) {
            q->diff_dB[b] = q->nl.level_dB[b] - q->lin.level_dB[b];
            sad += fabs(q->diff_dB[b]);
        }
        q->bands = p->bands;
        q->mean_abs_diff_dB = sad / nb;
        q->u0_m = m->u0[j];
        q->K_t_N_m = m->K_t[j];
        q->rms_over_u0 = q->rms_roughness_m / m->u0[j];
        q->max_force_over_load = q->nl.max_force_N / W;
        q->dt_s = dt;
        q->analysed_s = (double)L * dt;
        q->periodic = 1;
        q->seed = wheel && wheel[j] ? wheel[j]->seed : ref->seed;
    }
    /* eq. (1) line sums of the coupled system */
    {
        double ms[WR_MODEL_MAX_WHEELS][WR_MAX_BANDS];
        memset(ms, 0, sizeof ms);
        wr_system *s1 = NULL;
        if ((rc = wr_model_eq1_system(m, &s1, err))) goto done;
        const double df = ref->df_Hz > 0 ? ref->df_Hz : 1.0 / ((double)n * ref->dt_s);
        for (size_t b = 1; b < nbins; b++) {
            double complex R[WR_MODEL_MAX_WHEELS], F[WR_MODEL_MAX_WHEELS];
            int any = 0;
            for (int j = 0; j < N; j++) {
                R[j] = Z[(size_t)j * nbins + b];
                any |= R[j] != 0.0;
            }
            if (!any) continue;
            double f = (double)b * df;
            int band = -1;
            for (int k = 0; k < nb; k++)
                if (f >= p->bands.band[k].lower_Hz && f < p->bands.band[k].upper_Hz) band = k;
            if (band < 0) continue;
            if ((rc = wr_system_eq1(s1, f, R, F, NULL, NULL, NULL, err))) break;
            for (int j = 0; j < N; j++) {
                double aF = cabs(F[j]);
                ms[j][band] += 0.5 * aF * aF;
            }
        }
        wr_system_destroy(s1);
        if (rc) goto done;
        for (int j = 0; j < N; j++) wr_random_levels(ms[j], nb, 1.0, res[j].level_eq1_dB);
    }
    wr_model_sp_reset(m, sp);
    for (int j = 0; j < N && sp && m->spec.moving; j++)
        if ((rc = wr_model_sp_update(m, rn.f + (size_t)j * L, L, 1, dt, 0.0, &sp[j], err)))
            goto done;
    if (obs && obs->fn)
        for (size_t i = 0; i < L; i++) {
            double lf[WR_MODEL_MAX_WHEELS];
            for (int j = 0; j < N; j++) lf[j] = rl.f[(size_t)j * L + i];
            obs->lin_force_N = lf;
            if (obs->fn(obs->ctx, N, &rn.s[i * (size_t)N])) {
                rc = wr_error_set(err, WR_ESTOP, "random run: the observer stopped the run");
                break;
            }
        }
    goto done;
nomem:
    rc = wr_error_set(err, WR_ENOMEM, "random run: out of memory");
done:
    wr_analysis_destroy(a1);
    wr_analysis_destroy(aA);
    wr_driver_destroy(dn);
    wr_driver_destroy(dl);
    wr_system_destroy(rn.sys);
    wr_system_destroy(rl.sys);
    free(rn.s);
    free(buf);
    free(rtab);
    free(Z);
    return rc;
}

/* A synthesised series made zero: the same fs, period and lines, no roughness. */
static void series_zero(wr_rough_series *r)
{
    for (size_t i = 0; i < r->n; i++) r->r_m[i] = 0.0;
    for (size_t k = 0; k < r->nlines; k++) r->amp_m[k] = 0.0;
}

/* (wheel ? N : 0) + (rail ? 1 : 0) (header). */
int wr_model_random_series_per_realisation(int n_wheels, int rail, int wheel)
{
    return (wheel ? n_wheels : 0) + (rail ? 1 : 0);
}

/* Seeds of realisation k (wrsim/model.h): S = (wheel ? N : 0) + (rail ? 1 : 0) series per
 * realisation from base = seed + k S, the rail first (base), then wheel j at
 * base + j + (rail ? 1 : 0); MT19937 seeds are uint32_t, so the arithmetic wraps as the
 * CLI's always did. */
int wr_model_random_spectrum_run(const wr_model *m, const wr_random_params *p,
                                 const wr_band_spectrum *rail, const wr_band_spectrum *wheel,
                                 const wr_synth_params *synth, int k, int zero,
                                 wr_random_result *res, double *delay_s,
                                 wr_model_sleeper_passing *sp, wr_model_random_obs *obs,
                                 wr_error *err)
{
    const int N = m->spec.n_wheels;
    if (!rail && !wheel)
        return wr_error_set(err, WR_EINVAL, "random spectrum run: give a rail or a wheel "
                                            "roughness spectrum (both NULL)");
    if (k < 0) return wr_error_set(err, WR_EINVAL, "realisation k = %d: must be >= 0", k);
    const uint32_t S = (uint32_t)wr_model_random_series_per_realisation(N, rail != NULL, wheel != NULL);
    const uint32_t base = synth->seed + (uint32_t)k * S;
    wr_rough_series *rs = NULL, *ws[WR_MODEL_MAX_WHEELS] = {0};
    int rc = WR_OK;
    if (rail) {
        wr_synth_params s1 = *synth;
        s1.seed = base;
        if (!(rc = wr_rough_synth(rail, &s1, &rs, err)) && zero) series_zero(rs);
    }
    for (int j = 0; !rc && wheel && j < N; j++) {
        wr_synth_params s1 = *synth;
        s1.seed = base + (uint32_t)j + (rail ? 1u : 0u);
        if (!(rc = wr_rough_synth(wheel, &s1, &ws[j], err)) && zero) series_zero(ws[j]);
    }
    if (!rc)
        rc = wr_model_random_run(m, p, rs, wheel ? (const wr_rough_series *const *)ws : NULL, res,
                                 delay_s, sp, obs, err);
    wr_rough_series_destroy(rs);
    for (int j = 0; j < N; j++) wr_rough_series_destroy(ws[j]);
    return rc;
}

/* Realisations k0 .. k0 + n - 1: one rigid fixed wheel with one spectrum by
 * wr_random_realisations (its SIMD lanes; seeds synth->seed + k, as S = 1), otherwise one after
 * another by wr_model_random_spectrum_run (header). */
int wr_model_random_realisations(const wr_model *m, const wr_random_params *p,
                                 const wr_band_spectrum *rail, const wr_band_spectrum *wheel,
                                 const wr_synth_params *synth, int k0, int n, int zero,
                                 wr_random_result *res, wr_error *err)
{
    const int N = m->spec.n_wheels;
    if (k0 < 0 || n < 0)
        return wr_error_set(err, WR_EINVAL, "realisations %d .. %d: must be >= 0", k0, k0 + n - 1);
    if (n == 0) return WR_OK;
    if (!synth) return wr_error_set(err, WR_EINVAL, "realisations: no synthesis parameters");
    if (wr_model_is_siso_(m) && !zero && !!rail != !!wheel) {
        wr_synth_params s1 = *synth;
        s1.seed = synth->seed + (uint32_t)k0;
        return wr_model_siso_realisations_(m, p, rail ? rail : wheel, &s1, n, res, err);
    }
    for (int k = 0; k < n; k++) {
        int rc = wr_model_random_spectrum_run(m, p, rail, wheel, synth, k0 + k, zero,
                                              res + (size_t)k * N, NULL, NULL, NULL, err);
        if (rc) return rc;
    }
    return WR_OK;
}

/* The grid case by case, each on its own model (the decoupling of the N x N fit and the delays
 * follow the load and the speed), realisation k by wr_model_random_spectrum_run (wheel
 * roughness), statistics of wheel 1 as wr_random_study forms them. */
int wr_model_random_study(const wr_model_spec *spec, const wr_random_params *p,
                          const wr_random_grid *grid, wr_model_study_progress progress,
                          void *progress_ctx, wr_random_case *cases, wr_random_result *wheel_res,
                          wr_model_sleeper_passing *wheel_sp, wr_error *err)
{
    const int N = spec->n_wheels;
    if (N < 1 || N > WR_MODEL_MAX_WHEELS)
        return wr_error_set(err, WR_EINVAL, "number of wheels = %d: must be 1..%d", N,
                            WR_MODEL_MAX_WHEELS);
    int rc = wr_random_grid_check(grid, err);
    if (rc) return rc;
    if (!cases) return wr_error_set(err, WR_EINVAL, "random study: no cases array (NULL)");
    const wr_band_spectrum *spectra = grid->spectra;
    const double *loads_N = grid->loads_N;
    const wr_synth_params *synth = &grid->synth;
    const int nspectra = grid->nspectra, nloads = grid->nloads, nreal = grid->nrealisations;
    wr_random_result *runs = calloc((size_t)nreal * (size_t)N, sizeof *runs);
    wr_random_result *w1 = calloc((size_t)nreal, sizeof *w1);
    rc = runs && w1 ? WR_OK : wr_error_set(err, WR_ENOMEM, "random study: out of memory");
    const int total = nspectra * nloads;
    for (int c = 0; !rc && c < total; c++) {
        const int si = c / nloads, l = c % nloads;
        wr_model_spec s = *spec;
        for (int j = 0; j < N; j++) s.load_N[j] = loads_N[l];
        if (grid->speeds_m_s) s.speed_m_s = grid->speeds_m_s[si];
        wr_model *m = NULL;
        if ((rc = wr_model_create(&s, &m, err))) break;
        if (progress) progress(progress_ctx, m, c, 0, total);
        wr_random_case *k = &cases[c];
        k->spectrum = si;
        k->load_N = loads_N[l];
        wr_random_params rp = *p;
        rp.sim.load_N = loads_N[l];
        for (int q = 0; !rc && q < nreal; q++) {
            rc = wr_model_random_spectrum_run(m, &rp, NULL, &spectra[si], synth, q, 0,
                                              runs + (size_t)q * N, NULL,
                                              q == 0 && wheel_sp ? wheel_sp + (size_t)c * N : NULL,
                                              NULL, err);
            w1[q] = runs[(size_t)q * N];
        }
        wr_model_destroy(m);
        if (rc) break;
        for (int j = 0; wheel_res && j < N; j++) wheel_res[(size_t)c * N + j] = runs[j];
        k->first = w1[0];
        if ((rc = wr_random_stats_of(w1, nreal, &k->stats, err))) break; /* as wr_random_study */
        if (progress) progress(progress_ctx, NULL, c, 1, total);
    }
    free(runs);
    free(w1);
    return rc;
}
