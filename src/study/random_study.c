/*
 * Realisations and the TM 852 section 4 study (Figs 13-15): many random-phase draws of the
 * same band spectrum, and the matrix of spectra x loads, run in parallel.
 *
 * Determinism: realisation j of a case uses seed synth->seed + j; every (case, realisation)
 * writes its own result slot; statistics are formed afterwards in index order. Nothing
 * depends on which thread ran which task, so results are byte-identical for any
 * OMP_NUM_THREADS (tested with 1 and 2 threads).
 *
 * Speed: the realisations of a case run in groups of up to the SIMD width side by side (the
 * non-linear runs in one vector block, the linear runs in another: wr_random_run_many and
 * wrsim/sim_batch.h), which leaves every result bit-identical to a run on its own, so the
 * grouping (which depends on the CPU and the thread count) changes no result.
 *
 * Spread (wr_spread_of): mean, min, max and the empirical 5 % / 95 % points by linear
 * interpolation between order statistics, x_(h) with h = (n-1) q (Hyndman & Fan type 7, the
 * numpy default). Levels are averaged in dB (the mean of the per-realisation levels).
 */
#include <limits.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim/random.h"
#include "wrsim/sim_batch.h"

static void sort_small(double *v, int n)
{
    for (int i = 1; i < n; i++) {
        double x = v[i];
        int j = i - 1;
        while (j >= 0 && v[j] > x) {
            v[j + 1] = v[j];
            j--;
        }
        v[j + 1] = x;
    }
}

static double quantile_sorted(const double *v, int n, double q)
{
    double h = (n - 1) * q;
    int lo = (int)floor(h);
    if (lo >= n - 1) return v[n - 1];
    double a = h - lo;
    return v[lo] + a * (v[lo + 1] - v[lo]);
}

void wr_spread_of(const double *v, int n, double *work, wr_spread *o)
{
    double local[64];
    double *w = work ? work : local;
    if (n < 1 || (!work && n > 64)) {
        o->mean = o->min = o->max = o->p05 = o->p95 = NAN;
        return;
    }
    double sum = 0.0;
    for (int i = 0; i < n; i++) {
        if (!isfinite(v[i])) {
            o->mean = o->min = o->max = o->p05 = o->p95 = NAN;
            return;
        }
        w[i] = v[i];
        sum += v[i];
    }
    sort_small(w, n);
    o->mean = sum / n;
    o->min = w[0];
    o->max = w[n - 1];
    o->p05 = quantile_sorted(w, n, 0.05);
    o->p95 = quantile_sorted(w, n, 0.95);
}

int wr_random_stats_of(const wr_random_result *r, int nreal, wr_random_stats *st, wr_error *err)
{
    if (nreal < 1)
        return wr_error_set(err, WR_EINVAL, "realisations = %d: must be >= 1", nreal);
    double *v = malloc(2 * (size_t)nreal * sizeof *v);
    if (!v) return wr_error_set(err, WR_ENOMEM, "out of memory for %d realisations", nreal);
    double *w = v + nreal;
    memset(st, 0, sizeof *st);
    st->nreal = nreal;
    st->bands = r[0].bands;
    st->first_seed = r[0].seed;
#define SPREAD(dst, expr)                                                                       \
    do {                                                                                        \
        for (int j = 0; j < nreal; j++) v[j] = (expr);                                          \
        wr_spread_of(v, nreal, w, &(dst));                                                      \
    } while (0)
    for (int b = 0; b < st->bands.n; b++) {
        SPREAD(st->level_nl_dB[b], r[j].nl.level_dB[b]);
        SPREAD(st->level_lin_dB[b], r[j].lin.level_dB[b]);
        SPREAD(st->level_eq1_dB[b], r[j].level_eq1_dB[b]);
        SPREAD(st->diff_dB[b], r[j].diff_dB[b]);
    }
    SPREAD(st->mean_abs_diff_dB, r[j].mean_abs_diff_dB);
    SPREAD(st->loss_of_contact_percent, 100.0 * r[j].nl.loss_of_contact_fraction);
    SPREAD(st->max_force_over_load, r[j].max_force_over_load);
#undef SPREAD
    free(v);
    return WR_OK;
}

/* Realisations per batched group: enough to fill one vector block with the non-linear
 * runs and one with the linear ones (8 AVX-512, 4 AVX2, 2 generic). */
static int group_size(void)
{
    wr_simd_isa isa = wr_simd_isa_best();
    return isa == WR_SIMD_AVX512 ? 8 : isa == WR_SIMD_AVX2 ? 4 : 2;
}

/* One task: realisations j0 .. j0+m-1 of one case (seeds seed0 + j), synthesised, run side by
 * side (wr_random_run_many: each result as wr_random_run gives it), freed. status[j] per
 * realisation; the first failure's details in err. */
static int realisation_group(const wr_random_params *p, const wr_contact *law_nl,
                             const wr_track_ops *track, const wr_band_spectrum *spec,
                             const wr_synth_params *synth, uint32_t seed0, int m,
                             wr_receptance_fn alpha_R, const void *alpha_ctx,
                             wr_random_result *res, int *status, wr_error *err)
{
    wr_rough_series *s[64] = {0};
    const wr_rough_series *cs[64];
    const wr_random_params *pp[64];
    int run[64], nrun = 0, first_bad = -1;
    wr_random_result rr[64];
    int st[64];
    for (int j = 0; j < m; j++) {
        wr_synth_params sp = *synth;
        sp.seed = seed0 + (uint32_t)j;
        wr_error e = {0};
        status[j] = wr_rough_synth(spec, &sp, &s[j], &e);
        if (status[j]) {
            if (first_bad < 0 && err) *err = e;
            if (first_bad < 0) first_bad = j;
            continue;
        }
        cs[nrun] = s[j];
        pp[nrun] = p;
        run[nrun++] = j;
    }
    if (nrun) {
        wr_error e = {0};
        wr_random_run_many(pp, law_nl, track, cs, nrun, alpha_R, alpha_ctx, rr, st, &e);
        for (int k = 0; k < nrun; k++) {
            int j = run[k];
            res[j] = rr[k];
            status[j] = st[k];
            if (st[k] && (first_bad < 0 || j < first_bad)) {
                first_bad = j;
                if (err) *err = e;
            }
        }
    }
    for (int j = 0; j < m; j++) wr_rough_series_destroy(s[j]);
    return first_bad < 0 ? WR_OK : status[first_bad];
}

int wr_random_realisations(const wr_random_params *p, const wr_contact *law_nl,
                           const wr_track_ops *track, const wr_band_spectrum *spec,
                           const wr_synth_params *synth, int nreal, wr_receptance_fn alpha_R,
                           const void *alpha_ctx, wr_random_result *results,
                           wr_random_stats *stats, wr_error *err)
{
    int rc;
    if (nreal < 1) return wr_error_set(err, WR_EINVAL, "realisations = %d: must be >= 1", nreal);
    if (!spec || !synth) return wr_error_set(err, WR_EINVAL, "realisations: no spectrum");
    if ((rc = wr_random_params_check(p, err)) || (rc = wr_synth_params_check(synth, err)))
        return rc;
    wr_random_result *r = results ? results : malloc((size_t)nreal * sizeof *r);
    int *status = malloc((size_t)nreal * sizeof *status);
    if (!r || !status) {
        if (!results) free(r);
        free(status);
        return wr_error_set(err, WR_ENOMEM, "out of memory for %d realisations", nreal);
    }
    /* groups of realisations side by side in SIMD lanes, at least one group per thread where
     * there are enough realisations (synthesis and analysis run per group); one group: the
     * batch itself spreads its blocks over the threads */
    int first_bad = -1;
    const int nth = omp_in_parallel() ? 1 : wr_get_num_threads();
    int G = group_size();
    if (nth > 1 && (nreal + nth - 1) / nth < G) G = (nreal + nth - 1) / nth;
    const int ngroup = (nreal + G - 1) / G;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nth) if (ngroup > 1)
    for (int g = 0; g < ngroup; g++) {
        wr_error e = {0};
        const int j0 = g * G, m = nreal - j0 < G ? nreal - j0 : G;
        if (realisation_group(p, law_nl, track, spec, synth, synth->seed + (uint32_t)j0, m,
                              alpha_R, alpha_ctx, &r[j0], &status[j0], &e)) {
            int j = j0;
            while (!status[j]) j++;
#pragma omp critical(wr_random_err)
            if (first_bad < 0 || j < first_bad) {
                first_bad = j;
                if (err) *err = e;
            }
        }
    }
    rc = first_bad >= 0 ? status[first_bad] : WR_OK;
    if (!rc && stats) rc = wr_random_stats_of(r, nreal, stats, err);
    if (!results) free(r);
    free(status);
    return rc;
}

void wr_random_grid_default(wr_random_grid *g)
{
    memset(g, 0, sizeof *g);
    g->spectra = NULL;
    g->speeds_m_s = NULL;
    g->loads_N = NULL;
    wr_synth_params_default(&g->synth);
    g->nrealisations = 1;
}

int wr_random_grid_check(const wr_random_grid *g, wr_error *err)
{
    char name[48];
    int rc;
    if (!g) return wr_error_set(err, WR_EINVAL, "random grid: no grid (NULL)");
    if (g->nspectra < 1)
        return wr_error_set(err, WR_EINVAL, "random grid: nspectra = %d: must be >= 1",
                            g->nspectra);
    if (g->nloads < 1)
        return wr_error_set(err, WR_EINVAL, "random grid: nloads = %d: must be >= 1", g->nloads);
    if (g->nrealisations < 1)
        return wr_error_set(err, WR_EINVAL, "random grid: nrealisations = %d: must be >= 1",
                            g->nrealisations);
    if ((double)g->nspectra * g->nloads * g->nrealisations > INT_MAX)
        return wr_error_set(err, WR_EINVAL, "random grid: nspectra x nloads x nrealisations = "
                            "%d x %d x %d: more than %d runs", g->nspectra, g->nloads,
                            g->nrealisations, INT_MAX);
    if (!g->spectra)
        return wr_error_set(err, WR_EINVAL, "random grid: spectra = NULL with nspectra = %d",
                            g->nspectra);
    if (!g->loads_N)
        return wr_error_set(err, WR_EINVAL, "random grid: loads_N = NULL with nloads = %d",
                            g->nloads);
    for (int l = 0; l < g->nloads; l++) {
        snprintf(name, sizeof name, "random grid: loads_N[%d]", l);
        if ((rc = wr_check_positive(err, name, g->loads_N[l], "N"))) return rc;
    }
    for (int s = 0; g->speeds_m_s && s < g->nspectra; s++) {
        snprintf(name, sizeof name, "random grid: speeds_m_s[%d]", s);
        if (!isnan(g->speeds_m_s[s]) && (rc = wr_check_positive(err, name, g->speeds_m_s[s], "m/s")))
            return rc;
    }
    if ((rc = wr_synth_params_check(&g->synth, err))) {
        if (err) {
            wr_error e = *err;
            wr_error_set(err, rc, "random grid: synth.%s", e.msg);
        }
        return rc;
    }
    return WR_OK;
}

int wr_random_study(const wr_random_params *p, const wr_contact *law_nl,
                    const wr_track_ops *track, wr_receptance_fn alpha_R, const void *alpha_ctx,
                    const wr_random_grid *grid, wr_random_progress progress,
                    void *progress_ctx, wr_random_case *cases, wr_error *err)
{
    int rc;
    if ((rc = wr_random_grid_check(grid, err))) return rc;
    if (!cases) return wr_error_set(err, WR_EINVAL, "study: no cases array (NULL)");
    if ((rc = wr_random_params_check(p, err))) return rc;
    const wr_band_spectrum *spectra = grid->spectra;
    const double *loads_N = grid->loads_N;
    const wr_synth_params *synth = &grid->synth;
    const int nspectra = grid->nspectra, nloads = grid->nloads, nreal = grid->nrealisations;
    const int ncase = nspectra * nloads, ntask = ncase * nreal;
    wr_random_result *r = malloc((size_t)ntask * sizeof *r);
    int *status = malloc((size_t)ntask * sizeof *status);
    if (!r || !status) {
        free(r);
        free(status);
        return wr_error_set(err, WR_ENOMEM, "out of memory for %d runs", ntask);
    }
    /* tasks: groups of up to G realisations of one case, side by side in SIMD lanes */
    int first_bad = -1, done = 0;
    const int G = group_size(), gpc = (nreal + G - 1) / G, ngroup = ncase * gpc;
#pragma omp parallel for schedule(dynamic, 1) num_threads(wr_get_num_threads())
    for (int g = 0; g < ngroup; g++) {
        int c = g / gpc, j0 = (g % gpc) * G, m = nreal - j0 < G ? nreal - j0 : G;
        int t0 = c * nreal + j0;
        wr_random_params pc = *p;
        pc.sim.load_N = loads_N[c % nloads];
        wr_error e = {0};
        int bad = realisation_group(&pc, law_nl, track, &spectra[c / nloads], synth,
                                    synth->seed + (uint32_t)j0, m, alpha_R, alpha_ctx, &r[t0],
                                    &status[t0], &e);
#pragma omp critical(wr_random_err)
        {
            if (bad) {
                int t = t0;
                while (!status[t]) t++;
                if (first_bad < 0 || t < first_bad) {
                    first_bad = t;
                    if (err) *err = e;
                }
            }
            for (int k = 0; k < m; k++) {
                done++;
                if (progress) progress(progress_ctx, done, ntask);
            }
        }
    }
    rc = WR_OK;
    for (int c = 0; c < ncase; c++) {
        wr_random_case *k = &cases[c];
        wr_random_result *runs = k->runs;
        memset(k, 0, sizeof *k);
        k->runs = runs;
        k->spectrum = c / nloads;
        k->load_N = loads_N[c % nloads];
        k->status = WR_OK;
        for (int j = 0; j < nreal; j++)
            if (status[c * nreal + j]) k->status = status[c * nreal + j];
        if (k->status) continue;
        k->first = r[c * nreal];
        if (runs) memcpy(runs, &r[c * nreal], (size_t)nreal * sizeof *runs);
        int s = wr_random_stats_of(&r[c * nreal], nreal, &k->stats, first_bad >= 0 ? NULL : err);
        if (s) k->status = s;
        if (s && !rc) rc = s;
    }
    if (first_bad >= 0) rc = status[first_bad];
    free(r);
    free(status);
    return rc;
}
