/*
 * The emission and the section 4 study of the binding interface (wrsim/api.h): `wrsim
 * emission` and `wrsim study` on the handle's settings, through the library routines the CLI
 * calls, so that the two give the same numbers:
 *   emission: wr_emission_rows_load (the eight CNOSSOS-EU rows by spec), wr_cnossos_emission
 *     (the Directive's source, wrsim/noise.h) and, non-linear, wr_model_emission_corrected on
 *     the handle's model (dL_F = L_F,NL - L_F,L added to the roughness, TM 852 Fig. 14);
 *   study: wr_random_spectrum_list (the spectra), then wr_random_study_model (one rigid fixed
 *     wheel: the cases in SIMD lanes) or, with wheel settings, wr_model_random_study (a model
 *     per case from the handle's spec, every wheel at the case's load).
 * Results are numbers in the order of fixed key and column lists (NAN where the CLI prints
 * nothing or null) and JSON text for what is text (row sources and descriptions, spectrum
 * names). No computation of its own beyond arranging them.
 */
#include "wrsim/api.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim.h"
#include "api/api_internal.h"

/* ---- JSON text out --------------------------------------------------------------------- */

/* o printed into text (cap bytes; WR_EINVAL naming what when too small); o is freed. */
static int json_out(cJSON *o, const char *what, char *text, size_t cap, wr_error *err)
{
    char *t = o ? cJSON_PrintUnformatted(o) : NULL;
    cJSON_Delete(o);
    if (!t) return wr_error_set(err, WR_ENOMEM, "%s: out of memory for its text", what);
    const size_t n = strlen(t) + 1;
    int rc = WR_OK;
    if (!text || n > cap)
        rc = wr_error_set(err, WR_EINVAL, "%s: its text needs %zu bytes, room for %zu", what, n,
                          cap);
    else
        memcpy(text, t, n);
    free(t);
    return rc;
}

/* ---- emission ------------------------------------------------------------------------------ */

/* The rows by the CLI's options, in the order of the rows argument and of the JSON. */
static const char *const EMISSION_ROWS[] = {
    "wheel-roughness", "rail-roughness", "contact-filter", "vehicle-transfer", "track-transfer",
    "impact",          "superstructure-transfer", "bridge"};
#define NEMROWS ((int)(sizeof EMISSION_ROWS / sizeof *EMISSION_ROWS))

static const char *const EMISSION_KEYS[] = {
    "speed_m_s", "speed_km_h", "axles", "impact_joint_density_per_100m", "flow_veh_h",
    "lw_track_dBA_re_1pW", "lw_vehicle_dBA_re_1pW", "lw_superstructure_dBA_re_1pW",
    "lw_bridge_dBA_re_1pW", "lw_per_metre_dBA_re_1pW_m", "lw_rolling_linear_dBA_re_1pW",
    "lw_rolling_dBA_re_1pW", "has_impact", "has_superstructure", "has_bridge", "has_flow",
    "nonlinear", "n_held",
    /* the non-linear correction (NAN without it): the CLI's "nonlinear" object */
    "nonlinear.wheels_per_rail", "nonlinear.load_N", "nonlinear.realisations",
    "nonlinear.first_seed", "nonlinear.max_abs_delta_LF_dB", "nonlinear.max_abs_delta_LF_f_Hz",
    "nonlinear.threshold_dB", "nonlinear.linear_adequate", "nonlinear.rms_roughness_m",
    "nonlinear.u0_m", "nonlinear.rms_over_u0", "nonlinear.rms_u0_threshold",
    "nonlinear.rms_criterion_linear", "nonlinear.loss_of_contact_percent",
    "nonlinear.max_force_over_load"};
#define NEMKEYS ((int)(sizeof EMISSION_KEYS / sizeof *EMISSION_KEYS))
#define NEMNL 15 /* the keys of the non-linear correction, the last ones */

static const char *const EMISSION_COLS[] = {
    "f_Hz", "roughness_total_dB_re_1um", "lw_track_dB_re_1pW", "lw_vehicle_dB_re_1pW",
    "lw_superstructure_dB_re_1pW", "lw_bridge_dB_re_1pW", "lw_per_metre_dB_re_1pW_m",
    "roughness_linear_dB_re_1um", "lw_rolling_linear_dB_re_1pW", "delta_LF_dB",
    "delta_LF_p05_dB", "delta_LF_p95_dB", "lw_rolling_dB_re_1pW"};
#define NEMCOLS ((int)(sizeof EMISSION_COLS / sizeof *EMISSION_COLS))

int wr_api_emission_nrows(void) { return NEMROWS; }
const char *wr_api_emission_row(int i) { return i >= 0 && i < NEMROWS ? EMISSION_ROWS[i] : NULL; }
int wr_api_emission_nkeys(void) { return NEMKEYS; }
const char *wr_api_emission_key(int i) { return i >= 0 && i < NEMKEYS ? EMISSION_KEYS[i] : NULL; }
int wr_api_emission_ncols(void) { return NEMCOLS; }
const char *wr_api_emission_col(int j) { return j >= 0 && j < NEMCOLS ? EMISSION_COLS[j] : NULL; }

/* The correction on the handle's model with its synthesis settings (the CLI's --nonlinear). */
static int emission_nl(wr_api *a, const wr_cnossos_input *in, const wr_cnossos_result *lin,
                       double threshold_dB, double fmax_Hz, wr_cnossos_result *res,
                       wr_noise_nl_result *nl, wr_error *err)
{
    wr_api_random_settings rs;
    const wr_model *m;
    int rc;
    if ((rc = wr_api_random_settings_get(a, &rs, err)) ||
        (rc = wr_api_model_get(a, NAN, &m, err)))
        return rc;
    wr_noise_nl_params np;
    wr_noise_nl_params_default(&np);
    np.random = rs.rp; /* the step; the model's mass and load */
    np.synth = rs.synth;
    np.nreal = rs.nreal;
    np.threshold_dB = threshold_dB;
    np.fmax_Hz = fmax_Hz;
    return wr_model_emission_corrected(m, in, lin, &np, res, nl, err);
}

/* The keys and per-band columns of the result (lin: the linear emission; nl NULL: none). */
static void emission_numbers(const wr_cnossos_input *in, const wr_cnossos_result *lin,
                             const wr_cnossos_result *r, const wr_noise_nl_result *nl,
                             double *values, double *bands)
{
    const double v[NEMKEYS - NEMNL] = {
        in->speed_m_s, 3.6 * in->speed_m_s, in->axles, r->impact_joint_density_per_100m,
        r->has_flow ? in->flow_veh_h : (double)NAN, r->lw_track_dBA, r->lw_vehicle_dBA,
        r->has_superstructure ? r->lw_superstructure_dBA : (double)NAN,
        r->has_bridge ? r->lw_bridge_dBA : (double)NAN,
        r->has_flow ? r->lw_per_metre_dBA : (double)NAN, nl ? lin->lw_rolling_dBA : (double)NAN,
        r->lw_rolling_dBA, r->has_impact, r->has_superstructure, r->has_bridge, r->has_flow,
        nl != NULL, lin->n_held};
    memcpy(values, v, sizeof v);
    double *w = values + NEMKEYS - NEMNL;
    for (int k = 0; k < NEMNL; k++) w[k] = NAN;
    if (nl) {
        const double q[NEMNL] = {
            1, nl->load_N, nl->nreal, nl->first_seed, nl->max_abs_delta_dB,
            nl->max_abs_delta_f_Hz, nl->threshold_dB, nl->linear_adequate, nl->rms_roughness_m,
            nl->u0_m, nl->rms_over_u0, nl->rms_u0_threshold, nl->rms_criterion_linear,
            nl->loss_of_contact_percent, nl->max_force_over_load};
        memcpy(w, q, sizeof q);
    }
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        const double c[NEMCOLS] = {
            r->f_nominal_Hz[j], r->roughness_total_dB[j], r->lw_track_dB[j], r->lw_vehicle_dB[j],
            r->lw_superstructure_dB[j], r->lw_bridge_dB[j], r->lw_per_metre_dB[j],
            nl ? lin->roughness_total_dB[j] : (double)NAN,
            nl ? lin->lw_rolling_dB[j] : (double)NAN, nl ? nl->delta_dB[j] : (double)NAN,
            nl ? nl->delta_spread_dB[j].p05 : (double)NAN,
            nl ? nl->delta_spread_dB[j].p95 : (double)NAN, r->lw_rolling_dB[j]};
        memcpy(bands + (size_t)j * NEMCOLS, c, sizeof c);
    }
}

/* {"interpolation": .., "<row>": {"source": .., "description": ..}, ..} (the rows given). */
static int emission_text(const wr_cnossos_input *in, char *text, size_t cap, wr_error *err)
{
    const wr_cnossos_row *const row[NEMROWS] = {
        in->wheel_roughness, in->rail_roughness, in->contact_filter, in->vehicle_transfer,
        in->track_transfer,  in->impact,         in->superstructure, in->bridge};
    cJSON *o = cJSON_CreateObject();
    int ok = o && cJSON_AddStringToObject(o, "interpolation", in->interp == WR_CNOSSOS_INTERP_LEVEL
                                                                  ? "level" : "energy");
    for (int i = 0; ok && i < NEMROWS; i++) {
        if (!row[i]) continue;
        char key[32];
        size_t k = 0;
        for (const char *c = EMISSION_ROWS[i]; *c && k + 1 < sizeof key; c++)
            key[k++] = *c == '-' ? '_' : *c; /* the JSON's name of the option */
        key[k] = '\0';
        cJSON *r = cJSON_AddObjectToObject(o, key);
        ok = r && cJSON_AddStringToObject(r, "source", row[i]->source) &&
             cJSON_AddStringToObject(r, "description", row[i]->description);
    }
    if (!ok) {
        cJSON_Delete(o);
        o = NULL;
    }
    return json_out(o, "emission", text, cap, err);
}

int wr_api_emission(wr_api *a, double speed_m_s, double axles, const char *const *rows,
                    double joint_density_per_100m, double flow_veh_h, const char *interp,
                    int nonlinear, double threshold_dB, double fmax_Hz, double *values,
                    double *bands, char *text, size_t cap, wr_error *err)
{
    wr_api_study_begin(a);
    if (wr_api_wheels_given(a))
        return wr_error_set(err, WR_EINVAL, "emission: the wheel settings (wheels, moving, "
                            "wheel-modes, suspension, ...) do not apply: the non-linear "
                            "correction runs one wheel on the rail");
    wr_emission_spec es;
    wr_emission_spec_default(&es);
    const char **spec[NEMROWS] = {&es.wheel_roughness, &es.rail_roughness, &es.contact_filter,
                                  &es.vehicle_transfer, &es.track_transfer, &es.impact,
                                  &es.superstructure_transfer, &es.bridge};
    for (int i = 0; rows && i < NEMROWS; i++)
        if (rows[i]) *spec[i] = rows[i];
    if (interp) es.interp = interp;
    wr_cnossos_input in;
    wr_cnossos_input_default(&in);
    in.speed_m_s = speed_m_s;
    in.axles = axles;
    in.joint_density_per_100m = joint_density_per_100m;
    in.flow_veh_h = flow_veh_h;
    wr_cnossos_row rowbuf[WR_CNOSSOS_NTABLES];
    wr_cnossos_result lin, res;
    wr_noise_nl_result nl;
    int rc;
    if ((rc = wr_emission_rows_load(&es, rowbuf, &in, err)) ||
        (rc = wr_cnossos_emission(&in, &lin, err)))
        return rc;
    res = lin;
    if (nonlinear && (rc = emission_nl(a, &in, &lin, threshold_dB, fmax_Hz, &res, &nl, err)))
        return rc;
    if ((rc = emission_text(&in, text, cap, err))) return rc;
    emission_numbers(&in, &lin, &res, nonlinear ? &nl : NULL, values, bands);
    return WR_OK;
}

/* ---- the section 4 study ------------------------------------------------------------------- */

#define SPREAD(k) \
    k "_spread_mean", k "_spread_min", k "_spread_max", k "_spread_p05", k "_spread_p95"
static const char *const STUDY_COLS[] = {
    "case", "wheel", "spectrum", "speed_m_s", "load_N", "rms_roughness_m", "u0_m",
    "rms_over_u0", "mean_abs_diff_dB", "loss_of_contact_percent", "max_force_over_load",
    "max_abs_diff_dB", "f_max_abs_diff_Hz", "separations", "transient_periods",
    "transient_converged", "seed", "realisations", "status", "position_m",
    "rms_dynamic_force_N", "sleeper_passing_Hz", "sleeper_passing_1_N",
    SPREAD("mean_abs_diff_dB"), SPREAD("loss_of_contact_percent"),
    SPREAD("max_force_over_load")};
#undef SPREAD
#define NSTUDYCOLS ((int)(sizeof STUDY_COLS / sizeof *STUDY_COLS))
#define NSPREADCOLS 15 /* the spreads, the last columns */
#define NSTUDYBCOLS 22 /* the band columns: those of wr_api_random_col */

int wr_api_study_ncols(void) { return NSTUDYCOLS; }
const char *wr_api_study_col(int j) { return j >= 0 && j < NSTUDYCOLS ? STUDY_COLS[j] : NULL; }

/* The spread's five numbers (s NULL: NAN). */
static void spread5(double *v, const wr_spread *s)
{
    const wr_spread none = {NAN, NAN, NAN, NAN, NAN};
    if (!s) s = &none;
    const double x[5] = {s->mean, s->min, s->max, s->p05, s->p95};
    memcpy(v, x, sizeof x);
}

/* Row (c N + j): wheel j's first realisation r of case k (its spreads: wheel 1's, st). */
static void study_row(double *row, int c, int j, const wr_random_case *k, const wr_random_result *r,
                      const wr_random_stats *st, const wr_model_sleeper_passing *sp, double pos_m,
                      double speed_m_s, uint32_t seed, int nreal)
{
    double fw, worst = wr_random_result_max_abs_diff(r, &fw);
    const double v[NSTUDYCOLS - NSPREADCOLS] = {
        c, j + 1, k->spectrum, speed_m_s, k->load_N, r->rms_roughness_m, r->u0_m,
        r->rms_over_u0, r->mean_abs_diff_dB, 100 * r->nl.loss_of_contact_fraction,
        r->max_force_over_load, worst, fw, (double)r->nl.separations, r->transient_periods,
        r->nl.transient_converged && r->lin.transient_converged, seed, nreal, k->status, pos_m,
        r->nl.rms_dynamic_force_N, sp && sp->valid ? sp->sleeper_passing_Hz : (double)NAN,
        sp && sp->valid && sp->n_harm > 0 ? sp->harm[0].amplitude_N : (double)NAN};
    memcpy(row, v, sizeof v);
    double *w = row + NSTUDYCOLS - NSPREADCOLS;
    const int have = st != NULL && nreal > 1;
    spread5(w, have ? &st->mean_abs_diff_dB : NULL);
    spread5(w + 5, have ? &st->loss_of_contact_percent : NULL);
    spread5(w + 10, have ? &st->max_force_over_load : NULL);
}

/* Case k's bands (wheel 1's first realisation, the spread over the realisations when nreal > 1)
 * in the columns of wr_api_random_col. */
static void study_bands(double *out, const wr_random_case *k, int nreal)
{
    const wr_random_result *q = &k->first;
    const wr_random_stats *st = &k->stats;
    for (int b = 0; b < q->bands.n; b++) {
        double *row = out + (size_t)b * NSTUDYBCOLS;
        const double c[7] = {q->bands.band[b].nominal_Hz, q->bands.band[b].centre_Hz,
                             q->nl.level_dB[b], q->lin.level_dB[b], q->level_eq1_dB[b],
                             q->diff_dB[b], q->roughness_level_dB[b]};
        memcpy(row, c, sizeof c);
        spread5(row + 7, nreal > 1 ? &st->level_nl_dB[b] : NULL);
        spread5(row + 12, nreal > 1 ? &st->level_lin_dB[b] : NULL);
        spread5(row + 17, nreal > 1 ? &st->diff_dB[b] : NULL);
    }
}

/* {"seed_first", "seed_last", "realisations", "df_Hz", "fs_Hz", "spectra": [{"name",
 * "speed_m_s", "reconstructed_tm852_spectrum"}]}: the provenance of the CLI's study.json. */
static int study_text(const wr_random_grid *g, const wr_random_spectrum_info *info, char *text,
                      size_t cap, wr_error *err)
{
    cJSON *o = cJSON_CreateObject(), *list = NULL;
    int ok = o && cJSON_AddNumberToObject(o, "seed_first", g->synth.seed) &&
             cJSON_AddNumberToObject(o, "seed_last",
                                     (double)g->synth.seed + (g->nrealisations - 1)) &&
             cJSON_AddNumberToObject(o, "realisations", g->nrealisations) &&
             cJSON_AddNumberToObject(o, "df_Hz", g->synth.df_Hz) &&
             cJSON_AddNumberToObject(o, "fs_Hz", g->synth.fs_Hz) &&
             (list = cJSON_AddArrayToObject(o, "spectra"));
    for (int s = 0; ok && s < g->nspectra; s++) {
        cJSON *e = cJSON_CreateObject();
        ok = e && cJSON_AddItemToArray(list, e) &&
             cJSON_AddStringToObject(e, "name", info[s].name) &&
             (isnan(info[s].speed_m_s)
                  ? cJSON_AddNullToObject(e, "speed_m_s")
                  : cJSON_AddNumberToObject(e, "speed_m_s", info[s].speed_m_s)) &&
             cJSON_AddBoolToObject(e, "reconstructed_tm852_spectrum",
                                   wr_random_spectrum_tm852(info[s].name));
    }
    if (!ok) {
        cJSON_Delete(o);
        o = NULL;
    }
    return json_out(o, "study", text, cap, err);
}

/* The grid on the handle's wheels: a model per case from its spec, spectrum s at the speed
 * speed_m_s (NAN: its own); every wheel's first realisation and sleeper passing. */
static int study_wheels(wr_api *a, const wr_random_params *rp, const wr_random_grid *g0,
                        const wr_random_spectrum_info *info, double speed_m_s,
                        wr_random_case *cases, wr_random_result **res,
                        wr_model_sleeper_passing **sp, wr_model_spec *ms, wr_error *err)
{
    wr_track *track = NULL;
    int rc = wr_api_model_spec_get(a, speed_m_s, &track, ms, err);
    const size_t n = (size_t)g0->nspectra * (size_t)g0->nloads * (size_t)(rc ? 0 : ms->n_wheels);
    double V[WR_SPECTRUM_LIST_MAX];
    for (int s = 0; s < g0->nspectra; s++) V[s] = isnan(speed_m_s) ? info[s].speed_m_s : speed_m_s;
    wr_random_grid g = *g0;
    g.speeds_m_s = V;
    if (!rc && (!(*res = calloc(n, sizeof **res)) || !(*sp = calloc(n, sizeof **sp))))
        rc = wr_error_set(err, WR_ENOMEM, "out of memory for %zu wheels' results", n);
    if (!rc) rc = wr_model_random_study(ms, rp, &g, NULL, NULL, cases, *res, *sp, err);
    wr_track_destroy(track);
    return rc;
}

/* The table rows, the bands and the text of a finished study (N wheels; res, sp: N > 1). */
static int study_out(const wr_random_grid *g, const wr_random_spectrum_info *info,
                     const wr_random_case *cases, int N, const wr_random_result *res,
                     const wr_model_sleeper_passing *sp, const wr_model_spec *ms, double *rows,
                     size_t rows_cap, double *bands, size_t bands_cap, int *n_bands, char *text,
                     size_t text_cap, wr_error *err)
{
    const int ncase = g->nspectra * g->nloads, nb = cases[0].first.bands.n;
    *n_bands = nb;
    if (rows_cap < (size_t)ncase * (size_t)N * NSTUDYCOLS ||
        bands_cap < (size_t)ncase * (size_t)nb * NSTUDYBCOLS)
        return wr_error_set(err, WR_EINVAL, "study: %d cases x %d wheels of %d columns and %d "
                            "bands of %d, room for %zu and %zu values", ncase, N, NSTUDYCOLS, nb,
                            NSTUDYBCOLS, rows_cap, bands_cap);
    for (int c = 0; c < ncase; c++) {
        const wr_random_case *k = &cases[c];
        const double V = info[k->spectrum].speed_m_s;
        for (int j = 0; j < N; j++) {
            const size_t i = (size_t)c * N + j;
            study_row(rows + i * NSTUDYCOLS, c, j, k, N > 1 ? &res[i] : &k->first,
                      j == 0 ? &k->stats : NULL, N > 1 ? &sp[i] : NULL,
                      N > 1 ? ms->position_m[j] - ms->position_m[0] : 0.0, V, g->synth.seed,
                      g->nrealisations);
        }
        study_bands(bands + (size_t)c * nb * NSTUDYBCOLS, k, g->nrealisations);
    }
    return study_text(g, info, text, text_cap, err);
}

/* The grid of the settings: spectra, loads (distinct), synthesis, realisations, duration. */
static int study_grid(wr_api *a, const char *spectra, int nloads, const double *loads_N,
                      double speed_m_s, wr_band_spectrum *bs, wr_random_spectrum_info *info,
                      wr_random_params *rp, wr_random_grid *g, wr_error *err)
{
    wr_api_random_settings rs;
    int rc, ns = 0;
    if (!loads_N || nloads <= 0) {
        loads_N = wr_tm852_loads_N();
        nloads = WR_TM852_NLOADS;
    }
    for (int l = 0; l < nloads; l++)
        for (int k = 0; k < l; k++)
            if (loads_N[l] == loads_N[k])
                return wr_error_set(err, WR_EINVAL, "loads: %g N given twice", loads_N[l]);
    if ((rc = wr_api_random_settings_get(a, &rs, err))) return rc;
    *rp = rs.rp;
    if (!isnan(rs.duration_s)) {
        if (!(rs.duration_s > 0 && isfinite(rs.duration_s)))
            return wr_error_set(err, WR_EINVAL, "duration %g s: must be positive", rs.duration_s);
        /* the duration counted in periods of 1/df, as wrsim study rounds it */
        rp->analysis_periods = wr_random_analysis_periods(rs.duration_s * rs.synth.df_Hz, 1.0);
    }
    char tm852[128] = ""; /* the default: TM 852's four Fig. 11 spectra, as the CLI's */
    for (int i = 0; i < 4; i++)
        snprintf(tm852 + strlen(tm852), sizeof tm852 - strlen(tm852), "%s%s", i ? "," : "",
                 wr_tm852_spectrum_name(i));
    if ((rc = wr_random_spectrum_list(spectra ? spectra : tm852, NULL, speed_m_s, 50, 5000,
                                      WR_SPECTRUM_LIST_MAX, bs, info, &ns, err)))
        return rc;
    wr_random_grid_default(g);
    g->spectra = bs;
    g->nspectra = ns;
    g->loads_N = loads_N;
    g->nloads = nloads;
    g->synth = rs.synth;
    g->nrealisations = rs.nreal;
    return wr_random_grid_check(g, err);
}

int wr_api_study(wr_api *a, const char *spectra, int nloads, const double *loads_N,
                 double speed_m_s, double *rows, size_t rows_cap, double *bands,
                 size_t bands_cap, int *n_cases, int *n_wheels, int *n_bands, char *text,
                 size_t text_cap, wr_error *err)
{
    wr_band_spectrum bs[WR_SPECTRUM_LIST_MAX];
    wr_random_spectrum_info info[WR_SPECTRUM_LIST_MAX];
    wr_random_params rp;
    wr_random_grid g;
    wr_random_case *cases = NULL;
    wr_random_result *res = NULL;
    wr_model_sleeper_passing *sp = NULL;
    wr_model_spec ms;
    const wr_model *m;
    int rc, N = 1;
    wr_api_study_begin(a);
    *n_cases = *n_wheels = *n_bands = 0;
    if ((rc = study_grid(a, spectra, nloads, loads_N, speed_m_s, bs, info, &rp, &g, err)))
        return rc;
    const int ncase = g.nspectra * g.nloads;
    if (!(cases = calloc((size_t)ncase, sizeof *cases)))
        return wr_error_set(err, WR_ENOMEM, "out of memory for %d cases", ncase);
    if (wr_api_wheels_given(a)) { /* the CLI's multibody study */
        rc = study_wheels(a, &rp, &g, info, speed_m_s, cases, &res, &sp, &ms, err);
        if (!rc) N = ms.n_wheels;
    } else if (!(rc = wr_api_model_get(a, NAN, &m, err))) { /* one wheel: the lanes */
        rc = wr_random_study_model(m, &rp, &g, NULL, NULL, cases, err);
    }
    if (!rc) rc = study_out(&g, info, cases, N, res, sp, &ms, rows, rows_cap, bands, bands_cap,
                            n_bands, text, text_cap, err);
    if (!rc) {
        *n_cases = ncase;
        *n_wheels = N;
    }
    free(cases);
    free(res);
    free(sp);
    return rc;
}
