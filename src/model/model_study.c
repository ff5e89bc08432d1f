/*
 * The studies on a one-wheel model (wrsim/model.h "studies on a one-wheel model"): the
 * harmonic case, the Fig. 5 sweep, the random case, its realisations and the section 4 grid,
 * and the wheel flat, each run by the one-wheel fast path (src/study/: wr_sim's fused kernel
 * and the SIMD lanes) with everything the model fixes taken from the model:
 *   M_w   wheel mass (kg)          spec.wheel.mass_kg
 *   W     static load (N)          spec.load_N[0]
 *   f(u)  contact law              spec.law; linear runs its tangent about W (K_t, u0)
 *   track x' = A x + B F, y = C x  spec.ss (the rational track the model built or borrowed)
 *   alpha_R(f) of eq. (1), m/N     H(i 2 pi f) of the built track's H(s) (wr_track_tf), or
 *                                  C (i omega I - A)^-1 B + D of a borrowed state space
 * so the model integrated and the model of eq. (1) are the same H(s).
 */
#include "model/model_internal.h"
#include "study/harmonic_internal.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static wr_complex track_alpha(const void *ctx, double f_Hz)
{
    return wr_track_receptance_eq1(ctx, f_Hz);
}

static wr_complex ss_alpha(const void *ctx, double f_Hz)
{
    wr_complex H;
    if (wr_ss_eval(ctx, 2.0 * M_PI * f_Hz, &H, NULL)) return (wr_complex)NAN;
    return H;
}

/* The model integrates the track's own state space: eq. (1) uses the track's H(s). */
static const wr_track *ss_track(const wr_model *m)
{
    const wr_track *t = m->spec.track;
    return t && m->spec.ss == wr_track_ss(t) ? t : NULL;
}

wr_complex wr_model_receptance_eq1(const wr_model *m, double f_Hz)
{
    if (ss_track(m)) return wr_track_receptance_eq1(ss_track(m), f_Hz);
    if (m->spec.n_wheels == 1 && !m->spec.moving && m->spec.ss) return ss_alpha(m->spec.ss, f_Hz);
    return (wr_complex)NAN;
}

/* The one-wheel model for the study `entry`; any other model is refused naming `use`, the
 * entry that runs it. */
static int siso_for(const wr_model *m, double dt_s, wr_model_siso *o, const char *entry,
                    const char *use, wr_error *err)
{
    const wr_model_spec *s = &m->spec;
    if (s->n_wheels != 1 || s->moving || !s->ss)
        return wr_error_set(err, WR_EINVAL,
                            "%s on a model of %d wheel%s%s: it runs one wheel that does not move; "
                            "%s runs this model (every wheel's result, wheel 1 first)", entry,
                            s->n_wheels, s->n_wheels > 1 ? "s" : "", s->moving ? ", moving" : "",
                            use);
    if (s->wheel.n_modes > 0 || s->wheel.bogie_mass_kg > 0 || s->wheel.k_susp_N_m > 0)
        return wr_error_set(err, WR_EINVAL,
                            "%s on a wheel with %d radial modes, primary suspension %g N/m and "
                            "bogie %g kg: it runs a rigid wheel; %s runs flexible wheels", entry,
                            s->wheel.n_modes, s->wheel.k_susp_N_m, s->wheel.bogie_mass_kg, use);
    o->sim.wheel_mass_kg = s->wheel.mass_kg;
    o->sim.load_N = s->load_N[0];
    o->sim.dt_s = dt_s;
    o->law_nl = s->law;
    int rc = wr_model_law(m, 0, 1, &o->law_lin, err);
    if (rc) return rc;
    o->u0_m = wr_contact_linear_deflection(&o->law_lin);
    o->K_t_N_m = wr_contact_linear_stiffness(&o->law_lin);
    wr_track_ops_from_ss(s->ss, &o->ops);
    o->alpha_R = ss_track(m) ? track_alpha : ss_alpha;
    o->alpha_ctx = ss_track(m) ? (const void *)ss_track(m) : (const void *)s->ss;
    return WR_OK;
}

int wr_model_siso_get(const wr_model *m, double dt_s, wr_model_siso *o, wr_error *err)
{
    return siso_for(m, dt_s, o, "wr_model_siso_get", "wr_model_harmonic_run, "
                    "wr_model_random_run or wr_model_flat_run", err);
}

int wr_model_is_siso_(const wr_model *m)
{
    const wr_model_spec *s = &m->spec;
    return s->n_wheels == 1 && !s->moving && s->ss && !m->rep.ring && s->wheel.n_modes == 0 &&
           !(s->wheel.bogie_mass_kg > 0) && !(s->wheel.k_susp_N_m > 0) &&
           s->integrator == WR_INTEGRATOR_RK4;
}

/* An N-wheel observer fed by the one-wheel run: one sample, n_wheels = 1. */
typedef struct obs1 {
    wr_model_observer fn;
    void *ctx;
} obs1;

static int obs1_fn(void *ctx, const wr_sim_sample *s)
{
    const obs1 *o = ctx;
    return o->fn(o->ctx, 1, s);
}

int wr_model_siso_harmonic_(const wr_model *m, const wr_harmonic_params *p, int linear,
                            wr_harmonic_result *res, double *f_eq1_N, wr_model_observer obs,
                            void *ctx, wr_error *err)
{
    obs1 o = {obs, ctx};
    int rc = wr_harmonic_run_model(m, p, linear, res, obs ? obs1_fn : NULL, &o, err);
    if (rc || !f_eq1_N) return rc;
    wr_eq1 q;
    if ((rc = wr_model_eq1_eval(m, p->freq_Hz, &q, err))) return rc;
    f_eq1_N[0] = cabs(q.F_over_R) * p->amplitude_m;
    return WR_OK;
}

int wr_model_siso_flat_(const wr_model *m, double dt_max_s, const wr_flat *flat, double tail_s,
                        int linear, wr_flat_result *res, wr_model_observer obs, void *ctx,
                        wr_error *err)
{
    obs1 o = {obs, ctx};
    return wr_flat_run_model(m, dt_max_s, flat, tail_s, linear, obs ? obs1_fn : NULL, &o, res,
                             err);
}

/* The random observer of the one-wheel run feeding an N-wheel observer. */
typedef struct robs1 {
    wr_model_random_obs *o;
    double lin;
} robs1;

static int robs1_fn(void *ctx, const wr_sim_sample *nl, const wr_sim_sample *lin)
{
    robs1 *r = ctx;
    r->lin = lin->force_N;
    r->o->lin_force_N = &r->lin;
    return r->o->fn(r->o->ctx, 1, nl);
}

int wr_model_siso_random_(const wr_model *m, const wr_random_params *p,
                          const wr_rough_series *rough, wr_random_result *res,
                          wr_model_random_obs *obs, wr_error *err)
{
    robs1 r = {obs, 0.0};
    return wr_random_run_model(m, p, rough, obs && obs->fn ? robs1_fn : NULL, &r, res, err);
}

int wr_model_siso_realisations_(const wr_model *m, const wr_random_params *p,
                                const wr_band_spectrum *spec, const wr_synth_params *synth,
                                int nreal, wr_random_result *res, wr_error *err)
{
    return wr_random_realisations_model(m, p, spec, synth, nreal, res, NULL, err);
}

int wr_model_eq1_eval(const wr_model *m, double f_Hz, wr_eq1 *out, wr_error *err)
{
    wr_model_siso o;
    int rc = siso_for(m, 0.0, &o, "wr_model_eq1_eval", "wr_model_eq1", err);
    if (rc) return rc;
    return wr_eq1_eval(f_Hz, o.sim.wheel_mass_kg, o.K_t_N_m, o.alpha_R(o.alpha_ctx, f_Hz), out,
                       err);
}

int wr_harmonic_run_model(const wr_model *m, const wr_harmonic_params *p, int linear,
                          wr_harmonic_result *res, wr_sim_observer obs, void *obs_ctx,
                          wr_error *err)
{
    wr_model_siso o;
    int rc = siso_for(m, p->sim.dt_s, &o, "wr_harmonic_run_model", "wr_model_harmonic_run",
                      err);
    if (rc) return rc;
    wr_harmonic_params hp = *p;
    hp.sim = o.sim;
    return wr_harmonic_run(&hp, linear ? &o.law_lin : &o.law_nl, &o.ops, res, obs, obs_ctx, err);
}

double wr_fig4_amplitude_fn(void *ctx, double f_Hz)
{
    return wr_fig4_amplitude_m(f_Hz, ctx ? *(const double *)ctx : 1.0);
}

int wr_harmonic_sweep_model(const wr_model *m, const wr_harmonic_params *base,
                            const double *f_Hz, int nf, wr_amplitude_fn amplitude_m,
                            void *amp_ctx, wr_sweep_row *rows, wr_error *err)
{
    wr_model_siso o;
    int rc = siso_for(m, base->sim.dt_s, &o, "wr_harmonic_sweep_model",
                      "wr_model_harmonic_run (row by row)", err);
    if (rc) return rc;
    if (!amplitude_m) return wr_error_set(err, WR_EINVAL, "sweep: the amplitude function is NULL");
    if (nf <= 0) return WR_OK;
    double *amp = malloc(sizeof(double) * (size_t)nf);
    if (!amp) return wr_error_set(err, WR_ENOMEM, "out of memory for a sweep of %d rows", nf);
    for (int i = 0; i < nf && !rc; i++) {
        amp[i] = amplitude_m(amp_ctx, f_Hz[i]);
        if (!(amp[i] >= 0 && isfinite(amp[i])))
            rc = wr_error_set(err, WR_EINVAL, "sweep: roughness amplitude %g m at %g Hz: must be "
                              "finite and >= 0", amp[i], f_Hz[i]);
    }
    wr_harmonic_params hp = *base;
    hp.sim = o.sim;
    if (!rc)
        rc = wr_harmonic_sweep_rows_(&hp, f_Hz, amp, nf, &o.law_nl, &o.law_lin, &o.ops, o.alpha_R,
                                     o.alpha_ctx, rows, WR_HARMONIC_SWEEP_LANES, err);
    free(amp);
    return rc;
}

int wr_random_run_model(const wr_model *m, const wr_random_params *p,
                        const wr_rough_series *rough, wr_random_observer obs, void *obs_ctx,
                        wr_random_result *res, wr_error *err)
{
    wr_model_siso o;
    int rc = siso_for(m, p->sim.dt_s, &o, "wr_random_run_model",
                      "wr_model_random_run (rail and wheel series)", err);
    if (rc) return rc;
    wr_random_params rp = *p;
    rp.sim = o.sim;
    return wr_random_run(&rp, &o.law_nl, &o.ops, rough, o.alpha_R, o.alpha_ctx, obs, obs_ctx, res,
                         err);
}

int wr_random_run_many_model(const wr_model *m, const wr_random_params *const *p,
                             const wr_rough_series *const *rough, int n, wr_random_result *res,
                             int *status, wr_error *err)
{
    if (n <= 0) return WR_OK;
    wr_model_siso o;
    int rc = siso_for(m, p[0]->sim.dt_s, &o, "wr_random_run_many_model",
                      "wr_model_random_run (case by case)", err);
    if (rc) return rc;
    wr_random_params *rp = malloc(sizeof *rp * (size_t)n);
    const wr_random_params **pp = malloc(sizeof *pp * (size_t)n);
    if (!rp || !pp) {
        free(rp);
        free(pp);
        return wr_error_set(err, WR_ENOMEM, "out of memory for %d random runs", n);
    }
    for (int i = 0; i < n; i++) {
        rp[i] = *p[i];
        rp[i].sim.wheel_mass_kg = o.sim.wheel_mass_kg;
        rp[i].sim.load_N = o.sim.load_N;
        pp[i] = &rp[i];
    }
    rc = wr_random_run_many(pp, &o.law_nl, &o.ops, rough, n, o.alpha_R, o.alpha_ctx, res, status,
                            err);
    free(rp);
    free(pp);
    return rc;
}

int wr_random_realisations_model(const wr_model *m, const wr_random_params *p,
                                 const wr_band_spectrum *spec, const wr_synth_params *synth,
                                 int nreal, wr_random_result *results, wr_random_stats *stats,
                                 wr_error *err)
{
    wr_model_siso o;
    int rc = siso_for(m, p->sim.dt_s, &o, "wr_random_realisations_model",
                      "wr_model_random_spectrum_run (realisation k)", err);
    if (rc) return rc;
    wr_random_params rp = *p;
    rp.sim = o.sim;
    return wr_random_realisations(&rp, &o.law_nl, &o.ops, spec, synth, nreal, o.alpha_R,
                                  o.alpha_ctx, results, stats, err);
}

int wr_random_study_model(const wr_model *m, const wr_random_params *p,
                          const wr_random_grid *grid, wr_random_progress progress,
                          void *progress_ctx, wr_random_case *cases, wr_error *err)
{
    wr_model_siso o;
    int rc = siso_for(m, p->sim.dt_s, &o, "wr_random_study_model",
                      "wr_model_random_spectrum_run (case by case)", err);
    if (rc) return rc;
    wr_random_params rp = *p;
    rp.sim = o.sim;
    return wr_random_study(&rp, &o.law_nl, &o.ops, o.alpha_R, o.alpha_ctx, grid, progress,
                           progress_ctx, cases, err);
}

int wr_flat_run_model(const wr_model *m, double dt_max_s, const wr_flat *flat, double tail_s,
                      int linear, wr_sim_observer obs, void *obs_ctx, wr_flat_result *res,
                      wr_error *err)
{
    wr_model_siso o;
    int rc = siso_for(m, dt_max_s, &o, "wr_flat_run_model", "wr_model_flat_run", err);
    if (rc) return rc;
    return wr_flat_run(&o.sim, flat, tail_s, linear ? &o.law_lin : &o.law_nl, &o.ops, obs,
                       obs_ctx, res, err);
}

/* ---- many independent runs, the library's lanes (wrsim/model.h) ------------------------------ */

static int same_doubles(const double *x, const double *y, int n)
{
    return n <= 0 || !memcmp(x, y, sizeof *x * (size_t)n);
}

/* Do two one-wheel models integrate the same track with the same law and eq. (1) receptance,
 * bit for bit (so that one wr_random_run_many can carry both)? */
static int same_siso(const wr_model *a, const wr_model *b, const wr_model_siso *oa,
                     const wr_model_siso *ob)
{
    const wr_ss *s = a->spec.ss, *u = b->spec.ss;
    const wr_contact *l = &oa->law_nl, *k = &ob->law_nl;
    const wr_track *ta = ss_track(a), *tb = ss_track(b);
    const wr_tf *f = ta ? wr_track_tf(ta) : NULL, *g = tb ? wr_track_tf(tb) : NULL;
    return s->n == u->n && s->form == u->form && same_doubles(s->A, u->A, s->n * s->n) &&
           same_doubles(s->B, u->B, s->n) && same_doubles(s->C, u->C, s->n) &&
           same_doubles(&s->D, &u->D, 1) && l->force == k->force && l->kind == k->kind &&
           l->ctx == k->ctx && same_doubles(l->p, k->p, 4) && oa->alpha_R == ob->alpha_R &&
           !f == !g && (!f || (f->n == g->n && f->m == g->m && same_doubles(f->a, g->a, f->n) &&
                               same_doubles(f->b, g->b, f->m + 1))) &&
           oa->ops.nstate == ob->ops.nstate && oa->ops.deriv == ob->ops.deriv &&
           oa->ops.output == ob->ops.output && oa->ops.equilibrium == ob->ops.equilibrium;
}

/* Out of memory before any run: every run's status and error say so. */
static int many_nomem(int n, int *status, wr_error *err)
{
    for (int i = 0; i < n; i++) {
        if (status) status[i] = WR_ENOMEM;
        if (err) wr_error_set(&err[i], WR_ENOMEM, "out of memory for %d runs", n);
    }
    return WR_ENOMEM;
}

/* The status of the first failing run (lowest i), WR_OK if none. */
static int first_failure(const int *status, int n)
{
    for (int i = 0; i < n; i++)
        if (status[i]) return status[i];
    return WR_OK;
}

int wr_model_harmonic_run_many(const wr_model *const *m, const wr_harmonic_params *const *p,
                               const int *linear, int n, wr_harmonic_result *res, int *status,
                               wr_error *err)
{
    if (n <= 0) return WR_OK;
    const wr_harmonic_params **pp = malloc(sizeof *pp * (size_t)n);
    const wr_contact **law = malloc(sizeof *law * (size_t)n);
    const wr_track_ops **ops = malloc(sizeof *ops * (size_t)n);
    wr_harmonic_params *hp = malloc(sizeof *hp * (size_t)n);
    wr_model_siso *o = malloc(sizeof *o * (size_t)n);
    int *lane = malloc(sizeof *lane * (size_t)n), *st = malloc(sizeof *st * (size_t)n);
    wr_harmonic_result *lr = malloc(sizeof *lr * (size_t)n);
    wr_error *le = calloc((size_t)n, sizeof *le);
    int *sall = calloc((size_t)n, sizeof *sall);
    int rc = WR_OK, nl = 0, nomem = 0;
    if (!pp || !law || !ops || !hp || !o || !lane || !st || !lr || !le || !sall)
        rc = many_nomem(n, status, err);
    nomem = rc == WR_ENOMEM;
    /* the one-wheel models side by side in lanes (wr_harmonic_run_many), the others alone */
    for (int i = 0; !rc && i < n; i++) {
        wr_error e = {0};
        int s = WR_OK;
        lane[i] = -1;
        if (wr_model_is_siso_(m[i]) && !(s = siso_for(m[i], p[i]->sim.dt_s, &o[i], "", "", &e))) {
            hp[i] = *p[i];
            hp[i].sim = o[i].sim;
            pp[nl] = &hp[i];
            law[nl] = linear[i] ? &o[i].law_lin : &o[i].law_nl;
            ops[nl] = &o[i].ops;
            lane[i] = nl++;
            continue;
        }
        wr_harmonic_result w[WR_MODEL_MAX_WHEELS]; /* every wheel's; res[i] is wheel 1's */
        if (!s) s = wr_model_harmonic_run(m[i], p[i], linear[i], 0, w, NULL, NULL, NULL, NULL, &e);
        if (!s) res[i] = w[0];
        sall[i] = s;
        if (err) err[i] = e;
    }
    if (!rc && nl) wr_harmonic_run_many(pp, law, ops, nl, lr, st, le);
    for (int i = 0; !rc && i < n; i++) {
        if (lane[i] < 0) continue;
        res[i] = lr[lane[i]];
        sall[i] = st[lane[i]];
        if (err) err[i] = le[lane[i]];
    }
    if (!rc) rc = first_failure(sall, n);
    if (status && !nomem) memcpy(status, sall, sizeof *status * (size_t)n);
    free(sall);
    free(pp);
    free(law);
    free(ops);
    free(hp);
    free(o);
    free(lane);
    free(st);
    free(lr);
    free(le);
    return rc;
}

int wr_model_random_run_many(const wr_model *const *m, const wr_random_params *const *p,
                             const wr_rough_series *const *rough, int n, wr_random_result *res,
                             int *status, wr_error *err)
{
    if (n <= 0) return WR_OK;
    wr_model_siso *o = malloc(sizeof *o * (size_t)n);
    wr_random_params *rp = malloc(sizeof *rp * (size_t)n);
    int *done = calloc((size_t)n, sizeof *done), *idx = malloc(sizeof *idx * (size_t)n);
    int *st = malloc(sizeof *st * (size_t)n), *s1 = malloc(sizeof *s1 * (size_t)n);
    const wr_random_params **pp = malloc(sizeof *pp * (size_t)n);
    const wr_rough_series **rr = malloc(sizeof *rr * (size_t)n);
    wr_random_result *lr = malloc(sizeof *lr * (size_t)n);
    int *sall = calloc((size_t)n, sizeof *sall);
    int rc = WR_OK, nomem = 0;
    if (!o || !rp || !done || !idx || !st || !s1 || !pp || !rr || !lr || !sall)
        rc = many_nomem(n, status, err);
    nomem = rc == WR_ENOMEM;
    for (int i = 0; !rc && i < n; i++) { /* not one wheel: alone, through the one entry */
        s1[i] = wr_model_is_siso_(m[i]) ? siso_for(m[i], p[i]->sim.dt_s, &o[i], "", "", NULL) : 1;
        if (s1[i] == 0) continue;
        wr_error e = {0};
        const wr_rough_series *w[WR_MODEL_MAX_WHEELS] = {rough[i]}; /* wheel 1's series only */
        wr_random_result *wr = calloc(WR_MODEL_MAX_WHEELS, sizeof *wr); /* every wheel's */
        sall[i] = wr ? wr_model_random_run(m[i], p[i], NULL, w, wr, NULL, NULL, NULL, &e)
                     : wr_error_set(&e, WR_ENOMEM, "out of memory for run %d", i);
        if (!sall[i]) res[i] = wr[0];
        free(wr);
        done[i] = 1;
        if (err) err[i] = e;
    }
    /* the one-wheel runs on the same model (track, law, receptance bit for bit) together */
    for (int k = 0; !rc && k < n; k++) {
        if (done[k]) continue;
        int g = 0;
        for (int j = k; j < n; j++)
            if (!done[j] && (j == k || same_siso(m[k], m[j], &o[k], &o[j]))) {
                done[j] = 1;
                idx[g] = j;
                rp[j] = *p[j];
                rp[j].sim.wheel_mass_kg = o[j].sim.wheel_mass_kg;
                rp[j].sim.load_N = o[j].sim.load_N;
                pp[g] = &rp[j];
                rr[g++] = rough[j];
            }
        wr_error e = {0};
        const wr_model_siso *q = &o[k];
        for (int i = 0; i < g; i++) st[i] = WR_EINVAL; /* a status the call did not set fails */
        int r0 = wr_random_run_many(pp, &q->law_nl, &q->ops, rr, g, q->alpha_R, q->alpha_ctx, lr,
                                    st, &e);
        for (int i = 0, first = 1; i < g; i++) {
            const int j = idx[i];
            wr_error ej = {0};
            /* the first failing run's error is e; a later one's is its own single run's */
            if (st[i] && !first)
                st[i] = wr_random_run(pp[i], &q->law_nl, &q->ops, rr[i], q->alpha_R,
                                      q->alpha_ctx, NULL, NULL, &lr[i], &ej);
            else if (st[i]) {
                ej = e;
                st[i] = r0 ? r0 : st[i];
                first = 0;
            }
            res[j] = lr[i];
            sall[j] = st[i];
            if (err) err[j] = ej;
        }
    }
    if (!rc) rc = first_failure(sall, n);
    if (status && !nomem) memcpy(status, sall, sizeof *status * (size_t)n);
    free(sall);
    free(o);
    free(rp);
    free(done);
    free(idx);
    free(st);
    free(s1);
    free(pp);
    free(rr);
    free(lr);
    return rc;
}
