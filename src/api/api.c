/*
 * The flat binding interface (wrsim/api.h): settings by name, the model chain of the CLI
 * (track receptance -> rational fit -> state space -> track ops; Hertz law and its tangent
 * linearisation about W, eq. 8), and the harmonic, random and roughness studies returning
 * numbers in the order of fixed key lists.
 *
 * The chain mirrors cli/model.c and cli/track_opts.c (same defaults, same fit orders: invfreqs
 * m = 3, n = 4 for the continuous track and measured CSV, vector fitting with 16 poles for the
 * discrete track) so that a binding and `wrsim` give the same numbers for the same settings;
 * issue 10 part 1 (wr_model) is to make the CLI build its model through one library routine.
 */
#include "wrsim/api.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "wrsim.h"

#define TEXT_MAX 4096

struct wr_api {
    /* model settings (CLI names in the table below) */
    wr_sim_params sim;
    double C_H;
    char contact[16], track[TEXT_MAX], rail[64], beam[32], position[64], fit_method[16];
    double rail_eta;
    int layers;
    wr_foundation fdn;
    double d_m;
    int fit_num, fit_den, fit_points;
    double fit_fmin_Hz, fit_fmax_Hz;
    wr_tf tf_given;
    /* study settings */
    wr_harmonic_params hp;
    wr_random_params rp;
    wr_synth_params sp;
    double seed, duration_s;
    int nreal;
    /* the built model (valid while built = 1) */
    int built;
    wr_tf tf;
    wr_ss *ss;
    wr_track_ops ops;
    wr_contact nl, lin;
    double u0_m, K_t_N_m;
};

typedef enum { S_DOUBLE, S_INT, S_TEXT } setting_type;
typedef struct setting {
    const char *name;
    setting_type type;
    size_t off;
    size_t size; /* text capacity */
} setting;

#define SD(n, f) {n, S_DOUBLE, offsetof(wr_api, f), 0}
#define SI(n, f) {n, S_INT, offsetof(wr_api, f), 0}
#define ST(n, f) {n, S_TEXT, offsetof(wr_api, f), sizeof(((wr_api *)0)->f)}
static const setting SETTINGS[] = {
    SD("load", sim.load_N), SD("wheel-mass", sim.wheel_mass_kg), SD("hertz-constant", C_H),
    SD("dt", sim.dt_s), SD("rail-loss-factor", rail_eta), SI("supports", layers),
    SD("pad-stiffness", fdn.k_pad_N_m2), SD("pad-loss-factor", fdn.eta_pad),
    SD("pad-damping", fdn.c_pad_N_s_m2), SD("sleeper-mass", fdn.m_sleeper_kg_m),
    SD("ballast-stiffness", fdn.k_ballast_N_m2), SD("ballast-loss-factor", fdn.eta_ballast),
    SD("ballast-damping", fdn.c_ballast_N_s_m2), SD("sleeper-spacing", d_m),
    SI("fit-num", fit_num), SI("fit-den", fit_den), SD("fit-fmin", fit_fmin_Hz),
    SD("fit-fmax", fit_fmax_Hz), SI("fit-points", fit_points),
    SI("steps-per-period", hp.min_steps_per_period), SD("tol", hp.tol), SD("t-max", hp.t_max_s),
    SD("seed", seed), SD("fs", sp.fs_Hz), SD("df", sp.df_Hz), SI("realisations", nreal),
    SD("tol-dB", rp.transient_tol_dB), SI("max-transient-periods", rp.max_transient_periods),
    SD("duration", duration_s),
    ST("contact", contact), ST("track", track), ST("rail", rail), ST("beam", beam),
    ST("position", position), ST("fit-method", fit_method),
};
#undef SD
#undef SI
#undef ST
#define NSETTINGS (sizeof SETTINGS / sizeof *SETTINGS)

static const setting *find_setting(const char *name)
{
    for (size_t i = 0; name && i < NSETTINGS; i++)
        if (!strcmp(SETTINGS[i].name, name)) return &SETTINGS[i];
    return NULL;
}

static int unknown(const char *name, wr_error *err)
{
    return wr_error_set(err, WR_EINVAL, "unknown setting '%s' (names are the wrsim CLI's options)",
                        name ? name : "(null)");
}

int wr_api_create(wr_api **out, wr_error *err)
{
    wr_api *a = calloc(1, sizeof *a);
    *out = a;
    if (!a) return wr_error_set(err, WR_ENOMEM, "out of memory for the API handle");
    wr_sim_params_default(&a->sim);
    a->C_H = WR_TABLE1_C_H;
    strcpy(a->contact, "hertz");
    strcpy(a->track, "mdof");
    strcpy(a->rail, "TM852");
    strcpy(a->beam, "timoshenko");
    strcpy(a->position, "midspan");
    a->rail_eta = NAN;
    wr_foundation_default(&a->fdn);
    a->layers = a->fdn.layers;
    a->d_m = 0.6;
    a->fit_num = a->fit_den = -1;
    a->fit_points = 300;
    a->fit_fmin_Hz = 50.0;
    a->fit_fmax_Hz = 5000.0;
    wr_tf_table2(&a->tf_given);
    wr_harmonic_params_default(&a->hp);
    wr_random_params_default(&a->rp);
    wr_synth_params_default(&a->sp);
    a->seed = 1.0;
    a->duration_s = NAN;
    a->nreal = 1;
    return WR_OK;
}

void wr_api_destroy(wr_api *a)
{
    if (!a) return;
    wr_ss_destroy(a->ss);
    free(a);
}

int wr_api_set(wr_api *a, const char *name, double value, wr_error *err)
{
    const setting *s = find_setting(name);
    if (!s) return unknown(name, err);
    char *p = (char *)a + s->off;
    if (s->type == S_TEXT)
        return wr_error_set(err, WR_EINVAL, "setting '%s' takes text, not the number %g", name, value);
    if (s->type == S_INT) {
        if (!(value == floor(value) && fabs(value) <= 1e9))
            return wr_error_set(err, WR_EINVAL, "setting '%s' = %g: must be an integer", name, value);
        *(int *)(void *)p = (int)value;
    } else {
        if (isnan(value) && strcmp(name, "rail-loss-factor") && strcmp(name, "duration"))
            return wr_error_set(err, WR_EINVAL, "setting '%s' is NaN", name);
        *(double *)(void *)p = value;
    }
    a->built = 0;
    return WR_OK;
}

int wr_api_set_text(wr_api *a, const char *name, const char *value, wr_error *err)
{
    const setting *s = find_setting(name);
    if (!s) return unknown(name, err);
    if (s->type != S_TEXT)
        return wr_error_set(err, WR_EINVAL, "setting '%s' takes a number, not text", name);
    if (!value || strlen(value) >= s->size)
        return wr_error_set(err, WR_EINVAL, "setting '%s': value missing or longer than %zu bytes",
                            name, s->size - 1);
    strcpy((char *)a + s->off, value);
    a->built = 0;
    return WR_OK;
}

int wr_api_set_array(wr_api *a, const char *name, int n, const double *v, wr_error *err)
{
    int is_a = name && !strcmp(name, "track-a"), is_b = name && !strcmp(name, "track-b");
    if (!is_a && !is_b) return unknown(name, err);
    if (n < 1 || n > WR_TF_MAX_ORDER)
        return wr_error_set(err, WR_EINVAL, "%s: %d coefficients, need 1..%d", name, n,
                            WR_TF_MAX_ORDER);
    memcpy(is_a ? a->tf_given.a : a->tf_given.b, v, sizeof(double) * (size_t)n);
    if (is_a) a->tf_given.n = n;
    else a->tf_given.m = n - 1;
    a->built = 0;
    return WR_OK;
}

/* ---- the model chain --------------------------------------------------------------------- */

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), k = strlen(tail);
    return n > k && !strcmp(s + n - k, tail);
}

/* The exact model named by a->track (continuous | discrete | mdof). */
static int exact_track(const wr_api *a, wr_track_model *tm, wr_error *err)
{
    wr_track_kind kind;
    if (!strcmp(a->track, "continuous")) kind = WR_TRACK_CONTINUOUS;
    else if (!strcmp(a->track, "discrete")) kind = WR_TRACK_DISCRETE;
    else if (!strcmp(a->track, "mdof")) kind = WR_TRACK_RATIONAL;
    else
        return wr_error_set(err, WR_EINVAL, "track '%s': unknown (mdof, continuous, discrete, "
                            "FILE.json or FILE.csv)", a->track);
    wr_track_model_default(tm, kind);
    tm->tf = a->tf_given;
    wr_rail rail;
    int rc = wr_rail_section(a->rail, &rail, err);
    if (rc) return rc;
    if (!strcasecmp(a->beam, "euler") || !strcasecmp(a->beam, "euler-bernoulli"))
        rail.beam = WR_BEAM_EULER_BERNOULLI;
    else if (!strcasecmp(a->beam, "timoshenko"))
        rail.beam = WR_BEAM_TIMOSHENKO;
    else
        return wr_error_set(err, WR_EINVAL, "beam '%s': unknown (timoshenko or euler)", a->beam);
    if (!isnan(a->rail_eta)) rail.eta = a->rail_eta;
    wr_foundation fdn = a->fdn;
    fdn.layers = a->layers;
    if (kind == WR_TRACK_CONTINUOUS) {
        tm->continuous.rail = rail;
        tm->continuous.foundation = fdn;
    } else if (kind == WR_TRACK_DISCRETE) {
        tm->discrete.rail = rail;
        tm->discrete.d_m = a->d_m;
        if ((rc = wr_check_positive(err, "sleeper spacing d", a->d_m, "m")) ||
            (rc = wr_support_from_foundation(&fdn, a->d_m, &tm->discrete.support, err)))
            return rc;
        char *end = NULL;
        if (!strcmp(a->position, "midspan")) tm->x_m = 0.5 * a->d_m;
        else if (!strcmp(a->position, "sleeper")) tm->x_m = 0.0;
        else if ((tm->x_m = strtod(a->position, &end)), end == a->position || *end)
            return wr_error_set(err, WR_EINVAL, "position '%s': midspan, sleeper or a distance "
                                "in m from a sleeper", a->position);
    }
    return wr_track_model_check(tm, err);
}

/* The rational model: given (mdof), loaded (FILE.json) or fitted (exact track, FILE.csv). */
static int rational_track(wr_api *a, wr_error *err)
{
    if (!strcmp(a->track, "mdof")) {
        a->tf = a->tf_given;
        return WR_OK;
    }
    if (ends_with(a->track, ".json")) return wr_fit_load_tf_json(a->track, &a->tf, err);
    if (!(a->fit_fmin_Hz > 0 && a->fit_fmax_Hz > a->fit_fmin_Hz && isfinite(a->fit_fmax_Hz)))
        return wr_error_set(err, WR_EINVAL, "fit range fmin = %g Hz, fmax = %g Hz: need 0 < fmin "
                            "< fmax", a->fit_fmin_Hz, a->fit_fmax_Hz);
    int rc, n = 0, discrete = 0;
    double *f = NULL;
    wr_complex *h = NULL;
    wr_receptance *meas = NULL;
    wr_fit_result *fit = malloc(sizeof *fit);
    if (ends_with(a->track, ".csv")) {
        if ((rc = wr_receptance_load_csv(a->track, &meas, err))) goto done;
        f = malloc(sizeof(double) * (size_t)meas->n);
        h = malloc(sizeof(wr_complex) * (size_t)meas->n);
        for (int i = 0; f && h && i < meas->n; i++)
            if (meas->f_Hz[i] >= a->fit_fmin_Hz && meas->f_Hz[i] <= a->fit_fmax_Hz) {
                f[n] = meas->f_Hz[i];
                h[n++] = meas->alpha_m_N[i];
            }
    } else {
        wr_track_model tm;
        if ((rc = exact_track(a, &tm, err))) goto done;
        discrete = tm.kind == WR_TRACK_DISCRETE;
        if (a->fit_points < 8 || a->fit_points > 100000) {
            rc = wr_error_set(err, WR_EINVAL, "fit-points = %d: must be 8..100000", a->fit_points);
            goto done;
        }
        n = a->fit_points;
        f = malloc(sizeof(double) * (size_t)n);
        h = malloc(sizeof(wr_complex) * (size_t)n);
        if (f && h && (rc = wr_track_sample_log(&tm, a->fit_fmin_Hz, a->fit_fmax_Hz, n, f, h, err)))
            goto done;
    }
    if (!f || !h || !fit) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory for the track fit");
        goto done;
    }
    if (n < 8) {
        rc = wr_error_set(err, WR_EINVAL, "track %s: %d receptance points within %g..%g Hz: need "
                          ">= 8", a->track, n, a->fit_fmin_Hz, a->fit_fmax_Hz);
        goto done;
    }
    wr_fit_params fp;
    wr_fit_params_default(&fp);
    const char *method = a->fit_method[0] ? a->fit_method : (discrete ? "vf" : "invfreqs");
    if (!strcmp(method, "vf") || !strcmp(method, "vector")) fp.method = WR_FIT_VECTOR;
    else if (!strcmp(method, "invfreqs")) fp.method = WR_FIT_INVFREQS;
    else {
        rc = wr_error_set(err, WR_EINVAL, "fit-method '%s': unknown (invfreqs or vf)", method);
        goto done;
    }
    fp.n = a->fit_den > 0 ? a->fit_den : (discrete ? 16 : 4);
    fp.m = a->fit_num >= 0 ? a->fit_num : fp.n - 1;
    if (!(rc = wr_fit(&fp, n, f, h, fit, err))) a->tf = fit->tf;
done:
    free(f);
    free(h);
    free(fit);
    wr_receptance_destroy(meas);
    return rc;
}

static int build(wr_api *a, wr_error *err)
{
    if (a->built) return WR_OK;
    wr_ss_destroy(a->ss);
    a->ss = NULL;
    int rc;
    if ((rc = wr_sim_params_check(&a->sim, err)) || (rc = wr_contact_hertz(a->C_H, &a->nl, err)))
        return rc;
    if (strcmp(a->contact, "hertz") && strcmp(a->contact, "linear"))
        return wr_error_set(err, WR_EINVAL, "contact '%s': unknown (hertz or linear)", a->contact);
    if ((rc = rational_track(a, err)) || (rc = wr_tf_check(&a->tf, err)) ||
        (rc = wr_ss_from_tf(&a->tf, WR_SS_AUTO, &a->ss, err)))
        return rc;
    if (!(wr_tf_static_gain(&a->tf) > 0.0))
        return wr_error_set(err, WR_EINVAL, "track model: static receptance H(0) = %g m/N must be "
                            "positive", wr_tf_static_gain(&a->tf));
    wr_track_ops_from_ss(a->ss, &a->ops);
    if ((rc = wr_contact_linearise(&a->nl, a->sim.load_N, &a->lin, err))) return rc;
    if ((rc = wr_contact_static(&a->nl, a->sim.load_N, &a->u0_m, &a->K_t_N_m, err))) return rc;
    a->built = 1;
    return WR_OK;
}

static wr_complex alpha_R(const void *ctx, double f_Hz)
{
    return wr_tf_eval(&((const wr_api *)ctx)->tf, 2.0 * M_PI * f_Hz);
}

int wr_api_receptance(wr_api *a, int n, const double *f_Hz, double *alpha_re_im, wr_error *err)
{
    int rc;
    wr_track_model tm;
    if (ends_with(a->track, ".json") || ends_with(a->track, ".csv")) {
        if ((rc = build(a, err))) return rc;
        wr_track_model_default(&tm, WR_TRACK_RATIONAL);
        tm.tf = a->tf;
    } else if ((rc = exact_track(a, &tm, err))) {
        return rc;
    }
    for (int i = 0; i < n; i++) {
        wr_complex h;
        if ((rc = wr_track_receptance(&tm, f_Hz[i], &h, err))) return rc;
        alpha_re_im[2 * i] = creal(h);
        alpha_re_im[2 * i + 1] = cimag(h);
    }
    return WR_OK;
}

/* ---- harmonic ------------------------------------------------------------------------------ */

static const char *const HARMONIC_KEYS[] = {
    "freq_Hz", "load_N", "roughness_amplitude_m", "max_dynamic_force_N", "max_force_N",
    "min_force_N", "mean_force_N", "loss_of_contact_fraction", "separations_per_period",
    "deflection_over_roughness", "wheel_amplitude_m", "rail_amplitude_m", "max_force_eq1_N",
    "deflection_over_roughness_eq1", "u0_m", "K_t_N_m", "dt_s", "t_steady_s",
    "steady_state_residual", "steps_per_period", "converged", "period_multiple", "harmonic_1_N",
    "harmonic_2_N", "harmonic_3_N", "harmonic_4_N", "harmonic_5_N"};
#define NHARMKEYS ((int)(sizeof HARMONIC_KEYS / sizeof *HARMONIC_KEYS))

int wr_api_harmonic_nkeys(void) { return NHARMKEYS; }
const char *wr_api_harmonic_key(int i) { return i >= 0 && i < NHARMKEYS ? HARMONIC_KEYS[i] : NULL; }

int wr_api_harmonic(wr_api *a, double freq_Hz, double amplitude_m, double amp_scale,
                    double *values, wr_error *err)
{
    int rc;
    if ((rc = build(a, err))) return rc;
    if (!(freq_Hz > 0) || !isfinite(freq_Hz))
        return wr_error_set(err, WR_EINVAL, "freq_Hz = %g Hz: must be a positive frequency", freq_Hz);
    wr_harmonic_params hp = a->hp;
    hp.sim = a->sim;
    hp.freq_Hz = freq_Hz;
    hp.amplitude_m = amplitude_m > 0 ? amplitude_m : wr_fig4_amplitude_m(freq_Hz, amp_scale);
    if (!(hp.amplitude_m > 0) || !isfinite(hp.amplitude_m))
        return wr_error_set(err, WR_EINVAL, "roughness amplitude %g m (amp_scale %g): must be "
                            "positive", hp.amplitude_m, amp_scale);
    wr_harmonic_result r;
    const wr_contact *law = strcmp(a->contact, "linear") ? &a->nl : &a->lin;
    if ((rc = wr_harmonic_run(&hp, law, &a->ops, &r, NULL, NULL, err))) return rc;
    if (!r.converged)
        return wr_error_set(err, WR_ECONVERGE, "no periodic steady state within t-max %g s "
                            "(period-to-period residual %.3g)", hp.t_max_s, r.residual);
    wr_eq1 q;
    if ((rc = wr_eq1_eval(freq_Hz, a->sim.wheel_mass_kg, a->K_t_N_m, alpha_R(a, freq_Hz), &q, err)))
        return rc;
    const double v[NHARMKEYS] = {
        freq_Hz, a->sim.load_N, hp.amplitude_m, r.max_dynamic_force_N, r.max_force_N,
        r.min_force_N, r.mean_force_N, r.loss_of_contact_fraction, r.separations_per_period,
        r.deflection_over_roughness, r.wheel_amplitude_m, r.rail_amplitude_m,
        cabs(q.F_over_R) * hp.amplitude_m, cabs(q.U_over_R), a->u0_m, a->K_t_N_m, r.dt_s,
        r.t_steady_s, r.residual, r.steps_per_period, r.converged, r.period_multiple,
        r.harmonic_N[0], r.harmonic_N[1], r.harmonic_N[2], r.harmonic_N[3], r.harmonic_N[4]};
    memcpy(values, v, sizeof v);
    return WR_OK;
}

/* ---- random and roughness ---------------------------------------------------------------- */

#define SPREAD(k) k "_spread_mean", k "_spread_min", k "_spread_max", k "_spread_p05", k "_spread_p95"
static const char *const RANDOM_KEYS[] = {
    "load_N", "seed", "realisations", "periodic", "transient_converged", "transient_periods",
    "mean_abs_diff_dB", "loss_of_contact_percent", "max_force_over_load", "max_force_N",
    "min_force_N", "mean_force_N", "mean_force_lin_N", "rms_dynamic_force_N",
    "rms_dynamic_force_lin_N", "rms_roughness_m", "u0_m", "rms_over_u0", "K_t_N_m", "dt_s",
    "analysed_s", "transient_s", "separations", SPREAD("mean_abs_diff_dB"),
    SPREAD("loss_of_contact_percent"), SPREAD("max_force_over_load")};
static const char *const RANDOM_COLS[] = {
    "f_Hz", "f_centre_Hz", "level_nl_dB", "level_lin_dB", "level_eq1_dB", "diff_dB",
    "roughness_level_dB_re_1um", SPREAD("level_nl_dB"), SPREAD("level_lin_dB"),
    SPREAD("diff_dB")};
#undef SPREAD
#define NRANDKEYS ((int)(sizeof RANDOM_KEYS / sizeof *RANDOM_KEYS))
#define NRANDCOLS ((int)(sizeof RANDOM_COLS / sizeof *RANDOM_COLS))

int wr_api_random_nkeys(void) { return NRANDKEYS; }
const char *wr_api_random_key(int i) { return i >= 0 && i < NRANDKEYS ? RANDOM_KEYS[i] : NULL; }
int wr_api_random_ncols(void) { return NRANDCOLS; }
const char *wr_api_random_col(int j) { return j >= 0 && j < NRANDCOLS ? RANDOM_COLS[j] : NULL; }

static void put_spread(double *v, const wr_spread *s, int have)
{
    const double x[5] = {s->mean, s->min, s->max, s->p05, s->p95};
    for (int i = 0; i < 5; i++) v[i] = have ? x[i] : (double)NAN;
}

static int synth_params(const wr_api *a, wr_synth_params *sp, wr_error *err)
{
    if (!(a->seed >= 0 && a->seed <= 4294967295.0 && a->seed == floor(a->seed)))
        return wr_error_set(err, WR_EINVAL, "seed %g: must be an integer 0..4294967295", a->seed);
    *sp = a->sp;
    sp->seed = (uint32_t)a->seed;
    return wr_synth_params_check(sp, err);
}

int wr_api_roughness(wr_api *a, const char *spectrum, double speed_m_s, size_t n, double *r_m,
                     wr_error *err)
{
    wr_synth_params sp;
    wr_band_spectrum bs;
    wr_rough_series *r = NULL;
    int rc;
    if ((rc = synth_params(a, &sp, err)) ||
        (rc = wr_random_spectrum_bands(spectrum, NULL, speed_m_s, 50, 5000, &bs, NULL, err)) ||
        (rc = wr_rough_synth(&bs, &sp, &r, err)))
        return rc;
    for (size_t i = 0; i < n; i++) r_m[i] = r->r_m[i % r->n];
    wr_rough_series_destroy(r);
    return WR_OK;
}

int wr_api_random(wr_api *a, const char *spectrum, double speed_m_s, double *values,
                  double *bands, int max_bands, int *nbands, wr_error *err)
{
    wr_synth_params sp;
    wr_band_spectrum bs;
    wr_rough_series *r = NULL;
    wr_random_result *res = NULL;
    wr_random_stats *st = NULL;
    int rc, nreal = a->nreal;
    if (nreal < 1 || nreal > 10000)
        return wr_error_set(err, WR_EINVAL, "realisations %d: must be 1..10000", nreal);
    if ((rc = build(a, err)) || (rc = synth_params(a, &sp, err)) ||
        (rc = wr_random_spectrum_bands(spectrum, NULL, speed_m_s, 50, 5000, &bs, NULL, err)) ||
        (rc = wr_rough_synth(&bs, &sp, &r, err)))
        goto done;
    wr_random_params rp = a->rp;
    rp.sim = a->sim;
    if (!isnan(a->duration_s)) {
        if (!(a->duration_s > 0 && isfinite(a->duration_s))) {
            rc = wr_error_set(err, WR_EINVAL, "duration %g s: must be positive", a->duration_s);
            goto done;
        }
        rp.analysis_periods = fmax(1.0, ceil(a->duration_s / r->period_s - 1e-9));
    }
    res = calloc((size_t)nreal, sizeof *res);
    st = calloc(1, sizeof *st);
    if (!res || !st) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory for %d realisations", nreal);
        goto done;
    }
    if ((rc = wr_random_run(&rp, &a->nl, &a->ops, r, alpha_R, a, NULL, NULL, &res[0], err)))
        goto done;
    if (nreal > 1) {
        wr_synth_params s2 = sp;
        s2.seed = sp.seed + 1;
        if ((rc = wr_random_realisations(&rp, &a->nl, &a->ops, &bs, &s2, nreal - 1, alpha_R, a,
                                         res + 1, NULL, err)) ||
            (rc = wr_random_stats_of(res, nreal, st, err)))
            goto done;
    }
    const wr_random_result *q = &res[0];
    if (q->nbands > max_bands) {
        rc = wr_error_set(err, WR_EINVAL, "%d bands, room for %d", q->nbands, max_bands);
        goto done;
    }
    const double v[] = {
        a->sim.load_N, sp.seed, nreal, q->periodic,
        q->nl.transient_converged && q->lin.transient_converged, q->transient_periods,
        q->mean_abs_diff_dB, 100 * q->nl.loss_of_contact_fraction, q->max_force_over_load,
        q->nl.max_force_N, q->nl.min_force_N, q->nl.mean_force_N, q->lin.mean_force_N,
        q->nl.rms_dynamic_force_N, q->lin.rms_dynamic_force_N, q->rms_roughness_m, q->u0_m,
        q->rms_over_u0, q->K_t_N_m, q->dt_s, q->analysed_s, q->nl.transient_s,
        (double)q->nl.separations};
    memcpy(values, v, sizeof v);
    int k = (int)(sizeof v / sizeof *v);
    put_spread(values + k, &st->mean_abs_diff_dB, nreal > 1);
    put_spread(values + k + 5, &st->loss_of_contact_percent, nreal > 1);
    put_spread(values + k + 10, &st->max_force_over_load, nreal > 1);
    for (int b = 0; b < q->nbands; b++) {
        double *row = bands + (size_t)b * NRANDCOLS;
        const double c[] = {q->bands[b].nominal_Hz, q->bands[b].centre_Hz, q->nl.level_dB[b],
                            q->lin.level_dB[b], q->level_eq1_dB[b], q->diff_dB[b],
                            q->roughness_level_dB[b]};
        memcpy(row, c, sizeof c);
        put_spread(row + 7, &st->level_nl_dB[b], nreal > 1);
        put_spread(row + 12, &st->level_lin_dB[b], nreal > 1);
        put_spread(row + 17, &st->diff_dB[b], nreal > 1);
    }
    *nbands = q->nbands;
done:
    free(res);
    free(st);
    wr_rough_series_destroy(r);
    return rc;
}
