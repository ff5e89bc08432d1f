/* wrsim fit: rational fit of a track receptance (TM 852 2.3, Fig. 3, Table 2). */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

const char cli_fit_summary[] = "fit a rational MDOF model H(s) to a track receptance (Table 2)";

/* --plot: the exact receptance (when the track is an exact model) and the fitted H(i omega),
 * magnitude over phase, from a decade below the fitted band to a decade above it. */
static int plot_fit(const char *path, const cli_model *m, const char *track, double fmin,
                    double fmax)
{
    enum { NP = 400 };
    double f[NP];
    wr_complex a[NP];
    wr_error err = {0};
    const double f0 = fmin / 5, f1 = fmax * 2;
    for (int i = 0; i < NP; i++) f[i] = f0 * pow(f1 / f0, (double)i / (NP - 1));
    int exact = m->has_exact && wr_track_sample(&m->exact, NP, f, a, &err) == WR_OK;
    cli_plot p;
    char title[200];
    snprintf(title, sizeof title, "%s track: %sfitted H(s), m = %d, n = %d, %g-%g Hz", track,
             exact ? "exact receptance and " : "", m->fit.tf.m, m->fit.tf.n, fmin, fmax);
    if (cli_plot_open(&p, path, 800, 700, title, "fit")) return WR_EXIT_FAIL;
    fprintf(p.csv.fp, "f_Hz,exact_mag_m_N,exact_phase_deg,fit_mag_m_N,fit_phase_deg\n");
    for (int i = 0; i < NP; i++) {
        const wr_complex h = wr_tf_eval(&m->fit.tf, 2 * M_PI * f[i]);
        fprintf(p.csv.fp, "%.6f,", f[i]);
        if (exact) fprintf(p.csv.fp, "%.8e,%.4f", cabs(a[i]), carg(a[i]) * 180 / M_PI);
        else fprintf(p.csv.fp, ",");
        fprintf(p.csv.fp, ",%.8e,%.4f\n", cabs(h), carg(h) * 180 / M_PI);
    }
    fprintf(p.script,
            "set multiplot layout 2,1\nset logscale xy\nset format y '10^{%%L}'\n"
            "set autoscale xfix\nunset xlabel\nset ylabel '|{/Symbol a}| (m/N)'\n"
            "set key bottom left\nset arrow 1 from %g, graph 0 to %g, graph 1 nohead lt 7 dt 3 lw 1\n"
            "set arrow 2 from %g, graph 0 to %g, graph 1 nohead lt 7 dt 3 lw 1\n"
            "plot '%s' using 'f_Hz':'exact_mag_m_N' with lines lt 1 title 'exact', \\\n"
            "     '' using 'f_Hz':'fit_mag_m_N' with lines lt 2 title 'fitted'\n"
            "unset logscale y\nset format y '%%g'\nunset title\nset xlabel 'frequency (Hz)'\n"
            "set ylabel 'phase (degrees)'\nset yrange [-180:180]\nset ytics 45\n"
            "plot '%s' using 'f_Hz':'exact_phase_deg' with lines lt 1 title 'exact', \\\n"
            "     '' using 'f_Hz':'fit_phase_deg' with lines lt 2 title 'fitted'\n"
            "unset multiplot\n", fmin, fmin, fmax, fmax, p.csv_name, p.csv_name);
    return cli_plot_finish(&p, "fit");
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "fit", "--track continuous|discrete|FILE.csv [options]",
    "Fits H(s) = B(s)/A(s) (monic A, the paper's eq. 3 form) to the exact receptance of the\n"
    "continuous or discrete track, or to a measured receptance (CSV f_Hz,re_m_N,im_m_N),\n"
    "at --points log-spaced frequencies (measured: its own points) in --fmin..--fmax, with\n"
    "relative-error weights 1/|h|^2. Methods: invfreqs (Levy, Sanathanan-Koerner, damped\n"
    "Gauss-Newton, pole reflection; the paper's) or vf (relaxed vector fitting). An unstable\n"
    "or ill-conditioned result is an error. --save writes the model as JSON, usable as\n"
    "--track FILE.json by every simulating command.",
    "  wrsim fit --track continuous --num 3 --den 4 --json\n"
    "  wrsim fit --track discrete --method vf --den 16 --num 15 --save discrete16.json"};

int cli_fit(int argc, char **argv)
{
    cli_track_opts t;
    cli_track_defaults(&t);
    const char *track = "continuous", *method = NULL, *save = NULL, *plot = NULL;
    int num = INT_MIN, den = INT_MIN, json = 0; /* INT_MIN: not given */
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"track", OPT_STRING, Q_NUMBER, &track, "MODEL", "continuous (default), discrete or FILE.csv", NULL});
    cli_opt_add(&s, (cli_opt){"method", OPT_STRING, Q_NUMBER, &method, "invfreqs|vf", "fitting method (default invfreqs; vf for discrete)", NULL});
    cli_opt_add(&s, (cli_opt){"num", OPT_INT, Q_NUMBER, &num, "M", "numerator order m (default n - 1)", NULL});
    cli_opt_add(&s, (cli_opt){"den", OPT_INT, Q_NUMBER, &den, "N", "denominator order n (default 4; discrete 16)", NULL});
    cli_opt_add(&s, (cli_opt){"fmin", OPT_DOUBLE, Q_FREQ, &t.fit_fmin_Hz, "HZ", "lowest fitted frequency (default 50 Hz)", NULL});
    cli_opt_add(&s, (cli_opt){"fmax", OPT_DOUBLE, Q_FREQ, &t.fit_fmax_Hz, "HZ", "highest fitted frequency (default 5000 Hz)", NULL});
    cli_opt_add(&s, (cli_opt){"points", OPT_INT, Q_NUMBER, &t.fit_points, "N", "log-spaced points (default 300)", NULL});
    cli_track_options(&t, &s, 0);
    cli_opt_add(&s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &json, NULL, "print the result as JSON", NULL});
    cli_opt_add(&s, (cli_opt){"save", OPT_STRING, Q_NUMBER, &save, "FILE.json", "save the fitted model", NULL});
    cli_plot_option(&s, &plot, "the exact and the fitted receptance, magnitude and phase, over the fitted band");
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (plot && (rc = cli_plot_check(plot, save, cmd.name))) return rc;
    if (den != INT_MIN && (den < 1 || den > WR_TF_MAX_ORDER)) {
        cli_error(cmd.name, "--den %d: the denominator order must be 1..%d", den, WR_TF_MAX_ORDER);
        return WR_EXIT_USAGE;
    }
    if (num != INT_MIN && num < 0) {
        cli_error(cmd.name, "--num %d: the numerator order must be >= 0", num);
        return WR_EXIT_USAGE;
    }
    t.fit_num = num == INT_MIN ? -1 : num;
    t.fit_den = den == INT_MIN ? -1 : den;
    /* build the model through the shared path: same sampling, same defaults as --track */
    cli_model m;
    cli_model_defaults(&m);
    m.track = track;
    m.tk = t;
    m.quiet = 1; /* the fit is reported below */
    if (!strcmp(track, "mdof")) {
        cli_error(cmd.name, "--track mdof is already rational: nothing to fit");
        return WR_EXIT_USAGE;
    }
    if (method && !strcmp(method, "vector")) method = "vf";
    if (method && strcmp(method, "vf") && strcmp(method, "invfreqs")) {
        cli_error(cmd.name, "--method %s: unknown (invfreqs or vf)", method);
        return WR_EXIT_USAGE;
    }
    if (method) m.tk.fit_method = !strcmp(method, "vf") ? WR_FIT_VECTOR : WR_FIT_INVFREQS;
    m.report_only = 1; /* the fit is what it reports, however good */
    if ((rc = cli_model_build(&m, cmd.name))) {
        cli_model_free(&m); /* a failed build may hold the state space */
        return rc;
    }
    const wr_fit_result *r = &m.fit;
    wr_error err = {0};
    int stable = wr_tf_check_stable(&r->tf, &err) == WR_OK;
    if (save && wr_fit_save_tf_json(save, &r->tf, &err)) {
        cli_error(cmd.name, "--save %s: %s", save, err.msg);
        cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    wr_tf t2;
    wr_tf_table2(&t2);
    if (json) {
        printf("{\n  ");
        cli_track_json(stdout, &m);
        printf(",\n  \"track\": ");
        cli_json_str(stdout, track);
        printf(",\n  \"n\": %d,\n  \"m\": %d,\n  \"a\": [", r->tf.n, r->tf.m);
        for (int i = 0; i < r->tf.n; i++) printf("%s%.10g", i ? ", " : "", r->tf.a[i]);
        printf("],\n  \"b\": [");
        for (int i = 0; i <= r->tf.m; i++) printf("%s%.10g", i ? ", " : "", r->tf.b[i]);
        printf("],\n  \"poles\": [");
        for (int i = 0; i < r->n_poles; i++)
            printf("%s[%.10g, %.10g]", i ? ", " : "", creal(r->poles[i]), cimag(r->poles[i]));
        printf("],\n  \"stable\": %s,\n  \"rms_error_dB\": %.6g,\n  \"max_error_dB\": %.6g,\n"
               "  \"rms_error_deg\": %.6g,\n  \"max_error_deg\": %.6g,\n  \"max_error_at_Hz\": %.6g,\n"
               "  \"bands\": [",
               stable ? "true" : "false", r->rms_dB, r->max_dB, r->rms_deg, r->max_deg, r->f_max_dB_Hz);
        int first = 1;
        for (int i = 0; i < r->n_bands; i++) {
            const wr_fit_band_error *b = &r->bands[i];
            if (!b->npts) continue;
            printf("%s\n    {\"f_Hz\": %g, \"points\": %d, \"rms_dB\": %.4g, \"max_dB\": %.4g, "
                   "\"rms_deg\": %.4g, \"max_deg\": %.4g}",
                   first ? "" : ",", b->band.nominal_Hz, b->npts, b->rms_dB, b->max_dB, b->rms_deg, b->max_deg);
            first = 0;
        }
        printf("\n  ]\n}\n");
    } else {
        printf("fit of the %s track, m = %d, n = %d, %g-%g Hz: rms %.3f dB / %.2f deg, max %.3f dB "
               "(at %.0f Hz) / %.2f deg, %s\n",
               track, r->tf.m, r->tf.n, t.fit_fmin_Hz, t.fit_fmax_Hz, r->rms_dB, r->rms_deg,
               r->max_dB, r->f_max_dB_Hz, r->max_deg, stable ? "stable" : "UNSTABLE");
        int cmp = r->tf.n == 4 && r->tf.m == 3;
        printf("  %-4s %14s%s\n", "", "wrsim", cmp ? "     TM 852 Table 2   ratio" : "");
        for (int i = 0; i < r->tf.n; i++) {
            printf("  a%-3d %14.4g", i + 1, r->tf.a[i]);
            if (cmp) printf("   %14.4g   %5.3f", t2.a[i], r->tf.a[i] / t2.a[i]);
            printf("\n");
        }
        for (int i = 0; i <= r->tf.m; i++) {
            printf("  b%-3d %14.4g", i + 1, r->tf.b[i]);
            if (cmp) printf("   %14.4g   %5.3f", t2.b[i], r->tf.b[i] / t2.b[i]);
            printf("\n");
        }
        for (int i = 0; i < r->n_poles; i++)
            if (cimag(r->poles[i]) >= 0) {
                double fn, zeta;
                wr_pole_mode(r->poles[i], &fn, &zeta);
                printf("  pole %+.6g %+.6gi rad/s (%.1f Hz, zeta %.3f)\n", creal(r->poles[i]),
                       cimag(r->poles[i]), fn, zeta);
            }
    }
    rc = plot ? plot_fit(plot, &m, track, t.fit_fmin_Hz, t.fit_fmax_Hz) : WR_EXIT_OK;
    cli_model_free(&m);
    return rc;
}
