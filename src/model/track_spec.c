/*
 * The track specification (wrsim/track_spec.h): parameters by name, the refusal of a
 * parameter the chosen model does not use, and the exact track model it names.
 *
 * Rail (docs/track.md): the section's E, G, rho, A, I, kappa (wr_rail_section), each rail
 * parameter given over it. Supports of the discrete and finite tracks: the per-metre
 * foundation (k_pad N/m^2, c_pad N s/m^2, m_sleeper kg/m, k_ballast, c_ballast) times the
 * spacing d (m) gives K (N/m), C (N s/m), M (kg) per support (wr_support_from_foundation),
 * each per-support value given over it. Finite track (method A): N supports at
 * (i - floor((N-1)/2)) d, i = 0..N-1, centred on the force, which stays in the bay [0, d)
 * at its position reduced modulo d.
 */
#include "wrsim/track_spec.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

enum {
    U_MDOF = WR_TRACK_USE_MDOF,
    U_CONTINUOUS = WR_TRACK_USE_CONTINUOUS,
    U_DISCRETE = WR_TRACK_USE_DISCRETE,
    U_FINITE = WR_TRACK_USE_FINITE,
    U_MEASURED = WR_TRACK_USE_MEASURED,
    U_SAVED = WR_TRACK_USE_SAVED,
};
#define U_EXACT (U_CONTINUOUS | U_DISCRETE | U_FINITE)
#define U_SUPPORTS (U_DISCRETE | U_FINITE)
#define U_FIT (U_EXACT | U_MEASURED)

typedef struct param {
    const char *name;
    char type;  /* 'd' double, 'i' int, 't' text, 'a' array */
    size_t off; /* field of wr_track_spec ('d', 'i') */
    int uses;
    wr_qty qty; /* the unit of a number (wrsim/units.h) */
} param;

#define F(field) offsetof(wr_track_spec, field)
static const param PARAMS[WR_TRACK_P_COUNT] = {
    [WR_TRACK_P_RAIL] = {"rail", 't', 0, U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_BEAM] = {"beam", 't', 0, U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_RAIL_E] = {"rail-E", 'd', F(rail_set.E_Pa), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_RAIL_G] = {"rail-G", 'd', F(rail_set.G_Pa), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_RAIL_DENSITY] = {"rail-density", 'd', F(rail_set.rho_kg_m3), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_RAIL_AREA] = {"rail-area", 'd', F(rail_set.A_m2), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_RAIL_I] = {"rail-I", 'd', F(rail_set.I_m4), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_RAIL_KAPPA] = {"rail-shear-coefficient", 'd', F(rail_set.kappa), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_RAIL_MASS] = {"rail-mass", 'd', F(rail_set.m_kg_m), U_EXACT, WR_Q_MASS_PM},
    [WR_TRACK_P_RAIL_ETA] = {"rail-loss-factor", 'd', F(rail_set.eta), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_RAIL_DAMPING] = {"rail-damping", 'd', F(rail_set.c_N_s_m2), U_EXACT, WR_Q_DAMP_PM},
    [WR_TRACK_P_SUPPORTS] = {"supports", 'i', F(layers), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_PAD_K] = {"pad-stiffness", 'd', F(fdn.k_pad_N_m2), U_EXACT, WR_Q_STIFF_PM},
    [WR_TRACK_P_PAD_ETA] = {"pad-loss-factor", 'd', F(fdn.eta_pad), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_PAD_C] = {"pad-damping", 'd', F(fdn.c_pad_N_s_m2), U_EXACT, WR_Q_DAMP_PM},
    [WR_TRACK_P_SLEEPER_M] = {"sleeper-mass", 'd', F(fdn.m_sleeper_kg_m), U_EXACT, WR_Q_MASS_PM},
    [WR_TRACK_P_BALLAST_K] = {"ballast-stiffness", 'd', F(fdn.k_ballast_N_m2), U_EXACT, WR_Q_STIFF_PM},
    [WR_TRACK_P_BALLAST_ETA] = {"ballast-loss-factor", 'd', F(fdn.eta_ballast), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_BALLAST_C] = {"ballast-damping", 'd', F(fdn.c_ballast_N_s_m2), U_EXACT, WR_Q_DAMP_PM},
    [WR_TRACK_P_SUPPORT_DAMPING] = {"support-damping", 't', 0, U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_PAD_K_SUPPORT] = {"pad-stiffness-per-support", 'd', F(sup.K_pad_N_m), U_SUPPORTS, WR_Q_STIFFNESS},
    [WR_TRACK_P_PAD_C_SUPPORT] = {"pad-damping-per-support", 'd', F(sup.C_pad_N_s_m), U_SUPPORTS, WR_Q_DAMPING},
    [WR_TRACK_P_SLEEPER_M_SUPPORT] = {"sleeper-mass-per-support", 'd', F(sup.M_sleeper_kg), U_SUPPORTS, WR_Q_MASS},
    [WR_TRACK_P_BALLAST_K_SUPPORT] = {"ballast-stiffness-per-support", 'd', F(sup.K_ballast_N_m), U_SUPPORTS, WR_Q_STIFFNESS},
    [WR_TRACK_P_BALLAST_C_SUPPORT] = {"ballast-damping-per-support", 'd', F(sup.C_ballast_N_s_m), U_SUPPORTS, WR_Q_DAMPING},
    [WR_TRACK_P_SPACING] = {"sleeper-spacing", 'd', F(d_m), U_SUPPORTS, WR_Q_LENGTH},
    [WR_TRACK_P_POSITION] = {"position", 't', F(position_m), U_SUPPORTS, WR_Q_LENGTH},
    [WR_TRACK_P_N_SUPPORTS] = {"n-supports", 'i', F(n_supports), U_FINITE, WR_Q_NUMBER},
    [WR_TRACK_P_FIT_METHOD] = {"fit-method", 't', 0, U_FIT, WR_Q_NUMBER},
    [WR_TRACK_P_FIT_NUM] = {"fit-num", 'i', F(fit_num), U_FIT, WR_Q_NUMBER},
    [WR_TRACK_P_FIT_DEN] = {"fit-den", 'i', F(fit_den), U_FIT, WR_Q_NUMBER},
    [WR_TRACK_P_FIT_FMIN] = {"fit-fmin", 'd', F(fit_fmin_Hz), U_FIT, WR_Q_FREQ},
    [WR_TRACK_P_FIT_FMAX] = {"fit-fmax", 'd', F(fit_fmax_Hz), U_FIT, WR_Q_FREQ},
    [WR_TRACK_P_FIT_POINTS] = {"fit-points", 'i', F(fit_points), U_EXACT, WR_Q_NUMBER},
    [WR_TRACK_P_TRACK_A] = {"track-a", 'a', 0, U_MDOF, WR_Q_NUMBER},
    [WR_TRACK_P_TRACK_B] = {"track-b", 'a', 0, U_MDOF, WR_Q_NUMBER},
};
#undef F
_Static_assert(WR_TRACK_P_COUNT <= 64, "wr_track_spec.given holds one bit per parameter");

void wr_track_spec_default(wr_track_spec *s)
{
    memset(s, 0, sizeof *s);
    s->model = "mdof";
    wr_tf_table2(&s->tf);
    strcpy(s->rail, "TM852");
    s->beam = WR_BEAM_TIMOSHENKO;
    wr_rail_default(&s->rail_set);
    wr_foundation_default(&s->fdn);
    s->layers = s->fdn.layers;
    s->d_m = 0.6;
    (void)wr_support_from_foundation(&s->fdn, s->d_m, &s->sup, NULL);
    s->position = WR_TRACK_AT_MIDSPAN;
    s->n_supports = WR_TRACK_FINITE_DEFAULT_SUPPORTS;
    s->fit_method = -1;
    s->fit_num = -1;
    s->fit_den = -1;
    s->fit_fmin_Hz = 50.0;
    s->fit_fmax_Hz = 5000.0;
    s->fit_points = 300;
}

int wr_track_param_find(const char *name)
{
    for (int i = 0; name && i < WR_TRACK_P_COUNT; i++)
        if (!strcmp(PARAMS[i].name, name)) return i;
    return -1;
}

const char *wr_track_param_name(int p) { return p >= 0 && p < WR_TRACK_P_COUNT ? PARAMS[p].name : NULL; }
wr_qty wr_track_param_qty(int p) { return p >= 0 && p < WR_TRACK_P_COUNT ? PARAMS[p].qty : WR_Q_NUMBER; }
int wr_track_param_uses(int p) { return p >= 0 && p < WR_TRACK_P_COUNT ? PARAMS[p].uses : 0; }
int wr_track_spec_given(const wr_track_spec *s, int p)
{
    return p >= 0 && p < WR_TRACK_P_COUNT && (s->given >> p & 1ULL);
}

static int ends_with(const char *s, const char *suffix)
{
    size_t a = strlen(s), b = strlen(suffix);
    return a > b && !strcasecmp(s + a - b, suffix);
}

int wr_track_model_uses(const char *model)
{
    if (!model) return 0;
    if (!strcmp(model, "mdof")) return U_MDOF;
    if (ends_with(model, ".json")) return U_SAVED;
    if (ends_with(model, ".csv")) return U_MEASURED;
    if (!strcmp(model, "continuous")) return U_CONTINUOUS;
    if (!strcmp(model, "discrete")) return U_DISCRETE;
    if (!strcmp(model, "finite")) return U_FINITE;
    return 0;
}

const char *wr_track_kind_name(const char *model)
{
    int use = wr_track_model_uses(model);
    if (use == U_MDOF) return "rational";
    if (use == U_SAVED) return "saved fit";
    if (use == U_MEASURED) return "measured";
    return model;
}

static int lookup(const char *name, char type, wr_error *err)
{
    int p = wr_track_param_find(name);
    if (p < 0)
        return wr_error_set(err, WR_EINVAL, "'%s' is not a track parameter", name ? name : "(null)"),
               -1;
    if (PARAMS[p].type != type && !(type == 'd' && PARAMS[p].type == 'i') &&
        !(type == 'd' && p == WR_TRACK_P_POSITION)) {
        static const char *const what[] = {"a number", "text", "an array"};
        char t = PARAMS[p].type;
        wr_error_set(err, WR_EINVAL, "track parameter '%s' takes %s", name,
                     what[t == 't' ? 1 : t == 'a' ? 2 : 0]);
        return -1;
    }
    return p;
}

int wr_track_spec_set(wr_track_spec *s, const char *name, double value, wr_error *err)
{
    int p = lookup(name, 'd', err);
    if (p < 0) return WR_EINVAL;
    if (isnan(value)) return wr_error_set(err, WR_EINVAL, "track parameter '%s' is NaN", name);
    char *field = (char *)s + PARAMS[p].off;
    if (PARAMS[p].type == 'i') {
        if (!(value == floor(value) && fabs(value) <= 1e9))
            return wr_error_set(err, WR_EINVAL, "track parameter '%s' = %g: must be an integer",
                                name, value);
        *(int *)(void *)field = (int)value;
    } else {
        if (p == WR_TRACK_P_POSITION && !(fabs(value) <= WR_TRACK_MAX_POSITION_M))
            return wr_error_set(err, WR_EINVAL, "position %g m: within %g m of a sleeper (it is "
                                "taken modulo the sleeper spacing)", value,
                                WR_TRACK_MAX_POSITION_M);
        *(double *)(void *)field = value;
        if (p == WR_TRACK_P_POSITION) s->position = WR_TRACK_AT_X;
    }
    s->given |= 1ULL << p;
    return WR_OK;
}

/* A number given as text with its unit ("5.83e8", "583MN/m^2", "0.6m"): wr_quantity_parse. */
static int set_quantity(wr_track_spec *s, int p, const char *value, wr_error *err)
{
    double v;
    wr_error e = {0};
    if (wr_quantity_parse(value, PARAMS[p].qty, &v, &e))
        return wr_error_set(err, WR_EINVAL, "track parameter '%s': %s", PARAMS[p].name, e.msg);
    return wr_track_spec_set(s, PARAMS[p].name, v, err);
}

int wr_track_spec_set_text(wr_track_spec *s, const char *name, const char *value, wr_error *err)
{
    int q = wr_track_param_find(name);
    if (q >= 0 && value && (PARAMS[q].type == 'd' || PARAMS[q].type == 'i'))
        return set_quantity(s, q, value, err);
    if (q == WR_TRACK_P_POSITION && value && value[0] && (isdigit((unsigned char)value[0]) ||
                                              strchr("+-.", value[0])))
        return set_quantity(s, q, value, err); /* "0.15m" */
    int p = lookup(name, 't', err);
    if (p < 0) return WR_EINVAL;
    if (!value) return wr_error_set(err, WR_EINVAL, "track parameter '%s': no value", name);
    switch (p) {
    case WR_TRACK_P_RAIL:
        if (strlen(value) >= sizeof s->rail)
            return wr_error_set(err, WR_EINVAL, "longer than %zu characters", sizeof s->rail - 1);
        strcpy(s->rail, value);
        break;
    case WR_TRACK_P_BEAM:
        if (!strcasecmp(value, "euler") || !strcasecmp(value, "euler-bernoulli"))
            s->beam = WR_BEAM_EULER_BERNOULLI;
        else if (!strcasecmp(value, "timoshenko"))
            s->beam = WR_BEAM_TIMOSHENKO;
        else
            return wr_error_set(err, WR_EINVAL, "unknown beam theory (timoshenko or euler)");
        break;
    case WR_TRACK_P_SUPPORT_DAMPING:
        if (!strcasecmp(value, "hysteretic")) s->fdn.damping = WR_DAMPING_HYSTERETIC;
        else if (!strcasecmp(value, "causal")) s->fdn.damping = WR_DAMPING_CAUSAL;
        else
            return wr_error_set(err, WR_EINVAL, "support damping '%s': hysteretic or causal",
                                value);
        break;
    case WR_TRACK_P_FIT_METHOD:
        if (!strcmp(value, "vf") || !strcmp(value, "vector")) s->fit_method = WR_FIT_VECTOR;
        else if (!strcmp(value, "invfreqs")) s->fit_method = WR_FIT_INVFREQS;
        else return wr_error_set(err, WR_EINVAL, "unknown fit method (invfreqs or vf)");
        break;
    default: { /* position */
        char *end = NULL;
        double x;
        if (!strcmp(value, "midspan")) s->position = WR_TRACK_AT_MIDSPAN;
        else if (!strcmp(value, "sleeper")) s->position = WR_TRACK_AT_SLEEPER;
        else if ((x = strtod(value, &end)), end == value || *end || !isfinite(x))
            return wr_error_set(err, WR_EINVAL, "position '%s': midspan, sleeper or a distance "
                                "in m from a sleeper", value);
        else if (!(fabs(x) <= WR_TRACK_MAX_POSITION_M))
            return wr_error_set(err, WR_EINVAL, "position %g m: within %g m of a sleeper (it is "
                                "taken modulo the sleeper spacing)", x, WR_TRACK_MAX_POSITION_M);
        else {
            s->position = WR_TRACK_AT_X;
            s->position_m = x;
        }
    }
    }
    s->given |= 1ULL << p;
    return WR_OK;
}

int wr_track_spec_set_array(wr_track_spec *s, const char *name, int n, const double *v,
                            wr_error *err)
{
    int p = lookup(name, 'a', err);
    if (p < 0) return WR_EINVAL;
    if (n < 1 || n > WR_TF_MAX_ORDER || !v)
        return wr_error_set(err, WR_EINVAL, "%s: %d coefficients, need 1..%d", name, n,
                            WR_TF_MAX_ORDER);
    if (p == WR_TRACK_P_TRACK_A) {
        s->tf.n = n;
        memcpy(s->tf.a, v, sizeof(double) * (size_t)n);
    } else {
        s->tf.m = n - 1;
        memset(s->tf.b, 0, sizeof s->tf.b);
        memcpy(s->tf.b, v, sizeof(double) * (size_t)n);
    }
    s->given |= 1ULL << p;
    return WR_OK;
}

/* "continuous, discrete or finite": the models of a use mask, in bit order. */
static void uses_text(int uses, char *buf, size_t n)
{
    static const char *const names[] = {"mdof", "continuous", "discrete", "finite", "FILE.csv",
                                        "FILE.json"};
    int k = 0, count = 0;
    for (int b = 0; b < 6; b++) count += uses >> b & 1;
    buf[0] = '\0';
    for (int b = 0; b < 6; b++) {
        if (!(uses >> b & 1)) continue;
        size_t l = strlen(buf);
        snprintf(buf + l, n - l, "%s%s", k == 0 ? "" : (k == count - 1 ? " or " : ", "), names[b]);
        k++;
    }
}

/* Per-metre parameter and its per-support twin: the same quantity, given one way only. */
static const int TWINS[][2] = {
    {WR_TRACK_P_PAD_K, WR_TRACK_P_PAD_K_SUPPORT},
    {WR_TRACK_P_PAD_C, WR_TRACK_P_PAD_C_SUPPORT},
    {WR_TRACK_P_SLEEPER_M, WR_TRACK_P_SLEEPER_M_SUPPORT},
    {WR_TRACK_P_BALLAST_K, WR_TRACK_P_BALLAST_K_SUPPORT},
    {WR_TRACK_P_BALLAST_C, WR_TRACK_P_BALLAST_C_SUPPORT},
};
static const int TWO_LAYER[] = {
    WR_TRACK_P_SLEEPER_M, WR_TRACK_P_BALLAST_K, WR_TRACK_P_BALLAST_ETA, WR_TRACK_P_BALLAST_C,
    WR_TRACK_P_SLEEPER_M_SUPPORT, WR_TRACK_P_BALLAST_K_SUPPORT, WR_TRACK_P_BALLAST_C_SUPPORT};

int wr_track_spec_check_unused(const wr_track_spec *s, wr_error *err)
{
    const char *model = s->model ? s->model : "(none)";
    int use = wr_track_model_uses(s->model);
    char who[96];
    for (int i = 0; use && i < WR_TRACK_P_TRACK_A; i++) {
        if (!wr_track_spec_given(s, i) || (PARAMS[i].uses & use)) continue;
        uses_text(PARAMS[i].uses, who, sizeof who);
        return wr_error_set(err, WR_EINVAL,
                            "--%s is a parameter of --track %s; --track %s does not use it",
                            PARAMS[i].name, who, model);
    }
    if (use & U_EXACT) {
        for (size_t i = 0; i < sizeof TWINS / sizeof TWINS[0]; i++)
            if (wr_track_spec_given(s, TWINS[i][0]) && wr_track_spec_given(s, TWINS[i][1]))
                return wr_error_set(err, WR_EINVAL,
                                    "--%s (per metre) and --%s: the same quantity given twice; "
                                    "give one", PARAMS[TWINS[i][0]].name,
                                    PARAMS[TWINS[i][1]].name);
        for (size_t i = 0; s->layers == 1 && i < sizeof TWO_LAYER / sizeof *TWO_LAYER; i++)
            if (wr_track_spec_given(s, TWO_LAYER[i]))
                return wr_error_set(err, WR_EINVAL,
                                    "--%s: --supports 1 (pad on a rigid base) has no sleeper or "
                                    "ballast; it needs --supports 2", PARAMS[TWO_LAYER[i]].name);
        static const int timo[] = {WR_TRACK_P_RAIL_G, WR_TRACK_P_RAIL_KAPPA};
        for (size_t i = 0; s->beam == WR_BEAM_EULER_BERNOULLI && i < 2; i++)
            if (wr_track_spec_given(s, timo[i]))
                return wr_error_set(err, WR_EINVAL, "--%s is a parameter of --beam timoshenko; "
                                    "--beam euler does not use it", PARAMS[timo[i]].name);
    }
    int a = wr_track_spec_given(s, WR_TRACK_P_TRACK_A), b = wr_track_spec_given(s, WR_TRACK_P_TRACK_B);
    if ((a || b) && strcmp(model, "mdof") != 0)
        return wr_error_set(err, WR_EINVAL,
                            "--%s is a parameter of --track mdof; --track %s does not use it",
                            a ? "track-a" : "track-b", model);
    return WR_OK;
}

/* ---- the exact model ---------------------------------------------------------------------- */

/* The rail: the named section, then every rail parameter given. */
static int build_rail(const wr_track_spec *s, wr_rail *rail, wr_error *err)
{
    wr_error e = {0};
    if (wr_rail_section(s->rail, rail, &e))
        return wr_error_set(err, WR_EINVAL, "--rail: %s", e.msg);
    rail->beam = s->beam;
    const wr_rail *g = &s->rail_set;
    if (wr_track_spec_given(s, WR_TRACK_P_RAIL_E)) rail->E_Pa = g->E_Pa;
    if (wr_track_spec_given(s, WR_TRACK_P_RAIL_G)) rail->G_Pa = g->G_Pa;
    if (wr_track_spec_given(s, WR_TRACK_P_RAIL_DENSITY)) rail->rho_kg_m3 = g->rho_kg_m3;
    if (wr_track_spec_given(s, WR_TRACK_P_RAIL_AREA)) rail->A_m2 = g->A_m2;
    if (wr_track_spec_given(s, WR_TRACK_P_RAIL_I)) rail->I_m4 = g->I_m4;
    if (wr_track_spec_given(s, WR_TRACK_P_RAIL_KAPPA)) rail->kappa = g->kappa;
    if (wr_track_spec_given(s, WR_TRACK_P_RAIL_ETA)) rail->eta = g->eta;
    if (wr_track_spec_given(s, WR_TRACK_P_RAIL_DAMPING)) rail->c_N_s_m2 = g->c_N_s_m2;
    if (wr_track_spec_given(s, WR_TRACK_P_RAIL_MASS)) rail->m_kg_m = g->m_kg_m;
    if (wr_rail_check(rail, &e)) return wr_error_set(err, WR_EINVAL, "rail: %s", e.msg);
    return WR_OK;
}

/* Per-support values: the per-metre foundation x d, then each per-support value given. */
static int build_support(const wr_track_spec *s, const wr_foundation *fdn, wr_support *sup,
                         wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "--sleeper-spacing d", s->d_m, "m")) ||
        (rc = wr_support_from_foundation(fdn, s->d_m, sup, err)))
        return rc;
    static const int per[] = {WR_TRACK_P_PAD_K_SUPPORT, WR_TRACK_P_PAD_C_SUPPORT,
                              WR_TRACK_P_SLEEPER_M_SUPPORT, WR_TRACK_P_BALLAST_K_SUPPORT,
                              WR_TRACK_P_BALLAST_C_SUPPORT};
    for (size_t i = 0; i < sizeof per / sizeof *per; i++)
        if (wr_track_spec_given(s, per[i])) {
            size_t off = PARAMS[per[i]].off - offsetof(wr_track_spec, sup);
            *(double *)(void *)((char *)sup + off) = *(const double *)(const void *)((const char *)&s->sup + off);
        }
    wr_error e = {0};
    if (wr_support_check(sup, &e))
        return wr_error_set(err, WR_EINVAL, "support (per-metre values x --sleeper-spacing %g m, "
                            "or per support): %s", s->d_m, e.msg);
    return WR_OK;
}

static int make_finite(const wr_track_spec *s, const wr_rail *rail, wr_track_model *tm,
                       wr_error *err)
{
    int N = s->n_supports;
    if (N < 1 || N > WR_TRACK_FINITE_MAX_SUPPORTS)
        return wr_error_set(err, WR_EINVAL, "--n-supports %d: must be 1..%d", N,
                            WR_TRACK_FINITE_MAX_SUPPORTS);
    double *x = malloc(sizeof(double) * (size_t)N);
    if (!x) return wr_error_set(err, WR_ENOMEM, "out of memory for %d supports", N);
    for (int i = 0; i < N; i++) x[i] = (double)(i - (N - 1) / 2) * s->d_m;
    tm->x_m = fmod(tm->x_m, s->d_m);
    if (tm->x_m < 0) tm->x_m += s->d_m;
    wr_finite_track_params fp;
    memset(&fp, 0, sizeof fp);
    fp.rail = *rail;
    fp.n_supports = N;
    fp.x_m = x;
    fp.support = tm->discrete.support;
    wr_error e = {0};
    int rc = wr_finite_track_create(&fp, &tm->finite, &e);
    free(x);
    if (rc)
        return wr_error_set(err, rc == WR_ENOMEM ? WR_ENOMEM : WR_EINVAL, "finite track: %s",
                            e.msg);
    return WR_OK;
}

int wr_track_spec_exact(const wr_track_spec *s, wr_track_model *tm, wr_error *err)
{
    const char *name = s->model ? s->model : "(none)";
    wr_track_kind kind;
    int rc;
    tm->finite = NULL;
    if (!strcmp(name, "continuous")) kind = WR_TRACK_CONTINUOUS;
    else if (!strcmp(name, "discrete")) kind = WR_TRACK_DISCRETE;
    else if (!strcmp(name, "finite")) kind = WR_TRACK_FINITE;
    else if (!strcmp(name, "mdof")) kind = WR_TRACK_RATIONAL;
    else
        return wr_error_set(err, WR_EINVAL, "--track %s: unknown track (mdof, continuous, "
                            "discrete, finite, FILE.json or FILE.csv)", name);
    if ((rc = wr_track_spec_check_unused(s, err))) return rc;
    wr_track_model_default(tm, kind);
    tm->tf = s->tf;
    wr_error e = {0};
    if (kind == WR_TRACK_RATIONAL) {
        if (wr_track_model_check(tm, &e)) return wr_error_set(err, WR_EINVAL, "track: %s", e.msg);
        return WR_OK;
    }
    wr_rail rail;
    if ((rc = build_rail(s, &rail, err))) return rc;
    wr_foundation fdn = s->fdn;
    fdn.layers = s->layers;
    if (kind == WR_TRACK_CONTINUOUS) {
        tm->continuous.rail = rail;
        tm->continuous.foundation = fdn;
    } else {
        tm->discrete.rail = rail;
        tm->discrete.d_m = s->d_m;
        if ((rc = build_support(s, &fdn, &tm->discrete.support, err))) return rc;
        tm->x_m = s->position == WR_TRACK_AT_MIDSPAN ? 0.5 * s->d_m
                  : s->position == WR_TRACK_AT_SLEEPER ? 0.0
                                                       : s->position_m;
        if (!isfinite(tm->x_m))
            return wr_error_set(err, WR_EINVAL, "--position %g m: not finite", tm->x_m);
    }
    if (kind == WR_TRACK_FINITE && (rc = make_finite(s, &rail, tm, err))) return rc;
    if (wr_track_model_check(tm, &e)) {
        wr_finite_track_destroy(tm->finite);
        tm->finite = NULL;
        return wr_error_set(err, WR_EINVAL, "track: %s", e.msg);
    }
    return WR_OK;
}
