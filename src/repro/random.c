/*
 * The random-roughness study of TM 852 section 4: Fig. 11 (the four roughness spectra,
 * RECONSTRUCTED per model.md 5.4), Fig. 12 (time histories, corrugated, 25 kN), Fig. 13
 * (force spectra, corrugated, seven loads), Fig. 14 (NL - L per band, four spectra x seven
 * loads), Fig. 15 (mean |dL| and loss of contact against rms/u0); claims 11-17.
 *
 * The grid of Figs 13-15 is the library's random study, wr_random_study (one call per
 * spectrum, so that a stop request is honoured between spectra): every (spectrum, load) case
 * run for nreal random-phase realisations (seeds seed .. seed + nreal - 1, the same seeds for
 * every case), synthesis at 5 Hz line spacing (period 0.2 s), both contact models from
 * static equilibrium in lockstep, the transient discarded by the library's criterion, one
 * whole period analysed with a rectangular DFT. Plotted levels are the mean over
 * realisations (of the dB values); claims give the spread (min..max over realisations).
 * Fig. 12 and claim 12 come from separate runs of the corrugated 25 kN case with a
 * time-history observer (wr_random_run; same seeds, so the same realisations).
 *
 * Thresholds used by the claims (wrsim's reading of the paper's words, stated in the
 * report): a band difference |dL| >= REPRO_SIG_DB is "significant"; mean |dL| >=
 * REPRO_NL_THR_DB marks "non-linear effects"; loss of contact >= REPRO_LOC_THR_PCT % of the
 * time is "significant loss of contact".
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "repro/repro_internal.h"

#define REPRO_NSPEC WR_TM852_NSPECTRA
#define REPRO_NLOADS WR_TM852_NLOADS
#define REPRO_SIG_DB 1.0
#define REPRO_NL_THR_DB 0.25
#define REPRO_LOC_THR_PCT 1.0
#define REPRO_FIG12_S 0.1 /* time history kept for Fig. 12 */

typedef struct rcase {
    wr_random_result *res; /* nreal */
    wr_random_stats st;
    double maxabs_mean;    /* max over bands of |mean dL| */
    int band_maxabs;       /* its band */
} rcase;

typedef struct fig12_acc {
    double u0;
    double sum_r2, sum_d2, sum_r, sum_d;
    size_t n;
    wr_sim_sample *hist; /* first realisation only */
    size_t nh, caph;
} fig12_acc;

typedef struct rand_env {
    wr_tf tf;
    wr_ss *ss;
    wr_track_ops ops;
    wr_contact hertz;
    wr_random_params rp;
    wr_synth_params sp;
    wr_band_spectrum spec[REPRO_NSPEC];
    double rms250[REPRO_NSPEC], rms_all[REPRO_NSPEC];
    rcase cases[REPRO_NSPEC][REPRO_NLOADS];
    const double *loads_N;
    int nreal;
    uint32_t seed;
    /* Fig. 12 / claim 12 */
    double *peak_over_W, *loc_pct, *defl_ratio; /* nreal each */
    fig12_acc first;
    double max_eq1_dev_dB;
} rand_env;

static int obs12(void *ctx, const wr_sim_sample *nl, const wr_sim_sample *lin)
{
    (void)lin;
    fig12_acc *a = ctx;
    double d = nl->deflection_m - a->u0;
    a->sum_r += nl->roughness_m;
    a->sum_r2 += nl->roughness_m * nl->roughness_m;
    a->sum_d += d;
    a->sum_d2 += d * d;
    a->n++;
    if (a->caph && nl->t_s - (a->nh ? a->hist[0].t_s : nl->t_s) < REPRO_FIG12_S) {
        if (a->nh == a->caph) {
            size_t cap = 2 * a->caph;
            wr_sim_sample *h = realloc(a->hist, cap * sizeof *h);
            if (!h) return 1;
            a->hist = h;
            a->caph = cap;
        }
        a->hist[a->nh++] = *nl;
    }
    return 0;
}

static double acc_rms(double s2, double s, size_t n)
{
    double m = s / (double)n;
    return sqrt(fmax(s2 / (double)n - m * m, 0.0));
}

/* Corrugated, 25 kN, every realisation with the observer (Fig. 12, claim 12). */
static int run_fig12(repro_run *run, rand_env *e, wr_error *err)
{
    wr_random_params rp = e->rp;
    rp.sim.load_N = 25e3;
    double u0, K_t;
    int rc = wr_contact_static(&e->hertz, rp.sim.load_N, &u0, &K_t, err);
    if (rc) return rc;
    for (int k = 0; k < e->nreal; k++) {
        if (wr_rp_progress(run, "random roughness: Fig. 12 time histories, realisation %d/%d",
                           k + 1, e->nreal))
            return WR_ESTOP;
        wr_synth_params sp = e->sp;
        sp.seed = e->seed + (uint32_t)k;
        wr_rough_series *rs = NULL;
        if ((rc = wr_rough_synth(&e->spec[2], &sp, &rs, err))) return rc;
        fig12_acc a0 = {0}, *a = k == 0 ? &e->first : &a0;
        a->u0 = u0;
        if (k == 0) {
            a->caph = 16384;
            a->hist = malloc(a->caph * sizeof *a->hist);
            if (!a->hist) a->caph = 0;
        }
        wr_random_result r;
        rc = wr_random_run(&rp, &e->hertz, &e->ops, rs, NULL, NULL, obs12, a, &r, err);
        wr_rough_series_destroy(rs);
        if (rc) return rc;
        e->peak_over_W[k] = r.max_force_over_load;
        e->loc_pct[k] = 100 * r.nl.loss_of_contact_fraction;
        e->defl_ratio[k] = acc_rms(a->sum_d2, a->sum_d, a->n) / acc_rms(a->sum_r2, a->sum_r, a->n);
    }
    return WR_OK;
}

typedef struct grid_progress {
    repro_run *run;
    const char *spectrum;
    int s;
} grid_progress;

/* wr_random_study's progress (serialised): one message per finished run. */
static void grid_cb(void *ctx, int done, int total)
{
    grid_progress *g = ctx;
    wr_rp_progress(g->run, "random roughness: %s (spectrum %d/%d), %d/%d runs", g->spectrum,
                   g->s + 1, REPRO_NSPEC, done, total);
}

/* The grid of Figs 13-15: wr_random_study per spectrum, every realisation kept. */
static int run_grid(repro_run *run, rand_env *e, wr_error *err)
{
    int rc;
    wr_random_grid grid;
    wr_random_grid_default(&grid);
    grid.nspectra = 1;
    grid.loads_N = e->loads_N;
    grid.nloads = REPRO_NLOADS;
    grid.synth = e->sp;
    grid.synth.seed = e->seed;
    grid.nrealisations = e->nreal;
    for (int s = 0; s < REPRO_NSPEC; s++) {
        wr_random_case cs[REPRO_NLOADS];
        memset(cs, 0, sizeof cs);
        for (int l = 0; l < REPRO_NLOADS; l++) {
            rcase *k = &e->cases[s][l];
            k->res = calloc((size_t)e->nreal, sizeof *k->res);
            if (!k->res) return wr_error_set(err, WR_ENOMEM, "out of memory (random study)");
            cs[l].runs = k->res;
        }
        grid_progress g = {run, wr_tm852_spectrum_name(s), s};
        if (wr_rp_progress(run, "random roughness: %s (spectrum %d/%d, %d loads, %d "
                                "realisation(s) each)",
                           g.spectrum, s + 1, REPRO_NSPEC, REPRO_NLOADS, e->nreal))
            return WR_ESTOP;
        grid.spectra = &e->spec[s];
        if ((rc = wr_random_study(&e->rp, &e->hertz, &e->ops, wr_rp_tf_alpha, &e->tf, &grid,
                                  grid_cb, &g, cs, err)))
            return rc;
        if (run->stopped) return WR_ESTOP;
        for (int l = 0; l < REPRO_NLOADS; l++) {
            rcase *k = &e->cases[s][l];
            k->st = cs[l].stats;
            k->maxabs_mean = 0;
            for (int b = 0; b < k->st.bands.n; b++)
                if (fabs(k->st.diff_dB[b].mean) > k->maxabs_mean) {
                    k->maxabs_mean = fabs(k->st.diff_dB[b].mean);
                    k->band_maxabs = b;
                }
            for (int j = 0; j < e->nreal; j++)
                for (int b = 0; b < k->res[j].bands.n; b++) {
                    double d = fabs(k->res[j].lin.level_dB[b] - k->res[j].level_eq1_dB[b]);
                    if (isfinite(d) && d > e->max_eq1_dev_dB) e->max_eq1_dev_dB = d;
                }
        }
    }
    int nconv = 0;
    for (int s = 0; s < REPRO_NSPEC; s++)
        for (int l = 0; l < REPRO_NLOADS; l++)
            for (int j = 0; j < e->nreal; j++)
                nconv += e->cases[s][l].res[j].nl.transient_converged &&
                         e->cases[s][l].res[j].lin.transient_converged;
    wr_rp_param(run, "random study check: linear time domain vs eq. (1) line sums, largest band "
                     "difference %.3g dB over all cases; transient criterion met in %d of %d runs",
                e->max_eq1_dev_dB, nconv, REPRO_NSPEC * REPRO_NLOADS * e->nreal);
    return WR_OK;
}

static int compute(repro_run *run, rand_env *e, wr_error *err)
{
    int rc;
    wr_tf_table2(&e->tf);
    if ((rc = wr_ss_from_tf(&e->tf, WR_SS_OBSERVABLE, &e->ss, err)) ||
        (rc = wr_contact_hertz(WR_TABLE1_C_H, &e->hertz, err)))
        return rc;
    wr_track_ops_from_ss(e->ss, &e->ops);
    wr_random_params_default(&e->rp);
    wr_synth_params_default(&e->sp);
    e->nreal = run->o.realisations;
    e->seed = run->o.seed;
    e->loads_N = wr_tm852_loads_N();
    for (int s = 0; s < REPRO_NSPEC; s++) {
        wr_random_spectrum_info info;
        if ((rc = wr_random_spectrum_bands(wr_tm852_spectrum_name(s), NULL, NAN, 50, 5000,
                                           &e->spec[s], &info, err)) ||
            (rc = wr_band_spectrum_rms(&e->spec[s], 250, 5000, &e->rms250[s], err)) ||
            (rc = wr_band_spectrum_rms(&e->spec[s], 50, 5000, &e->rms_all[s], err)))
            return rc;
    }
    wr_rp_param(run, "random study: %d spectra x %d loads x %d realisation(s), lines every %g Hz "
                     "(period %g s), fs %g Hz, %s below %g Hz; RK4 dt <= %.6g s; transient "
                     "criterion %.2g dB (at most %d periods); %g analysed period(s), rectangular "
                     "DFT",
                REPRO_NSPEC, REPRO_NLOADS, e->nreal, e->sp.df_Hz, 1.0 / e->sp.df_Hz, e->sp.fs_Hz,
                e->sp.low_mode == WR_SYNTH_LOW_KEEP ? "lines kept" : "lines changed",
                e->sp.low_cutoff_Hz, e->rp.sim.dt_s, e->rp.transient_tol_dB,
                e->rp.max_transient_periods, e->rp.analysis_periods);
    e->peak_over_W = calloc((size_t)e->nreal * 3, sizeof(double));
    if (!e->peak_over_W) return wr_error_set(err, WR_ENOMEM, "out of memory (random study)");
    e->loc_pct = e->peak_over_W + e->nreal;
    e->defl_ratio = e->loc_pct + e->nreal;
    if (wr_rp_wanted(run, "fig12") && (rc = run_fig12(run, e, err))) return rc;
    int need_grid = wr_rp_wanted(run, "fig13") || wr_rp_wanted(run, "fig14") ||
                    wr_rp_wanted(run, "fig15");
    if (!need_grid) return WR_OK;
    return run_grid(run, e, err);
}

/* max over bands of |dL| of realisation j */
static double real_maxabs(const rcase *k, int j)
{
    return wr_random_result_max_abs_diff(&k->res[j], NULL);
}

/* min..max over realisations of real_maxabs */
static void real_maxabs_range(const rand_env *e, const rcase *k, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int j = 0; j < e->nreal; j++) {
        double m = real_maxabs(k, j);
        if (m < *lo) *lo = m;
        if (m > *hi) *hi = m;
    }
}

static const char *nominal(const wr_band *b, char *buf, size_t n)
{
    if (b->nominal_Hz >= 1000)
        snprintf(buf, n, "%g kHz", b->nominal_Hz / 1000);
    else
        snprintf(buf, n, "%g Hz", b->nominal_Hz);
    return buf;
}

/* "tread-braked" -> "tread_braked" (column names). */
static void col_name(const char *s, char *buf, size_t n)
{
    snprintf(buf, n, "%s", s);
    for (char *p = buf; *p; p++)
        if (*p == '-') *p = '_';
}

/* ---------------------------------------------------------------------------------------- */

static void fig11(repro_run *run, rand_env *e)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig11",
                                         "TM 852 Fig. 11 (RECONSTRUCTED): the four one-third octave band roughness spectra");
    if (!fig) return;
    snprintf(fig->caption, sizeof fig->caption,
             "RECONSTRUCTED spectra, not digitised from the paper (its Fig. 11 image is not "
             "available): model.md section 5.4, built from ISO 3095 and CNOSSOS-EU data to meet "
             "the paper's r.m.s. values over the bands >= 250 Hz. r.m.s. (>= 250 Hz / all bands "
             "50-5000 Hz): tread-braked %.2f / %.1f um, intermediate %.2f / %.1f um, corrugated "
             "%.2f / %.1f um, extreme %.2f / %.1f um. Data: data/roughness/*.csv.",
             1e6 * e->rms250[0], 1e6 * e->rms_all[0], 1e6 * e->rms250[1], 1e6 * e->rms_all[1],
             1e6 * e->rms250[2], 1e6 * e->rms_all[2], 1e6 * e->rms250[3], 1e6 * e->rms_all[3]);
    char header[512];
    size_t u = (size_t)snprintf(header, sizeof header, "f_nominal_Hz,f_centre_Hz");
    for (int s = 0; s < REPRO_NSPEC; s++) {
        char c[32];
        col_name(wr_tm852_spectrum_name(s), c, sizeof c);
        u += (size_t)snprintf(header + u, sizeof header - u, ",%s_dB_re_1um", c);
    }
    wr_table *t = wr_rp_table(run, fig, "fig11.csv", NULL, header, "%g,%.4f,%.2f,%.2f,%.2f,%.2f");
    for (int b = 0; t && b < e->spec[0].bands.n; b++)
        wr_rp_row(run, t,
                  (double[]){e->spec[0].bands.band[b].nominal_Hz,
                             e->spec[0].bands.band[b].centre_Hz, e->spec[0].level_dB[b], e->spec[1].level_dB[b],
                             e->spec[2].level_dB[b], e->spec[3].level_dB[b]});
}

static void fig12(repro_run *run, rand_env *e)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig12",
                                         "TM 852 Fig. 12: contact force and displacements, random corrugated roughness, W = 25 kN");
    if (!fig) return;
    const fig12_acc *a = &e->first;
    if (a->nh < 2) {
        wr_rp_fig_skip(fig, "no time history was recorded");
        return;
    }
    snprintf(fig->caption, sizeof fig->caption,
             "Non-linear contact, W = 25 kN, random-phase roughness from the RECONSTRUCTED "
             "corrugated spectrum (seed %u), the first %.2g s of the analysed (steady-state) "
             "period. (a) contact force; (b) roughness input (positive = dip) and dynamic "
             "contact deflection u - u0; (c) dynamic wheel and rail displacements (static "
             "values removed). Peak force %.2f W; loss of contact %.2f %% of the time.",
             e->seed, REPRO_FIG12_S, e->peak_over_W[0], e->loc_pct[0]);
    wr_table *t = wr_rp_table(run, fig, "fig12.csv", NULL,
                              "t_ms,force_kN,roughness_um,deflection_dyn_um,wheel_dyn_um,rail_dyn_um",
                              "%.5f,%.6e,%.6e,%.6e,%.6e,%.6e");
    double xr0 = wr_tf_static_gain(&e->tf) * 25e3;
    for (size_t i = 0; t && i < a->nh; i++) {
        const wr_sim_sample *s = &a->hist[i];
        wr_rp_row(run, t,
                  (double[]){1e3 * (s->t_s - a->hist[0].t_s), 1e-3 * s->force_N,
                             1e6 * s->roughness_m, 1e6 * (s->deflection_m - a->u0),
                             1e6 * (s->wheel_m - xr0 - a->u0), 1e6 * (s->rail_m - xr0)});
    }
}

static void fig13(repro_run *run, rand_env *e)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig13",
                                         "TM 852 Fig. 13: one-third octave contact force spectra, corrugated roughness, W = 10-100 kN");
    if (!fig) return;
    snprintf(fig->caption, sizeof fig->caption,
             "One-third octave band spectra of the dynamic contact force (dB re 1 N) for the "
             "RECONSTRUCTED corrugated roughness, (a) linear contact, (b) non-linear contact; "
             "from bottom to top W = 10, 15, 25, 35, 50, 70, 100 kN. Mean over %d realisation(s) "
             "(seeds %u..%u) of the band levels in dB; fig13.csv also has the min and max over "
             "realisations.",
             e->nreal, e->seed, e->seed + (uint32_t)(e->nreal - 1));
    char header[2048], formats[512];
    size_t u = (size_t)snprintf(header, sizeof header, "f_nominal_Hz,f_centre_Hz");
    size_t v = (size_t)snprintf(formats, sizeof formats, "%%g,%%.4f");
    for (int l = 0; l < REPRO_NLOADS; l++) {
        u += (size_t)snprintf(header + u, sizeof header - u, ",L_lin_%gkN_dB_re_1N,L_nl_%gkN_dB_re_1N",
                              1e-3 * e->loads_N[l], 1e-3 * e->loads_N[l]);
        v += (size_t)snprintf(formats + v, sizeof formats - v, ",%%.3f,%%.3f");
    }
    for (int l = 0; l < REPRO_NLOADS; l++) {
        u += (size_t)snprintf(header + u, sizeof header - u, ",L_nl_%gkN_min_dB,L_nl_%gkN_max_dB",
                              1e-3 * e->loads_N[l], 1e-3 * e->loads_N[l]);
        v += (size_t)snprintf(formats + v, sizeof formats - v, ",%%.3f,%%.3f");
    }
    wr_table *t = wr_rp_table(run, fig, "fig13.csv", NULL, header, formats);
    const rcase *k0 = &e->cases[2][0];
    double row[2 + 4 * REPRO_NLOADS];
    for (int b = 0; t && b < k0->st.bands.n; b++) {
        int c = 0;
        row[c++] = k0->st.bands.band[b].nominal_Hz;
        row[c++] = k0->st.bands.band[b].centre_Hz;
        for (int l = 0; l < REPRO_NLOADS; l++) {
            row[c++] = e->cases[2][l].st.level_lin_dB[b].mean;
            row[c++] = e->cases[2][l].st.level_nl_dB[b].mean;
        }
        for (int l = 0; l < REPRO_NLOADS; l++) {
            row[c++] = e->cases[2][l].st.level_nl_dB[b].min;
            row[c++] = e->cases[2][l].st.level_nl_dB[b].max;
        }
        wr_rp_row(run, t, row);
    }
}

static void fig14(repro_run *run, rand_env *e)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig14",
                                         "TM 852 Fig. 14: non-linear minus linear force level per band, four spectra x seven loads");
    if (!fig) return;
    snprintf(fig->caption, sizeof fig->caption,
             "Difference dL = L_NL - L_L of the one-third octave band contact force levels, "
             "W = 10 ... 100 kN, for the four RECONSTRUCTED spectra: (a) tread-braked wheel, "
             "100 km/h, (b) intermediate, (c) corrugated rail, 140 km/h, (d) extreme. Mean over "
             "%d realisation(s); fig14.csv also has the min and max over realisations.",
             e->nreal);
    char header[8192], formats[2048];
    size_t u = (size_t)snprintf(header, sizeof header, "f_nominal_Hz,f_centre_Hz");
    size_t v = (size_t)snprintf(formats, sizeof formats, "%%g,%%.4f");
    for (int s = 0; s < REPRO_NSPEC; s++)
        for (int l = 0; l < REPRO_NLOADS; l++) {
            u += (size_t)snprintf(header + u, sizeof header - u, ",dL_%s_%gkN_dB",
                                  wr_tm852_spectrum_name(s), 1e-3 * e->loads_N[l]);
            v += (size_t)snprintf(formats + v, sizeof formats - v, ",%%.4f");
        }
    for (int s = 0; s < REPRO_NSPEC; s++)
        for (int l = 0; l < REPRO_NLOADS; l++) {
            u += (size_t)snprintf(header + u, sizeof header - u, ",dL_%s_%gkN_min_dB,dL_%s_%gkN_max_dB",
                                  wr_tm852_spectrum_name(s), 1e-3 * e->loads_N[l],
                                  wr_tm852_spectrum_name(s), 1e-3 * e->loads_N[l]);
            v += (size_t)snprintf(formats + v, sizeof formats - v, ",%%.4f,%%.4f");
        }
    wr_table *t = wr_rp_table(run, fig, "fig14.csv", NULL, header, formats);
    const rcase *k0 = &e->cases[0][0];
    double row[2 + 3 * REPRO_NSPEC * REPRO_NLOADS];
    for (int b = 0; t && b < k0->st.bands.n; b++) {
        int c = 0;
        row[c++] = k0->st.bands.band[b].nominal_Hz;
        row[c++] = k0->st.bands.band[b].centre_Hz;
        for (int s = 0; s < REPRO_NSPEC; s++)
            for (int l = 0; l < REPRO_NLOADS; l++) row[c++] = e->cases[s][l].st.diff_dB[b].mean;
        for (int s = 0; s < REPRO_NSPEC; s++)
            for (int l = 0; l < REPRO_NLOADS; l++) {
                row[c++] = e->cases[s][l].st.diff_dB[b].min;
                row[c++] = e->cases[s][l].st.diff_dB[b].max;
            }
        wr_rp_row(run, t, row);
    }
    /* the extremes of every plotted (mean) curve, for one y range over the four panels */
    double lo = 0.0, hi = 0.0;
    for (int s = 0; s < REPRO_NSPEC; s++)
        for (int l = 0; l < REPRO_NLOADS; l++)
            for (int b = 0; b < k0->st.bands.n; b++) {
                double d = e->cases[s][l].st.diff_dB[b].mean;
                if (isfinite(d)) {
                    lo = fmin(lo, d);
                    hi = fmax(hi, d);
                }
            }
    wr_rp_fig_value(fig, "dL_mean_min_dB", lo);
    wr_rp_fig_value(fig, "dL_mean_max_dB", hi);
}

static void fig15(repro_run *run, rand_env *e)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig15",
                                         "TM 852 Fig. 15: mean |L_NL - L_L| and loss of contact against rms roughness / u0");
    if (!fig) return;
    snprintf(fig->caption, sizeof fig->caption,
             "(a) Mean over the 21 bands (50-5000 Hz) of |L_NL - L_L|, (b) percentage of the "
             "time with the contact fully unloaded (f = 0), against the ratio of the r.m.s. "
             "roughness (bands >= 250 Hz) to the static contact deflection u0, for the four "
             "RECONSTRUCTED spectra (x tread-braked, + intermediate, * corrugated, o extreme) "
             "and W = 10 ... 100 kN. Points: mean over %d realisation(s); bars: min to max.",
             e->nreal);
    wr_table *t = wr_rp_table(run, fig, "fig15.csv", NULL,
                              "spectrum,load_kN,rms_roughness_um,u0_um,rms_over_u0,mean_abs_dL_dB,"
                              "mean_abs_dL_min_dB,mean_abs_dL_max_dB,loss_of_contact_percent,"
                              "loss_of_contact_min_percent,loss_of_contact_max_percent,peak_force_over_W",
                              "%s,%g,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f");
    for (int s = 0; t && s < REPRO_NSPEC; s++)
        for (int l = 0; l < REPRO_NLOADS; l++) {
            const rcase *k = &e->cases[s][l];
            const wr_random_result *r = &k->res[0];
            int row = wr_rp_row(run, t,
                                (double[]){0, 1e-3 * e->loads_N[l], 1e6 * r->rms_roughness_m,
                                           1e6 * r->u0_m, r->rms_over_u0,
                                           k->st.mean_abs_diff_dB.mean, k->st.mean_abs_diff_dB.min,
                                           k->st.mean_abs_diff_dB.max,
                                           k->st.loss_of_contact_percent.mean,
                                           k->st.loss_of_contact_percent.min,
                                           k->st.loss_of_contact_percent.max,
                                           k->st.max_force_over_load.mean});
            wr_rp_text(run, t, row, 0, wr_tm852_spectrum_name(s));
        }
}

/* ---- claims ---- */

static void claim11(repro_run *run, rand_env *e)
{
    static const double paper_um[REPRO_NSPEC] = {7.6, 13.2, 25, 50};
    static const char *const names[REPRO_NSPEC] = {"rms_tread_braked_um", "rms_intermediate_um",
                                                   "rms_corrugated_um", "rms_extreme_um"};
    int ok = 1;
    for (int s = 0; s < REPRO_NSPEC; s++) ok &= fabs(e->rms250[s] / (1e-6 * paper_um[s]) - 1) <= 0.02;
    wr_rp_claim_set(run, 11, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS, "each within 2 %",
                    "the spectra were CONSTRUCTED to meet these values (model.md 5.4), so "
                    "the agreement checks the data files and the band r.m.s., not the paper",
                    "%.2f, %.2f, %.2f, %.2f um", 1e6 * e->rms250[0], 1e6 * e->rms250[1],
                    1e6 * e->rms250[2], 1e6 * e->rms250[3]);
    for (int s = 0; s < REPRO_NSPEC; s++) wr_rp_claim_value(run, 11, names[s], 1e6 * e->rms250[s]);
}

static void claims12(repro_run *run, rand_env *e)
{
    wr_spread pk, loc, dr;
    wr_spread_of(e->peak_over_W, e->nreal, NULL, &pk);
    wr_spread_of(e->loc_pct, e->nreal, NULL, &loc);
    wr_spread_of(e->defl_ratio, e->nreal, NULL, &dr);
    int ok = pk.mean >= 2.4 && pk.mean <= 3.6 && loc.mean < 2.0 && dr.mean < 0.3;
    wr_rp_claim_set(run, 12, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS,
                    "mean peak force 2.4-3.6 W; loss of contact < 2 % of the time ('rare'); "
                    "rms(u - u0) / rms(r) < 0.3 ('much smaller')",
                    "with the RECONSTRUCTED corrugated spectrum most of the roughness above "
                    "250 Hz lies at 500-1000 Hz, where the contact deflection follows the "
                    "roughness (Fig. 10b), so rms(u - u0)/rms(r) depends strongly on that "
                    "reconstruction",
                    "peak force %.2f W (%.2f-%.2f); loss of contact %.2f %% of the time "
                    "(%.2f-%.2f); rms(u - u0)/rms(r) = %.3f (%.3f-%.3f); mean (min-max) over %d "
                    "realisation(s)",
                    pk.mean, pk.min, pk.max, loc.mean, loc.min, loc.max, dr.mean, dr.min, dr.max,
                    e->nreal);
    wr_rp_claim_values(run, 12, 3,
                       (const char *const[]){"peak_force_over_W_mean",
                         "loss_of_contact_percent_mean", "deflection_over_roughness_rms_mean"},
                       (const double[]){pk.mean, loc.mean, dr.mean});
}

/* Index of the load in e->loads_N. */
static int load_ix(const rand_env *e, double kN)
{
    for (int l = 0; l < REPRO_NLOADS; l++)
        if (fabs(e->loads_N[l] - 1e3 * kN) < 1) return l;
    return 0;
}

/* Index of the band with this nominal centre (0 if absent). */
static int band_ix(const wr_random_stats *st, double nominal_Hz)
{
    for (int b = 0; b < st->bands.n; b++)
        if (fabs(st->bands.band[b].nominal_Hz - nominal_Hz) < 1e-6) return b;
    return 0;
}

/* Highest load whose max |dL| >= REPRO_SIG_DB (realisation j, or the mean if j < 0); 0 if none. */
static double highest_significant(const rand_env *e, int s, int j)
{
    double h = 0;
    for (int l = 0; l < REPRO_NLOADS; l++) {
        const rcase *k = &e->cases[s][l];
        double m = j < 0 ? k->maxabs_mean : real_maxabs(k, j);
        if (m >= REPRO_SIG_DB) h = 1e-3 * e->loads_N[l];
    }
    return h;
}

/* Smallest rms/u0 over all cases where the value (mean over realisations) reaches thr. */
static double threshold_x(const rand_env *e, int loc, double thr)
{
    double x = INFINITY;
    for (int s = 0; s < REPRO_NSPEC; s++)
        for (int l = 0; l < REPRO_NLOADS; l++) {
            const rcase *k = &e->cases[s][l];
            double v = loc ? k->st.loss_of_contact_percent.mean : k->st.mean_abs_diff_dB.mean;
            if (v >= thr && k->res[0].rms_over_u0 < x) x = k->res[0].rms_over_u0;
        }
    return x;
}

/* Largest value over cases with rms/u0 below x (mean over realisations). */
static double max_below(const rand_env *e, int loc, double x)
{
    double m = 0;
    for (int s = 0; s < REPRO_NSPEC; s++)
        for (int l = 0; l < REPRO_NLOADS; l++) {
            const rcase *k = &e->cases[s][l];
            double v = loc ? k->st.loss_of_contact_percent.mean : k->st.mean_abs_diff_dB.mean;
            if (k->res[0].rms_over_u0 < x && v > m) m = v;
        }
    return m;
}

static void claims_grid(repro_run *run, rand_env *e)
{
    char b1[32], b2[32], why[768];
    /* 13: corrugated, max |dL| at 50 and 25 kN; NL below L near 250 and 800 Hz */
    {
        const rcase *k50 = &e->cases[2][load_ix(e, 50)], *k25 = &e->cases[2][load_ix(e, 25)];
        double lo50, hi50, lo25, hi25;
        real_maxabs_range(e, k50, &lo50, &hi50);
        real_maxabs_range(e, k25, &lo25, &hi25);
        const wr_band *bb50 = &k50->st.bands.band[k50->band_maxabs];
        int neg = 1, i250 = band_ix(&k25->st, 250), i800 = band_ix(&k25->st, 800);
        char lows[256] = "";
        size_t u = 0;
        for (int l = 0; l < load_ix(e, 25) + 1; l++) {
            const rcase *k = &e->cases[2][l];
            double d250 = k->st.diff_dB[i250].mean, d800 = k->st.diff_dB[i800].mean;
            neg &= d250 < 0 && d800 < 0;
            u += (size_t)snprintf(lows + u, sizeof lows - u, "%s%g kN %+.2f/%+.2f", l ? ", " : "",
                                  1e-3 * e->loads_N[l], d250, d800);
        }
        int ok = k50->maxabs_mean >= 1.0 && k50->maxabs_mean <= 3.0 && bb50->nominal_Hz >= 1600 &&
                 bb50->nominal_Hz <= 2500 && k25->maxabs_mean >= 3.0 &&
                 k25->maxabs_mean <= 5.0 && neg;
        int mag50 = k50->maxabs_mean >= 1.0 && k50->maxabs_mean <= 3.0;
        snprintf(why, sizeof why, "%sdL = L_NL - L_L per band at 250/800 Hz: %s",
                 mag50 ? ""
                       : "the 50 kN magnitude is outside 1-3 dB while the band and the 25 kN "
                         "value are as in the paper; the level of the RECONSTRUCTED spectrum "
                         "near 2 kHz sets it. ",
                 lows);
        wr_rp_claim_set(run, 13, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS,
                        "max |dL| 1-3 dB at 50 kN in the 1.6-2.5 kHz bands; 3-5 dB at 25 kN; "
                        "dL < 0 in the 250 and 800 Hz bands for W <= 25 kN (mean over "
                        "realisations)",
                        why,
                        "50 kN: max |dL| %.2f dB in the %s band (per realisation %.2f-%.2f dB); "
                        "25 kN: %.2f dB in the %s band (%.2f-%.2f dB)",
                        k50->maxabs_mean, nominal(bb50, b1, sizeof b1), lo50, hi50,
                        k25->maxabs_mean,
                        nominal(&k25->st.bands.band[k25->band_maxabs], b2, sizeof b2), lo25, hi25);
        wr_rp_claim_values(run, 13, 4,
                           (const char *const[]){"max_abs_dL_50kN_dB", "band_max_abs_dL_50kN_Hz",
                             "max_abs_dL_25kN_dB", "band_max_abs_dL_25kN_Hz"},
                           (const double[]){k50->maxabs_mean, bb50->nominal_Hz, k25->maxabs_mean,
                             k25->st.bands.band[k25->band_maxabs].nominal_Hz});
    }
    /* 14: smoothest < 0.5 dB; intermediate significant only at 10 kN; corrugated up to 35 kN,
     * extreme up to 70 kN */
    {
        double smooth = 0, shi = 0;
        for (int l = 0; l < REPRO_NLOADS; l++) {
            const rcase *k = &e->cases[0][l];
            double lo, hi;
            real_maxabs_range(e, k, &lo, &hi);
            if (k->maxabs_mean > smooth) smooth = k->maxabs_mean;
            if (hi > shi) shi = hi;
            (void)lo;
        }
        double hs[REPRO_NSPEC], hlo[REPRO_NSPEC], hhi[REPRO_NSPEC];
        for (int s = 0; s < REPRO_NSPEC; s++) {
            hs[s] = highest_significant(e, s, -1);
            hlo[s] = INFINITY;
            hhi[s] = 0;
            for (int j = 0; j < e->nreal; j++) {
                double h = highest_significant(e, s, j);
                if (h < hlo[s]) hlo[s] = h;
                if (h > hhi[s]) hhi[s] = h;
            }
        }
        int ok = smooth < 0.5 && hs[1] == 10 && hs[2] == 35 && hs[3] == 70;
        snprintf(why, sizeof why,
                 "'significant' read as a band difference |dL| >= %.1f dB; highest such load "
                 "per realisation: intermediate %g-%g kN, corrugated %g-%g kN, extreme %g-%g kN "
                 "(0 = none); tread-braked, largest |dL| in any single realisation %.2f dB",
                 REPRO_SIG_DB, hlo[1], hhi[1], hlo[2], hhi[2], hlo[3], hhi[3], shi);
        wr_rp_claim_set(run, 14, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS,
                        "mean over realisations: tread-braked every |dL| < 0.5 dB; highest load "
                        "with a significant difference: intermediate 10 kN, corrugated 35 kN, "
                        "extreme 70 kN",
                        why,
                        "tread-braked: max |dL| %.2f dB; highest load with |dL| >= %.0f dB: "
                        "intermediate %g kN, corrugated %g kN, extreme %g kN",
                        smooth, REPRO_SIG_DB, hs[1], hs[2], hs[3]);
        wr_rp_claim_values(run, 14, 4,
                           (const char *const[]){"max_abs_dL_tread_braked_dB",
                             "highest_significant_intermediate_kN",
                             "highest_significant_corrugated_kN",
                             "highest_significant_extreme_kN"},
                           (const double[]){smooth, hs[1], hs[2], hs[3]});
    }
    /* 15 and 16: thresholds in rms/u0 */
    double xnl = threshold_x(e, 0, REPRO_NL_THR_DB), xloc = threshold_x(e, 1, REPRO_LOC_THR_PCT);
    {
        double below = max_below(e, 0, 0.3);
        /* "rises rapidly": mean |dL| at the largest rms/u0 */
        double xmax = 0, vmax = 0;
        for (int s = 0; s < REPRO_NSPEC; s++)
            for (int l = 0; l < REPRO_NLOADS; l++) {
                const rcase *k = &e->cases[s][l];
                if (k->res[0].rms_over_u0 > xmax) {
                    xmax = k->res[0].rms_over_u0;
                    vmax = k->st.mean_abs_diff_dB.mean;
                }
            }
        int ok = xnl >= 0.25 && xnl <= 0.45 && below < REPRO_NL_THR_DB && vmax > 1.0;
        snprintf(why, sizeof why,
                 "threshold = smallest rms/u0 where mean |dL| >= %.2f dB (mean over "
                 "realisations), fixed before the run; it depends on that choice: 0.1 dB gives "
                 "%.2f, 0.2 dB %.2f, 0.3 dB %.2f",
                 REPRO_NL_THR_DB, threshold_x(e, 0, 0.1), threshold_x(e, 0, 0.2),
                 threshold_x(e, 0, 0.3));
        wr_rp_claim_set(run, 15, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS,
                        "threshold 0.25-0.45; mean |dL| < 0.25 dB for every case below 0.3; "
                        "> 1 dB at the largest rms/u0",
                        why,
                        "threshold rms/u0 = %.2f; largest mean |dL| below 0.3: %.3f dB; %.2f dB "
                        "at rms/u0 = %.2f",
                        xnl, below, vmax, xmax);
        wr_rp_claim_values(run, 15, 4,
                           (const char *const[]){"nl_threshold_rms_over_u0",
                             "max_mean_abs_dL_below_0.3_dB", "mean_abs_dL_at_largest_dB",
                             "largest_rms_over_u0"},
                           (const double[]){xnl, below, vmax, xmax});
    }
    {
        const rcase *k = &e->cases[3][0];
        int ok = k->st.loss_of_contact_percent.mean >= 45 &&
                 k->st.loss_of_contact_percent.mean <= 75 && xloc >= 0.4 && xloc <= 0.65 &&
                 xnl < xloc;
        double mx = 0;
        for (int s = 0; s < REPRO_NSPEC; s++)
            for (int l = 0; l < REPRO_NLOADS; l++)
                if (e->cases[s][l].st.loss_of_contact_percent.mean > mx)
                    mx = e->cases[s][l].st.loss_of_contact_percent.mean;
        snprintf(why, sizeof why,
                 "significant loss of contact read as >= %.0f %% of the time (0.5 %% gives "
                 "%.2f, 2 %% gives %.2f); largest over all cases %.1f %%; the order of the two "
                 "thresholds depends on both criteria (claim 15)",
                 REPRO_LOC_THR_PCT, threshold_x(e, 1, 0.5), threshold_x(e, 1, 2.0), mx);
        wr_rp_claim_set(run, 16, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS,
                        "extreme/10 kN 45-75 %; loss-of-contact threshold rms/u0 0.4-0.65; "
                        "non-linear threshold (claim 15) below it",
                        why,
                        "extreme, 10 kN: %.1f %% of the time (%.1f-%.1f); loss of contact >= "
                        "%.0f %% from rms/u0 = %.2f; non-linear effects from %.2f",
                        k->st.loss_of_contact_percent.mean, k->st.loss_of_contact_percent.min,
                        k->st.loss_of_contact_percent.max, REPRO_LOC_THR_PCT, xloc, xnl);
        wr_rp_claim_values(run, 16, 4,
                           (const char *const[]){"loss_of_contact_extreme_10kN_percent",
                             "loc_threshold_rms_over_u0", "nl_threshold_rms_over_u0",
                             "loss_of_contact_max_percent"},
                           (const double[]){k->st.loss_of_contact_percent.mean, xloc, xnl, mx});
    }
    /* 17: abstract */
    {
        double good = 0; /* tread-braked and intermediate, W >= 25 kN */
        for (int s = 0; s < 2; s++)
            for (int l = load_ix(e, 25); l < REPRO_NLOADS; l++)
                if (e->cases[s][l].maxabs_mean > good) good = e->cases[s][l].maxabs_mean;
        double corr50 = 0;
        for (int l = load_ix(e, 50); l < REPRO_NLOADS; l++)
            if (e->cases[2][l].maxabs_mean > corr50) corr50 = e->cases[2][l].maxabs_mean;
        double corr25 = e->cases[2][load_ix(e, 25)].maxabs_mean;
        int ok = good < REPRO_SIG_DB && corr50 <= 2.0 && corr25 >= 3.0 && corr25 <= 5.0;
        snprintf(why, sizeof why,
                 "r.m.s. (>= 250 Hz) of the RECONSTRUCTED spectra: %.1f, %.1f, %.1f, %.1f um",
                 1e6 * e->rms250[0], 1e6 * e->rms250[1], 1e6 * e->rms250[2], 1e6 * e->rms250[3]);
        wr_rp_claim_set(run, 17, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS,
                        "spectra < 15 um at W >= 25 kN: every |dL| < 1 dB; corrugated: |dL| <= "
                        "2 dB at W >= 50 kN and 3-5 dB at 25 kN (mean over realisations)",
                        why,
                        "tread-braked and intermediate, W >= 25 kN: max |dL| %.2f dB; corrugated: "
                        "max |dL| %.2f dB at W >= 50 kN, %.2f dB at 25 kN",
                        good, corr50, corr25);
        wr_rp_claim_values(run, 17, 3,
                           (const char *const[]){"max_abs_dL_smooth_25kN_up_dB",
                             "max_abs_dL_corrugated_50kN_up_dB", "max_abs_dL_corrugated_25kN_dB"},
                           (const double[]){good, corr50, corr25});
    }
}

int wr_rp_random(repro_run *run, wr_error *err)
{
    int want11 = wr_rp_wanted(run, "fig11"), want12 = wr_rp_wanted(run, "fig12");
    int wantg = wr_rp_wanted(run, "fig13") || wr_rp_wanted(run, "fig14") ||
                wr_rp_wanted(run, "fig15");
    if (!want11 && !want12 && !wantg) return WR_OK;
    rand_env *e = calloc(1, sizeof *e);
    if (!e) return wr_error_set(err, WR_ENOMEM, "out of memory");
    int rc = compute(run, e, err);
    if (!rc) {
        claim11(run, e);
        if (want11) fig11(run, e);
        if (want12) {
            fig12(run, e);
            claims12(run, e);
        }
        if (wantg) {
            if (wr_rp_wanted(run, "fig13")) fig13(run, e);
            if (wr_rp_wanted(run, "fig14")) fig14(run, e);
            if (wr_rp_wanted(run, "fig15")) fig15(run, e);
            claims_grid(run, e);
        }
    }
    for (int s = 0; s < REPRO_NSPEC; s++)
        for (int l = 0; l < REPRO_NLOADS; l++) free(e->cases[s][l].res);
    free(e->first.hist);
    free(e->peak_over_W);
    wr_ss_destroy(e->ss);
    free(e);
    return rc;
}
