/* wrsim sweep: the Fig. 5 table, harmonic roughness at 1/3-octave centres (TM 852 3.2). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"
#include "progress.h"

const char cli_sweep_summary[] = "harmonic sweep over fractional-octave centres (TM 852 Fig. 5)";

/* Fig. 4's amplitude at a row, reporting the row as started (wr_model_harmonic_sweep calls it
 * once per row, in order, on the calling thread). */
typedef struct sweep_amp {
    double *scale;
    cli_progress *prog;
    int first, total; /* rows before this load's, all rows */
} sweep_amp;

static double amplitude_progress(void *ctx, double f_Hz)
{
    sweep_amp *a = ctx;
    cli_progress_update(a->prog, a->first++, a->total, NULL);
    return wr_fig4_amplitude_fn(a->scale, f_Hz);
}

/* The table: a row per load and band (rows[(l nb + i) NW + j], wsp alike), wheel 1's columns,
 * then wheels 2..NW's forces and a rolling wheel's sleeper passing; counts the rows that did
 * not converge and the converged rows with a non-finite force. */
static void write_table(FILE *tf, const wr_sweep_row *rows, const wr_model_sleeper_passing *wsp,
                        int nb, int NW, const cli_dlist *loads, int moving, int *unconverged,
                        int *nonfinite)
{
    const int nl = loads->n;
    fprintf(tf, "%sf_Hz,roughness_amplitude_m,max_force_nl_N,max_force_lin_N,max_force_eq1_N,"
                  "ratio_nl_lin,loss_of_contact_fraction,deflection_ratio_lin,deflection_ratio_nl,"
                  "h2_over_h1_nl,period_multiple_nl,converged", nl > 1 ? "load_N," : "");
    for (int j = 2; j <= NW; j++)
        fprintf(tf, ",max_force_nl_%d_N,max_force_lin_%d_N,max_force_eq1_%d_N", j, j, j);
    fprintf(tf, "%s\n", moving ? ",sleeper_passing_Hz,sleeper_passing_1_N" : "");
    *unconverged = *nonfinite = 0;
    for (int l = 0; l < nl; l++)
        for (int i = 0; i < nb; i++) {
            const size_t row = ((size_t)l * nb + (size_t)i) * NW;
            const wr_sweep_row *r = &rows[row];
            int conv = r->nl.converged && r->lin.converged;
            *unconverged += !conv;
            double h21 = r->nl.harmonic_N[0] > 0 ? r->nl.harmonic_N[1] / r->nl.harmonic_N[0] : (double)NAN;
            double ratio = r->nl.max_dynamic_force_N / r->lin.max_dynamic_force_N;
            *nonfinite += conv && !(isfinite(r->nl.max_dynamic_force_N) &&
                                   isfinite(r->lin.max_dynamic_force_N) &&
                                   isfinite(r->max_force_eq1_N));
            if (nl > 1) fprintf(tf, "%.6g,", loads->v[l]);
            fprintf(tf, "%.6f,%.6e,%.6e,%.6e,%.6e,", r->f_Hz, r->amplitude_m,
                    r->nl.max_dynamic_force_N, r->lin.max_dynamic_force_N, r->max_force_eq1_N);
            if (isfinite(ratio)) fprintf(tf, "%.6f", ratio); /* empty when undefined */
            fprintf(tf, ",%.6f,%.6f,%.6f,", r->nl.loss_of_contact_fraction,
                    r->lin.deflection_over_roughness, r->nl.deflection_over_roughness);
            if (isfinite(h21)) fprintf(tf, "%.6f", h21);
            fprintf(tf, ",%d,%d", r->nl.period_multiple, conv);
            for (int j = 1; j < NW; j++)
                fprintf(tf, ",%.6e,%.6e,%.6e", r[j].nl.max_dynamic_force_N,
                        r[j].lin.max_dynamic_force_N, r[j].max_force_eq1_N);
            if (moving) {
                const wr_model_sleeper_passing *q = &wsp[row];
                if (q->valid) fprintf(tf, ",%.6g,%.6e", q->sleeper_passing_Hz, q->harm[0].amplitude_N);
                else fprintf(tf, ",,");
            }
            fputc('\n', tf);
        }
}

/* --plot: the maximum dynamic force, non-linear, linearised and eq. (1), against frequency. */
static int plot_sweep(const char *plot, const char *tbuf, size_t tlen, int nb, int nl)
{
    char title[160], script[1600];
    snprintf(title, sizeof title, "maximum dynamic force against roughness frequency "
             "(TM 852 Fig. 5)%s", nl > 1 ? ", one curve set per load" : "");
    snprintf(script, sizeof script,
             "set logscale x\nset xrange [40:6300]\nset xlabel 'roughness frequency (Hz)'\n"
             "set ylabel 'maximum dynamic force (kN)'\nset key top left\n"
             "nb = %d\n"
             "plot for [k=0:%d] @CSV@ every ::(k*nb)::(k*nb+nb-1) using 'f_Hz':(1e-3 * "
             "column('max_force_nl_N')) with linespoints lt 1 pt 7 ps 0.5 title (k == 0 ? "
             "'non-linear (Hertz)' : ''), \\\n"
             "     for [k=0:%d] '' every ::(k*nb)::(k*nb+nb-1) using 'f_Hz':(1e-3 * "
             "column('max_force_lin_N')) with linespoints lt 2 pt 5 ps 0.5 title (k == 0 ? "
             "'linearised' : ''), \\\n"
             "     for [k=0:%d] '' every ::(k*nb)::(k*nb+nb-1) using 'f_Hz':(1e-3 * "
             "column('max_force_eq1_N')) with lines lt 3 title (k == 0 ? 'eq. (1)' : '')\n",
             nb, nl - 1, nl - 1, nl - 1);
    return cli_plot_table(plot, 800, 500, title, tbuf, tlen, script, "sweep");
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "sweep", "[options]",
    "For each exact base-10 band centre from --fmin to --fmax (nominal values), runs the\n"
    "harmonic case with the non-linear Hertz contact and with its tangent linearisation,\n"
    "and evaluates eq. (1). CSV columns:\n"
    "  f_Hz,roughness_amplitude_m,max_force_nl_N,max_force_lin_N,max_force_eq1_N,\n"
    "  ratio_nl_lin,loss_of_contact_fraction,deflection_ratio_lin,deflection_ratio_nl,\n"
    "  h2_over_h1_nl,period_multiple_nl,converged\n"
    "Several loads (--load 25kN,50kN) add a leading load_N column, a row per load and band.\n"
    "A case that does not settle within --t-max is flagged converged = 0 and the command\n"
    "exits 2 (the table is still written).\n"
    "(max force = peak - W; loss of contact and h2/h1 of the non-linear model; deflection\n"
    "ratio = (max u - min u)/(2R), u = x_w - x_r - r, the gap counting while contact is lost).\n"
    "Several wheels (--wheels N ...): the rows are wheel 1's; the table adds\n"
    "max_force_nl_J_N,max_force_lin_J_N,max_force_eq1_J_N for J = 2..N (eq. 1 of the coupled\n"
    "system). --moving (one wheel, --speed): each row runs 0.1 s and analyses the next\n"
    "max(0.25 s, 4 d/V) (no periodic steady state) and adds sleeper_passing_Hz,\n"
    "sleeper_passing_1_N (non-linear model).",
    "  wrsim sweep --load 25000 --out sweep25.csv\n  wrsim sweep --load 25kN --amp-scale 3"};

/* The sweep at every load (rows and wsp at (l nb + i) NW + j), the model's load changed per
 * load; with wheel options the rows run one after another and are reported as progress (one
 * wheel's run side by side in lanes). Prints; a WR_EXIT_* code. */
static int run_loads(cli_model *m, wr_harmonic_params *hp, const cli_dlist *loads, int excite,
                     const double *f, int nb, int NW, int wheels_given, double *scale,
                     wr_sweep_row *rows, wr_model_sleeper_passing *wsp)
{
    const int nl = loads->n;
    int rc = WR_EXIT_OK;
    wr_error err = {0};
    cli_progress prog;
    cli_progress_start(&prog, "sweep", "rows");
    for (int l = 0; l < nl; l++) {
        if ((rc = cli_model_set_load(m, loads->v[l], "load", cmd.name))) break;
        hp->sim = m->sim;
        sweep_amp sa = {scale, &prog, nb * l, nb * nl};
        int st = wr_model_harmonic_sweep(m->model, hp, excite, f, nb,
                                         wheels_given ? amplitude_progress : wr_fig4_amplitude_fn,
                                         wheels_given ? (void *)&sa : (void *)scale,
                                         rows + (size_t)l * nb * NW, wsp + (size_t)l * nb * NW,
                                         &err);
        if (st) {
            cli_error(cmd.name, "--load %g N: %s", loads->v[l], err.msg);
            rc = cli_exit_code(st);
            break;
        }
    }
    if (!rc && wheels_given) cli_progress_end(&prog, (long)nb * nl, (long)nb * nl, NULL);
    return rc;
}

int cli_sweep(int argc, char **argv)
{
    cli_model m;
    cli_model_defaults(&m);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    double fmin = 50, fmax = 5000, scale = 1.0;
    int per_octave = 3;
    const char *out = NULL, *plot = NULL;
    cli_dlist loads = {1, {m.sim.load_N}};
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"fmin", OPT_DOUBLE, Q_FREQ, &fmin, "HZ", "lowest nominal band centre (default 50 Hz)", NULL});
    cli_opt_add(&s, (cli_opt){"fmax", OPT_DOUBLE, Q_FREQ, &fmax, "HZ", "highest nominal band centre (default 5000 Hz)", NULL});
    cli_opt_add(&s, (cli_opt){"per-octave", OPT_INT, Q_NUMBER, &per_octave, "N", "bands per octave (default 3)", NULL});
    cli_opt_add(&s, (cli_opt){"amp-scale", OPT_DOUBLE, Q_NUMBER, &scale, "X", "factor on the Fig. 4 amplitudes (default 1)", NULL});
    cli_model_options(&m, &s);
    cli_opt_remove(&s, "contact"); /* both models always run */
    cli_load_option(&s, &loads);
    cli_opt_add(&s, (cli_opt){"steps-per-period", OPT_INT, Q_NUMBER, &hp.min_steps_per_period, "N", "at least N RK4 steps per period (default 128)", NULL});
    cli_opt_add(&s, (cli_opt){"tol", OPT_DOUBLE, Q_NUMBER, &hp.tol, "X", "steady-state tolerance (default 1e-7)", NULL});
    cli_opt_add(&s, (cli_opt){"t-max", OPT_DOUBLE, Q_TIME, &hp.t_max_s, "S", "give up after this simulated time (default 10 s)", NULL});
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv", "write the table here (default stdout)", NULL});
    cli_plot_option(&s, &plot, "the maximum dynamic force, non-linear, linearised and eq. (1), against frequency (wheel 1)");
    double speed = NAN;
    cli_opt_add(&s, (cli_opt){"speed", OPT_DOUBLE, Q_SPEED, &speed, "M/S", "train speed: the rail roughness reaches wheel j after (x_j - x_1)/V (--wheels N > 1); the speed of a --moving contact", NULL});
    cli_mb mb;
    cli_mb_options(&mb, &s, WR_CLI_MB_EXCITE | WR_CLI_MB_MOVING);
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (plot && (rc = cli_plot_check(plot, out, cmd.name))) return rc;
    const int wheels_given = cli_mb_active(&mb, &s);
    if (wheels_given && (rc = cli_mb_check(&mb, &s, speed, cmd.name))) return rc;
    if (wheels_given && mb.loads.n) loads.v[0] = mb.loads.v[0]; /* wheel 1's */
    if (!wheels_given && !isnan(speed)) {
        cli_error(cmd.name, "--speed applies to several wheels (--wheels N) or a --moving "
                               "contact: one wheel stands on a fixed point of the track");
        return WR_EXIT_USAGE;
    }
    if (!isnan(speed) && !(speed > 0 && isfinite(speed))) {
        cli_error(cmd.name, "--speed %g m/s: must be positive", speed);
        return WR_EXIT_USAGE;
    }
    if (!(scale > 0) || !isfinite(scale)) {
        cli_error(cmd.name, "--amp-scale %g: must be a positive factor", scale);
        return WR_EXIT_USAGE;
    }
    m.mb = wheels_given ? &mb : NULL; /* one model: the wheels of the options, or one wheel */
    m.speed_m_s = speed;
    if ((rc = cli_model_build_loads(&m, &loads, "load", cmd.name))) return rc;
    wr_band bands[512];
    int nb = 0;
    wr_error err = {0};
    if (wr_bands_range(fmin, fmax, per_octave, bands, 512, &nb, &err)) {
        cli_error(cmd.name, "%s", err.msg);
        cli_model_free(&m);
        return WR_EXIT_USAGE;
    }
    if (cli_validate_only()) { /* wrsim batch: inputs checked, nothing computed */
        cli_model_free(&m);
        return WR_EXIT_OK;
    }
    double f[512];
    for (int i = 0; i < nb; i++) f[i] = bands[i].centre_Hz;
    const int nl = loads.n;
    const int NW = wheels_given ? mb.wheels : 1;
    /* rows[(l nb + i) NW + j]: load l, band i, wheel j (one wheel: NW = 1); the sleeper
     * passing of the non-linear run at the same index (moving) */
    wr_sweep_row *rows = calloc((size_t)nb * (size_t)nl * (size_t)NW, sizeof *rows);
    wr_model_sleeper_passing *wsp = calloc((size_t)nb * (size_t)nl * (size_t)NW, sizeof *wsp);
    if (!rows || !wsp) {
        free(rows);
        free(wsp);
        cli_error(cmd.name, "out of memory");
        cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    rc = run_loads(&m, &hp, &loads, cli_opt_given(&s, "excite") ? mb.excite : 0, f, nb, NW,
                   wheels_given, &scale, rows, wsp);
    const int moving = wheels_given && mb.moving;
    if (rc) {
        free(rows);
        free(wsp);
        cli_model_free(&m);
        return rc;
    }
    wr_out o;
    if (cli_out_open(&o, out, cmd.name)) {
        free(rows);
        free(wsp);
        cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    char *tbuf = NULL;
    size_t tlen = 0;
    FILE *tf = plot ? open_memstream(&tbuf, &tlen) : o.fp; /* the table, kept for --plot */
    if (!tf) {
        cli_error(cmd.name, "out of memory");
        cli_out_abort(&o);
        free(rows);
        free(wsp);
        cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    int unconverged = 0, nonfinite = 0;
    write_table(tf, rows, wsp, nb, NW, &loads, moving, &unconverged, &nonfinite);
    if (plot) {
        fclose(tf);
        fwrite(tbuf, 1, tlen, o.fp);
    }
    free(rows);
    free(wsp);
    cli_model_free(&m);
    if (nonfinite) {
        cli_error(cmd.name, "%d case(s) gave a non-finite force: nothing written", nonfinite);
        free(tbuf);
        cli_out_abort(&o);
        return WR_EXIT_FAIL;
    }
    if (cli_out_commit(&o, cmd.name)) {
        free(tbuf);
        return WR_EXIT_FAIL;
    }
    if (plot) {
        int prc = plot_sweep(plot, tbuf, tlen, nb, nl);
        free(tbuf);
        if (prc) return prc;
    }
    if (unconverged) {
        cli_error(cmd.name, "%d case(s) did not reach a periodic steady state within --t-max "
                               "(rows with converged = 0; exit 2)", unconverged);
        return WR_EXIT_FAIL;
    }
    return WR_EXIT_OK;
}
