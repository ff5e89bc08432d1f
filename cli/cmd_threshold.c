/* wrsim threshold: where loss of contact, or a given non-linear/linear difference, begins as
 * the roughness amplitude, the load or the speed varies, for harmonic or random roughness: the
 * options into a wr_threshold_study, the library's wr_threshold_study_run, the result printed
 * (wrsim/threshold_study.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot.h"
#include "random_cli.h"

const char cli_threshold_summary[] =
    "where loss of contact or a NL-L difference begins: amplitude, load or speed (bisection)";

/* --plot: the signed measure g of the search (wrsim/threshold_study.h: > 0 where the condition
 * does not hold) at every run against the parameter, the scan grid and the bisection apart,
 * g = 0 dashed and the bracket found shaded. */
static int plot_search(const char *path, const wr_threshold_study_result *res, const char *what,
                       const char *over)
{
    const wr_threshold_result *r = &res->bracket;
    cli_plot p;
    char title[200];
    snprintf(title, sizeof title, "%s against %s: %d runs%s", what, over, r->runs,
             r->found ? "" : " (no threshold in the range)");
    if (cli_plot_open(&p, path, 800, 500, title, "threshold")) return WR_EXIT_FAIL;
    fprintf(p.csv.fp, "run,stage,%s_%s,g\n", over, res->unit);
    for (int i = 0; i < r->runs && i < WR_THRESHOLD_MAX_RUNS; i++)
        fprintf(p.csv.fp, "%d,%s,%.10g,%.10g\n", i + 1, i < r->scan_runs ? "scan" : "bisection",
                r->x[i], r->g[i]);
    fprintf(p.script, "set xlabel '%s (%s)'\nset ylabel 'signed measure g (> 0: the condition "
                     "does not hold)'\nset key top right\n", over, res->unit);
    if (r->found)
        fprintf(p.script, "set object 1 rect from %.10g, graph 0 to %.10g, graph 1 fc rgb "
                         "'#f4c7c3' fs solid 0.5 noborder behind\n", r->lo, r->hi);
    fprintf(p.script, "plot '%s' using (strcol('stage') eq 'scan' ? column(3) : 1/0):4 with points "
                     "lt 1 pt 7 title 'scan', \\\n"
                     "     '' using (strcol('stage') eq 'bisection' ? column(3) : 1/0):4 with "
                     "points lt 2 pt 5 title 'bisection', \\\n"
                     "     0 with lines lt 7 dt 2 lw 1 title 'threshold (g = 0)'\n", p.csv_name);
    return cli_plot_finish(&p, "threshold");
}

static const char *what_of(const wr_threshold_study *st)
{
    return st->quantity == WR_THRESHOLD_LOSS ? "loss of contact" : "non-linear/linear difference";
}

/* --json, or the text summary: the bracket found (or none), its midpoint and the runs. */
static void write_result(const wr_threshold_study *st, const wr_threshold_study_result *res,
                         int json)
{
    const wr_threshold_result *r = &res->bracket;
    const wr_threshold_params *tp = &res->search;
    const char *unit = res->unit, *over = wr_threshold_study_over_name(st->over);
    const char *what = what_of(st);
    if (json) {
        printf("{\n  \"quantity\": \"%s\",\n  \"over\": \"%s\",\n  \"unit\": \"%s\",\n"
               "  \"roughness\": \"%s\",\n  \"level\": ",
               wr_threshold_study_quantity_name(st->quantity), over, unit,
               st->random ? "random" : "harmonic");
        cli_json_num(stdout, st->level);
        printf(",\n  \"level_unit\": \"%s\",\n  \"found\": %s,\n", res->level_unit,
               r->found ? "true" : "false");
        const struct { const char *k; double v; } f[] = {
            {"bracket_lo", r->lo}, {"bracket_hi", r->hi}, {"value", r->value},
            {"measure_lo", r->g_lo}, {"measure_hi", r->g_hi}, {"scan_from", tp->from},
            {"scan_to", tp->to}, {"tol_rel", tp->rel_tol}};
        for (size_t i = 0; i < sizeof f / sizeof *f; i++) {
            printf("  \"%s\": ", f[i].k);
            cli_json_num(stdout, r->found || i >= 5 ? f[i].v : (double)NAN);
            printf(",\n");
        }
        printf("  \"holds_above\": %s,\n  \"runs\": %d,\n  \"scan_runs\": %d,\n"
               "  \"simulations\": %d\n}\n",
               r->found && r->holds_above ? "true" : "false", r->runs, r->scan_runs,
               res->simulations);
    } else if (r->found) {
        char lv[64] = " onset";
        if (st->quantity == WR_THRESHOLD_NLDIFF || st->level > 0)
            snprintf(lv, sizeof lv, " %s %g %s", st->quantity == WR_THRESHOLD_LOSS ? ">" : "=",
                     st->level, st->quantity == WR_THRESHOLD_LOSS ? "% of the time" : "dB");
        printf("%s%s over %s: between %.6g and %.6g %s (midpoint %.6g %s, relative tolerance "
               "%g; it holds %s)\n  %d runs (%d on the scan grid), %d simulations\n",
               what, lv, over, r->lo, r->hi, unit, r->value, unit, tp->rel_tol,
               r->holds_above ? "above" : "below", r->runs, r->scan_runs, res->simulations);
    } else {
        printf("%s: no threshold between %g and %g %s (the condition %s throughout); %d runs\n",
               what, tp->from, tp->to, unit, r->g_from > 0 ? "does not hold" : "holds", r->runs);
    }
}

/* The model, the checks that need it and the run into res (the caller's). A WR_EXIT_* code, or
 * -1 in validation mode (checked, nothing run); the model freed. */
static int run_study(const char *cmd, cli_model *m, wr_threshold_study *st,
                     wr_threshold_study_result *res)
{
    int rc = cli_model_build(m, cmd);
    if (rc) return rc;
    if (st->random) { /* the spectrum must resolve (at the speed, or over the speed range) */
        wr_band_spectrum a, b;
        wr_random_spectrum_info info;
        const int speed = st->over == WR_THRESHOLD_OVER_SPEED;
        const double V1 = speed ? st->search.from : st->speed_m_s;
        const double V2 = speed ? st->search.to : st->speed_m_s;
        if (cli_random_spectrum(cmd, st->spectrum, V1, 50, 5000, &a, &info) ||
            cli_random_spectrum(cmd, st->spectrum, V2, 50, 5000, &b, &info)) {
            cli_model_free(m);
            return WR_EXIT_USAGE;
        }
    }
    st->harmonic.sim = m->sim;
    st->random_params.sim = m->sim;
    wr_error err = {0};
    if (wr_threshold_study_check(m->model, st, &err)) {
        cli_error(cmd, "%s", err.msg);
        cli_model_free(m);
        return WR_EXIT_USAGE;
    }
    if (cli_validate_only()) { /* wrsim batch: inputs checked, nothing computed */
        cli_model_free(m);
        return -1;
    }
    rc = wr_threshold_study_run(m->model, st, res, &err);
    cli_model_free(m);
    if (rc) cli_error(cmd, "%s", err.msg);
    return rc == WR_OK ? WR_EXIT_OK : rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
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

int cli_threshold(int argc, char **argv)
{
    cli_model m;
    cli_model_defaults(&m);
    m.quiet = 0;
    wr_threshold_study st;
    wr_threshold_study_default(&st);
    wr_threshold_options o; /* the study as the options give it (NAN, NULL: not given) */
    wr_threshold_options_default(&o);
    wr_threshold_params *tp = &o.search;
    int json = 0;
    const char *plot = NULL;
    cli_synth so;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"quantity", OPT_STRING, Q_NUMBER, &o.quantity, "loss-of-contact|nl-difference", "what begins (required)", NULL});
    cli_opt_add(&s, (cli_opt){"over", OPT_STRING, Q_NUMBER, &o.over, "amplitude|load|speed", "the parameter varied (required)", NULL});
    cli_opt_add(&s, (cli_opt){"level", OPT_DOUBLE, Q_NUMBER, &o.level, "X", "loss of contact: % of the time (default 0: onset); nl-difference: dB (default 1)", NULL});
    cli_opt_add(&s, (cli_opt){"from", OPT_DOUBLE, Q_NUMBER, &tp->from, "X", "scan start, SI units of --over (default: see above)", NULL});
    cli_opt_add(&s, (cli_opt){"to", OPT_DOUBLE, Q_NUMBER, &tp->to, "X", "scan end (default: see above)", NULL});
    cli_opt_add(&s, (cli_opt){"scan-points", OPT_INT, Q_NUMBER, &tp->scan_points, "N", "scan grid points, both ends included (default 9)", NULL});
    cli_opt_add(&s, (cli_opt){"tol", OPT_DOUBLE, Q_NUMBER, &tp->rel_tol, "X", "relative width of the final bracket (default 1e-3)", NULL});
    cli_opt_add(&s, (cli_opt){"max-runs", OPT_INT, Q_NUMBER, &tp->max_runs, "N", "at most N evaluations (default 100)", NULL});
    cli_opt_add(&s, (cli_opt){"freq", OPT_DOUBLE, Q_FREQ, &o.freq_Hz, "HZ", "harmonic roughness frequency", NULL});
    cli_opt_add(&s, (cli_opt){"wavelength", OPT_DOUBLE, Q_LENGTH, &o.wavelength_m, "M", "harmonic roughness wavelength (with --over speed)", NULL});
    cli_opt_add(&s, (cli_opt){"amplitude", OPT_DOUBLE, Q_LENGTH, &o.amplitude_m, "M", "harmonic roughness amplitude R (default Fig. 4's at f)", NULL});
    cli_opt_add(&s, (cli_opt){"amp-scale", OPT_DOUBLE, Q_NUMBER, &o.amp_scale, "X", "factor on the Fig. 4 amplitude (default 1)", NULL});
    cli_opt_add(&s, (cli_opt){"spectrum", OPT_STRING, Q_NUMBER, &o.spectrum, "NAME|FILE.csv", "random roughness spectrum (as for wrsim random)", NULL});
    cli_opt_add(&s, (cli_opt){"speed", OPT_DOUBLE, Q_SPEED, &o.speed_m_s, "M/S", "train speed for wavelength-domain spectra", NULL});
    cli_synth_options(&so, &s, 0);
    cli_model_options(&m, &s);
    cli_opt_add(&s, (cli_opt){"t-max", OPT_DOUBLE, Q_TIME, &st.harmonic.t_max_s, "S", "harmonic: give up a run after this simulated time (default 10 s)", NULL});
    cli_opt_add(&s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &json, NULL, "print a JSON summary on stdout", NULL});
    cli_plot_option(&s, &plot, "the search's signed measure at every run (scan grid and bisection) against the parameter, with the bracket found");
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (plot && (rc = cli_plot_check(plot, NULL, cmd.name))) return rc;
    static const char *const SYNTH[] = {"seed", "fs", "df"};
    for (int i = 2; i >= 0; i--)
        if (cli_opt_given(&s, SYNTH[i])) o.synth_option = SYNTH[i];
    o.contact = m.contact;
    wr_error err = {0};
    if (wr_threshold_study_from_options(&o, &st, &err)) {
        cli_error(cmd.name, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    if (st.random && (rc = cli_synth_check(&so, cmd.name))) return rc;
    st.synth = so.sp;
    wr_threshold_study_result *res = malloc(sizeof *res);
    if (!res) {
        cli_error(cmd.name, "out of memory");
        return WR_EXIT_FAIL;
    }
    rc = run_study(cmd.name, &m, &st, res);
    if (rc == 0) {
        write_result(&st, res, json);
        if (plot) rc = plot_search(plot, res, what_of(&st), wr_threshold_study_over_name(st.over));
    }
    free(res);
    return rc < 0 ? WR_EXIT_OK : rc;
}
