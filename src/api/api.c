/*
 * The flat binding interface (wrsim/api.h): settings by name, the model of the CLI (a
 * wr_model over a wr_track_spec: track receptance -> rational fit -> state space -> track
 * ops, in the library, src/model/track_build.c; Hertz law and its tangent linearisation
 * about W, eq. 8) with the wheels of the CLI's wheel options, and the harmonic, random and
 * roughness studies on that model (wr_model_harmonic_run, wr_model_random_spectrum_run,
 * wr_model_random_realisations: one entry per study whatever the model) returning numbers in
 * the order of fixed key lists, wheel 1's and, kept in the handle, every wheel's. The CLI builds its model through the same wr_model_create, so a
 * binding and `wrsim` give the same numbers for the same settings.
 */
#include "wrsim/api.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "wrsim.h"
#include "api/api_internal.h"
#include "api/api_rough.h"

#define TEXT_MAX 4096

struct wr_api {
    /* model settings (CLI names in the table below) */
    wr_sim_params sim;
    double C_H;
    char contact[16], track[TEXT_MAX];
    /* text track parameters, applied when the model is built ("" = not given) */
    char rail[64], beam[32], position[64], fit_method[16];
    wr_track_spec ts; /* numbers and arrays of the track (wr_track_spec_set*) */
    /* study settings */
    wr_harmonic_params hp;
    wr_random_params rp;
    wr_synth_params sp;
    double seed, duration_s;
    int nreal;
    /* the wheels, as the CLI's wheel options (wrsim/model.h); given: any of them set */
    int wheels, excite, moving, wheels_given, wheels_set, excite_set; /* *_set: given */
    double axle_spacing, speed, k_s, c_s, M_b;
    int npos, nloads;
    double positions[WR_MODEL_MAX_WHEELS], loads[WR_MODEL_MAX_WHEELS];
    char wheel_modes[TEXT_MAX], time_track[16], integrator[16], moving_split[8];
    int nmodes;                                 /* wheel-modes given as an array */
    double modes[3 * WR_WHEEL_MAX_MODES];
    char rail_spectrum[TEXT_MAX], wheel_spectrum[TEXT_MAX];
    wr_api_rough rough; /* random on a measured series, the contact filter (api_rough.c) */
    /* the built model (valid while built = 1) */
    int built;
    double built_speed;  /* the train speed it was built for (random: the spectrum's) */
    wr_model *model;
    wr_contact nl;       /* the Hertz law the model is made of */
    double u0_m, K_t_N_m;
    /* the last study's results per wheel (wr_api_*_wheel): n wheels x nvals, and bands */
    int last, last_n, last_nbands, last_bmax; /* last: 1 harmonic, 2 random; bmax: rows
                                                 stored per wheel */
    double *last_values, *last_bands;
    /* the last time-domain run's history (harmonic: its last `periods` periods; flat: the
     * whole passage): rows of 1 + 5 hist_N doubles */
    double *hist;
    size_t hist_n, hist_cap; /* rows, and room in doubles */
    int hist_N;
    /* the wheel flat (flat): its settings as the CLI's flat options */
    double flat_length, flat_depth, flat_radius, flat_tail;
    int flat_rounded;
};

typedef enum { S_DOUBLE, S_INT, S_TEXT } setting_type;
typedef struct setting {
    const char *name;
    setting_type type;
    size_t off;
    size_t size; /* text capacity */
    wr_qty qty;  /* numbers: the unit their text takes (wr_api_set_text "25kN") */
} setting;

#define SD(n, f) {n, S_DOUBLE, offsetof(wr_api, f), 0, WR_Q_NUMBER}
#define SQ(n, f, q) {n, S_DOUBLE, offsetof(wr_api, f), 0, WR_Q_##q}
#define SI(n, f) {n, S_INT, offsetof(wr_api, f), 0, WR_Q_NUMBER}
#define ST(n, f) {n, S_TEXT, offsetof(wr_api, f), sizeof(((wr_api *)0)->f), WR_Q_NUMBER}
static const setting SETTINGS[] = {
    SQ("load", sim.load_N, FORCE), SQ("wheel-mass", sim.wheel_mass_kg, MASS), SQ("hertz-constant", C_H, HERTZ),
    SQ("dt", sim.dt_s, TIME),
    SI("steps-per-period", hp.min_steps_per_period), SD("tol", hp.tol), SQ("t-max", hp.t_max_s, TIME),
    SD("seed", seed), SQ("fs", sp.fs_Hz, FREQ), SQ("df", sp.df_Hz, FREQ), SI("realisations", nreal),
    SD("tol-dB", rp.transient_tol_dB), SI("max-transient-periods", rp.max_transient_periods),
    SQ("duration", duration_s, TIME), SI("periods", hp.history_periods),
    SQ("length", flat_length, LENGTH), SQ("depth", flat_depth, LENGTH), SQ("wheel-radius", flat_radius, LENGTH),
    SQ("tail", flat_tail, TIME), SI("rounded", flat_rounded),
    ST("contact", contact), ST("track", track), ST("rail", rail), ST("beam", beam),
    ST("position", position), ST("fit-method", fit_method),
    /* the wheels (the CLI's names) */
    SI("wheels", wheels), SQ("axle-spacing", axle_spacing, LENGTH), SI("excite", excite),
    SI("moving", moving), SQ("speed", speed, SPEED), SQ("suspension-stiffness", k_s, STIFFNESS),
    SQ("suspension-damping", c_s, DAMPING), SQ("bogie-mass", M_b, MASS), ST("wheel-modes", wheel_modes),
    ST("time-track", time_track), ST("integrator", integrator), ST("moving-split", moving_split),
    ST("rail-spectrum", rail_spectrum), ST("wheel-spectrum", wheel_spectrum),
    /* random on a measured series, the contact filter (api_rough.c) */
    ST("roughness-file", rough.file), SI("resample", rough.resample),
    SQ("period", rough.period_s, TIME), SQ("transient", rp.nonperiodic_transient_s, TIME),
    SQ("welch-segment", rp.welch_segment_s, TIME), ST("contact-filter", rough.contact_filter),
};
/* the settings that make the model one of wheels (and its results show each wheel) */
static const char *const WHEEL_SETTINGS[] = {
    "wheels", "axle-spacing", "wheel-positions", "loads", "excite", "moving", "speed",
    "suspension-stiffness", "suspension-damping", "bogie-mass", "wheel-modes", "time-track",
    "integrator", "rail-spectrum", "wheel-spectrum", "moving-split"};
#undef SD
#undef SQ
#undef SI
#undef ST
#define NSETTINGS (sizeof SETTINGS / sizeof *SETTINGS)

static const setting *find_setting(const char *name)
{
    for (size_t i = 0; name && i < NSETTINGS; i++)
        if (!strcmp(SETTINGS[i].name, name)) return &SETTINGS[i];
    return NULL;
}

/* The other numbers and arrays are the track's (wr_track_param_find). */
static int unknown(const char *name, wr_error *err)
{
    return wr_error_set(err, WR_EINVAL, "unknown setting '%s' (names are the wrsim CLI's options)",
                        name ? name : "(null)");
}

/* The settings of a study, not of the model: changing one keeps the built model (a handle
 * reused for many runs fits its track once). */
static int study_setting(const char *name)
{
    static const char *const study[] = {
        "steps-per-period", "tol", "t-max", "seed", "fs", "df", "realisations", "tol-dB",
        "max-transient-periods", "duration", "periods", "length", "depth", "wheel-radius",
        "tail", "rounded", "resample", "period", "transient", "welch-segment", "roughness-file",
        "contact-filter"};
    for (size_t i = 0; i < sizeof study / sizeof *study; i++)
        if (!strcmp(name, study[i])) return 1;
    return 0;
}

static void note_wheel_setting(wr_api *a, const char *name)
{
    for (size_t i = 0; i < sizeof WHEEL_SETTINGS / sizeof *WHEEL_SETTINGS; i++)
        if (!strcmp(name, WHEEL_SETTINGS[i])) a->wheels_given = 1;
    if (!strcmp(name, "wheels")) a->wheels_set = 1;
    if (!strcmp(name, "excite")) a->excite_set = 1;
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
    wr_track_spec_default(&a->ts);
    wr_harmonic_params_default(&a->hp);
    wr_random_params_default(&a->rp);
    wr_synth_params_default(&a->sp);
    a->seed = 1.0;
    a->duration_s = NAN;
    a->nreal = 1;
    a->wheels = 1;
    a->axle_spacing = NAN;
    a->speed = NAN;
    a->built_speed = NAN;
    strcpy(a->time_track, "auto");
    strcpy(a->integrator, "auto");
    wr_flat f;
    wr_flat_default(&f);
    a->flat_length = f.length_m;
    a->flat_depth = f.depth_m;
    a->flat_radius = f.wheel_radius_m;
    a->flat_tail = 0.05; /* the CLI's --tail */
    return WR_OK;
}

void wr_api_destroy(wr_api *a)
{
    if (!a) return;
    wr_model_destroy(a->model);
    free(a->last_values);
    free(a->last_bands);
    free(a->hist);
    free(a);
}

/* ---- time histories ---------------------------------------------------------------------- */

/* The observer of a run: one row t_s, then per wheel roughness, wheel, rail, deflection, force. */
static int hist_row(void *ctx, int N, const wr_sim_sample *s)
{
    wr_api *a = ctx;
    const size_t w = 1 + 5 * (size_t)N;
    if ((a->hist_n + 1) * w > a->hist_cap) { /* room in doubles: rows of any width fit */
        size_t cap = a->hist_cap ? 2 * a->hist_cap : 4096 * w;
        while (cap < (a->hist_n + 1) * w) cap *= 2;
        double *h = realloc(a->hist, sizeof(double) * cap);
        if (!h) return 1; /* WR_ESTOP: the run stops, the caller reports it */
        a->hist = h;
        a->hist_cap = cap;
    }
    double *r = a->hist + a->hist_n++ * w;
    r[0] = s[0].t_s;
    for (int j = 0; j < N; j++) {
        const double v[5] = {s[j].roughness_m, s[j].wheel_m, s[j].rail_m, s[j].deflection_m,
                             s[j].force_N};
        memcpy(r + 1 + 5 * j, v, sizeof v);
    }
    a->hist_N = N;
    return 0;
}

static void hist_reset(wr_api *a, int N)
{
    a->hist_n = 0;
    a->hist_N = N;
}

/* A study starts: no results of an earlier one remain (wheels, history), whatever its end. */
static void study_start(wr_api *a)
{
    a->last = 0;
    a->hist_n = 0;
}

int wr_api_history(wr_api *a, double *out, size_t cap, size_t *n_rows, int *n_wheels,
                   wr_error *err)
{
    const size_t w = 1 + 5 * (size_t)a->hist_N;
    if (n_rows) *n_rows = a->hist_n;
    if (n_wheels) *n_wheels = a->hist_N;
    if (!out) return WR_OK;
    if (cap < a->hist_n * w)
        return wr_error_set(err, WR_EINVAL, "history: %zu rows of %zu values, room for %zu values",
                            a->hist_n, w, cap);
    if (a->hist_n) memcpy(out, a->hist, sizeof(double) * w * a->hist_n);
    return WR_OK;
}

int wr_api_set(wr_api *a, const char *name, double value, wr_error *err)
{
    const setting *s = find_setting(name);
    if (!s && wr_track_param_find(name) >= 0) {
        a->built = a->last = 0;
    a->hist_n = 0;
        return wr_track_spec_set(&a->ts, name, value, err);
    }
    if (!s) return unknown(name, err);
    char *p = (char *)a + s->off;
    if (s->type == S_TEXT)
        return wr_error_set(err, WR_EINVAL, "setting '%s' takes text, not the number %g", name, value);
    if (s->type == S_INT) {
        if (!(value == floor(value) && fabs(value) <= 1e9))
            return wr_error_set(err, WR_EINVAL, "setting '%s' = %g: must be an integer", name, value);
        *(int *)(void *)p = (int)value;
    } else {
        if (isnan(value) && strcmp(name, "duration"))
            return wr_error_set(err, WR_EINVAL, "setting '%s' is NaN", name);
        *(double *)(void *)p = value;
    }
    note_wheel_setting(a, name);
    a->rough.given |= wr_api_rough_given_bit(name); /* the CLI's rules: what was given */
    if (!study_setting(name)) a->built = 0; /* a study's setting keeps the built model */
    a->last = 0;
    a->hist_n = 0;
    return WR_OK;
}

int wr_api_set_text(wr_api *a, const char *name, const char *value, wr_error *err)
{
    const setting *s = find_setting(name);
    if (!s && wr_track_param_find(name) >= 0) { /* a text track parameter (support-damping),
                                                  or the named refusal of a numeric one */
        a->built = a->last = 0;
    a->hist_n = 0;
        return wr_track_spec_set_text(&a->ts, name, value, err);
    }
    if (!s) return unknown(name, err);
    if (s->type != S_TEXT) { /* a number with its unit, as the CLI's option: "25kN" */
        double v;
        wr_error e = {0};
        if (wr_quantity_parse(value, s->qty, &v, &e))
            return wr_error_set(err, WR_EINVAL, "setting '%s': %s", name, e.msg);
        return wr_api_set(a, name, v, err);
    }
    if (!value || strlen(value) >= s->size)
        return wr_error_set(err, WR_EINVAL, "setting '%s': value missing or longer than %zu bytes",
                            name, s->size - 1);
    strcpy((char *)a + s->off, value);
    if (!strcmp(name, "wheel-modes")) a->nmodes = 0; /* the last of file and array wins */
    note_wheel_setting(a, name);
    if (!study_setting(name)) a->built = 0; /* a study's setting keeps the built model */
    a->last = 0;
    a->hist_n = 0;
    return WR_OK;
}

int wr_api_set_array(wr_api *a, const char *name, int n, const double *v, wr_error *err)
{
    int is_a = name && !strcmp(name, "track-a"), is_b = name && !strcmp(name, "track-b");
    int is_p = name && !strcmp(name, "wheel-positions"), is_l = name && !strcmp(name, "loads");
    if (is_p || is_l) {
        if (n < 1 || n > WR_MODEL_MAX_WHEELS)
            return wr_error_set(err, WR_EINVAL, "setting '%s': %d values, 1..%d wheels", name, n,
                                WR_MODEL_MAX_WHEELS);
        for (int j = 0; j < n; j++)
            if (!isfinite(v[j]))
                return wr_error_set(err, WR_EINVAL, "setting '%s': value %d = %g %s is not finite",
                                    name, j + 1, v[j], is_p ? "m" : "N");
        memcpy(is_p ? a->positions : a->loads, v, sizeof *v * (size_t)n);
        *(is_p ? &a->npos : &a->nloads) = n;
        a->wheels_given = 1;
        a->built = a->last = 0;
    a->hist_n = 0;
        return WR_OK;
    }
    if (name && !strcmp(name, "wheel-modes")) { /* n triples f_Hz, modal_mass_kg, zeta */
        if (n < 3 || n % 3 || n > 3 * WR_WHEEL_MAX_MODES)
            return wr_error_set(err, WR_EINVAL, "setting 'wheel-modes': %d values, need 3 per "
                                "mode (f_Hz, modal_mass_kg, damping_ratio), 1..%d modes", n,
                                WR_WHEEL_MAX_MODES);
        memcpy(a->modes, v, sizeof *v * (size_t)n);
        a->wheel_modes[0] = '\0'; /* the last of file and array wins */
        a->nmodes = n / 3;
        a->wheels_given = 1;
        a->built = a->last = 0;
        a->hist_n = 0;
        return WR_OK;
    }
    if (!is_a && !is_b) return unknown(name, err);
    a->built = a->last = 0;
    a->hist_n = 0;
    return wr_track_spec_set_array(&a->ts, name, n, v, err);
}

/* ---- the model: the library's (wr_model over a wr_track_spec) ---------------------------- */

/* The track spec of the settings: the numbers set, the text ones given, the model named. */
static int track_spec(const wr_api *a, wr_track_spec *ts, wr_error *err)
{
    *ts = a->ts;
    ts->model = a->track;
    if (!wr_track_model_uses(a->track))
        return wr_error_set(err, WR_EINVAL, "track '%s': unknown (mdof, continuous, discrete, "
                            "finite, FILE.json or FILE.csv)", a->track);
    const struct { const char *name, *value; } text[] = {
        {"rail", a->rail}, {"beam", a->beam}, {"position", a->position},
        {"fit-method", a->fit_method}};
    for (size_t i = 0; i < sizeof text / sizeof *text; i++) {
        wr_error e = {0};
        if (text[i].value[0] && wr_track_spec_set_text(ts, text[i].name, text[i].value, &e))
            return wr_error_set(err, WR_EINVAL, "%s '%s': %s", text[i].name, text[i].value, e.msg);
    }
    return WR_OK;
}

/* The wheel options of the settings at train speed V (wr_wheels_options). */
static void wheels_options(const wr_api *a, double V, wr_wheels_options *o)
{
    wr_wheels_options_default(o);
    o->wheels = a->wheels;
    o->wheels_given = a->wheels_set;
    o->axle_spacing_m = a->axle_spacing;
    o->n_positions = a->npos;
    o->positions_m = a->positions;
    o->n_loads = a->nloads;
    o->loads_N = a->loads;
    o->excite = a->excite;
    o->excite_given = a->excite_set;
    o->moving = a->moving;
    o->speed_m_s = V;
    o->time_track = a->time_track;
    o->integrator = a->integrator;
    o->moving_split = a->moving_split[0] ? a->moving_split : NULL;
    o->rail_spectrum = a->rail_spectrum[0] != 0;
    o->k_susp_N_m = a->k_s;
    o->c_susp_N_s_m = a->c_s;
    o->bogie_mass_kg = a->M_b;
}

/* A harmonic study's rules of --excite (the CLI's: a wheel 1..N; several wheels without a
 * speed excite one wheel), beside the rest of the wheel rules. */
static int excite_check(const wr_api *a, wr_error *err)
{
    if (!a->wheels_given) return WR_OK;
    wr_wheels_options o;
    wheels_options(a, a->speed, &o);
    o.excite_applies = 1;
    wr_wheels_resolved r;
    return wr_wheels_resolve(&o, &r, err);
}

/* The wheels of the settings into ms: the CLI's rules for its wheel options
 * (wr_wheels_resolve: N, positions, loads, the time-domain track, integrator, moving split,
 * suspension; messages name the options, which the settings are named after), the modes (the
 * CSV wheel-modes or the array), moving at the train speed V (NAN: none). The library checks
 * the rest (wr_model_create). Not here: --load with --loads (the binding always has a load:
 * Python refuses the pair) and --excite's rules (the harmonic studies', excite_check). */
static int wheels_spec(const wr_api *a, double V, wr_model_spec *ms, wr_error *err)
{
    if (!isnan(V) && !(V > 0 && isfinite(V)))
        return wr_error_set(err, WR_EINVAL, "speed %g m/s: must be positive", V);
    wr_wheels_options o;
    wheels_options(a, V, &o);
    wr_wheels_resolved r;
    int rc = wr_wheels_resolve(&o, &r, err);
    if (rc) return rc;
    if (a->wheel_modes[0] && a->nmodes)
        return wr_error_set(err, WR_EINVAL, "wheel-modes: give a CSV file or an array, not "
                            "both");
    if (a->wheel_modes[0] && (rc = wr_wheel_modes_load_csv(a->wheel_modes, &ms->wheel, err)))
        return rc;
    if (a->nmodes && (rc = wr_wheel_modes_set(&ms->wheel, a->nmodes, a->modes, err))) return rc;
    wr_model_spec_wheels(ms, &o, &r, a->sim.load_N);
    return WR_OK;
}

/* The spec of the settings' model at train speed V (NAN: none; only wheels use it): one
 * wheel, or the wheels of the wheel settings, on the track of *ts (filled here). */
static int model_spec(wr_api *a, double V, wr_track_spec *ts, wr_model_spec *ms, wr_error *err)
{
    int rc;
    if ((rc = wr_sim_params_check(&a->sim, err)) || (rc = wr_contact_hertz(a->C_H, &a->nl, err)))
        return rc;
    if (strcmp(a->contact, "hertz") && strcmp(a->contact, "linear"))
        return wr_error_set(err, WR_EINVAL, "contact '%s': unknown (hertz or linear)", a->contact);
    if ((rc = track_spec(a, ts, err))) return rc;
    wr_model_spec_one_wheel(ms, a->sim.wheel_mass_kg, a->sim.load_N, &a->nl, ts);
    return a->wheels_given ? wheels_spec(a, V, ms, err) : WR_OK;
}

/* The model of the settings at train speed V (NAN: none; only wheels use it). */
static int build_at(wr_api *a, double V, wr_error *err)
{
    if (a->built && (a->built_speed == V || (isnan(a->built_speed) && isnan(V)))) return WR_OK;
    wr_model_destroy(a->model);
    a->model = NULL;
    a->built = a->last = 0;
    a->hist_n = 0;
    int rc;
    wr_track_spec ts;
    wr_model_spec ms;
    if ((rc = model_spec(a, V, &ts, &ms, err)) || (rc = wr_model_create(&ms, &a->model, err)))
        return rc;
    wr_model_contact_static(a->model, 0, &a->u0_m, &a->K_t_N_m);
    a->built = 1;
    a->built_speed = V;
    return WR_OK;
}

static int build(wr_api *a, wr_error *err) { return build_at(a, a->speed, err); }

int wr_api_n_wheels(wr_api *a, int *n, wr_error *err)
{
    int rc = build(a, err);
    *n = rc ? 0 : wr_model_get_spec(a->model)->n_wheels;
    return rc;
}

int wr_api_wheels_given(const wr_api *a) { return a->wheels_given; }

/* Room for the last study's per-wheel results: n wheels x nv values, n x nb x nc bands. */
static int keep_last(wr_api *a, int kind, int n, int nv, int nb, int nc, wr_error *err)
{
    free(a->last_values);
    free(a->last_bands);
    a->last_values = calloc((size_t)n * (size_t)nv, sizeof(double));
    a->last_bands = nb ? calloc((size_t)n * (size_t)nb * (size_t)nc, sizeof(double)) : NULL;
    a->last = 0;
    if (!a->last_values || (nb && !a->last_bands))
        return wr_error_set(err, WR_ENOMEM, "out of memory for %d wheels' results", n);
    a->last = kind;
    a->last_n = n;
    a->last_nbands = 0;
    a->last_bmax = nb;
    return WR_OK;
}

/* The receptance kinds of wr_api_receptance_of (the CLI's receptance, --transfer, --effective,
 * --wheel). */
enum { REC_POINT, REC_TRANSFER, REC_EFFECTIVE, REC_WHEEL };

static int receptance_of(wr_api *a, int kind, double X_m, int n, const double *f_Hz,
                         double *alpha_re_im, wr_error *err)
{
    int rc;
    wr_track_model tm;
    int use = wr_track_model_uses(a->track);
    wr_complex *h = malloc(sizeof *h * (size_t)(n > 0 ? n : 1));
    if (!h) return wr_error_set(err, WR_ENOMEM, "out of memory for %d frequencies", n);
    memset(&tm, 0, sizeof tm);
    if (kind == REC_WHEEL) { /* the wheel of the settings (mass, modes, suspension, bogie) */
        if (!(rc = build(a, err)))
            for (int i = 0; i < n; i++) h[i] = wr_model_wheel_receptance(a->model, 0, f_Hz[i]);
    } else if (use == WR_TRACK_USE_SAVED || use == WR_TRACK_USE_MEASURED) {
        rc = kind != REC_POINT ? wr_error_set(err, WR_EINVAL, "%s receptance of track '%s': it "
                                              "needs the exact continuous, discrete or finite "
                                              "track (a rational model has no positions)",
                                              kind == REC_TRANSFER ? "transfer" : "effective",
                                              a->track)
                               : build(a, err);
        if (!rc) {
            wr_track_model_default(&tm, WR_TRACK_RATIONAL);
            tm.tf = *wr_track_tf(wr_model_track(a->model));
        }
    } else {
        wr_track_spec ts;
        rc = track_spec(a, &ts, err);
        if (!rc) rc = wr_track_spec_exact(&ts, &tm, err);
    }
    /* the force at x0 (continuous: 0; discrete, finite: the position setting) */
    const double x0 = tm.kind == WR_TRACK_CONTINUOUS ? 0.0 : tm.x_m;
    if (!rc && kind == REC_TRANSFER) {
        if (!isfinite(X_m))
            rc = wr_error_set(err, WR_EINVAL, "transfer distance %g m: must be finite", X_m);
        else
            rc = wr_track_transfer_sample(&tm, x0, x0 + X_m, n, f_Hz, h, err);
    } else if (!rc && kind == REC_EFFECTIVE) { /* the wheels of the settings, on contacts */
        wr_model_spec ms;
        wr_model_spec_default(&ms);
        ms.wheel.mass_kg = a->sim.wheel_mass_kg;
        ms.load_N[0] = a->sim.load_N;
        rc = wr_contact_hertz(a->C_H, &a->nl, err);
        if (!rc) rc = wheels_spec(a, a->speed, &ms, err);
        ms.wheel.load_N = a->sim.load_N;
        if (!rc)
            rc = wr_track_effective_receptance(&tm, ms.n_wheels, ms.position_m, &ms.wheel,
                                               ms.load_N, &a->nl, n, f_Hz, h, err);
    } else if (!rc && kind == REC_POINT) {
        for (int i = 0; i < n && !rc; i++) rc = wr_track_receptance(&tm, f_Hz[i], &h[i], err);
    }
    for (int i = 0; !rc && i < n; i++) {
        alpha_re_im[2 * i] = creal(h[i]);
        alpha_re_im[2 * i + 1] = cimag(h[i]);
    }
    wr_finite_track_destroy(tm.finite);
    free(h);
    return rc;
}

int wr_api_receptance(wr_api *a, int n, const double *f_Hz, double *alpha_re_im, wr_error *err)
{
    return receptance_of(a, REC_POINT, 0.0, n, f_Hz, alpha_re_im, err);
}

int wr_api_receptance_transfer(wr_api *a, double X_m, int n, const double *f_Hz,
                               double *alpha_re_im, wr_error *err)
{
    return receptance_of(a, REC_TRANSFER, X_m, n, f_Hz, alpha_re_im, err);
}

int wr_api_receptance_effective(wr_api *a, int n, const double *f_Hz, double *alpha_re_im,
                                wr_error *err)
{
    return receptance_of(a, REC_EFFECTIVE, 0.0, n, f_Hz, alpha_re_im, err);
}

int wr_api_receptance_wheel(wr_api *a, int n, const double *f_Hz, double *alpha_re_im,
                            wr_error *err)
{
    return receptance_of(a, REC_WHEEL, 0.0, n, f_Hz, alpha_re_im, err);
}

int wr_api_track_json(wr_api *a, char *buf, size_t cap, size_t *len, wr_error *err)
{
    int rc = a->built ? WR_OK : build(a, err); /* the model as built (random: at its speed) */
    if (rc) return rc;
    return wr_track_json(wr_model_track(a->model), buf, cap, len, err);
}

/* ---- harmonic ------------------------------------------------------------------------------ */

static const char *const HARMONIC_KEYS[] = {
    "freq_Hz", "load_N", "roughness_amplitude_m", "max_dynamic_force_N", "max_force_N",
    "min_force_N", "mean_force_N", "loss_of_contact_fraction", "separations_per_period",
    "deflection_over_roughness", "wheel_amplitude_m", "rail_amplitude_m", "max_force_eq1_N",
    "deflection_over_roughness_eq1", "u0_m", "K_t_N_m", "dt_s", "t_steady_s",
    "steady_state_residual", "steps_per_period", "converged", "period_multiple", "harmonic_1_N",
    "harmonic_2_N", "harmonic_3_N", "harmonic_4_N", "harmonic_5_N",
    /* the wheel's place among the wheels, and a rolling wheel's sleeper passing (NAN: none) */
    "n_wheels", "position_m", "sleeper_passing_Hz", "sleeper_passing_1_N",
    "sleeper_passing_2_N", "sleeper_passing_3_N"};
#define NHARMKEYS ((int)(sizeof HARMONIC_KEYS / sizeof *HARMONIC_KEYS))

int wr_api_harmonic_nkeys(void) { return NHARMKEYS; }
const char *wr_api_harmonic_key(int i) { return i >= 0 && i < NHARMKEYS ? HARMONIC_KEYS[i] : NULL; }

/* The sleeper-passing keys of wheel j: V/d and the first three harmonics (NAN: none). */
static void put_sleeper(double *v, const wr_model_sleeper_passing *sp)
{
    v[0] = sp->valid ? sp->sleeper_passing_Hz : (double)NAN;
    for (int h = 0; h < 3; h++) v[1 + h] = sp->valid && h < sp->n_harm ? sp->harm[h].amplitude_N : (double)NAN;
}

int wr_api_harmonic(wr_api *a, double freq_Hz, double amplitude_m, double amp_scale,
                    double *values, wr_error *err)
{
    int rc;
    study_start(a);
    if ((rc = excite_check(a, err)) || (rc = build(a, err))) return rc;
    if (!(freq_Hz > 0) || !isfinite(freq_Hz))
        return wr_error_set(err, WR_EINVAL, "freq_Hz = %g Hz: must be a positive frequency", freq_Hz);
    wr_harmonic_params hp = a->hp;
    hp.sim = a->sim;
    hp.freq_Hz = freq_Hz;
    const wr_model_spec *spec = wr_model_get_spec(a->model);
    const int N = spec->n_wheels, moving = spec->moving; /* rolling: R = 0 allowed (sleepers) */
    if (!isnan(amplitude_m) && (!(amplitude_m > 0 || (moving && amplitude_m == 0.0)) ||
                                !isfinite(amplitude_m)))
        return wr_error_set(err, WR_EINVAL, "amplitude_m = %g m: the roughness amplitude must be "
                            "%s and finite (NAN: the Fig. 4 amplitude)", amplitude_m,
                            moving ? "non-negative" : "positive");
    hp.amplitude_m = isnan(amplitude_m) ? wr_fig4_amplitude_m(freq_Hz, amp_scale) : amplitude_m;
    if (!(hp.amplitude_m > 0 || (moving && hp.amplitude_m == 0.0)) || !isfinite(hp.amplitude_m))
        return wr_error_set(err, WR_EINVAL, "roughness amplitude %g m (amp_scale %g): must be "
                            "positive", hp.amplitude_m, amp_scale);
    wr_harmonic_result r[WR_MODEL_MAX_WHEELS];
    wr_model_sleeper_passing sp[WR_MODEL_MAX_WHEELS];
    double feq[WR_MODEL_MAX_WHEELS];
    hist_reset(a, N);
    if ((rc = wr_model_harmonic_run(a->model, &hp, !strcmp(a->contact, "linear"), a->excite, r,
                                    feq, sp, hist_row, a, err)))
        return rc == WR_ESTOP ? wr_error_set(err, WR_ENOMEM, "out of memory for the history") : rc;
    if (!r[0].converged) {
        a->hist_n = 0; /* no steady state: no history */
        return wr_error_set(err, WR_ECONVERGE, "no periodic steady state within t-max %g s "
                            "(period-to-period residual %.3g)", hp.t_max_s, r[0].residual);
    }
    if ((rc = keep_last(a, 1, N, NHARMKEYS, 0, 0, err))) return rc;
    wr_eq1 q1; /* |U/R| of one rigid fixed wheel: its eq. (1) directly, as the CLI's */
    wr_error e1 = {0};
    const int one = N == 1 && !wr_model_eq1_eval(a->model, freq_Hz, &q1, &e1);
    for (int j = 0; j < N; j++) {
        const wr_harmonic_result *q = &r[j];
        double u0, K_t;
        wr_model_contact_static(a->model, j, &u0, &K_t);
        const double v[NHARMKEYS - 4] = {
            freq_Hz, spec->load_N[j], q->amplitude_m, q->max_dynamic_force_N, q->max_force_N,
            q->min_force_N, q->mean_force_N, q->loss_of_contact_fraction, q->separations_per_period,
            q->deflection_over_roughness, q->wheel_amplitude_m, q->rail_amplitude_m, feq[j],
            one ? cabs(q1.U_over_R)
                : wr_model_eq1_deflection_ratio(a->model, j, feq[j], q->amplitude_m),
            u0, K_t, q->dt_s,
            q->t_steady_s, q->residual, q->steps_per_period, q->converged, q->period_multiple,
            q->harmonic_N[0], q->harmonic_N[1], q->harmonic_N[2], q->harmonic_N[3],
            q->harmonic_N[4], N, spec->position_m[j] - spec->position_m[0]};
        double *w = a->last_values + (size_t)j * NHARMKEYS;
        memcpy(w, v, sizeof v);
        put_sleeper(w + NHARMKEYS - 4, &sp[j]);
    }
    memcpy(values, a->last_values, sizeof(double) * NHARMKEYS);
    return WR_OK;
}

/* Wheel j's nv values of the last run of this kind (1 harmonic, 2 random, 3 flat). */
static int last_wheel(const wr_api *a, int kind, int j, int nv, double *values, wr_error *err)
{
    static const char *const study[] = {"", "harmonic", "random", "flat"};
    if (a->last != kind)
        return wr_error_set(err, WR_EINVAL, "%s wheel results: no %s run on this handle since "
                            "its last setting", study[kind], study[kind]);
    if (j < 0 || j >= a->last_n)
        return wr_error_set(err, WR_EINVAL, "wheel %d: the run had wheels 0..%d", j, a->last_n - 1);
    memcpy(values, a->last_values + (size_t)j * nv, sizeof(double) * (size_t)nv);
    return WR_OK;
}

int wr_api_harmonic_wheel(wr_api *a, int j, double *values, wr_error *err)
{
    return last_wheel(a, 1, j, NHARMKEYS, values, err);
}

/* ---- random and roughness ---------------------------------------------------------------- */

#define SPREAD(k) k "_spread_mean", k "_spread_min", k "_spread_max", k "_spread_p05", k "_spread_p95"
static const char *const RANDOM_KEYS[] = {
    "load_N", "seed", "realisations", "periodic", "transient_converged", "transient_periods",
    "mean_abs_diff_dB", "loss_of_contact_percent", "max_force_over_load", "max_force_N",
    "min_force_N", "mean_force_N", "mean_force_lin_N", "rms_dynamic_force_N",
    "rms_dynamic_force_lin_N", "rms_roughness_m", "u0_m", "rms_over_u0", "K_t_N_m", "dt_s",
    "analysed_s", "transient_s", "separations", "reconstructed_tm852_spectrum", "speed_m_s",
    "n_wheels", "position_m", "delay_s", "loss_of_contact_fraction", "max_dynamic_force_N",
    "sleeper_passing_Hz", "sleeper_passing_1_N",
    "sleeper_passing_2_N", "sleeper_passing_3_N",
    SPREAD("mean_abs_diff_dB"),
    SPREAD("loss_of_contact_percent"), SPREAD("max_force_over_load")};
static const char *const RANDOM_COLS[] = {
    "f_Hz", "f_centre_Hz", "level_nl_dB_re_1N", "level_lin_dB_re_1N", "level_eq1_dB_re_1N",
    "diff_dB", "roughness_level_dB_re_1um", SPREAD("level_nl_dB_re_1N"),
    SPREAD("level_lin_dB_re_1N"), SPREAD("diff_dB")};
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

/* wr_api_roughness: src/api/api_rough.c */

/* The spectra of a random case: spectrum alone is the wheels' (independent at every wheel;
 * one wheel: its roughness), rail-spectrum / wheel-spectrum as the CLI's options; each mapped
 * at V (NAN: its own speed); the first's info. */
static int random_spectra(const wr_api *a, const char *spectrum, double V, wr_band_spectrum *rail,
                          wr_band_spectrum *wheel, int *have_rail, int *have_wheel,
                          int *tm852, wr_random_spectrum_info *info, wr_error *err)
{
    const char *rs = a->rail_spectrum[0] ? a->rail_spectrum : NULL;
    const char *ws = a->wheel_spectrum[0] ? a->wheel_spectrum : NULL;
    if (spectrum && spectrum[0] && (rs || ws))
        return wr_error_set(err, WR_EINVAL, "spectrum '%s' means independent roughness at each "
                            "wheel: give it, or rail-spectrum and/or wheel-spectrum, not both",
                            spectrum);
    if (!rs && !ws) ws = spectrum;
    if (!(rs || (ws && ws[0])))
        return wr_error_set(err, WR_EINVAL, "random: no roughness spectrum (spectrum, "
                            "rail-spectrum or wheel-spectrum)");
    *have_rail = rs != NULL;
    *have_wheel = ws != NULL;
    *tm852 = (ws && wr_random_spectrum_tm852(ws)) || (rs && wr_random_spectrum_tm852(rs));
    wr_random_spectrum_info i2;
    int rc = WR_OK;
    if (ws && !(rc = wr_random_spectrum_bands(ws, NULL, V, 50, 5000, wheel, info, err)))
        rc = wr_band_spectrum_check(wheel, err);
    if (!rc && rs && !(rc = wr_random_spectrum_bands(rs, NULL, V, 50, 5000, rail, ws ? &i2 : info,
                                                      err)))
        rc = wr_band_spectrum_check(rail, err);
    return rc;
}

int wr_api_random(wr_api *a, const char *spectrum, double speed_m_s, double *values,
                  double *bands, int max_bands, int *nbands, wr_error *err)
{
    wr_synth_params sp;
    wr_band_spectrum rb, wb;
    wr_random_spectrum_info info;
    wr_random_result *res = NULL;
    wr_random_stats *st = NULL;
    int rc, nreal = a->nreal, hr = 0, hw = 0, tm = 0, N = 1;
    study_start(a);
    a->rough.from_file = 0;
    memset(&info, 0, sizeof info);
    /* the train speed: the argument, else the speed setting; the spectra mapped at it, the
     * model built at it (or at a spectrum's own speed) */
    const double V = !isnan(speed_m_s) ? speed_m_s : a->speed;
    if ((rc = wr_api_rough_rules(&a->rough, spectrum,
                                 a->rail_spectrum[0] || a->wheel_spectrum[0], a->wheels_given,
                                 a->duration_s, err)))
        return rc;
    if (a->rough.file[0]) /* a measured series (api_rough.c) */
        return wr_api_rough_random_file(a, &a->rough, V, values, bands, max_bands, nbands, err);
    if (nreal < 1 || nreal > 10000)
        return wr_error_set(err, WR_EINVAL, "realisations %d: must be 1..10000", nreal);
    if ((rc = synth_params(a, &sp, err)) ||
        (rc = random_spectra(a, spectrum, V, &rb, &wb, &hr, &hw, &tm, &info, err)) ||
        (rc = build_at(a, isnan(V) && a->wheels_given ? info.speed_m_s : V, err)) ||
        (rc = wr_api_rough_filter(&a->rough, &wb, a->sim.load_N, isnan(V) ? info.speed_m_s : V,
                                  err)))
        goto done;
    N = wr_model_get_spec(a->model)->n_wheels;
    const wr_band_spectrum *rail = hr ? &rb : NULL, *wheel = hw ? &wb : NULL;
    wr_random_params rp = a->rp;
    rp.sim = a->sim;
    if (!isnan(a->duration_s)) {
        if (!(a->duration_s > 0 && isfinite(a->duration_s))) {
            rc = wr_error_set(err, WR_EINVAL, "duration %g s: must be positive", a->duration_s);
            goto done;
        }
        rp.analysis_periods = wr_random_analysis_periods(a->duration_s, 1.0 / sp.df_Hz);
    }
    res = calloc((size_t)nreal * (size_t)N, sizeof *res); /* [k N + j] */
    st = calloc((size_t)N, sizeof *st);
    double delay[WR_MODEL_MAX_WHEELS];
    wr_model_sleeper_passing sl[WR_MODEL_MAX_WHEELS];
    if (!res || !st) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory for %d realisations", nreal);
        goto done;
    }
    /* realisation 0 (the seed's), the others side by side (one wheel) or one by one */
    if ((rc = wr_model_random_spectrum_run(a->model, &rp, rail, wheel, &sp, 0, 0, res, delay, sl,
                                           NULL, err)) ||
        (rc = wr_model_random_realisations(a->model, &rp, rail, wheel, &sp, 1, nreal - 1, 0,
                                           res + N, err)))
        goto done;
    wr_random_result *w1 = malloc(sizeof *w1 * (size_t)nreal);
    for (int j = 0; w1 && !rc && nreal > 1 && j < N; j++) {
        for (int k = 0; k < nreal; k++) w1[k] = res[(size_t)k * N + j];
        rc = wr_random_stats_of(w1, nreal, &st[j], err);
    }
    /* the CLI's rule: no steady response (or a band without a line) is an error, not numbers */
    for (int k = 0; w1 && !rc && k < nreal * N; k++)
        rc = wr_random_result_check(&res[k], wr_model_get_spec(a->model)->load_N[k % N], err);
    free(w1);
    if (!w1 && !rc) rc = wr_error_set(err, WR_ENOMEM, "out of memory for %d realisations", nreal);
    if (rc || (rc = wr_api_random_keep(a, res, nreal > 1 ? st : NULL, nreal, sp.seed, tm,
                                       isnan(V) ? info.speed_m_s : V, delay, sl, max_bands, err)))
        goto done;
    rc = wr_api_random_wheel(a, 0, values, bands, max_bands, nbands, err);
done:
    free(res);
    free(st);
    return rc;
}

/* A random run's results kept per wheel (api_rough.h): the keys of RANDOM_KEYS, the bands of
 * RANDOM_COLS. */
int wr_api_random_keep(wr_api *a, const wr_random_result *res, const wr_random_stats *st,
                       int nreal, double seed, int tm, double speed_m_s, const double *delay,
                       const wr_model_sleeper_passing *sl, int max_bands, wr_error *err)
{
    static const wr_random_stats none; /* one realisation: no spread (NAN) */
    const wr_model_spec *spec = wr_model_get_spec(a->model);
    const int N = spec->n_wheels;
    int rc;
    if (res[0].bands.n > max_bands)
        return wr_error_set(err, WR_EINVAL, "%d bands, room for %d", res[0].bands.n, max_bands);
    if ((rc = keep_last(a, 2, N, NRANDKEYS, max_bands, NRANDCOLS, err))) return rc;
    for (int j = 0; j < N; j++) {
        const wr_random_stats *sj = st ? &st[j] : &none;
        const wr_random_result *q = &res[j];
        double *vj = a->last_values + (size_t)j * NRANDKEYS;
        const double v[] = {
            spec->load_N[j], seed, nreal, q->periodic,
            q->nl.transient_converged && q->lin.transient_converged, q->transient_periods,
            q->mean_abs_diff_dB, 100 * q->nl.loss_of_contact_fraction, q->max_force_over_load,
            q->nl.max_force_N, q->nl.min_force_N, q->nl.mean_force_N, q->lin.mean_force_N,
            q->nl.rms_dynamic_force_N, q->lin.rms_dynamic_force_N, q->rms_roughness_m, q->u0_m,
            q->rms_over_u0, q->K_t_N_m, q->dt_s, q->analysed_s, q->nl.transient_s,
            (double)q->nl.separations, tm, speed_m_s, N,
            spec->position_m[j] - spec->position_m[0], delay[j], q->nl.loss_of_contact_fraction,
            q->nl.max_force_N - spec->load_N[j]};
        memcpy(vj, v, sizeof v);
        int k = (int)(sizeof v / sizeof *v);
        put_sleeper(vj + k, &sl[j]);
        k += 4;
        put_spread(vj + k, &sj->mean_abs_diff_dB, nreal > 1);
        put_spread(vj + k + 5, &sj->loss_of_contact_percent, nreal > 1);
        put_spread(vj + k + 10, &sj->max_force_over_load, nreal > 1);
        for (int b = 0; b < q->bands.n; b++) {
            double *row = a->last_bands + ((size_t)j * max_bands + b) * NRANDCOLS;
            const double c[] = {q->bands.band[b].nominal_Hz, q->bands.band[b].centre_Hz,
                                q->nl.level_dB[b],           q->lin.level_dB[b],
                                q->level_eq1_dB[b],          q->diff_dB[b],
                                q->roughness_level_dB[b]};
            memcpy(row, c, sizeof c);
            put_spread(row + 7, &sj->level_nl_dB[b], nreal > 1);
            put_spread(row + 12, &sj->level_lin_dB[b], nreal > 1);
            put_spread(row + 17, &sj->diff_dB[b], nreal > 1);
        }
    }
    a->last_nbands = res[0].bands.n;
    return WR_OK;
}

int wr_api_random_wheel(wr_api *a, int j, double *values, double *bands, int max_bands,
                        int *nbands, wr_error *err)
{
    int rc = last_wheel(a, 2, j, NRANDKEYS, values, err);
    if (rc) return rc;
    if (a->last_nbands > max_bands)
        return wr_error_set(err, WR_EINVAL, "%d bands, room for %d", a->last_nbands, max_bands);
    /* wheel j's rows: last_bmax apart (the run's max_bands) */
    for (int b = 0; b < a->last_nbands; b++)
        memcpy(bands + (size_t)b * NRANDCOLS,
               a->last_bands + ((size_t)j * a->last_bmax + b) * NRANDCOLS,
               sizeof(double) * NRANDCOLS);
    *nbands = a->last_nbands;
    return WR_OK;
}

/* ---- wheel flat ------------------------------------------------------------------------------ */

static const char *const FLAT_KEYS[] = {
    "speed_m_s", "depth_m", "critical_speed_m_s", "max_force_N", "max_force_over_load",
    "t_max_force_s", "min_force_N", "loss_of_contact_s", "separations", "dt_s", "load_N",
    "n_wheels", "position_m", "sleeper_passing_Hz", "sleeper_passing_1_N",
    "sleeper_passing_2_N", "sleeper_passing_3_N"};
#define NFLATKEYS ((int)(sizeof FLAT_KEYS / sizeof *FLAT_KEYS))

int wr_api_flat_nkeys(void) { return NFLATKEYS; }
const char *wr_api_flat_key(int i) { return i >= 0 && i < NFLATKEYS ? FLAT_KEYS[i] : NULL; }

int wr_api_flat(wr_api *a, double speed_m_s, double *values, wr_error *err)
{
    study_start(a);
    wr_flat f;
    wr_flat_default(&f);
    f.kind = a->flat_rounded ? WR_FLAT_ROUNDED : WR_FLAT_NEW;
    f.length_m = a->flat_length;
    f.depth_m = a->flat_depth;
    f.wheel_radius_m = a->flat_radius;
    f.speed_m_s = speed_m_s;
    int rc = wr_flat_check(&f, err);
    if (rc) return rc;
    if (!a->flat_rounded && f.depth_m != 0.0)
        return wr_error_set(err, WR_EINVAL, "depth %g m applies to a rounded flat (a new flat's "
                            "depth follows from its length)", f.depth_m);
    f.t_centre_s = wr_flat_lead_in_s(&f);
    /* the train speed is the flat's (a rolling model is built at it) */
    if ((rc = build_at(a, a->wheels_given ? speed_m_s : a->speed, err))) return rc;
    const wr_model_spec *spec = wr_model_get_spec(a->model);
    const int N = spec->n_wheels;
    wr_flat_result r[WR_MODEL_MAX_WHEELS];
    wr_model_sleeper_passing sp[WR_MODEL_MAX_WHEELS];
    hist_reset(a, N);
    if ((rc = wr_model_flat_run(a->model, a->sim.dt_s, &f, a->flat_tail,
                                !strcmp(a->contact, "linear"), r, sp, hist_row, a, err)))
        return rc == WR_ESTOP ? wr_error_set(err, WR_ENOMEM, "out of memory for the history") : rc;
    if ((rc = keep_last(a, 3, N, NFLATKEYS, 0, 0, err))) return rc;
    for (int j = 0; j < N; j++) {
        const wr_flat_result *q = &r[j];
        if (!isfinite(q->max_force_N) || !isfinite(q->min_force_N)) {
            study_start(a);
            return wr_error_set(err, WR_ENUMERIC, "speed %g m/s: the result is not finite (peak "
                                "force %g N)", speed_m_s, q->max_force_N);
        }
        double *w = a->last_values + (size_t)j * NFLATKEYS;
        const double v[NFLATKEYS - 4] = {
            q->speed_m_s, q->depth_m, q->critical_speed_m_s, q->max_force_N,
            q->max_force_over_load, q->t_max_force_s, q->min_force_N, q->loss_of_contact_s,
            (double)q->separations, q->dt_s, spec->load_N[j], N,
            spec->position_m[j] - spec->position_m[0]};
        memcpy(w, v, sizeof v);
        put_sleeper(w + NFLATKEYS - 4, &sp[j]);
    }
    memcpy(values, a->last_values, sizeof(double) * NFLATKEYS);
    return WR_OK;
}

int wr_api_flat_wheel(wr_api *a, int j, double *values, wr_error *err)
{
    return last_wheel(a, 3, j, NFLATKEYS, values, err);
}

/* ---- the Fig. 5 sweep -------------------------------------------------------------------------- */

static const char *const SWEEP_COLS[] = {
    "f_Hz", "roughness_amplitude_m", "max_force_nl_N", "max_force_lin_N", "max_force_eq1_N",
    "ratio_nl_lin", "loss_of_contact_fraction", "deflection_ratio_lin", "deflection_ratio_nl",
    "h2_over_h1_nl", "period_multiple_nl", "converged", "sleeper_passing_Hz",
    "sleeper_passing_1_N"};
#define NSWEEPCOLS ((int)(sizeof SWEEP_COLS / sizeof *SWEEP_COLS))

int wr_api_sweep_ncols(void) { return NSWEEPCOLS; }
const char *wr_api_sweep_col(int j) { return j >= 0 && j < NSWEEPCOLS ? SWEEP_COLS[j] : NULL; }

int wr_api_sweep(wr_api *a, double fmin_Hz, double fmax_Hz, int per_octave, double amp_scale,
                 double *rows, size_t cap, int *n_rows, wr_error *err)
{
    wr_band bands[512];
    int nb = 0, rc;
    study_start(a);
    if (!(amp_scale > 0) || !isfinite(amp_scale))
        return wr_error_set(err, WR_EINVAL, "amp_scale %g: must be a positive factor", amp_scale);
    if ((rc = wr_bands_range(fmin_Hz, fmax_Hz, per_octave, bands, 512, &nb, err)) ||
        (rc = excite_check(a, err)) || (rc = build(a, err)))
        return rc;
    const int N = wr_model_get_spec(a->model)->n_wheels;
    *n_rows = nb;
    if (cap < (size_t)nb * (size_t)N * NSWEEPCOLS)
        return wr_error_set(err, WR_EINVAL, "sweep: %d bands x %d wheels of %d columns, room for "
                            "%zu values", nb, N, NSWEEPCOLS, cap);
    double f[512];
    for (int i = 0; i < nb; i++) f[i] = bands[i].centre_Hz;
    wr_sweep_row *sr = calloc((size_t)nb * (size_t)N, sizeof *sr);
    wr_model_sleeper_passing *sp = calloc((size_t)nb * (size_t)N, sizeof *sp);
    wr_harmonic_params hp = a->hp;
    hp.sim = a->sim;
    if (!sr || !sp) rc = wr_error_set(err, WR_ENOMEM, "out of memory for %d sweep rows", nb);
    if (!rc) rc = wr_model_harmonic_sweep(a->model, &hp, a->excite, f, nb, wr_fig4_amplitude_fn,
                                          &amp_scale, sr, sp, err);
    for (int k = 0; !rc && k < nb * N; k++) {
        const wr_sweep_row *r = &sr[k];
        const int conv = r->nl.converged && r->lin.converged;
        if (conv && !(isfinite(r->nl.max_dynamic_force_N) && isfinite(r->lin.max_dynamic_force_N) &&
                      isfinite(r->max_force_eq1_N))) {
            rc = wr_error_set(err, WR_ENUMERIC, "sweep: a non-finite force at %g Hz", r->f_Hz);
            break;
        }
        const double h1 = r->nl.harmonic_N[0];
        const double v[NSWEEPCOLS] = {
            r->f_Hz, r->amplitude_m, r->nl.max_dynamic_force_N, r->lin.max_dynamic_force_N,
            r->max_force_eq1_N, r->nl.max_dynamic_force_N / r->lin.max_dynamic_force_N,
            r->nl.loss_of_contact_fraction, r->lin.deflection_over_roughness,
            r->nl.deflection_over_roughness, h1 > 0 ? r->nl.harmonic_N[1] / h1 : (double)NAN,
            r->nl.period_multiple, conv,
            sp[k].valid ? sp[k].sleeper_passing_Hz : (double)NAN,
            sp[k].valid && sp[k].n_harm > 0 ? sp[k].harm[0].amplitude_N : (double)NAN};
        memcpy(rows + (size_t)k * NSWEEPCOLS, v, sizeof v);
    }
    free(sr);
    free(sp);
    return rc;
}

/* ---- the track's rational model ------------------------------------------------------------ */

int wr_api_save_track_tf(wr_api *a, const char *path, wr_error *err)
{
    int rc = a->built ? WR_OK : build(a, err);
    if (rc) return rc;
    if (!path || !*path) return wr_error_set(err, WR_EINVAL, "save: no file name");
    return wr_fit_save_tf_json(path, wr_track_tf(wr_model_track(a->model)), err);
}

/* ---- the contact law ------------------------------------------------------------------------ */

int wr_api_contact(wr_api *a, double load_N, int n, const double *u_m, double *f_hertz_N,
                   double *f_lin_N, wr_error *err)
{
    wr_contact hz, lin;
    int rc = wr_contact_hertz(a->C_H, &hz, err);
    if (rc) return rc;
    if (f_lin_N && (rc = wr_contact_linearise(&hz, load_N, &lin, err))) return rc;
    for (int i = 0; i < n; i++) {
        if (!isfinite(u_m[i]))
            return wr_error_set(err, WR_EINVAL, "deflection %d = %g m: must be finite", i, u_m[i]);
        if (f_hertz_N) f_hertz_N[i] = wr_contact_force(&hz, u_m[i], NULL);
        if (f_lin_N) f_lin_N[i] = wr_contact_force(&lin, u_m[i], NULL);
    }
    return WR_OK;
}

/* ---- params: the model's parameters and derived quantities (`wrsim params`) ------------- */

static const char *const PARAMS_KEYS[] = {
    "load_N", "wheel_mass_kg", "hertz_constant_N_m1.5", "dt_s", "rk4_lambda_max_1_s",
    "rk4_dt_max_s", "rk4_stable", "u0_m", "K_t_N_m", "track_static_receptance_m_N",
    "wheel_contact_resonance_Hz", "n_wheels"};
#define NPARAMSKEYS ((int)(sizeof PARAMS_KEYS / sizeof *PARAMS_KEYS))
int wr_api_params_nkeys(void) { return NPARAMSKEYS; }
const char *wr_api_params_key(int i) { return i >= 0 && i < NPARAMSKEYS ? PARAMS_KEYS[i] : NULL; }

int wr_api_params(wr_api *a, double *values, wr_error *err)
{
    int rc = build(a, err);
    wr_model_summary s;
    if (rc || (rc = wr_model_summary_get(a->model, a->sim.dt_s, &s, err))) return rc;
    const wr_model_spec *ms = wr_model_get_spec(a->model);
    const double v[NPARAMSKEYS] = {
        ms->load_N[0], ms->wheel.mass_kg, a->C_H, a->sim.dt_s, s.rk4_lambda_max_1_s,
        s.rk4_dt_max_s, isnan(s.rk4_dt_max_s) ? NAN : a->sim.dt_s <= s.rk4_dt_max_s, s.u0_m,
        s.K_t_N_m, s.H0_m_N, s.f_contact_Hz, ms->n_wheels};
    memcpy(values, v, sizeof v);
    return WR_OK;
}

int wr_api_params_array(wr_api *a, const char *name, double *out, int cap, int *n,
                        wr_error *err)
{
    int rc = build(a, err);
    wr_model_summary s;
    if (rc || (rc = wr_model_summary_get(a->model, a->sim.dt_s, &s, err))) return rc;
    const wr_model_spec *ms = wr_model_get_spec(a->model);
    double buf[2 * WR_TF_MAX_ORDER + 2 * WR_MODEL_MAX_WHEELS];
    int k = 0;
    if (!name) name = "";
    if (!strcmp(name, "track_a"))
        for (int i = 0; i < s.tf.n; i++) buf[k++] = s.tf.a[i];
    else if (!strcmp(name, "track_b"))
        for (int i = 0; i <= s.tf.m; i++) buf[k++] = s.tf.b[i];
    else if (!strcmp(name, "poles"))
        for (int i = 0; i < s.n_poles; i++) {
            buf[k++] = creal(s.poles[i]);
            buf[k++] = cimag(s.poles[i]);
        }
    else if (!strcmp(name, "positions_m") || !strcmp(name, "loads_N"))
        for (int j = 0; j < ms->n_wheels; j++)
            buf[k++] = name[0] == 'p' ? ms->position_m[j] - ms->position_m[0] : ms->load_N[j];
    else
        return wr_error_set(err, WR_EINVAL, "params array '%s': track_a, track_b, poles, "
                            "positions_m or loads_N", name);
    *n = k;
    if (k > cap) return wr_error_set(err, WR_EINVAL, "params array '%s': %d values, room for %d",
                                     name, k, cap);
    memcpy(out, buf, sizeof(double) * (size_t)k);
    return WR_OK;
}

int wr_api_setting_known(const char *name)
{
    return name && (find_setting(name) || wr_track_param_find(name) >= 0 ||
                    !strcmp(name, "wheel-positions") || !strcmp(name, "loads"));
}

/* ---- the sleeper passing by the periodic solver (`wrsim harmonic --method periodic`) ------ */

int wr_api_periodic(wr_api *a, double *rows, int cap, int *n_wheels, double *stats,
                    wr_error *err)
{
    if (!a->moving || isnan(a->speed))
        return wr_error_set(err, WR_EINVAL, "method periodic computes wheels rolling over the "
                            "sleepers: set moving and speed");
    study_start(a);
    wr_track_spec ts;
    wr_model_spec ms; /* the settings' spec (contact, track, wheels checked as for a run) */
    int rc = model_spec(a, a->speed, &ts, &ms, err);
    if (rc) return rc;
    const int N = ms.n_wheels, w = 4 + WR_MODEL_SP_MAX_HARM;
    *n_wheels = N;
    if (cap < N * w)
        return wr_error_set(err, WR_EINVAL, "periodic: %d wheels need %d doubles, room for %d",
                            N, N * w, cap);
    wr_model_sleeper_passing sp[WR_MODEL_MAX_WHEELS];
    wr_periodic_stats st;
    wr_track *trk = NULL; /* the exact track, no time-domain model */
    if ((rc = wr_track_create(&ts, &trk, err))) return rc;
    ms.track = trk;
    ms.track_spec = NULL;
    rc = wr_model_spec_sleeper_passing(&ms, NULL, sp, &st, err);
    wr_track_destroy(trk);
    if (rc) return rc;
    for (int j = 0; j < N; j++) {
        double *r = rows + (size_t)j * w;
        r[0] = ms.position_m[j] - ms.position_m[0];
        r[1] = ms.load_N[j];
        r[2] = sp[j].valid ? sp[j].sleeper_passing_Hz : (double)NAN;
        r[3] = sp[j].valid ? sp[j].n_harm : 0;
        for (int h = 0; h < WR_MODEL_SP_MAX_HARM; h++)
            r[4 + h] = sp[j].valid && h < sp[j].n_harm ? sp[j].harm[h].amplitude_N : (double)NAN;
    }
    stats[0] = (double)st.n_points;
    stats[1] = st.symmetry_defect;
    return WR_OK;
}

/* ---- for the module's other files (api/api_internal.h: api_noise.c, api_impact.c) -------- */

void wr_api_study_begin(wr_api *a) { study_start(a); }

/* api/api_rough.h (api_rough.c) */
wr_api_rough *wr_api_rough_of(wr_api *a) { return &a->rough; }

int wr_api_track_spec_get(const wr_api *a, wr_track_spec *ts, wr_error *err)
{
    return track_spec(a, ts, err);
}

void wr_api_model_settings_get(const wr_api *a, wr_sim_params *sim, const char **contact)
{
    *sim = a->sim;
    *contact = a->contact;
}

void wr_api_model_invalidate(wr_api *a) { a->built = 0; }

int wr_api_model_get(wr_api *a, double V, const wr_model **m, wr_error *err)
{
    int rc = build_at(a, V, err);
    *m = rc ? NULL : a->model;
    return rc;
}

int wr_api_random_settings_get(const wr_api *a, wr_api_random_settings *s, wr_error *err)
{
    s->rp = a->rp;
    s->rp.sim = a->sim;
    s->nreal = a->nreal;
    s->duration_s = a->duration_s;
    return synth_params(a, &s->synth, err);
}

int wr_api_model_spec_get(wr_api *a, double V, wr_track **track, wr_model_spec *ms,
                          wr_error *err)
{
    wr_track_spec ts;
    *track = NULL;
    int rc = model_spec(a, V, &ts, ms, err);
    if (!rc) rc = wr_track_create(&ts, track, err);
    ms->track_spec = NULL; /* ts dies here: the spec borrows the track built from it */
    ms->track = *track;
    return rc;
}

int wr_api_model_json(wr_api *a, char *buf, size_t cap, size_t *len, wr_error *err)
{
    int rc = a->built ? WR_OK : build(a, err); /* the last run's model (random: its speed) */
    return rc ? rc : wr_model_json(a->model, "", buf, cap, len, err);
}
