/*
 * Track options of the CLI: exact receptance models (continuous, discrete, finite), saved
 * fits (JSON) and measured receptances (CSV), and the on-the-fly rational fit that turns any
 * of them into the state-space track the time-domain simulation needs.
 *
 * One table (TRACK_OPTS) declares every track option: its field, its unit and the --track
 * models that use it. The same table adds the options to a command, records which were
 * given (bit i of wr_cli_track_opts.given for entry i) and refuses, by name, an option the
 * chosen --track does not use: nothing a user gives is silently ignored.
 *
 * Defaults: TM 852 Table 1. The continuous track and measured CSV are fitted like the paper
 * (invfreqs, m = 3, n = 4, 50-5000 Hz); the discrete and finite tracks need a higher order
 * to capture the pinned-pinned resonance (vector fitting, 16 poles by default).
 */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"

/* Which --track models use an option. */
enum {
    U_RATIONAL = 1,   /* mdof, FILE.json */
    U_CONTINUOUS = 2,
    U_DISCRETE = 4,
    U_FINITE = 8,
    U_MEASURED = 16,  /* FILE.csv */
};
#define U_EXACT (U_CONTINUOUS | U_DISCRETE | U_FINITE)
#define U_SUPPORTS (U_DISCRETE | U_FINITE)
#define U_FIT (U_EXACT | U_MEASURED)

#define WR_FINITE_DEFAULT_SUPPORTS 201 /* method A vs B within 2e-4 (docs/track.md) */
/* A dense N x N complex solve per frequency: 2001 supports are 64 MB and ~1e10 flops per
 * frequency; method A has converged to ~1e-5 by 401 even for a lossless rail. */
#define WR_FINITE_MAX_SUPPORTS 2001

typedef struct track_opt {
    const char *name;
    wr_opt_type type; /* OPT_DOUBLE, OPT_INT or OPT_STRING (validated below) */
    wr_qty qty;
    size_t off;       /* field in wr_cli_track_opts */
    const char *arg, *help;
    int uses;
    int fit;          /* a fitting option (added only with_fit) */
    char check;       /* doubles: 'P' finite > 0, 'N' finite >= 0; ints: lo..hi; 0: none */
    int lo, hi;
} track_opt;

#define F(field) offsetof(wr_cli_track_opts, field)
static const track_opt TRACK_OPTS[] = {
    {"rail", OPT_STRING, Q_NUMBER, F(rail), "NAME", "rail section: TM852 (Table 1, default), UIC60, 60E1, UIC54 or 54E1 (each its own A and I; EN/UIC values as commonly quoted, not checked against the standards: docs/track.md)", U_EXACT, 0, 0, 0, 0},
    {"beam", OPT_STRING, Q_NUMBER, F(beam), "timoshenko|euler", "rail beam theory (default timoshenko)", U_EXACT, 0, 0, 0, 0},
    {"rail-E", OPT_DOUBLE, Q_NUMBER, F(rail_set.E_Pa), "PA", "rail Young's modulus, overriding --rail (default 2.1e11 Pa)", U_EXACT, 0, 'P', 0, 0},
    {"rail-G", OPT_DOUBLE, Q_NUMBER, F(rail_set.G_Pa), "PA", "rail shear modulus, Timoshenko only (default 0.77e11 Pa TM852, 0.81e11 Pa others)", U_EXACT, 0, 'P', 0, 0},
    {"rail-density", OPT_DOUBLE, Q_NUMBER, F(rail_set.rho_kg_m3), "KG/M3", "rail density (default 7850 kg/m^3)", U_EXACT, 0, 'P', 0, 0},
    {"rail-area", OPT_DOUBLE, Q_NUMBER, F(rail_set.A_m2), "M2", "rail cross-section area, overriding --rail (TM852 7.69e-3 m^2)", U_EXACT, 0, 'P', 0, 0},
    {"rail-I", OPT_DOUBLE, Q_NUMBER, F(rail_set.I_m4), "M4", "rail second moment of area, vertical bending (TM852 30.55e-6 m^4)", U_EXACT, 0, 'P', 0, 0},
    {"rail-shear-coefficient", OPT_DOUBLE, Q_NUMBER, F(rail_set.kappa), "K", "rail shear coefficient kappa, Timoshenko only (default 0.4)", U_EXACT, 0, 'P', 0, 0},
    {"rail-mass", OPT_DOUBLE, Q_MASS_PM, F(rail_set.m_kg_m), "KG/M", "rail mass per metre when it is not density x area (default density x area)", U_EXACT, 0, 'P', 0, 0},
    {"rail-loss-factor", OPT_DOUBLE, Q_NUMBER, F(rail_set.eta), "ETA", "rail loss factor (default 0.01; 0 allowed)", U_EXACT, 0, 'N', 0, 0},
    {"rail-damping", OPT_DOUBLE, Q_DAMP_PM, F(rail_set.c_N_s_m2), "NS/M2", "rail viscous damping per metre, beside the loss factor (default 0)", U_EXACT, 0, 'N', 0, 0},
    {"supports", OPT_INT, Q_NUMBER, F(layers), "1|2", "support layers: 2 = pad-sleeper-ballast (default), 1 = pad on rigid base", U_EXACT, 0, 'I', 1, 2},
    {"pad-stiffness", OPT_DOUBLE, Q_STIFF_PM, F(fdn.k_pad_N_m2), "N/m2", "pad stiffness per metre (default 5.83e8 N/m^2)", U_EXACT, 0, 'P', 0, 0},
    {"pad-loss-factor", OPT_DOUBLE, Q_NUMBER, F(fdn.eta_pad), "ETA", "pad loss factor (default 0.25)", U_EXACT, 0, 'N', 0, 0},
    {"pad-damping", OPT_DOUBLE, Q_DAMP_PM, F(fdn.c_pad_N_s_m2), "Ns/m2", "pad viscous damping per metre (default 0)", U_EXACT, 0, 'N', 0, 0},
    {"sleeper-mass", OPT_DOUBLE, Q_MASS_PM, F(fdn.m_sleeper_kg_m), "KG/M", "sleeper mass per metre of rail (default 270 kg/m)", U_EXACT, 0, 'N', 0, 0},
    {"ballast-stiffness", OPT_DOUBLE, Q_STIFF_PM, F(fdn.k_ballast_N_m2), "N/m2", "ballast stiffness per metre (default 8.33e7 N/m^2)", U_EXACT, 0, 'P', 0, 0},
    {"ballast-loss-factor", OPT_DOUBLE, Q_NUMBER, F(fdn.eta_ballast), "ETA", "ballast loss factor (default 1.0)", U_EXACT, 0, 'N', 0, 0},
    {"ballast-damping", OPT_DOUBLE, Q_DAMP_PM, F(fdn.c_ballast_N_s_m2), "Ns/m2", "ballast viscous damping per metre (default 0)", U_EXACT, 0, 'N', 0, 0},
    {"pad-stiffness-per-support", OPT_DOUBLE, Q_STIFFNESS, F(sup.K_pad_N_m), "N/M", "discrete/finite: pad stiffness per support, instead of --pad-stiffness x spacing", U_SUPPORTS, 0, 'P', 0, 0},
    {"pad-damping-per-support", OPT_DOUBLE, Q_DAMPING, F(sup.C_pad_N_s_m), "NS/M", "discrete/finite: pad viscous damping per support", U_SUPPORTS, 0, 'N', 0, 0},
    {"sleeper-mass-per-support", OPT_DOUBLE, Q_MASS, F(sup.M_sleeper_kg), "KG", "discrete/finite: sleeper mass per support (half sleeper for one rail)", U_SUPPORTS, 0, 'N', 0, 0},
    {"ballast-stiffness-per-support", OPT_DOUBLE, Q_STIFFNESS, F(sup.K_ballast_N_m), "N/M", "discrete/finite: ballast stiffness per support", U_SUPPORTS, 0, 'P', 0, 0},
    {"ballast-damping-per-support", OPT_DOUBLE, Q_DAMPING, F(sup.C_ballast_N_s_m), "NS/M", "discrete/finite: ballast viscous damping per support", U_SUPPORTS, 0, 'N', 0, 0},
    {"sleeper-spacing", OPT_DOUBLE, Q_LENGTH, F(d_m), "M", "sleeper spacing d of the discrete and finite tracks (default 0.6 m)", U_SUPPORTS, 0, 'P', 0, 0},
    {"position", OPT_STRING, Q_NUMBER, F(position), "midspan|sleeper|X", "discrete/finite track: force position in the bay (X in m from a sleeper; default midspan)", U_SUPPORTS, 0, 0, 0, 0},
    {"n-supports", OPT_INT, Q_NUMBER, F(n_supports), "N", "finite track: number of supports, centred on the force (default 201, at most 2001)", U_FINITE, 0, 'I', 1, WR_FINITE_MAX_SUPPORTS},
    {"fit-method", OPT_STRING, Q_NUMBER, F(fit_method), "invfreqs|vf", "how a receptance is fitted for the time domain (default invfreqs; vf for discrete, finite)", U_FIT, 1, 0, 0, 0},
    {"fit-num", OPT_INT, Q_NUMBER, F(fit_num), "M", "numerator order of the fit (default n - 1)", U_FIT, 1, 'I', 0, WR_TF_MAX_ORDER - 1},
    {"fit-den", OPT_INT, Q_NUMBER, F(fit_den), "N", "denominator order of the fit (default 4; discrete, finite 16)", U_FIT, 1, 'I', 1, WR_TF_MAX_ORDER},
    {"fit-fmin", OPT_DOUBLE, Q_FREQ, F(fit_fmin_Hz), "HZ", "lowest fitted frequency (default 50 Hz)", U_FIT, 1, 'P', 0, 0},
    {"fit-fmax", OPT_DOUBLE, Q_FREQ, F(fit_fmax_Hz), "HZ", "highest fitted frequency (default 5000 Hz)", U_FIT, 1, 'P', 0, 0},
    {"fit-points", OPT_INT, Q_NUMBER, F(fit_points), "N", "log-spaced points fitted (default 300; a measured CSV is fitted at its own points)", U_EXACT, 1, 'I', 8, 100000},
};
#undef F
#define N_TRACK_OPTS (sizeof TRACK_OPTS / sizeof TRACK_OPTS[0])
_Static_assert(N_TRACK_OPTS <= 64, "wr_cli_track_opts.given holds one bit per track option");

static int opt_index(const char *name)
{
    for (size_t i = 0; i < N_TRACK_OPTS; i++)
        if (!strcmp(TRACK_OPTS[i].name, name)) return (int)i;
    return -1;
}

static int given(const wr_cli_track_opts *t, const char *name)
{
    int i = opt_index(name);
    return i >= 0 && (t->given >> i & 1ULL);
}

void wr_cli_track_defaults(wr_cli_track_opts *t)
{
    memset(t, 0, sizeof *t);
    snprintf(t->position, sizeof t->position, "midspan");
    t->beam = "timoshenko";
    snprintf(t->rail, sizeof t->rail, "TM852");
    wr_rail_default(&t->rail_set);
    wr_foundation_default(&t->fdn);
    t->layers = t->fdn.layers;
    t->d_m = 0.6;
    (void)wr_support_from_foundation(&t->fdn, t->d_m, &t->sup, NULL);
    t->n_supports = WR_FINITE_DEFAULT_SUPPORTS;
    t->fit_method = NULL;
    t->fit_num = -1;
    t->fit_den = -1;
    t->fit_fmin_Hz = 50.0;
    t->fit_fmax_Hz = 5000.0;
    t->fit_points = 300;
}

/* OPT_FN callback: o->dest is the wr_cli_track_opts; parse into the table's field and set
 * the option's given bit. Strings are copied or mapped to literals (the value's storage may
 * not outlive the parse). */
static int apply_track_opt(const wr_opt *o, const char *val, char *msg, size_t n)
{
    wr_cli_track_opts *t = o->dest;
    int i = opt_index(o->name);
    if (i < 0 || !val) {
        snprintf(msg, n, "internal: not a track option");
        return -1;
    }
    const track_opt *d = &TRACK_OPTS[i];
    char *field = (char *)t + d->off;
    if (d->type == OPT_DOUBLE) {
        double v;
        if (wr_cli_quantity(val, d->qty, &v, msg, n)) return -1;
        if (!isfinite(v) || (d->check == 'P' && !(v > 0)) || (d->check == 'N' && !(v >= 0))) {
            snprintf(msg, n, "must be a finite number %s 0 (%s)", d->check == 'P' ? ">" : ">=",
                     wr_cli_unit(d->qty));
            return -1;
        }
        *(double *)(void *)field = v;
    } else if (d->type == OPT_INT) {
        double v;
        if (wr_cli_quantity(val, Q_NUMBER, &v, msg, n) || v != floor(v) || fabs(v) > 1e9) {
            snprintf(msg, n, "'%s' is not an integer", val);
            return -1;
        }
        if (v < d->lo || v > d->hi) {
            snprintf(msg, n, "must be %d..%d", d->lo, d->hi);
            return -1;
        }
        *(int *)(void *)field = (int)v;
    } else if (!strcmp(d->name, "beam")) {
        if (!strcasecmp(val, "euler") || !strcasecmp(val, "euler-bernoulli")) t->beam = "euler";
        else if (!strcasecmp(val, "timoshenko")) t->beam = "timoshenko";
        else {
            snprintf(msg, n, "unknown beam theory (timoshenko or euler)");
            return -1;
        }
    } else if (!strcmp(d->name, "fit-method")) {
        if (!strcmp(val, "vf") || !strcmp(val, "vector")) t->fit_method = "vf";
        else if (!strcmp(val, "invfreqs")) t->fit_method = "invfreqs";
        else {
            snprintf(msg, n, "unknown fit method (invfreqs or vf)");
            return -1;
        }
    } else { /* rail, position: fixed buffers */
        size_t cap = !strcmp(d->name, "rail") ? sizeof t->rail : sizeof t->position;
        if (strlen(val) >= cap) {
            snprintf(msg, n, "longer than %zu characters", cap - 1);
            return -1;
        }
        memcpy(field, val, strlen(val) + 1);
    }
    t->given |= 1ULL << i;
    return 0;
}

void wr_cli_track_options(wr_cli_track_opts *t, wr_optset *s, int with_fit)
{
    for (size_t i = 0; i < N_TRACK_OPTS; i++) {
        const track_opt *d = &TRACK_OPTS[i];
        if (d->fit && !with_fit) continue;
        wr_opt_add(s, (wr_opt){d->name, OPT_FN, d->qty, t, d->arg, d->help, apply_track_opt});
    }
}

int wr_cli_is_path(const char *name) { return strchr(name, '.') || strchr(name, '/'); }

static int ends_with(const char *s, const char *suffix)
{
    size_t a = strlen(s), b = strlen(suffix);
    return a > b && !strcasecmp(s + a - b, suffix);
}

/* The use class of a --track value (0: unknown name, reported by the builder). */
static int track_use(const char *track)
{
    if (!strcmp(track, "mdof") || ends_with(track, ".json")) return U_RATIONAL;
    if (ends_with(track, ".csv")) return U_MEASURED;
    if (!strcmp(track, "continuous")) return U_CONTINUOUS;
    if (!strcmp(track, "discrete")) return U_DISCRETE;
    if (!strcmp(track, "finite")) return U_FINITE;
    return 0;
}

static void uses_text(int uses, char *buf, size_t n)
{
    static const char *const names[] = {"mdof", "continuous", "discrete", "finite", "FILE.csv"};
    int k = 0, count = 0;
    for (int b = 0; b < 5; b++) count += uses >> b & 1;
    buf[0] = '\0';
    for (int b = 0; b < 5; b++) {
        if (!(uses >> b & 1)) continue;
        size_t l = strlen(buf);
        snprintf(buf + l, n - l, "%s%s", k == 0 ? "" : (k == count - 1 ? " or " : ", "), names[b]);
        k++;
    }
}

/* Per-metre option and its per-support twin: the same quantity, given one way only. */
static const char *const TWINS[][2] = {
    {"pad-stiffness", "pad-stiffness-per-support"},
    {"pad-damping", "pad-damping-per-support"},
    {"sleeper-mass", "sleeper-mass-per-support"},
    {"ballast-stiffness", "ballast-stiffness-per-support"},
    {"ballast-damping", "ballast-damping-per-support"},
};

int wr_cli_track_refuse_unused(const wr_cli_track_opts *t, const char *track, const char *cmd)
{
    int use = track_use(track);
    if (!use) return WR_EXIT_OK; /* the builder names the unknown track */
    char who[96];
    for (size_t i = 0; i < N_TRACK_OPTS; i++) {
        const track_opt *d = &TRACK_OPTS[i];
        if (!(t->given >> i & 1ULL) || (d->uses & use)) continue;
        uses_text(d->uses, who, sizeof who);
        wr_cli_error(cmd, "--%s is a parameter of --track %s; --track %s does not use it", d->name,
                     who, track);
        return WR_EXIT_USAGE;
    }
    if (!(use & U_EXACT)) return WR_EXIT_OK;
    for (size_t i = 0; i < sizeof TWINS / sizeof TWINS[0]; i++)
        if (given(t, TWINS[i][0]) && given(t, TWINS[i][1])) {
            wr_cli_error(cmd, "--%s (per metre) and --%s: the same quantity given twice; give "
                         "one", TWINS[i][0], TWINS[i][1]);
            return WR_EXIT_USAGE;
        }
    if (t->layers == 1) {
        static const char *const two_layer[] = {
            "sleeper-mass", "ballast-stiffness", "ballast-loss-factor", "ballast-damping",
            "sleeper-mass-per-support", "ballast-stiffness-per-support",
            "ballast-damping-per-support"};
        for (size_t i = 0; i < sizeof two_layer / sizeof two_layer[0]; i++)
            if (given(t, two_layer[i])) {
                wr_cli_error(cmd, "--%s: --supports 1 (pad on a rigid base) has no sleeper or "
                             "ballast; it needs --supports 2", two_layer[i]);
                return WR_EXIT_USAGE;
            }
    }
    if (!strcmp(t->beam, "euler")) {
        static const char *const timo[] = {"rail-G", "rail-shear-coefficient"};
        for (size_t i = 0; i < 2; i++)
            if (given(t, timo[i])) {
                wr_cli_error(cmd, "--%s is a parameter of --beam timoshenko; --beam euler does "
                             "not use it", timo[i]);
                return WR_EXIT_USAGE;
            }
    }
    return WR_EXIT_OK;
}

/* The rail: the named section, then every --rail-* option given. */
static int build_rail(const wr_cli_track_opts *t, wr_rail *rail, const char *cmd)
{
    wr_error err = {0};
    if (wr_rail_section(t->rail, rail, &err)) {
        wr_cli_error(cmd, "--rail: %s", err.msg);
        return WR_EXIT_USAGE;
    }
    rail->beam = !strcmp(t->beam, "euler") ? WR_BEAM_EULER_BERNOULLI : WR_BEAM_TIMOSHENKO;
    const wr_rail *g = &t->rail_set;
    if (given(t, "rail-E")) rail->E_Pa = g->E_Pa;
    if (given(t, "rail-G")) rail->G_Pa = g->G_Pa;
    if (given(t, "rail-density")) rail->rho_kg_m3 = g->rho_kg_m3;
    if (given(t, "rail-area")) rail->A_m2 = g->A_m2;
    if (given(t, "rail-I")) rail->I_m4 = g->I_m4;
    if (given(t, "rail-shear-coefficient")) rail->kappa = g->kappa;
    if (given(t, "rail-loss-factor")) rail->eta = g->eta;
    if (given(t, "rail-damping")) rail->c_N_s_m2 = g->c_N_s_m2;
    if (given(t, "rail-mass")) rail->m_kg_m = g->m_kg_m;
    if (wr_rail_check(rail, &err)) {
        wr_cli_error(cmd, "rail: %s", err.msg);
        return WR_EXIT_USAGE;
    }
    return WR_EXIT_OK;
}

/* Per-support values: the per-metre foundation x d, then each per-support option given. */
static int build_support(const wr_cli_track_opts *t, const wr_foundation *fdn, wr_support *sup,
                         const char *cmd)
{
    wr_error err = {0};
    if (wr_check_positive(&err, "--sleeper-spacing d", t->d_m, "m") ||
        wr_support_from_foundation(fdn, t->d_m, sup, &err)) {
        wr_cli_error(cmd, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    if (given(t, "pad-stiffness-per-support")) sup->K_pad_N_m = t->sup.K_pad_N_m;
    if (given(t, "pad-damping-per-support")) sup->C_pad_N_s_m = t->sup.C_pad_N_s_m;
    if (given(t, "sleeper-mass-per-support")) sup->M_sleeper_kg = t->sup.M_sleeper_kg;
    if (given(t, "ballast-stiffness-per-support")) sup->K_ballast_N_m = t->sup.K_ballast_N_m;
    if (given(t, "ballast-damping-per-support")) sup->C_ballast_N_s_m = t->sup.C_ballast_N_s_m;
    if (wr_support_check(sup, &err)) {
        wr_cli_error(cmd, "support (per-metre values x --sleeper-spacing %g m, or per support): "
                     "%s", t->d_m, err.msg);
        return WR_EXIT_USAGE;
    }
    return WR_EXIT_OK;
}

int wr_cli_track_exact(const wr_cli_track_opts *t, const char *name, const wr_tf *tf,
                       wr_track_model *tm, int *n_supports, const char *cmd)
{
    wr_error err = {0};
    wr_track_kind kind;
    int rc;
    if (!strcmp(name, "continuous")) kind = WR_TRACK_CONTINUOUS;
    else if (!strcmp(name, "discrete")) kind = WR_TRACK_DISCRETE;
    else if (!strcmp(name, "finite")) kind = WR_TRACK_FINITE;
    else if (!strcmp(name, "mdof")) kind = WR_TRACK_RATIONAL;
    else {
        wr_cli_error(cmd, "--track %s: unknown track (mdof, continuous, discrete, finite, "
                     "FILE.json or FILE.csv)", name);
        return WR_EXIT_USAGE;
    }
    if ((rc = wr_cli_track_refuse_unused(t, name, cmd))) return rc;
    wr_track_model_default(tm, kind);
    if (tf) tm->tf = *tf;
    if (n_supports) *n_supports = 0;
    if (kind == WR_TRACK_RATIONAL) {
        if (wr_track_model_check(tm, &err)) {
            wr_cli_error(cmd, "track: %s", err.msg);
            return WR_EXIT_USAGE;
        }
        return WR_EXIT_OK;
    }
    wr_rail rail;
    if ((rc = build_rail(t, &rail, cmd))) return rc;
    wr_foundation fdn = t->fdn;
    fdn.layers = t->layers;
    if (kind == WR_TRACK_CONTINUOUS) {
        tm->continuous.rail = rail;
        tm->continuous.foundation = fdn;
    } else {
        tm->discrete.rail = rail;
        tm->discrete.d_m = t->d_m;
        if ((rc = build_support(t, &fdn, &tm->discrete.support, cmd))) return rc;
        if (!strcmp(t->position, "midspan")) tm->x_m = 0.5 * t->d_m;
        else if (!strcmp(t->position, "sleeper")) tm->x_m = 0.0;
        else {
            char msg[256];
            if (wr_cli_quantity(t->position, Q_LENGTH, &tm->x_m, msg, sizeof msg) ||
                !isfinite(tm->x_m)) {
                wr_cli_error(cmd, "--position %s: %s (midspan, sleeper or a distance in m)",
                             t->position, isfinite(tm->x_m) ? msg : "not finite");
                return WR_EXIT_USAGE;
            }
        }
    }
    if (kind == WR_TRACK_FINITE) {
        /* supports at (i - h) d, i = 0..N-1, h = (N-1)/2 rounded down: centred on the
         * force, which stays in the bay [0, d) at x_m reduced modulo d. */
        int N = t->n_supports;
        if (N < 1 || N > WR_FINITE_MAX_SUPPORTS) {
            wr_cli_error(cmd, "--n-supports %d: must be 1..%d", N, WR_FINITE_MAX_SUPPORTS);
            return WR_EXIT_USAGE;
        }
        double *x = malloc(sizeof(double) * (size_t)N);
        if (!x) {
            wr_cli_error(cmd, "out of memory for %d supports", N);
            return WR_EXIT_FAIL;
        }
        for (int i = 0; i < N; i++) x[i] = (double)(i - (N - 1) / 2) * t->d_m;
        tm->x_m = fmod(tm->x_m, t->d_m);
        if (tm->x_m < 0) tm->x_m += t->d_m;
        wr_finite_track_params fp;
        memset(&fp, 0, sizeof fp);
        fp.rail = rail;
        fp.n_supports = N;
        fp.x_m = x;
        fp.support = tm->discrete.support;
        rc = wr_finite_track_create(&fp, &tm->finite, &err);
        free(x);
        if (rc) {
            wr_cli_error(cmd, "finite track: %s", err.msg);
            return rc == WR_ENOMEM ? WR_EXIT_FAIL : WR_EXIT_USAGE;
        }
        if (n_supports) *n_supports = N;
    }
    if (wr_track_model_check(tm, &err)) {
        wr_cli_error(cmd, "track: %s", err.msg);
        wr_finite_track_destroy(tm->finite);
        tm->finite = NULL;
        return WR_EXIT_USAGE;
    }
    return WR_EXIT_OK;
}

int wr_cli_track_fit(const wr_cli_track_opts *t, int discrete, int npts, const double *f_Hz,
                     const double complex *h, wr_fit_result *fit, const char **method_used,
                     const char *cmd)
{
    wr_fit_params fp;
    wr_fit_params_default(&fp);
    const char *method = t->fit_method ? t->fit_method : (discrete ? "vf" : "invfreqs");
    if (!strcmp(method, "vector")) method = "vf";
    if (!strcmp(method, "vf")) fp.method = WR_FIT_VECTOR;
    else if (!strcmp(method, "invfreqs")) fp.method = WR_FIT_INVFREQS;
    else {
        wr_cli_error(cmd, "--method %s: unknown (invfreqs or vf)", method);
        return WR_EXIT_USAGE;
    }
    if (t->fit_den == 0 || t->fit_den < -1 || t->fit_num < -1) { /* -1: not given (default) */
        wr_cli_error(cmd, "--fit-den %d / --fit-num %d: the orders must be >= 1 and >= 0",
                     t->fit_den, t->fit_num);
        return WR_EXIT_USAGE;
    }
    fp.n = t->fit_den > 0 ? t->fit_den : (discrete ? 16 : 4);
    fp.m = t->fit_num >= 0 ? t->fit_num : fp.n - 1;
    if (method_used) *method_used = method;
    wr_error err = {0};
    int rc = wr_fit(&fp, npts, f_Hz, h, fit, &err);
    if (rc) {
        wr_cli_error(cmd, "fit (%s, m = %d, n = %d): %s", method, fp.m, fp.n, err.msg);
        return rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
    }
    return WR_EXIT_OK;
}

/* ---- what was used: JSON and text ------------------------------------------------------- */

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
        else if (*c < 0x20) fprintf(f, "\\u%04x", *c);
        else fputc(*c, f);
    }
    fputc('"', f);
}

static void json_kv(FILE *f, const char *sep, const char *key, double v)
{
    fprintf(f, "%s\"%s\": ", sep, key);
    wr_json_num(f, v);
}

static const char *kind_name(const wr_cli_model *m)
{
    int use = track_use(m->track);
    if (use == U_RATIONAL) return ends_with(m->track, ".json") ? "saved fit" : "rational";
    if (use == U_MEASURED) return "measured";
    return m->track;
}

static double rail_mass(const wr_rail *r) { return r->m_kg_m > 0 ? r->m_kg_m : r->rho_kg_m3 * r->A_m2; }

void wr_cli_track_json(FILE *f, const wr_cli_model *m)
{
    fprintf(f, "\"track_model\": {\"track\": ");
    json_str(f, m->track);
    fprintf(f, ", \"kind\": \"%s\"", kind_name(m));
    if (m->has_exact) {
        const wr_track_model *tm = &m->exact;
        int cont = tm->kind == WR_TRACK_CONTINUOUS;
        const wr_rail *r = cont ? &tm->continuous.rail : &tm->discrete.rail;
        fprintf(f, ",\n    \"rail\": {\"section\": ");
        json_str(f, m->tk.rail);
        fprintf(f, ", \"beam\": \"%s\"", r->beam == WR_BEAM_EULER_BERNOULLI ? "euler" : "timoshenko");
        json_kv(f, ", ", "E_Pa", r->E_Pa);
        json_kv(f, ", ", "G_Pa", r->G_Pa);
        json_kv(f, ", ", "density_kg_m3", r->rho_kg_m3);
        json_kv(f, ", ", "area_m2", r->A_m2);
        json_kv(f, ", ", "I_m4", r->I_m4);
        json_kv(f, ", ", "shear_coefficient", r->kappa);
        json_kv(f, ", ", "mass_kg_m", rail_mass(r));
        json_kv(f, ", ", "loss_factor", r->eta);
        json_kv(f, ", ", "damping_N_s_m2", r->c_N_s_m2);
        fprintf(f, "}");
        /* per metre (continuous) or per support: the same seven quantities, in the order
         * pad stiffness, loss factor, damping, sleeper mass, ballast stiffness, loss factor,
         * damping (the ballast and sleeper only with two layers) */
        static const char *const keys[2][7] = {
            {"pad_stiffness_N_m2", "pad_loss_factor", "pad_damping_N_s_m2", "sleeper_mass_kg_m",
             "ballast_stiffness_N_m2", "ballast_loss_factor", "ballast_damping_N_s_m2"},
            {"pad_stiffness_N_m", "pad_loss_factor", "pad_damping_N_s_m", "sleeper_mass_kg",
             "ballast_stiffness_N_m", "ballast_loss_factor", "ballast_damping_N_s_m"}};
        const wr_foundation *fd = &tm->continuous.foundation;
        const wr_support *sp = &tm->discrete.support;
        double v[7] = {fd->k_pad_N_m2, fd->eta_pad, fd->c_pad_N_s_m2, fd->m_sleeper_kg_m,
                       fd->k_ballast_N_m2, fd->eta_ballast, fd->c_ballast_N_s_m2};
        if (!cont) {
            double w[7] = {sp->K_pad_N_m, sp->eta_pad, sp->C_pad_N_s_m, sp->M_sleeper_kg,
                           sp->K_ballast_N_m, sp->eta_ballast, sp->C_ballast_N_s_m};
            memcpy(v, w, sizeof v);
        }
        int layers = cont ? fd->layers : sp->layers;
        fprintf(f, ",\n    \"%s\": {\"layers\": %d", cont ? "foundation_per_metre" : "support",
                layers);
        for (int i = 0; i < (layers == 2 ? 7 : 3); i++) json_kv(f, ", ", keys[!cont][i], v[i]);
        fprintf(f, "}");
        if (!cont) {
            json_kv(f, ",\n    ", "sleeper_spacing_m", tm->discrete.d_m);
            json_kv(f, ", ", "force_position_m", tm->x_m);
            if (tm->kind == WR_TRACK_FINITE) fprintf(f, ", \"n_supports\": %d", m->tk.n_supports);
        }
    }
    if (m->fitted) {
        fprintf(f, ",\n    \"fit\": {\"method\": \"%s\", \"m\": %d, \"n\": %d", m->fit_method,
                m->tf.m, m->tf.n);
        json_kv(f, ", ", "fmin_Hz", m->tk.fit_fmin_Hz);
        json_kv(f, ", ", "fmax_Hz", m->tk.fit_fmax_Hz);
        fprintf(f, ", \"points\": %d", m->fit_npts);
        json_kv(f, ", ", "rms_error_dB", m->fit.rms_dB);
        json_kv(f, ", ", "max_error_dB", m->fit.max_dB);
        fprintf(f, "}");
    }
    fprintf(f, ",\n    \"a\": [");
    for (int i = 0; i < m->tf.n; i++) {
        fprintf(f, "%s", i ? ", " : "");
        wr_json_num(f, m->tf.a[i]);
    }
    fprintf(f, "], \"b\": [");
    for (int i = 0; i <= m->tf.m; i++) {
        fprintf(f, "%s", i ? ", " : "");
        wr_json_num(f, m->tf.b[i]);
    }
    fprintf(f, "]}");
}

void wr_cli_track_print(FILE *f, const wr_cli_model *m)
{
    if (strcmp(m->track, kind_name(m)) != 0)
        fprintf(f, "track model               %s (%s)\n", m->track, kind_name(m));
    else
        fprintf(f, "track model               %s\n", m->track);
    if (m->has_exact) {
        const wr_track_model *tm = &m->exact;
        int cont = tm->kind == WR_TRACK_CONTINUOUS;
        const wr_rail *r = cont ? &tm->continuous.rail : &tm->discrete.rail;
        int overridden = 0;
        for (size_t i = 0; i < N_TRACK_OPTS; i++)
            overridden |= !strncmp(TRACK_OPTS[i].name, "rail-", 5) && (m->tk.given >> i & 1ULL);
        fprintf(f, "  rail section            %s%s, %s beam\n", m->tk.rail,
                overridden ? " with --rail-* values" : "",
                r->beam == WR_BEAM_EULER_BERNOULLI ? "Euler-Bernoulli" : "Timoshenko");
        fprintf(f, "    E %.6g Pa, G %.6g Pa, density %.6g kg/m^3, kappa %.4g\n", r->E_Pa, r->G_Pa,
                r->rho_kg_m3, r->kappa);
        fprintf(f, "    A %.6g m^2, I %.6g m^4, mass %.6g kg/m%s\n", r->A_m2, r->I_m4, rail_mass(r),
                r->m_kg_m > 0 ? " (given)" : " (density x area)");
        fprintf(f, "    loss factor %.4g, viscous damping %.6g N s/m^2\n", r->eta, r->c_N_s_m2);
        if (cont) {
            const wr_foundation *d = &tm->continuous.foundation;
            fprintf(f, "  foundation, per metre   %d layer%s: pad %.6g N/m^2 (eta %.4g, c %.6g N s/m^2)\n",
                    d->layers, d->layers == 2 ? "s" : "", d->k_pad_N_m2, d->eta_pad, d->c_pad_N_s_m2);
            if (d->layers == 2)
                fprintf(f, "    sleeper %.6g kg/m, ballast %.6g N/m^2 (eta %.4g, c %.6g N s/m^2)\n",
                        d->m_sleeper_kg_m, d->k_ballast_N_m2, d->eta_ballast, d->c_ballast_N_s_m2);
        } else {
            const wr_support *d = &tm->discrete.support;
            fprintf(f, "  support, each           %d layer%s: pad %.6g N/m (eta %.4g, C %.6g N s/m)\n",
                    d->layers, d->layers == 2 ? "s" : "", d->K_pad_N_m, d->eta_pad, d->C_pad_N_s_m);
            if (d->layers == 2)
                fprintf(f, "    sleeper %.6g kg, ballast %.6g N/m (eta %.4g, C %.6g N s/m)\n",
                        d->M_sleeper_kg, d->K_ballast_N_m, d->eta_ballast, d->C_ballast_N_s_m);
            fprintf(f, "  sleeper spacing d       %.6g m, force at %.6g m from a support", tm->discrete.d_m,
                    tm->x_m);
            if (tm->kind == WR_TRACK_FINITE) fprintf(f, ", %d supports", m->tk.n_supports);
            fprintf(f, "\n");
        }
    }
    if (m->fitted)
        fprintf(f, "  fitted                  %s, m = %d, n = %d, %d points over %g-%g Hz: rms %.3g dB, max %.3g dB\n",
                m->fit_method, m->tf.m, m->tf.n, m->fit_npts, m->tk.fit_fmin_Hz, m->tk.fit_fmax_Hz,
                m->fit.rms_dB, m->fit.max_dB);
}
