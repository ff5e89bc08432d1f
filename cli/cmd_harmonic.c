/* wrsim harmonic: one harmonic-roughness case run to periodic steady state (TM 852 3). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"
#include "harmonic_cli.h"

const char cli_harmonic_summary[] = "one harmonic-roughness run to steady state (TM 852 §3)";

typedef struct hist {
    FILE *fp;      /* --out, or NULL */
    double load_N; /* NaN: one load, no load_N column */
    FILE *plot;    /* --plot's data (the first load only), or NULL */
    int wheels;    /* 1: the columns of each wheel (wheel options given), 0: one wheel's */
} hist;

static int history_row(void *ctx, int N, const wr_sim_sample *x)
{
    const hist *h = ctx;
    if (!h->wheels) {
        if (h->plot) cli_history_row(h->plot, x);
        if (!h->fp) return 0;
        if (!isnan(h->load_N)) fprintf(h->fp, "%.6g,", h->load_N);
        return cli_history_row(h->fp, x);
    }
    if (h->plot) {
        cli_mb_history_row(h->plot, N, x);
        fputc('\n', h->plot);
    }
    if (!h->fp) return 0;
    if (!isnan(h->load_N)) fprintf(h->fp, "%.6g,", h->load_N);
    cli_mb_history_row(h->fp, N, x);
    fputc('\n', h->fp);
    return 0;
}

/* The per-wheel results of a run (model NULL: no wheel option given, no wheels block). */
typedef struct mb_case {
    const wr_model *model;       /* the command's model of the wheels */
    const wr_harmonic_result *r; /* n_wheels */
    const double *f_eq1;         /* n_wheels */
    const double *load_N, *u0, *Kt;     /* n_wheels, this load's (the model holds the last) */
    const wr_model_sleeper_passing *sp; /* n_wheels, this load's */
} mb_case;

static void json_result(FILE *f, const wr_harmonic_result *r, double f_eq1, double u_eq1,
                        double u0, double K_t, const char *ind, const char *sep)
{
    const struct { const char *k; double v; } v[] = {
        {"max_dynamic_force_N", r->max_dynamic_force_N}, {"max_force_N", r->max_force_N},
        {"min_force_N", r->min_force_N}, {"mean_force_N", r->mean_force_N},
        {"loss_of_contact_fraction", r->loss_of_contact_fraction},
        {"separations_per_period", r->separations_per_period},
        {"deflection_over_roughness", r->deflection_over_roughness},
        {"wheel_amplitude_m", r->wheel_amplitude_m}, {"rail_amplitude_m", r->rail_amplitude_m},
        {"max_force_eq1_N", f_eq1}, {"deflection_over_roughness_eq1", u_eq1},
        {"u0_m", u0}, {"K_t_N_m", K_t}, {"dt_s", r->dt_s},
        {"t_steady_s", r->t_steady_s}, {"steady_state_residual", r->residual}};
    for (size_t i = 0; i < sizeof v / sizeof *v; i++) {
        fprintf(f, ",%s%s\"%s\": ", sep, ind, v[i].k);
        cli_json_num(f, v[i].v);
    }
}

static void json_harmonics(FILE *f, const wr_harmonic_result *r, double freq)
{
    fprintf(f, "[");
    for (int k = 0; k < WR_HARMONIC_NHARM; k++) {
        fprintf(f, "%s{\"f_Hz\": ", k ? ", " : "");
        cli_json_num(f, (k + 1) * freq);
        fprintf(f, ", \"amplitude_N\": ");
        cli_json_num(f, r->harmonic_N[k]);
        fprintf(f, "}");
    }
    fprintf(f, "]");
}

static void json_wheels(FILE *f, const mb_case *mc, double freq, const char *ind)
{
    const wr_model_spec *sp = wr_model_get_spec(mc->model);
    char in2[16];
    snprintf(in2, sizeof in2, "%s  ", ind);
    cli_mb_json_model(f, mc->model, in2);
    fprintf(f, ",\n%s  \"wheels\": [", ind);
    for (int j = 0; j < sp->n_wheels; j++) {
        const wr_harmonic_result *r = &mc->r[j];
        const double u0 = mc->u0[j], Kt = mc->Kt[j];
        fprintf(f, "%s\n%s    ", j ? "," : "", ind);
        cli_mb_json_wheel_head(f, mc->model, j, mc->load_N[j]);
        fprintf(f, ", \"roughness_amplitude_m\": ");
        cli_json_num(f, r->amplitude_m);
        json_result(f, r, mc->f_eq1[j],
                    r->amplitude_m > 0 ? mc->f_eq1[j] / (Kt * r->amplitude_m) : (double)NAN,
                    u0, Kt, "", " ");
        fprintf(f, ", \"period_multiple\": %d, \"harmonics\": ", r->period_multiple);
        json_harmonics(f, r, freq);
        if (wr_model_get_spec(mc->model)->moving) cli_sleeper_json(f, &mc->sp[j], " ");
        fprintf(f, "}");
    }
    fprintf(f, "\n%s  ]", ind);
}

static void json_case(FILE *f, const cli_model *m, const wr_harmonic_result *r, double W,
                      double freq, double R, const char *contact, double f_eq1, double u_eq1,
                      double u0, double K_t, const char *ind, const mb_case *mc)
{
    fprintf(f, "%s{\n%s  ", ind, ind);
    cli_track_json(f, m);
    fprintf(f, ",\n%s  \"freq_Hz\": ", ind);
    cli_json_num(f, freq);
    fprintf(f, ",\n%s  \"load_N\": ", ind);
    cli_json_num(f, W);
    fprintf(f, ",\n%s  \"contact\": ", ind);
    cli_json_str(f, contact);
    fprintf(f, ",\n%s  \"roughness_amplitude_m\": ", ind);
    cli_json_num(f, R);
    char in2[16];
    snprintf(in2, sizeof in2, "%s  ", ind);
    json_result(f, r, f_eq1, u_eq1, u0, K_t, in2, "\n");
    fprintf(f, ",\n%s  \"steps_per_period\": %d,\n%s  \"converged\": %s,\n%s  \"period_multiple\": %d,\n"
               "%s  \"harmonics\": ", ind, r->steps_per_period, ind, r->converged ? "true" : "false",
            ind, r->period_multiple, ind);
    json_harmonics(f, r, freq);
    if (mc && mc->model) {
        char sep[24];
        snprintf(sep, sizeof sep, "\n%s  ", ind);
        if (wr_model_get_spec(mc->model)->moving) cli_sleeper_json(f, &mc->sp[0], sep);
        json_wheels(f, mc, freq, ind);
    }
    fprintf(f, "\n%s}", ind);
}

/* One harmonic case: its options, model and results (harmonic_cli.h). The option table holds
 * pointers into this struct: it lives on the heap and does not move. */
struct cli_hcase {
    cli_model m;
    wr_harmonic_params hp;
    double freq, amp, scale, speed;
    const char *out, *plot;
    int json;
    cli_dlist loads;
    cli_optset s;
    cli_mb mb;
    int show_wheels, nl, NW; /* show_wheels: a wheel option was given (cli_mb_active): the
                                JSON and text show each wheel */
    wr_harmonic_result *res, *wres;
    double *wfeq, *f_eq1, *u_eq1, *u0, *Kt;
    double *wload, *wu0, *wKt;      /* nl x NW: each load's wheel loads and static contacts */
    wr_model_sleeper_passing *wsp;  /* nl x NW: each load's sleeper passing */
    const char *method;      /* --method time|periodic */
    int periodic;            /* --method periodic: the periodic solver, no time domain */
    wr_model_sleeper_passing *psp; /* periodic: nl x NW */
    wr_periodic_stats *pst;        /* periodic: nl */
};

static const cli_cmd cmd = {
    "harmonic", "--freq HZ [options]",
    "Roughness r = R sin(2 pi f t) with R = 10 um x (1000 Hz/f) x scale (TM 852 Fig. 4), or\n"
    "--amplitude R. Runs eq. (7) by RK4 from static equilibrium until the response is\n"
    "periodic (period-to-period change, extrapolated geometrically, below --tol), then\n"
    "reports the steady-state force statistics; the non-linear Hertz contact by default.\n"
    "Several loads (--load 25kN,50kN) run one after the other: a block each, a JSON array.\n"
    "A case that does not settle within --t-max is an error (exit 2, nothing written).\n"
    "Several wheels (--wheels N ...): wheel 1 at the top level, wheels: [...] in the JSON.\n"
    "--moving (--speed V, exact continuous or discrete track, one wheel): the contact rolls\n"
    "from --position over the sleepers; no periodic steady state: 0.1 s is skipped and the\n"
    "next max(0.25 s, 4 d/V) analysed; --amplitude 0 is allowed; the JSON adds\n"
    "sleeper_passing_Hz and sleeper_passing_harmonics (V/d and its first 3 harmonics).\n"
    "--method periodic (with --moving --speed V --amplitude 0, discrete track, rigid wheels,\n"
    "any number): the steady sleeper passing by the periodic solver instead of a time-domain\n"
    "run: the exact infinite track (its damping exact), contacts linearised about each load;\n"
    "harmonics 1..8 of V/d per wheel; --freq not needed.",
    "  wrsim harmonic --load 25000 --freq 180 --json\n"
    "  wrsim harmonic --load 25kN --freq 80 --amp-scale 3 --out bounce.csv\n"
    "  wrsim harmonic --method periodic --moving --speed 20 --amplitude 0 --track discrete \\\n"
    "      --wheels 2 --axle-spacing 2.5 --load 50kN --json"};

void cli_harmonic_free(cli_hcase *c)
{
    if (!c) return;
    free(c->wres);
    free(c->wfeq);
    free(c->wload);
    free(c->wu0);
    free(c->wKt);
    free(c->wsp);
    free(c->res);
    free(c->f_eq1);
    free(c->u_eq1);
    free(c->u0);
    free(c->Kt);
    free(c->psp);
    free(c->pst);
    cli_model_free(&c->m);
    free(c);
}

/* --method periodic: wheels rolling with no roughness, none of the time domain's options. */
static int periodic_check(cli_hcase *c, int wheels_given)
{
    static const char *const unused[] = {"out", "periods", "amp-scale", "time-track",
                                         "moving-split", "excite", "steps-per-period", "tol",
                                         "t-max", "dt"};
    if (!wheels_given || !c->mb.moving) {
        cli_error(cmd.name, "--method periodic computes wheels rolling over the sleepers: "
                               "give --moving --speed V");
        return WR_EXIT_USAGE;
    }
    if (isnan(c->amp) || c->amp != 0.0) {
        cli_error(cmd.name, "--method periodic has no roughness (the sleepers excite): "
                               "give --amplitude 0");
        return WR_EXIT_USAGE;
    }
    for (size_t i = 0; i < sizeof unused / sizeof *unused; i++)
        if (cli_opt_given(&c->s, unused[i])) {
            cli_error(cmd.name, "--%s sets the time-domain run; --method periodic has "
                                   "none", unused[i]);
            return WR_EXIT_USAGE;
        }
    if (isnan(c->freq)) c->freq = 100.0; /* unused: no roughness */
    return WR_EXIT_OK;
}

/* Room for the results: per load, and per load and wheel (NW wheels). */
static int alloc_results(cli_hcase *c, int NW)
{
    const int nl = c->nl = c->loads.n;
    c->NW = NW;
    c->res = calloc((size_t)nl, sizeof *c->res);
    c->wres = calloc((size_t)nl * (size_t)NW, sizeof *c->wres);
    c->wfeq = calloc((size_t)nl * (size_t)NW, sizeof *c->wfeq);
    c->wload = calloc((size_t)nl * (size_t)NW, sizeof *c->wload);
    c->wu0 = calloc((size_t)nl * (size_t)NW, sizeof *c->wu0);
    c->wKt = calloc((size_t)nl * (size_t)NW, sizeof *c->wKt);
    c->wsp = calloc((size_t)nl * (size_t)NW, sizeof *c->wsp);
    c->f_eq1 = calloc((size_t)nl, sizeof *c->f_eq1);
    c->u_eq1 = calloc((size_t)nl, sizeof *c->u_eq1);
    c->u0 = calloc((size_t)nl, sizeof *c->u0);
    c->Kt = calloc((size_t)nl, sizeof *c->Kt);
    if (!c->res || !c->f_eq1 || !c->u_eq1 || !c->u0 || !c->Kt || !c->wres || !c->wfeq ||
        !c->wload || !c->wu0 || !c->wKt || !c->wsp) {
        cli_error(cmd.name, "out of memory");
        return WR_EXIT_FAIL;
    }
    return WR_EXIT_OK;
}

int cli_harmonic_parse(int argc, char **argv, cli_hcase **outp)
{
    *outp = NULL;
    cli_hcase *c = calloc(1, sizeof *c);
    if (!c) {
        cli_error(cmd.name, "out of memory");
        return WR_EXIT_FAIL;
    }
    cli_model_defaults(&c->m);
    wr_harmonic_params_default(&c->hp);
    c->freq = NAN, c->amp = NAN, c->scale = 1.0;
    c->out = c->plot = NULL;
    c->json = 0;
    c->loads = (cli_dlist){1, {c->m.sim.load_N}};
    cli_opt_add(&c->s, (cli_opt){"freq", OPT_DOUBLE, Q_FREQ, &c->freq, "HZ", "roughness frequency (required; a --moving run on the discrete track with --amplitude 0 may leave it out and is analysed over whole sleeper-passing periods, V/d)", NULL});
    cli_opt_add(&c->s, (cli_opt){"amp-scale", OPT_DOUBLE, Q_NUMBER, &c->scale, "X", "factor on the Fig. 4 amplitude (default 1; the paper also uses 3)", NULL});
    cli_opt_add(&c->s, (cli_opt){"amplitude", OPT_DOUBLE, Q_LENGTH, &c->amp, "M", "roughness amplitude R, instead of Fig. 4 (not with --amp-scale)", NULL});
    cli_model_options(&c->m, &c->s);
    cli_load_option(&c->s, &c->loads);
    cli_opt_add(&c->s, (cli_opt){"steps-per-period", OPT_INT, Q_NUMBER, &c->hp.min_steps_per_period, "N", "at least N RK4 steps per period (default 128)", NULL});
    cli_opt_add(&c->s, (cli_opt){"tol", OPT_DOUBLE, Q_NUMBER, &c->hp.tol, "X", "steady-state tolerance, relative to the force range (default 1e-7)", NULL});
    cli_opt_add(&c->s, (cli_opt){"t-max", OPT_DOUBLE, Q_TIME, &c->hp.t_max_s, "S", "give up after this simulated time (default 10 s)", NULL});
    cli_opt_add(&c->s, (cli_opt){"periods", OPT_INT, Q_NUMBER, &c->hp.history_periods, "N", "periods of steady-state history written by --out (default 2)", NULL});
    cli_opt_add(&c->s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &c->out, "FILE.csv", "write the time history (t_s,roughness_m,wheel_m,rail_m,deflection_m,force_N; load_N first for several loads)", NULL});
    cli_plot_option(&c->s, &c->plot, "the contact force over the analysed periods (wheel 1, first load), loss of contact shaded");
    cli_opt_add(&c->s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &c->json, NULL, "print a JSON summary on stdout (an array for several loads)", NULL});
    c->speed = NAN;
    cli_opt_add(&c->s, (cli_opt){"speed", OPT_DOUBLE, Q_SPEED, &c->speed, "M/S", "train speed: the rail roughness reaches wheel j after (x_j - x_1)/V (--wheels N > 1); the speed of a --moving contact", NULL});
    cli_opt_add(&c->s, (cli_opt){"method", OPT_STRING, Q_NUMBER, &c->method, "time|periodic", "time: the time-domain run (default); periodic: the steady sleeper passing of --moving wheels by the periodic solver (discrete track, --amplitude 0, rigid wheels, contacts linearised; docs/multibody.md)", NULL});
    cli_mb_options(&c->mb, &c->s, WR_CLI_MB_EXCITE | WR_CLI_MB_MOVING);
    int ex, rc = cli_parse(&cmd, &c->s, argc, argv, &ex);
    if (rc || ex) goto fail;
    const int wheels_given = c->show_wheels = cli_mb_active(&c->mb, &c->s);
    rc = WR_EXIT_USAGE;
    if (c->method && strcmp(c->method, "time") && strcmp(c->method, "periodic")) {
        cli_error(cmd.name, "--method %s: must be time or periodic", c->method);
        goto fail;
    }
    c->periodic = c->mb.periodic = c->method && !strcmp(c->method, "periodic");
    if (wheels_given && (rc = cli_mb_check(&c->mb, &c->s, c->speed, cmd.name))) goto fail;
    rc = WR_EXIT_USAGE;
    if (wheels_given && c->mb.loads.n) c->loads.v[0] = c->mb.loads.v[0]; /* wheel 1's, at the top level */
    if (!wheels_given && !isnan(c->speed)) {
        cli_error(cmd.name, "--speed applies to several wheels (--wheels N) or a --moving "
                               "contact: one wheel stands on a fixed point of the track");
        goto fail;
    }
    if (!isnan(c->speed) && !(c->speed > 0 && isfinite(c->speed))) {
        cli_error(cmd.name, "--speed %g m/s: must be positive", c->speed);
        goto fail;
    }
    if (c->periodic && periodic_check(c, wheels_given)) goto fail;
    /* a wheel rolling with no roughness: the sleepers excite, --freq may be left out */
    const int sleepers_only = wheels_given && c->mb.moving && c->amp == 0.0;
    if (isnan(c->freq) && !sleepers_only) {
        cli_error(cmd.name, "--freq is required (roughness frequency in Hz)");
        goto fail;
    }
    if (!isnan(c->freq) && (!(c->freq > 0) || !isfinite(c->freq))) {
        cli_error(cmd.name, "--freq %g Hz: must be a positive frequency", c->freq);
        goto fail;
    }
    if (!isnan(c->amp) && cli_opt_given(&c->s, "amp-scale")) {
        cli_error(cmd.name, "give --amplitude R or --amp-scale X (a factor on the Fig. 4 "
                               "amplitude), not both");
        goto fail;
    }
    if (c->plot && (rc = cli_plot_check(c->plot, c->out, cmd.name))) goto fail;
    if (c->plot && c->periodic) {
        cli_error(cmd.name, "--plot draws the time-domain run; --method periodic has none");
        rc = WR_EXIT_USAGE;
        goto fail;
    }
    if (!cli_opt_given(&c->s, "out") && !c->plot && cli_opt_given(&c->s, "periods")) {
        cli_error(cmd.name, "--periods sets the history written by --out: give --out FILE");
        goto fail;
    }
    /* one model: the wheels of the options, or one wheel (the periodic solver builds its
     * own from the spec: no time-domain model of the wheels) */
    c->m.mb = wheels_given && !c->periodic ? &c->mb : NULL;
    c->m.speed_m_s = c->speed;
    if ((rc = cli_model_build_loads(&c->m, &c->loads, "load", cmd.name))) goto fail;
    rc = WR_EXIT_USAGE;
    if (isnan(c->freq)) { /* sleepers_only: the analysis period is the sleeper passing's, d/V */
        const int sleepers = c->m.has_exact && (c->m.exact.kind == WR_TRACK_DISCRETE ||
                                                c->m.exact.kind == WR_TRACK_FINITE);
        if (!sleepers) {
            cli_error(cmd.name, "--freq is required: with --amplitude 0 on the continuous "
                         "track nothing excites the rolling wheel");
            goto fail;
        }
        c->freq = c->speed / c->m.tk.d_m; /* the discrete and finite tracks' spacing */
    }
    c->hp.freq_Hz = c->freq;
    c->hp.amplitude_m = isnan(c->amp) ? wr_fig4_amplitude_m(c->freq, c->scale) : c->amp;
    const int zero_ok = wheels_given && c->mb.moving; /* the force still varies at V/d */
    if (!(c->scale > 0) || !isfinite(c->scale) || !isfinite(c->hp.amplitude_m) ||
        !(c->hp.amplitude_m > 0 || (zero_ok && c->hp.amplitude_m == 0.0))) {
        cli_error(cmd.name, "roughness amplitude %g m (%s %g): must be %s and finite",
                     c->hp.amplitude_m, isnan(c->amp) ? "--amp-scale" : "--amplitude",
                     isnan(c->amp) ? c->scale : c->amp, zero_ok ? "non-negative" : "positive");
        goto fail;
    }
    if ((c->out || c->plot) && c->hp.history_periods < 1) {
        cli_error(cmd.name, "--periods %d: --out needs at least 1 period of history",
                     c->hp.history_periods);
        goto fail;
    }
    if ((rc = alloc_results(c, wheels_given ? c->mb.wheels : 1))) goto fail;
    *outp = c;
    return WR_EXIT_OK;
fail:
    cli_harmonic_free(c);
    return rc;
}

/* Load l: the model at that load and the run's parameters. */
static int set_load(cli_hcase *c, int l)
{
    int rc = cli_model_set_load(&c->m, c->loads.v[l], "load", cmd.name);
    c->hp.sim = c->m.sim;
    return rc;
}

/* After load l's run (status st): the checks, eq. (1) and the static contact. */
static int load_done(cli_hcase *c, int l, int st, const wr_error *e)
{
    const int NW = c->NW;
    wr_harmonic_result *r = &c->res[l];
    *r = c->wres[(size_t)l * NW]; /* wheel 1's at the top level */
    if (st) {
        cli_error(cmd.name, "%s", e->msg);
        return cli_exit_code(st);
    }
    if (!r->converged) {
        cli_error(cmd.name,
                     "no periodic steady state within --t-max %g s at %g N (period-to-period "
                     "residual %.3g, mean force %.6g N): nothing written; raise --t-max or "
                     "check the case",
                     c->hp.t_max_s, c->m.sim.load_N, r->residual, r->mean_force_N);
        return WR_EXIT_FAIL;
    }
    /* eq. (1) of the coupled system, wheel 1 */
    wr_model_contact_static(c->m.model, 0, &c->u0[l], &c->Kt[l]);
    c->f_eq1[l] = c->wfeq[(size_t)l * NW];
    /* |U/R|: one rigid fixed wheel's eq. (1) gives it directly (the paper's); else |F| / K_t R */
    wr_eq1 q;
    wr_error qe = {0};
    c->u_eq1[l] = !wr_model_eq1_eval(c->m.model, c->freq, &q, &qe)
                      ? cabs(q.U_over_R)
                      : wr_model_eq1_deflection_ratio(c->m.model, 0, c->f_eq1[l], c->hp.amplitude_m);
    if (!isfinite(r->max_force_N) || !isfinite(r->min_force_N) || !isfinite(c->f_eq1[l])) {
        cli_error(cmd.name, "--load %g N: the force is not finite (max %g N): nothing "
                     "written", c->m.sim.load_N, r->max_force_N);
        return WR_EXIT_FAIL;
    }
    return WR_EXIT_OK;
}

int cli_harmonic_single_run(const cli_hcase *c)
{
    return !c->show_wheels && c->nl == 1 && !c->out && !c->plot;
}

int cli_harmonic_prepare(cli_hcase *c, const wr_model **m, const wr_harmonic_params **p,
                         int *linear, wr_harmonic_result **res)
{
    int rc = set_load(c, 0);
    if (rc) return rc;
    *m = c->m.model;
    *p = &c->hp;
    *linear = !strcmp(c->m.contact, "linear");
    *res = &c->wres[0];
    return WR_EXIT_OK;
}

int cli_harmonic_done(cli_hcase *c, int st, const wr_error *err)
{
    /* eq. (1) as wr_model_harmonic_run gives it for one wheel: |F/R| R */
    wr_eq1 q;
    wr_error e = {0};
    if (!st && !wr_model_eq1_eval(c->m.model, c->freq, &q, &e))
        c->wfeq[0] = cabs(q.F_over_R) * c->hp.amplitude_m;
    return load_done(c, 0, st, err);
}

/* --method periodic: per load, the spec of the wheels and the periodic solver. */
static int compute_periodic(cli_hcase *c)
{
    const int nl = c->nl, NW = c->NW;
    c->psp = calloc((size_t)nl * (size_t)NW, sizeof *c->psp);
    c->pst = calloc((size_t)nl, sizeof *c->pst);
    if (!c->psp || !c->pst) {
        cli_error(cmd.name, "out of memory");
        return WR_EXIT_FAIL;
    }
    for (int l = 0; l < nl; l++) {
        wr_model_spec spec;
        wr_error err = {0};
        int rc;
        if ((rc = cli_mb_spec(&c->mb, &c->m, c->loads.v[l], c->speed, &spec, cmd.name)))
            return rc;
        if ((rc = wr_model_spec_sleeper_passing(&spec, NULL, c->psp + (size_t)l * NW, &c->pst[l],
                                                &err))) {
            cli_error(cmd.name, "%s", err.msg);
            return cli_exit_code(rc);
        }
    }
    return WR_EXIT_OK;
}

/* --method periodic: JSON or text, one block per load. */
static void write_periodic(const cli_hcase *c)
{
    const int nl = c->nl, NW = c->NW;
    const wr_track_model *tm = wr_track_exact(wr_model_track(c->m.model));
    if (c->json && nl > 1) printf("[\n");
    for (int l = 0; l < nl; l++) {
        const wr_model_sleeper_passing *sp = c->psp + (size_t)l * NW;
        const double W1 = c->mb.loads.n ? c->mb.loads.v[0] : c->loads.v[l];
        if (c->json) {
            printf("%s{\"method\": \"periodic\", \"track_model\": ", nl > 1 ? "  " : "");
            cli_json_str(stdout, c->m.track);
            printf(", \"speed_m_s\": ");
            cli_json_num(stdout, c->speed);
            printf(", \"load_N\": ");
            cli_json_num(stdout, W1);
            printf(", \"contact\": \"linearised\", \"n_wheels\": %d", NW);
            cli_sleeper_json(stdout, &sp[0], " ");
            printf(", \"quadrature_points\": %ld, \"symmetry_defect\": ", c->pst[l].n_points);
            cli_json_num(stdout, c->pst[l].symmetry_defect);
            printf(", \"wheels\": [");
            for (int j = 0; j < NW; j++) {
                printf("%s{\"index\": %d, \"position_m\": ", j ? ", " : "", j + 1);
                cli_json_num(stdout, c->mb.pos[j] - c->mb.pos[0]);
                printf(", \"load_N\": ");
                cli_json_num(stdout, c->mb.loads.n ? c->mb.loads.v[j] : c->loads.v[l]);
                cli_sleeper_json(stdout, &sp[j], " ");
                printf("}");
            }
            printf("]}%s\n", nl > 1 && l + 1 < nl ? "," : "");
            continue;
        }
        printf("sleeper passing by the periodic solver: %d wheel%s at %g m/s on the exact discrete "
               "track (d %g m), load %.6g N, contacts linearised, no roughness\n", NW,
               NW > 1 ? "s" : "", c->speed, tm ? tm->discrete.d_m : (double)NAN, W1);
        for (int j = 0; j < NW; j++) {
            printf("  wheel %d at %g m:\n", j + 1, c->mb.pos[j] - c->mb.pos[0]);
            cli_sleeper_print(stdout, &sp[j], 1);
        }
    }
    if (c->json && nl > 1) printf("]\n");
}

int cli_harmonic_compute(cli_hcase *c)
{
    const int nl = c->nl, NW = c->NW, wheels_given = c->show_wheels;
    if (c->periodic) return compute_periodic(c);
    wr_out o;
    hist h = {NULL, NAN, NULL, wheels_given};
    cli_plot pl;
    int have_out = 0, have_plot = 0, rc = WR_EXIT_FAIL;
    if (c->plot) {
        char title[160];
        snprintf(title, sizeof title, "contact force, %.4g Hz roughness of %.3g um, %.4g kN, %s "
                 "contact", c->freq, 1e6 * c->hp.amplitude_m, 1e-3 * c->loads.v[0], c->m.contact);
        if (cli_plot_open(&pl, c->plot, 900, 500, title, cmd.name)) return WR_EXIT_FAIL;
        have_plot = 1;
        h.plot = pl.csv.fp;
        if (wheels_given) cli_mb_history_header(h.plot, NW);
        else fprintf(h.plot, WR_CLI_HISTORY_HEADER);
        fputc('\n', h.plot);
    }
    if (c->out) {
        if (cli_out_open(&o, c->out, cmd.name)) return WR_EXIT_FAIL;
        have_out = 1;
        h.fp = o.fp;
        if (wheels_given) {
            fprintf(h.fp, "%s", nl > 1 ? "load_N," : "");
            cli_mb_history_header(h.fp, NW);
            fputc('\n', h.fp);
        } else {
            fprintf(h.fp, "%s" WR_CLI_HISTORY_HEADER "\n", nl > 1 ? "load_N," : "");
        }
    }
    for (int l = 0; l < nl; l++) {
        if ((rc = set_load(c, l))) goto done;
        h.load_N = nl > 1 ? c->loads.v[l] : (double)NAN;
        wr_error err = {0};
        const size_t o0 = (size_t)l * NW;
        int st = wr_model_harmonic_run(c->m.model, &c->hp, !strcmp(c->m.contact, "linear"),
                                       cli_opt_given(&c->s, "excite") ? c->mb.excite : 0,
                                       c->wres + o0, c->wfeq + o0, c->wsp + o0,
                                       h.fp || h.plot ? history_row : NULL, &h, &err);
        for (int j = 0; j < NW; j++) {
            c->wload[o0 + j] = wr_model_get_spec(c->m.model)->load_N[j];
            wr_model_contact_static(c->m.model, j, &c->wu0[o0 + j], &c->wKt[o0 + j]);
        }
        h.plot = NULL; /* the plot shows the first load */
        if ((rc = load_done(c, l, st, &err))) goto done;
    }
    rc = WR_EXIT_OK;
    if (c->out) {
        have_out = 0;
        if (cli_out_commit(&o, cmd.name)) rc = WR_EXIT_FAIL;
    }
    if (have_plot) {
        have_plot = 0;
        cli_plot_history_script(pl.script, pl.csv_name, wheels_given, c->loads.v[0]);
        if (!rc) rc = cli_plot_finish(&pl, cmd.name);
        else cli_plot_abort(&pl);
    }
done:
    if (have_out) cli_out_abort(&o);
    if (have_plot) cli_plot_abort(&pl);
    return rc;
}

int cli_harmonic_write(cli_hcase *c)
{
    const int nl = c->nl, NW = c->NW, wheels_given = c->show_wheels;
    const wr_harmonic_result *res = c->res, *wres = c->wres;
    const double *f_eq1 = c->f_eq1, *u_eq1 = c->u_eq1, *wfeq = c->wfeq;
    if (c->periodic) {
        write_periodic(c);
        return WR_EXIT_OK;
    }
    if (c->json) {
        if (nl > 1) printf("[\n");
        for (int l = 0; l < nl; l++) {
            const size_t o = (size_t)l * NW;
            mb_case mc = {wheels_given ? c->m.model : NULL, wres + o, wfeq + o, c->wload + o, c->wu0 + o,
                          c->wKt + o, c->wsp + o};
            json_case(stdout, &c->m, &res[l], c->loads.v[l], c->freq, c->hp.amplitude_m, c->m.contact, f_eq1[l],
                      u_eq1[l], c->u0[l], c->Kt[l], nl > 1 ? "  " : "", &mc);
            printf("%s\n", nl > 1 && l + 1 < nl ? "," : "");
        }
        if (nl > 1) printf("]\n");
        return WR_EXIT_OK;
    }
    for (int l = 0; l < nl; l++) {
        const wr_harmonic_result *r = &res[l];
        const int moving = wheels_given && c->mb.moving, rough = c->hp.amplitude_m > 0.0;
        if (rough)
            printf("harmonic roughness %.4g Hz, amplitude %.4g um, load %.6g N, %s contact\n",
                   c->freq, c->hp.amplitude_m * 1e6, c->loads.v[l], c->m.contact);
        else
            printf("no roughness (the sleepers excite), load %.6g N, %s contact\n", c->loads.v[l],
                   c->m.contact);
        if (moving) /* a rolling wheel: analysed over whole periods after a skipped transient */
            printf("  moving at %g m/s, wheel 1 from x = %g m: %.4g s skipped, %d periods of "
                   "%.4g Hz analysed (%d steps/period, dt %.4g s)\n", c->speed,
                   wr_model_get_spec(c->m.model)->exact->x_m, r->t_steady_s, r->period_multiple,
                   c->freq, r->steps_per_period, r->dt_s);
        else
            printf("  steady state %s after %.4g s (%d steps/period, dt %.4g s, response period "
                   "%d T)\n", r->converged ? "reached" : "NOT reached", r->t_steady_s,
                   r->steps_per_period, r->dt_s, r->period_multiple);
        printf("  max dynamic force      %.6g N   (eq. 1, linear: %.6g N)\n",
               r->max_dynamic_force_N, f_eq1[l]);
        printf("  min force              %.6g N\n", r->min_force_N);
        printf("  loss of contact        %.4g %% of the time\n", 100 * r->loss_of_contact_fraction);
        if (rough) {
            printf("  deflection/roughness   %.4g    (eq. 1: %.4g)\n",
                   r->deflection_over_roughness, u_eq1[l]);
            if (moving) printf("  harmonics of %.4g Hz (N)", c->freq); /* not the sleepers' */
            else printf("  harmonics (N)         ");
            for (int k = 0; k < WR_HARMONIC_NHARM; k++) printf(" %df: %.4g", k + 1, r->harmonic_N[k]);
            printf("\n");
        }
        if (moving)
            cli_sleeper_print(stdout, &c->wsp[(size_t)l * NW],
                              wr_model_sleeper_spacing_m(c->m.model) > 0);
        for (int j = 0; wheels_given && j < NW; j++) {
            const wr_harmonic_result *w = &wres[(size_t)l * NW + j];
            printf("  wheel %d %s %g m, %g N: max dynamic force %.6g N (eq. 1: %.6g N), min "
                   "%.6g N, loss of contact %.4g %%\n", j + 1, moving ? "from x =" : "at",
                   c->mb.pos[j] - c->mb.pos[0] +
                       (moving ? wr_model_get_spec(c->m.model)->exact->x_m : 0.0),
                   c->wload[(size_t)l * NW + j], w->max_dynamic_force_N,
                   wfeq[(size_t)l * NW + j], w->min_force_N, 100 * w->loss_of_contact_fraction);
        }
    }
    return WR_EXIT_OK;
}


int cli_harmonic(int argc, char **argv)
{
    cli_hcase *c;
    int rc = cli_harmonic_parse(argc, argv, &c);
    if (rc || !c) return rc;
    if (cli_validate_only()) { /* wrsim batch: inputs checked, nothing computed */
        cli_harmonic_free(c);
        return WR_EXIT_OK;
    }
    rc = cli_harmonic_compute(c);
    if (!rc) rc = cli_harmonic_write(c);
    cli_harmonic_free(c);
    return rc;
}
