/* wrsim flat: impact of a wheel flat, one speed (time history) or a speed sweep. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

/* The history: one wheel's columns, or each wheel's when wheel options are given. */
typedef struct flat_hist {
    FILE *fp;
    int wheels;
} flat_hist;

static int flat_row(void *ctx, int N, const wr_sim_sample *x)
{
    const flat_hist *h = ctx;
    if (!h->wheels) return cli_history_row(h->fp, x);
    cli_mb_history_row(h->fp, N, x);
    fputc('\n', h->fp);
    return 0;
}

/* --plot: a history (force against time, loss of contact shaded) or the speed table (peak
 * force / W and the loss of contact against speed). */
static int plot_flat(const char *path, const char *data, size_t n, int history, int mb,
                     double load_N, const wr_flat *f, int rounded)
{
    char title[200], script[1400];
    if (history) {
        snprintf(title, sizeof title, "contact force over a %s wheel flat of %.4g mm, %.4g km/h, "
                 "%.4g kN", rounded ? "rounded" : "new", 1e3 * f->length_m, 3.6 * f->speed_m_s,
                 1e-3 * load_N);
        cli_plot p;
        if (cli_plot_open(&p, path, 900, 500, title, "flat")) return WR_EXIT_FAIL;
        fwrite(data, 1, n, p.csv.fp);
        cli_plot_history_script(p.script, p.csv_name, mb, load_N);
        return cli_plot_finish(&p, "flat");
    }
    snprintf(title, sizeof title, "impact of a %s wheel flat of %.4g mm against speed, %.4g kN",
             rounded ? "rounded" : "new", 1e3 * f->length_m, 1e-3 * load_N);
    snprintf(script, sizeof script,
             "set xlabel 'train speed (km/h)'\nset ylabel 'peak force / static load'\n"
             "set y2label 'loss of contact (ms)'\nset ytics nomirror\nset y2tics\n"
             "set key top left\n"
             "plot @CSV@ using 'speed_km_h':'max_force_over_load' with linespoints lt 1 pt 7 "
             "title 'peak force / W', \\\n"
             "     '' using 'speed_km_h':'loss_of_contact_ms' axes x1y2 with linespoints lt 2 "
             "pt 5 title 'loss of contact'\n");
    return cli_plot_table(path, 800, 500, title, data, n, script, "flat");
}

/* The JSON members of a multibody flat run: the model, sleeper passing, wheels: [...]. */
static void flat_json_wheels(FILE *f, const cli_mb *mb, const wr_model *model,
                             const wr_flat_result *w)
{
    cli_mb_json_model(f, model, "  ");
    cli_mb_json_sleeper(f, mb, model, 0, "\n  ");
    fprintf(f, ",\n  \"wheels\": [");
    for (int j = 0; j < mb->wheels; j++) {
        fprintf(f, "%s\n    ", j ? "," : "");
        cli_mb_json_wheel_head(f, model, j, wr_model_get_spec(model)->load_N[j]);
        const struct { const char *k; double v; } v[] = {
            {"depth_m", w[j].depth_m}, {"critical_speed_m_s", w[j].critical_speed_m_s},
            {"max_force_N", w[j].max_force_N}, {"max_force_over_load", w[j].max_force_over_load},
            {"t_max_force_s", w[j].t_max_force_s}, {"min_force_N", w[j].min_force_N},
            {"loss_of_contact_s", w[j].loss_of_contact_s}};
        for (size_t i = 0; i < sizeof v / sizeof *v; i++) {
            fprintf(f, ", \"%s\": ", v[i].k);
            cli_json_num(f, v[i].v);
        }
        fprintf(f, ", \"separations\": %zu", w[j].separations);
        cli_mb_json_sleeper(f, mb, model, j, " ");
        fprintf(f, "}");
    }
    fprintf(f, "\n  ]");
}

const char cli_flat_summary[] = "wheel-flat impact forces against speed (beyond TM 852)";

/* One speed's result: a table row (--speeds), or the JSON or text of one --speed; wheel 1's
 * r = w[0], every wheel's with wheel options (mb NULL: none). */
static void write_speed(FILE *tf, int history, int json, const cli_model *m, const cli_mb *mb,
                        const wr_flat_result *w)
{
    const wr_flat_result r = w[0];
    const wr_flat_result *wr = w;
    if (!history) {
        fprintf(tf, "%.4f,%.3f,%.6e,%.5f,%.6e,%.4f,%zu", r.speed_m_s, 3.6 * r.speed_m_s,
                r.max_force_N, r.max_force_over_load, r.min_force_N, 1e3 * r.loss_of_contact_s,
                r.separations);
        if (mb && mb->moving) {
            const wr_model_sleeper_passing sp = mb->sp[0];
            if (sp.valid) fprintf(tf, ",%.6g,%.6e", sp.sleeper_passing_Hz, sp.harm[0].amplitude_N);
            else fprintf(tf, ",,");
        }
        fputc('\n', tf);
    } else if (json) {
        printf("{\n  ");
        cli_track_json(stdout, m);
        printf(",\n  \"speed_m_s\": %.17g,\n  \"depth_m\": %.17g,\n  \"critical_speed_m_s\": %.17g,\n"
               "  \"max_force_N\": %.17g,\n  \"max_force_over_load\": %.17g,\n  \"t_max_force_s\": %.17g,\n"
               "  \"min_force_N\": %.17g,\n  \"loss_of_contact_s\": %.17g,\n  \"separations\": %zu,\n"
               "  \"dt_s\": %.17g",
               r.speed_m_s, r.depth_m, r.critical_speed_m_s, r.max_force_N, r.max_force_over_load,
               r.t_max_force_s, r.min_force_N, r.loss_of_contact_s, r.separations, r.dt_s);
        if (mb) flat_json_wheels(stdout, mb, m->model, wr);
        printf("\n}\n");
    } else {
        printf("flat at %.4g m/s (%.4g km/h): peak force %.6g N (%.3f W) at t = %.5f s, min %.6g N, "
               "loss of contact %.4g ms in %zu separation(s)\n",
               r.speed_m_s, 3.6 * r.speed_m_s, r.max_force_N, r.max_force_over_load,
               r.t_max_force_s, r.min_force_N, 1e3 * r.loss_of_contact_s, r.separations);
        for (int j = 1; mb && j < mb->wheels; j++)
            printf("  wheel %d at %g m, %g N: peak force %.6g N, min %.6g N, loss of contact "
                   "%.4g ms\n", j + 1, mb->pos[j] - mb->pos[0],
                   wr_model_get_spec(m->model)->load_N[j], wr[j].max_force_N,
                   wr[j].min_force_N, 1e3 * wr[j].loss_of_contact_s);
        if (mb) cli_mb_print_sleeper(stdout, mb, m->model, 0);
    }
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "flat", "[--length M] (--speed V | --speeds V1,V2,..) [options]",
    "A wheel flat as a moving-irregularity input (model.md 7): a new flat, whose input is the\n"
    "wheel-centre path as the wheel pivots on its edges (a cusp of depth d = R - sqrt(R^2 - l^2/4)),\n"
    "or a rounded flat (1 - cos) of --length and --depth. One passage from static equilibrium,\n"
    "non-linear Hertz contact (loss of contact allowed). With --speed, --out writes the time\n"
    "history (t_s,roughness_m,wheel_m,rail_m,deflection_m,force_N); with --speeds, the table\n"
    "speed_m_s,speed_km_h,max_force_N,max_force_over_load,min_force_N,loss_of_contact_ms,\n"
    "separations. The wheel loses contact above V_c = sqrt(R W/M_w) (printed).\n"
    "Several wheels (--wheels N ...): the flat is on wheel 1, the others roll on a smooth\n"
    "rail coupled through the track; the table and the top-level JSON are wheel 1's, the\n"
    "JSON adds wheels: [...], the history one column set per wheel. --moving: the contact\n"
    "travels at the speed over the sleepers (one wheel); the JSON adds sleeper_passing_Hz\n"
    "and sleeper_passing_harmonics: the V/d content of the whole passage, impacts included\n"
    "(null if it holds no whole passing period: raise --tail; the flat recurs every 2 pi R/V),\n"
    "and the table the first harmonic.",
    "  wrsim flat --length 50mm --speeds 2,5,10,20,30,40 --load 50kN\n"
    "  wrsim flat --length 50mm --speed 20 --out flat20.csv"};

/* Every speed's flat checked, and the run's RK4 steps (wr_flat_run: dt <= l/(200 V), at most
 * 1e8 steps) named by the option that sets them (opt: --speed or --speeds). */
static int check_speeds(wr_flat f, const cli_dlist *speeds, double tail, double dt_s,
                        const char *opt)
{
    wr_error err = {0};
    for (int i = 0; i < speeds->n; i++) {
        f.speed_m_s = speeds->v[i];
        if (wr_flat_check(&f, &err)) {
            cli_error(cmd.name, "%s", err.msg);
            return WR_EXIT_USAGE;
        }
    }
    for (int i = 0; i < speeds->n; i++) {
        double V = speeds->v[i];
        f.speed_m_s = V;
        double t_c = wr_flat_lead_in_s(&f), dt = wr_flat_step_s(&f, dt_s);
        double steps = (t_c + tail) / dt;
        if (!(steps <= WR_FLAT_MAX_STEPS)) {
            if ((t_c + tail) / dt_s > WR_FLAT_MAX_STEPS)
                cli_error(cmd.name, "--tail %g s: %.3g RK4 steps of %g s, more than 1e8",
                             tail, steps, dt);
            else
                cli_error(cmd.name, "%s %g m/s: the flat (--length %g m) passes in %.3g s; "
                             "resolving it needs RK4 steps of %.3g s, %.3g of them, more than "
                             "1e8", opt, V, f.length_m, f.length_m / V, dt, steps);
            return WR_EXIT_USAGE;
        }
    }
    return WR_EXIT_OK;
}

/* The header of the history (one speed) or of the table over speeds (mb: the wheels). */
static void write_header(FILE *tf, int history, const cli_mb *mb)
{
    if (history && mb) {
        cli_mb_history_header(tf, mb->wheels);
        fputc('\n', tf);
    } else if (history) {
        fprintf(tf, WR_CLI_HISTORY_HEADER "\n");
    } else {
        fprintf(tf, "speed_m_s,speed_km_h,max_force_N,max_force_over_load,min_force_N,"
                      "loss_of_contact_ms,separations%s\n",
                mb && mb->moving ? ",sleeper_passing_Hz,sleeper_passing_1_N" : "");
    }
}

int cli_flat(int argc, char **argv)
{
    cli_model m;
    cli_model_defaults(&m);
    wr_flat f;
    wr_flat_default(&f);
    double speed = NAN, tail = 0.05;
    int rounded = 0, json = 0;
    cli_dlist speeds = {0};
    const char *out = NULL, *plot = NULL;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"length", OPT_DOUBLE, Q_LENGTH, &f.length_m, "M", "flat length l (default 0.05 m)", NULL});
    cli_opt_add(&s, (cli_opt){"rounded", OPT_FLAG, Q_NUMBER, &rounded, NULL, "a rounded (worn, 1 - cos) flat instead of a new one", NULL});
    cli_opt_add(&s, (cli_opt){"depth", OPT_DOUBLE, Q_LENGTH, &f.depth_m, "M", "rounded flat depth (default: that of a new flat of length l/sqrt 2)", NULL});
    cli_opt_add(&s, (cli_opt){"wheel-radius", OPT_DOUBLE, Q_LENGTH, &f.wheel_radius_m, "M", "wheel rolling radius R (default 0.46 m)", NULL});
    cli_opt_add(&s, (cli_opt){"speed", OPT_DOUBLE, Q_SPEED, &speed, "M/S", "train speed (one run)", NULL});
    cli_opt_add(&s, (cli_opt){"speeds", OPT_DLIST, Q_SPEED, &speeds, "V1,V2,..", "speeds for a sweep", NULL});
    cli_opt_add(&s, (cli_opt){"tail", OPT_DOUBLE, Q_TIME, &tail, "S", "simulated time after the flat centre passes (default 0.05 s)", NULL});
    cli_model_options(&m, &s);
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv", "write the history or table here (table default: stdout)", NULL});
    cli_opt_add(&s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &json, NULL, "one speed: print a JSON summary", NULL});
    cli_plot_option(&s, &plot, "one speed: the contact force history, loss of contact shaded; --speeds: the peak force / W and the loss of contact against speed");
    cli_mb mb;
    cli_mb_options(&mb, &s, WR_CLI_MB_MOVING);
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (plot && (rc = cli_plot_check(plot, out, cmd.name))) return rc;
    if (isnan(speed) == (speeds.n == 0)) {
        cli_error(cmd.name, "give either --speed or --speeds (not both)");
        return WR_EXIT_USAGE;
    }
    const int wheels_given = cli_mb_active(&mb, &s);
    if (wheels_given && (rc = cli_mb_check(&mb, &s, isnan(speed) ? speeds.v[0] : speed, cmd.name)))
        return rc;
    if (wheels_given && mb.loads.n) m.sim.load_N = mb.loads.v[0]; /* wheel 1's, at the top level */
    if (cli_opt_given(&s, "depth") && !(f.depth_m > 0)) {
        cli_error(cmd.name, "--depth %g m: a rounded flat's depth must be positive (omit "
                               "--depth for that of a new flat of length l/sqrt 2)", f.depth_m);
        return WR_EXIT_USAGE;
    }
    if (!rounded && f.depth_m != 0.0) {
        cli_error(cmd.name, "--depth %g m applies to a --rounded flat (a new flat's depth follows from its length)", f.depth_m);
        return WR_EXIT_USAGE;
    }
    if (json && isnan(speed)) {
        cli_error(cmd.name, "--json applies to one --speed (a sweep writes a CSV table)");
        return WR_EXIT_USAGE;
    }
    f.kind = rounded ? WR_FLAT_ROUNDED : WR_FLAT_NEW;
    if (!isnan(speed)) {
        speeds.n = 1;
        speeds.v[0] = speed;
    }
    wr_error err = {0};
    if ((rc = check_speeds(f, &speeds, tail, m.sim.dt_s, isnan(speed) ? "--speeds" : "--speed")))
        return rc;
    m.mb = wheels_given ? &mb : NULL; /* one model: the wheels of the options, or one wheel */
    m.speed_m_s = speeds.v[0];
    if ((rc = cli_model_build(&m, cmd.name))) {
        cli_model_free(&m); /* a failed build may hold the state space */
        return rc;
    }
    if (cli_validate_only()) { /* wrsim batch: inputs checked, nothing computed */
        cli_model_free(&m);
        return WR_EXIT_OK;
    }
    double Vc = wr_flat_critical_speed_m_s(f.wheel_radius_m, m.sim.load_N, m.sim.wheel_mass_kg);
    fprintf(stderr, "wrsim flat: %s flat, length %.4g m, depth %.4g mm; critical speed V_c = %.3g m/s (%.3g km/h)\n",
            rounded ? "rounded" : "new", f.length_m, 1e3 * wr_flat_effective_depth_m(&f), Vc, 3.6 * Vc);
    wr_out o;
    int history = !isnan(speed);
    if ((out || !history) && cli_out_open(&o, out, cmd.name)) {
        cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    /* the history or table: into a buffer when it is also plotted, else straight to --out */
    char *tbuf = NULL;
    size_t tlen = 0;
    FILE *tf = plot ? open_memstream(&tbuf, &tlen) : (out || !history) ? o.fp : NULL;
    if (plot && !tf) {
        if (out || !history) cli_out_abort(&o);
        cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    if (tf) write_header(tf, history, wheels_given ? &mb : NULL);
    wr_flat_result wr[WR_MODEL_MAX_WHEELS];
    for (int i = 0; i < speeds.n; i++) {
        f.speed_m_s = speeds.v[i];
        f.t_centre_s = wr_flat_lead_in_s(&f);
        flat_hist hf = {history ? tf : NULL, wheels_given};
        /* the moving model follows the speed; a fixed one is built once */
        if ((rc = cli_model_set_speed(&m, f.speed_m_s, cmd.name))) {
            if (out || !history) cli_out_abort(&o);
            cli_model_free(&m);
            return rc;
        }
        rc = wr_model_flat_run(m.model, m.sim.dt_s, &f, tail, !strcmp(m.contact, "linear"), wr,
                               mb.sp, hf.fp ? flat_row : NULL, &hf, &err);
        const wr_flat_result r = wr[0];
        if (rc) {
            cli_error(cmd.name, "%s", err.msg);
            if (out || !history) cli_out_abort(&o);
            cli_model_free(&m);
            return rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
        }
        if (!isfinite(r.max_force_N) || !isfinite(r.min_force_N) || !isfinite(r.depth_m)) {
            cli_error(cmd.name, "speed %g m/s: the result is not finite (peak force %g N, "
                         "depth %g m): nothing written", f.speed_m_s, r.max_force_N, r.depth_m);
            if (out || !history) cli_out_abort(&o);
            cli_model_free(&m);
            return WR_EXIT_FAIL;
        }
        write_speed(tf, history, json, &m, wheels_given ? &mb : NULL, wr);
    }
    cli_model_free(&m);
    if (plot) {
        fclose(tf);
        if (out || !history) fwrite(tbuf, 1, tlen, o.fp);
    }
    rc = (out || !history) && cli_out_commit(&o, cmd.name) ? WR_EXIT_FAIL : WR_EXIT_OK;
    if (!rc && plot) rc = plot_flat(plot, tbuf, tlen, history, wheels_given, m.sim.load_N, &f, rounded);
    free(tbuf);
    return rc;
}
