/* wrsim threshold: where loss of contact, or a given non-linear/linear difference, begins as
 * the roughness amplitude, the load or the speed varies (bracketing and bisection, library
 * wr_threshold_find), for harmonic or random roughness. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "random_cli.h"

const char wr_cli_threshold_summary[] =
    "where loss of contact or a NL-L difference begins: amplitude, load or speed (bisection)";

enum { Q_LOSS, Q_NLDIFF };
enum { OVER_AMPLITUDE, OVER_LOAD, OVER_SPEED };

typedef struct tctx {
    int quantity, over, random;
    double level;          /* loss of contact: % of time (0 = onset); nl-difference: dB */
    wr_cli_model *m;
    /* harmonic */
    wr_harmonic_params hp;
    double amplitude_m;    /* fixed R, or NAN: Fig. 4 at f times scale */
    double scale, wavelength_m, freq_Hz;
    /* random */
    wr_random_params rp;
    const char *spec;
    double speed_m_s;
    wr_synth_params sp;
    int sim_runs;          /* simulations (a harmonic nl-difference evaluation runs two) */
} tctx;


/* g > 0 where the condition does not hold (wrsim/threshold.h). */
static double measure(const tctx *c, double min_force_N, double loc_fraction, double nl_diff_dB,
                      double W)
{
    if (c->quantity == Q_NLDIFF) return c->level - nl_diff_dB;
    if (c->level > 0) return c->level / 100.0 - loc_fraction;
    /* onset: the minimum force (in W) while in contact, minus the time out of contact */
    return loc_fraction > 0 ? -loc_fraction : min_force_N / W;
}

static int eval(void *vctx, double x, double *g, wr_error *err)
{
    tctx *c = vctx;
    wr_cli_model *m = c->m;
    double W = m->sim.load_N;
    if (c->over == OVER_LOAD) {
        W = x;
        int rc = wr_model_set_load(m->model, 0, x, err);
        if (rc) return rc;
        m->sim.load_N = x;
    }
    if (!c->random) {
        wr_harmonic_params hp = c->hp;
        hp.sim = m->sim;
        hp.freq_Hz = c->over == OVER_SPEED ? x / c->wavelength_m : c->freq_Hz;
        hp.amplitude_m = c->over == OVER_AMPLITUDE ? x
                         : isnan(c->amplitude_m) ? wr_fig4_amplitude_m(hp.freq_Hz, c->scale)
                                                 : c->amplitude_m;
        wr_harmonic_result nl, lin;
        int linear = c->quantity == Q_LOSS && !strcmp(m->contact, "linear");
        int rc = wr_harmonic_run_model(m->model, &hp, linear, &nl, NULL, NULL, err);
        c->sim_runs++;
        if (!rc && c->quantity == Q_NLDIFF) {
            rc = wr_harmonic_run_model(m->model, &hp, 1, &lin, NULL, NULL, err);
            c->sim_runs++;
        }
        if (rc) return rc;
        if (!nl.converged || (c->quantity == Q_NLDIFF && !lin.converged))
            return wr_error_set(err, WR_ECONVERGE,
                                "no periodic steady state at %g (f = %g Hz, R = %g m) within "
                                "--t-max %g s", x, hp.freq_Hz, hp.amplitude_m, hp.t_max_s);
        double d = c->quantity == Q_NLDIFF
                       ? fabs(20 * log10(nl.max_dynamic_force_N / lin.max_dynamic_force_N))
                       : 0;
        *g = measure(c, nl.min_force_N, nl.loss_of_contact_fraction, d, W);
        return WR_OK;
    }
    wr_band_spectrum bs;
    wr_random_spectrum_info info;
    double V = c->over == OVER_SPEED ? x : c->speed_m_s;
    int rc = wr_random_spectrum_bands(c->spec, NULL, V, 50, 5000, &bs, &info, err);
    if (rc) return rc;
    if (c->over == OVER_AMPLITUDE) /* every line scaled by x: the phases stay those of the seed */
        for (int b = 0; b < bs.bands.n; b++) bs.level_dB[b] += 20 * log10(x);
    wr_rough_series *r = NULL;
    if ((rc = wr_rough_synth(&bs, &c->sp, &r, err))) return rc;
    wr_random_params rp = c->rp;
    rp.sim = m->sim;
    wr_random_result *res = malloc(sizeof *res);
    if (!res) {
        wr_rough_series_destroy(r);
        return wr_error_set(err, WR_ENOMEM, "out of memory");
    }
    rc = wr_random_run_model(m->model, &rp, r, NULL, NULL, res, err);
    c->sim_runs++;
    wr_rough_series_destroy(r);
    if (!rc)
        *g = measure(c, res->nl.min_force_N, res->nl.loss_of_contact_fraction,
                     res->mean_abs_diff_dB, W);
    free(res);
    return rc;
}

static int parse_name(const char *cmd, const char *opt, const char *v, const char *const *names,
                      int n, int *out)
{
    for (int i = 0; i < n; i++)
        if (v && !strcmp(v, names[i])) {
            *out = i;
            return 0;
        }
    wr_cli_error(cmd, "--%s %s: unknown (%s%s%s%s%s)", opt, v ? v : "(missing)", names[0],
                 n > 1 ? ", " : "", n > 1 ? names[1] : "", n > 2 ? " or " : "", n > 2 ? names[2] : "");
    return -1;
}

int wr_cli_threshold(int argc, char **argv)
{
    static const wr_cmd cmd = {
        "threshold",
        "--quantity loss-of-contact|nl-difference --over amplitude|load|speed (--freq HZ | "
        "--wavelength M | --spectrum NAME) [options]",
        "Finds the value of the swept parameter at which the quantity first reaches --level,\n"
        "scanning --scan-points values from --from to --to (geometric) until the condition\n"
        "changes, then bisecting that interval to --tol (relative width of the bracket).\n"
        "  loss-of-contact: the wheel leaves the rail at some instant (level 0, default) or for\n"
        "    more than --level % of the time; the law is --contact (hertz; 'linear' finds where\n"
        "    the linear force first reaches zero, eq. (1)'s |F| = W).\n"
        "  nl-difference: the non-linear and linear results differ by --level dB (default 1):\n"
        "    harmonic, |20 log10(NL/L)| of the maximum dynamic force; random, mean |diff| over\n"
        "    the bands (Fig. 15a).\n"
        "  --over amplitude: harmonic R in m (default scan 1 um..1 mm); random, a factor on\n"
        "    every roughness line (default 0.1..10; phases those of --seed).\n"
        "  --over load: W in N (default 1 kN..300 kN); loss of contact at low loads gives the\n"
        "    largest load at which it still occurs.\n"
        "  --over speed: V in m/s (default 5..150 m/s); harmonic roughness of --wavelength\n"
        "    (f = V/lambda; R = --amplitude, or Fig. 4's at f); random needs a wavelength-domain\n"
        "    spectrum.\n"
        "Harmonic roughness with --freq (or --wavelength), random with --spectrum (one\n"
        "realisation, --seed). Prints the bracket, its midpoint and the number of runs; --json\n"
        "gives them as quantity, over, unit, level, found, bracket_lo/hi, value, holds_above,\n"
        "runs, scan_runs, simulations. No crossing within the range: found = false (exit 0).",
        "  wrsim threshold --quantity loss-of-contact --over amplitude --freq 200 --load 25kN\n"
        "  wrsim threshold --quantity nl-difference --level 1 --over load --spectrum corrugated"};
    wr_cli_model m;
    wr_cli_model_defaults(&m);
    m.quiet = 0;
    tctx c;
    memset(&c, 0, sizeof c);
    c.m = &m;
    wr_harmonic_params_default(&c.hp);
    wr_random_params_default(&c.rp);
    wr_threshold_params tp;
    wr_threshold_params_default(&tp);
    const char *quantity = NULL, *over = NULL;
    double level = NAN, freq = NAN, amp = NAN, scale = 1.0, wavelength = NAN, speed = NAN;
    int json = 0;
    wr_cli_synth so;
    wr_optset s = {0};
    wr_opt_add(&s, (wr_opt){"quantity", OPT_STRING, Q_NUMBER, &quantity, "loss-of-contact|nl-difference", "what begins (required)", NULL});
    wr_opt_add(&s, (wr_opt){"over", OPT_STRING, Q_NUMBER, &over, "amplitude|load|speed", "the parameter varied (required)", NULL});
    wr_opt_add(&s, (wr_opt){"level", OPT_DOUBLE, Q_NUMBER, &level, "X", "loss of contact: % of the time (default 0: onset); nl-difference: dB (default 1)", NULL});
    wr_opt_add(&s, (wr_opt){"from", OPT_DOUBLE, Q_NUMBER, &tp.from, "X", "scan start, SI units of --over (default: see above)", NULL});
    wr_opt_add(&s, (wr_opt){"to", OPT_DOUBLE, Q_NUMBER, &tp.to, "X", "scan end (default: see above)", NULL});
    wr_opt_add(&s, (wr_opt){"scan-points", OPT_INT, Q_NUMBER, &tp.scan_points, "N", "scan grid points, both ends included (default 9)", NULL});
    wr_opt_add(&s, (wr_opt){"tol", OPT_DOUBLE, Q_NUMBER, &tp.rel_tol, "X", "relative width of the final bracket (default 1e-3)", NULL});
    wr_opt_add(&s, (wr_opt){"max-runs", OPT_INT, Q_NUMBER, &tp.max_runs, "N", "at most N evaluations (default 100)", NULL});
    wr_opt_add(&s, (wr_opt){"freq", OPT_DOUBLE, Q_FREQ, &freq, "HZ", "harmonic roughness frequency", NULL});
    wr_opt_add(&s, (wr_opt){"wavelength", OPT_DOUBLE, Q_LENGTH, &wavelength, "M", "harmonic roughness wavelength (with --over speed)", NULL});
    wr_opt_add(&s, (wr_opt){"amplitude", OPT_DOUBLE, Q_LENGTH, &amp, "M", "harmonic roughness amplitude R (default Fig. 4's at f)", NULL});
    wr_opt_add(&s, (wr_opt){"amp-scale", OPT_DOUBLE, Q_NUMBER, &scale, "X", "factor on the Fig. 4 amplitude (default 1)", NULL});
    wr_opt_add(&s, (wr_opt){"spectrum", OPT_STRING, Q_NUMBER, &c.spec, "NAME|FILE.csv", "random roughness spectrum (as for wrsim random)", NULL});
    wr_opt_add(&s, (wr_opt){"speed", OPT_DOUBLE, Q_SPEED, &speed, "M/S", "train speed for wavelength-domain spectra", NULL});
    wr_cli_synth_options(&so, &s, 0);
    wr_cli_model_options(&m, &s);
    wr_opt_add(&s, (wr_opt){"t-max", OPT_DOUBLE, Q_TIME, &c.hp.t_max_s, "S", "harmonic: give up a run after this simulated time (default 10 s)", NULL});
    wr_opt_add(&s, (wr_opt){"json", OPT_FLAG, Q_NUMBER, &json, NULL, "print a JSON summary on stdout", NULL});
    int ex, rc = wr_cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    static const char *const QN[] = {"loss-of-contact", "nl-difference"};
    static const char *const ON[] = {"amplitude", "load", "speed"};
    if (parse_name(cmd.name, "quantity", quantity, QN, 2, &c.quantity) ||
        parse_name(cmd.name, "over", over, ON, 3, &c.over))
        return WR_EXIT_USAGE;
    c.random = c.spec != NULL;
    int harmonic_src = !isnan(freq) + !isnan(wavelength);
    if (c.random == (harmonic_src > 0) || harmonic_src > 1) {
        wr_cli_error(cmd.name, "give one roughness: --freq HZ or --wavelength M (harmonic), or "
                               "--spectrum NAME (random)");
        return WR_EXIT_USAGE;
    }
    if (!c.random && (c.over == OVER_SPEED) != !isnan(wavelength)) {
        wr_cli_error(cmd.name, c.over == OVER_SPEED
                                   ? "--over speed with harmonic roughness needs --wavelength M (f = V/lambda)"
                                   : "--wavelength applies to --over speed (otherwise give --freq)");
        return WR_EXIT_USAGE;
    }
    if (!c.random && c.over == OVER_AMPLITUDE && (!isnan(amp) || scale != 1.0)) {
        wr_cli_error(cmd.name, "--amplitude and --amp-scale: the amplitude is what --over amplitude varies");
        return WR_EXIT_USAGE;
    }
    if (!isnan(amp) && scale != 1.0) {
        wr_cli_error(cmd.name, "give --amplitude or --amp-scale, not both");
        return WR_EXIT_USAGE;
    }
    if (c.random && (!isnan(amp) || scale != 1.0)) {
        wr_cli_error(cmd.name, "--amplitude and --amp-scale apply to harmonic roughness");
        return WR_EXIT_USAGE;
    }
    static const char *const SYNTH[] = {"seed", "fs", "df"};
    for (int i = 0; i < 3; i++)
        if (!c.random && wr_opt_given(&s, SYNTH[i])) {
            wr_cli_error(cmd.name, "--%s applies to random roughness (--spectrum); harmonic "
                                   "roughness (--freq, --wavelength) synthesises nothing", SYNTH[i]);
            return WR_EXIT_USAGE;
        }
    if (!c.random && (!isnan(speed))) {
        wr_cli_error(cmd.name, "--speed applies to --spectrum (harmonic roughness: --freq, or "
                               "--wavelength with --over speed)");
        return WR_EXIT_USAGE;
    }
    if (c.random && c.over == OVER_SPEED && !isnan(speed)) {
        wr_cli_error(cmd.name, "--speed: the speed is what --over speed varies");
        return WR_EXIT_USAGE;
    }
    if (c.quantity == Q_NLDIFF && strcmp(m.contact, "hertz") != 0) {
        wr_cli_error(cmd.name, "--contact %s: nl-difference compares the Hertz law with its "
                               "linearisation (both always run)", m.contact);
        return WR_EXIT_USAGE;
    }
    if (c.random && strcmp(m.contact, "hertz") != 0) {
        wr_cli_error(cmd.name, "--contact %s: random roughness runs the Hertz law (and its "
                               "linearisation) always", m.contact);
        return WR_EXIT_USAGE;
    }
    if (isnan(level)) level = c.quantity == Q_NLDIFF ? 1.0 : 0.0;
    if (!(level >= 0 && isfinite(level)) || (c.quantity == Q_LOSS && level >= 100) ||
        (c.quantity == Q_NLDIFF && !(level > 0))) {
        wr_cli_error(cmd.name, "--level %g: %s", level,
                     c.quantity == Q_LOSS ? "a percentage of the time, 0 <= level < 100"
                                          : "a positive difference in dB");
        return WR_EXIT_USAGE;
    }
    c.level = level;
    static const double DFLT[2][3][2] = {{{1e-6, 1e-3}, {1e3, 3e5}, {5, 150}},   /* harmonic */
                                         {{0.1, 10}, {1e3, 3e5}, {5, 150}}};    /* random */
    static const char *const UNIT[2][3] = {{"m", "N", "m/s"}, {"-", "N", "m/s"}};
    if (isnan(tp.from)) tp.from = DFLT[c.random][c.over][0];
    if (isnan(tp.to)) tp.to = DFLT[c.random][c.over][1];
    wr_error err = {0};
    if (wr_threshold_params_check(&tp, &err)) {
        wr_cli_error(cmd.name, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    if (!(fmin(tp.from, tp.to) > 0)) {
        wr_cli_error(cmd.name, "--from %g, --to %g: the %s must stay positive", tp.from, tp.to, ON[c.over]);
        return WR_EXIT_USAGE;
    }
    if (!isnan(freq) && !(freq > 0 && isfinite(freq))) {
        wr_cli_error(cmd.name, "--freq %g Hz: must be a positive frequency", freq);
        return WR_EXIT_USAGE;
    }
    if (!isnan(wavelength) && !(wavelength > 0 && isfinite(wavelength))) {
        wr_cli_error(cmd.name, "--wavelength %g m: must be positive", wavelength);
        return WR_EXIT_USAGE;
    }
    if (!(scale > 0 && isfinite(scale)) || (!isnan(amp) && !(amp > 0 && isfinite(amp)))) {
        wr_cli_error(cmd.name, "roughness amplitude (--amplitude %g m, --amp-scale %g): must be positive", amp, scale);
        return WR_EXIT_USAGE;
    }
    if (c.random && (rc = wr_cli_synth_check(&so, cmd.name))) return rc;
    c.sp = so.sp;
    c.freq_Hz = freq;
    c.wavelength_m = wavelength;
    c.amplitude_m = amp;
    c.scale = scale;
    c.speed_m_s = speed;
    if ((rc = wr_cli_model_build(&m, cmd.name))) return rc;
    if (c.random) {
        /* the spectrum must resolve (at the speed, or over the speed range) */
        wr_band_spectrum a, b;
        wr_random_spectrum_info info;
        double V1 = c.over == OVER_SPEED ? tp.from : speed, V2 = c.over == OVER_SPEED ? tp.to : speed;
        if (wr_cli_random_spectrum(cmd.name, c.spec, V1, 50, 5000, &a, &info) ||
            wr_cli_random_spectrum(cmd.name, c.spec, V2, 50, 5000, &b, &info)) {
            wr_cli_model_free(&m);
            return WR_EXIT_USAGE;
        }
        if (c.over == OVER_SPEED && !memcmp(a.level_dB, b.level_dB, sizeof a.level_dB)) {
            wr_cli_error(cmd.name, "--over speed: spectrum '%s' is the same at %g and %g m/s "
                                   "(a frequency-domain spectrum; speed changes nothing)",
                         c.spec, V1, V2);
            wr_cli_model_free(&m);
            return WR_EXIT_USAGE;
        }
    }
    if (wr_cli_validate_only()) { /* wrsim batch: inputs checked, nothing computed */
        wr_cli_model_free(&m);
        return WR_EXIT_OK;
    }
    wr_threshold_result *r = malloc(sizeof *r);
    if (!r) {
        wr_cli_error(cmd.name, "out of memory");
        wr_cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    rc = wr_threshold_find(&tp, eval, &c, r, &err);
    wr_cli_model_free(&m);
    if (rc) {
        wr_cli_error(cmd.name, "%s", err.msg);
        free(r);
        return rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
    }
    const char *unit = UNIT[c.random][c.over];
    const char *what = c.quantity == Q_LOSS ? "loss of contact" : "non-linear/linear difference";
    if (json) {
        printf("{\n  \"quantity\": \"%s\",\n  \"over\": \"%s\",\n  \"unit\": \"%s\",\n"
               "  \"roughness\": \"%s\",\n  \"level\": ",
               QN[c.quantity], ON[c.over], unit, c.random ? "random" : "harmonic");
        wr_json_num(stdout, c.level);
        printf(",\n  \"level_unit\": \"%s\",\n  \"found\": %s,\n", c.quantity == Q_LOSS ? "%" : "dB",
               r->found ? "true" : "false");
        const struct { const char *k; double v; } f[] = {
            {"bracket_lo", r->lo}, {"bracket_hi", r->hi}, {"value", r->value},
            {"measure_lo", r->g_lo}, {"measure_hi", r->g_hi}, {"scan_from", tp.from},
            {"scan_to", tp.to}, {"tol_rel", tp.rel_tol}};
        for (size_t i = 0; i < sizeof f / sizeof *f; i++) {
            printf("  \"%s\": ", f[i].k);
            wr_json_num(stdout, r->found || i >= 5 ? f[i].v : (double)NAN);
            printf(",\n");
        }
        printf("  \"holds_above\": %s,\n  \"runs\": %d,\n  \"scan_runs\": %d,\n"
               "  \"simulations\": %d\n}\n",
               r->found && r->holds_above ? "true" : "false", r->runs, r->scan_runs, c.sim_runs);
    } else if (r->found) {
        char lv[64] = " onset";
        if (c.quantity == Q_NLDIFF || c.level > 0)
            snprintf(lv, sizeof lv, " %s %g %s", c.quantity == Q_LOSS ? ">" : "=", c.level,
                     c.quantity == Q_LOSS ? "% of the time" : "dB");
        printf("%s%s over %s: between %.6g and %.6g %s (midpoint %.6g %s, relative tolerance "
               "%g; it holds %s)\n  %d runs (%d on the scan grid), %d simulations\n",
               what, lv, ON[c.over], r->lo, r->hi, unit, r->value, unit, tp.rel_tol,
               r->holds_above ? "above" : "below", r->runs, r->scan_runs, c.sim_runs);
    } else {
        printf("%s: no threshold between %g and %g %s (the condition %s throughout); %d runs\n",
               what, tp.from, tp.to, unit, r->g_from > 0 ? "does not hold" : "holds", r->runs);
    }
    free(r);
    return WR_EXIT_OK;
}
