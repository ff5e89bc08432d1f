/*
 * The impact and the threshold of the binding interface (wrsim/api.h): `wrsim impact` and
 * `wrsim threshold` on the handle's model and settings, through the library routines the CLI
 * calls, so that the two give the same numbers and refuse the same inputs:
 *   impact: wr_impact_from_options (the CLI's --flat, --rounded, --depth, --joint, --dip,
 *     --joint-density, --wheel-radius, --speed and their rules), the contact filter row
 *     (wr_cnossos_row_load), wr_model_impact_run on the handle's model (its law, or the tangent
 *     with contact = linear; its track and eq. (1) receptance), wr_impact_description;
 *   threshold: wr_threshold_study_from_options (the CLI's --quantity, --over, --level, the
 *     scan, the roughness options and their rules), then wr_threshold_study_run on the model.
 * The study's own options are parameters by the CLI's names (NAN: not given, the CLI's
 * default), not settings of the handle: several of them share a setting's name with another
 * meaning or default (tol, tail, speed). Results are numbers in the order of fixed key lists
 * (NAN where the CLI prints null) and band rows. No computation of its own beyond arranging
 * them.
 */
#include "wrsim/api.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim.h"
#include "api/api_internal.h"

#define COUNT(a) ((int)(sizeof a / sizeof *a))
#define NAME(a, i) ((i) >= 0 && (i) < COUNT(a) ? (a)[i] : NULL)

/* ---- impact ------------------------------------------------------------------------------ */

static const char *const IMPACT_PARAMS[] = {"flat", "rounded", "depth", "joint-density",
                                            "wheel-radius", "speed", "tail"};
static const char *const IMPACT_KEYS[] = {
    "speed_m_s", "load_N", "impacts_per_100m", "rate_per_s", "max_force_N",
    "max_force_over_load", "min_force_N", "loss_of_contact_s", "separations", "dt_s"};
static const char *const IMPACT_COLS[] = {"f_Hz", "force_level_dB_re_1N", "energy_N2s",
                                          "transfer_dB_re_1N_m", "roughness_eq_dB_re_1um"};
static const char *const IMPACT_LCOLS[] = {"lambda_mm", "f_image_Hz",
                                           "roughness_eq_single_dB_re_1um", "computed"};
enum { IP_FLAT, IP_ROUNDED, IP_DEPTH, IP_DENSITY, IP_RADIUS, IP_SPEED, IP_TAIL };

int wr_api_impact_nparams(void) { return COUNT(IMPACT_PARAMS); }
const char *wr_api_impact_param(int i) { return NAME(IMPACT_PARAMS, i); }
int wr_api_impact_nkeys(void) { return COUNT(IMPACT_KEYS); }
const char *wr_api_impact_key(int i) { return NAME(IMPACT_KEYS, i); }
int wr_api_impact_nbands(void) { return WR_CNOSSOS_NFREQ; }
int wr_api_impact_ncols(void) { return COUNT(IMPACT_COLS); }
const char *wr_api_impact_col(int j) { return NAME(IMPACT_COLS, j); }
int wr_api_impact_nlambda(void) { return WR_CNOSSOS_NLAMBDA; }
int wr_api_impact_nlcols(void) { return COUNT(IMPACT_LCOLS); }
const char *wr_api_impact_lcol(int j) { return NAME(IMPACT_LCOLS, j); }

/* The impact options of the parameters (NAN: not given) and the texts. */
static int impact_options(const double *p, const char *joint, const char *dip,
                          wr_impact_options *o, wr_error *err)
{
    wr_impact_options_default(o);
    const double r = p[IP_ROUNDED];
    if (!isnan(r) && r != 0.0 && r != 1.0)
        return wr_error_set(err, WR_EINVAL, "rounded = %g: 0 or 1 (a flag)", r);
    o->flat_m = p[IP_FLAT];
    o->rounded = r == 1.0;
    o->depth_m = p[IP_DEPTH];
    o->joint = joint;
    o->dip = dip;
    o->joint_density_per_100m = p[IP_DENSITY];
    if (!isnan(p[IP_RADIUS])) o->wheel_radius_m = p[IP_RADIUS];
    o->speed_m_s = p[IP_SPEED];
    return WR_OK;
}

/* The result as the keys and the two band tables of `wrsim impact --json`. */
static void impact_numbers(const wr_impact_result *r, double *values, double *bands,
                           double *lambda_bands)
{
    const double v[] = {r->speed_m_s,  r->load_N,         r->density_per_100m,
                        r->rate_per_s, r->max_force_N,    r->max_force_over_load,
                        r->min_force_N, r->loss_of_contact_s, (double)r->separations,
                        r->dt_s};
    memcpy(values, v, sizeof v);
    for (int j = 0; bands && j < WR_CNOSSOS_NFREQ; j++) {
        const double b[] = {r->f_nominal_Hz[j], r->force_level_dB[j], r->energy_N2s[j],
                            r->transfer_dB[j], r->roughness_eq_dB[j]};
        memcpy(bands + (size_t)j * COUNT(IMPACT_COLS), b, sizeof b);
    }
    for (int i = 0; lambda_bands && i < WR_CNOSSOS_NLAMBDA; i++) {
        const double l[] = {wr_cnossos_lambda_nominal_mm(i), r->speed_m_s / wr_cnossos_lambda_m(i),
                            r->roughness_eq_lambda_dB[i], r->lambda_computed[i] ? 1.0 : 0.0};
        memcpy(lambda_bands + (size_t)i * COUNT(IMPACT_LCOLS), l, sizeof l);
    }
}

int wr_api_impact(wr_api *a, const double *params, const char *joint, const char *dip,
                  const char *contact_filter, double *values, double *bands,
                  double *lambda_bands, char *description, size_t cap, wr_error *err)
{
    wr_api_study_begin(a);
    if (!params || !values)
        return wr_error_set(err, WR_EINVAL, "impact: no parameters or no room for the values");
    wr_impact_options o;
    wr_impact imp;
    int rc;
    if ((rc = impact_options(params, joint, dip, &o, err)) ||
        (rc = wr_impact_from_options(&o, &imp, err)))
        return rc;
    wr_cnossos_row A3;
    wr_error e = {0};
    if (contact_filter &&
        wr_cnossos_row_load(WR_CNOSSOS_CONTACT_FILTER, contact_filter, NULL, &A3, &e))
        return wr_error_set(err, e.status, "--contact-filter: %s", e.msg);
    wr_impact_params ip;
    wr_impact_params_default(&ip);
    if (!isnan(params[IP_TAIL])) ip.tail_s = params[IP_TAIL];
    const char *contact;
    wr_api_model_settings_get(a, &ip.sim, &contact); /* the step; the model's mass and load */
    const wr_model *m;
    wr_impact_result r;
    if ((rc = wr_api_model_get(a, NAN, &m, err)) ||
        (rc = wr_model_impact_run(m, !strcmp(contact, "linear"), &ip, &imp,
                                  contact_filter ? A3.value_dB : NULL, &r, err)))
        return rc;
    impact_numbers(&r, values, bands, lambda_bands);
    if (description) wr_impact_description(&imp, r.load_N, description, cap);
    return WR_OK;
}

/* ---- threshold ------------------------------------------------------------------------- */

static const char *const THRESHOLD_PARAMS[] = {
    "level", "from", "to", "scan-points", "tol", "max-runs", "freq", "wavelength", "amplitude",
    "amp-scale", "speed", "seed", "fs", "df", "t-max"};
static const char *const THRESHOLD_KEYS[] = {
    "level", "found", "bracket_lo", "bracket_hi", "value", "measure_lo", "measure_hi",
    "scan_from", "scan_to", "tol_rel", "holds_above", "runs", "scan_runs", "simulations"};
static const char *const THRESHOLD_TEXTS[] = {"quantity", "over", "unit", "roughness",
                                              "level_unit"};
enum { TP_LEVEL, TP_FROM, TP_TO, TP_SCAN, TP_TOL, TP_MAXRUNS, TP_FREQ, TP_WAVELENGTH,
       TP_AMPLITUDE, TP_SCALE, TP_SPEED, TP_SEED, TP_FS, TP_DF, TP_TMAX };

int wr_api_threshold_nparams(void) { return COUNT(THRESHOLD_PARAMS); }
const char *wr_api_threshold_param(int i) { return NAME(THRESHOLD_PARAMS, i); }
int wr_api_threshold_nkeys(void) { return COUNT(THRESHOLD_KEYS); }
const char *wr_api_threshold_key(int i) { return NAME(THRESHOLD_KEYS, i); }
int wr_api_threshold_ntexts(void) { return COUNT(THRESHOLD_TEXTS); }
const char *wr_api_threshold_text(int i) { return NAME(THRESHOLD_TEXTS, i); }

/* An integer parameter (NAN: *v kept). */
static int int_param(const double *p, int k, int *v, wr_error *err)
{
    if (isnan(p[k])) return WR_OK;
    if (!(p[k] == floor(p[k]) && fabs(p[k]) <= 1e9))
        return wr_error_set(err, WR_EINVAL, "%s = %g: must be an integer", THRESHOLD_PARAMS[k],
                            p[k]);
    *v = (int)p[k];
    return WR_OK;
}

/* The study of the parameters and texts, checked as the CLI checks its options (the model's
 * own checks come with the run). */
static int threshold_study(const double *p, const char *quantity, const char *over,
                           const char *spectrum, const char *contact, wr_threshold_study *st,
                           wr_error *err)
{
    wr_threshold_options o;
    wr_threshold_options_default(&o);
    o.quantity = quantity;
    o.over = over;
    o.spectrum = spectrum;
    o.contact = contact;
    o.level = p[TP_LEVEL];
    o.search.from = p[TP_FROM];
    o.search.to = p[TP_TO];
    if (!isnan(p[TP_TOL])) o.search.rel_tol = p[TP_TOL];
    int rc;
    if ((rc = int_param(p, TP_SCAN, &o.search.scan_points, err)) ||
        (rc = int_param(p, TP_MAXRUNS, &o.search.max_runs, err)))
        return rc;
    o.freq_Hz = p[TP_FREQ];
    o.wavelength_m = p[TP_WAVELENGTH];
    o.amplitude_m = p[TP_AMPLITUDE];
    if (!isnan(p[TP_SCALE])) o.amp_scale = p[TP_SCALE];
    o.speed_m_s = p[TP_SPEED];
    for (int k = TP_DF; k >= TP_SEED; k--)
        if (!isnan(p[k])) o.synth_option = THRESHOLD_PARAMS[k];
    wr_threshold_study_default(st);
    if ((rc = wr_threshold_study_from_options(&o, st, err))) return rc;
    if (!isnan(p[TP_TMAX])) st->harmonic.t_max_s = p[TP_TMAX];
    if (!st->random) return WR_OK;
    const double seed = isnan(p[TP_SEED]) ? 1.0 : p[TP_SEED];
    if (!(seed >= 0 && seed <= 4294967295.0 && seed == floor(seed)))
        return wr_error_set(err, WR_EINVAL, "--seed %g: must be an integer 0..4294967295", seed);
    st->synth.seed = (uint32_t)seed;
    if (!isnan(p[TP_FS])) st->synth.fs_Hz = p[TP_FS];
    if (!isnan(p[TP_DF])) st->synth.df_Hz = p[TP_DF];
    return wr_synth_params_check(&st->synth, err);
}

int wr_api_threshold(wr_api *a, const char *quantity, const char *over, const char *spectrum,
                     const double *params, double *values, const char **texts, wr_error *err)
{
    wr_api_study_begin(a);
    if (!params || !values)
        return wr_error_set(err, WR_EINVAL, "threshold: no parameters or no room for the values");
    wr_threshold_study st;
    wr_sim_params sim;
    const char *contact;
    wr_api_model_settings_get(a, &sim, &contact);
    int rc = threshold_study(params, quantity, over, spectrum, contact, &st, err);
    if (rc) return rc;
    st.harmonic.sim = sim; /* the step; the model's mass and load */
    st.random_params.sim = sim;
    const wr_model *m;
    if ((rc = wr_api_model_get(a, NAN, &m, err))) return rc;
    wr_threshold_study_result *res = malloc(sizeof *res);
    if (!res) return wr_error_set(err, WR_ENOMEM, "threshold: out of memory for the result");
    /* the handle's own model: over the load the study sets its load and restores it */
    rc = wr_threshold_study_run((wr_model *)(uintptr_t)m, &st, res, err);
    if (rc) wr_api_model_invalidate(a); /* a failed run over the load may not have restored it */
    const wr_threshold_result *r = &res->bracket;
    const double nan = NAN, f = r->found;
    const double v[] = {st.level, f, f ? r->lo : nan, f ? r->hi : nan, f ? r->value : nan,
                        f ? r->g_lo : nan, f ? r->g_hi : nan, res->search.from, res->search.to,
                        res->search.rel_tol, f && r->holds_above, r->runs, r->scan_runs,
                        res->simulations};
    if (!rc) memcpy(values, v, sizeof v);
    const char *t[] = {wr_threshold_study_quantity_name(st.quantity),
                       wr_threshold_study_over_name(st.over), res->unit,
                       st.random ? "random" : "harmonic", res->level_unit};
    if (!rc && texts) memcpy(texts, t, sizeof t);
    free(res);
    return rc;
}
