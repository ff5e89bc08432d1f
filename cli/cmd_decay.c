/* wrsim decay: the track decay rate per 1/3-octave band (issue 22 section 1, wrsim/decay.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

const char cli_decay_summary[] = "track decay rate per 1/3-octave band: wave and summation (dB/m)";

/* --plot: both rates (log frequency, dB/m), the data the table's. */
static int plot_decay(const char *path, const char *track, const wr_decay_table *t,
                      const char *cmd)
{
    const int n = t->n;
    const double *wave = t->wave_dB_m, *sum = t->sum_dB_m;
    cli_plot p;
    char title[160];
    snprintf(title, sizeof title, "track decay rate, %s track", track);
    if (cli_plot_open(&p, path, 800, 500, title, cmd)) return WR_EXIT_FAIL;
    fprintf(p.csv.fp, "f_Hz,decay_wave_dB_m,decay_sum_dB_m\n");
    for (int i = 0; i < n; i++) {
        fprintf(p.csv.fp, "%g,", t->f_Hz[i]);
        if (isfinite(wave[i])) fprintf(p.csv.fp, "%.6g", wave[i]);
        fprintf(p.csv.fp, ",%.6g\n", sum[i]);
    }
    fprintf(p.script,
            "set datafile separator ','\nset datafile missing ''\n"
            "set logscale xy\nset xrange [40:6300]\nset xlabel '1/3-octave band centre (Hz)'\n"
            "set ylabel 'decay rate (dB/m)'\nset key top right\n"
            "plot '%s' using 'f_Hz':'decay_sum_dB_m' with linespoints lt 1 pt 7 "
            "title 'summation over the transfer receptances (EN 15461 formula)'%s",
            p.csv_name, isfinite(wave[0]) ? ", \\\n" : "\n");
    if (isfinite(wave[0]))
        fprintf(p.script, "     '%s' using 'f_Hz':'decay_wave_dB_m' with lines lt 2 dt 2 "
                "title 'rail wave, 8.686 |Im k|'\n", p.csv_name);
    return cli_plot_finish(&p, cmd);
}

int cli_decay(int argc, char **argv)
{
    const cli_cmd cmd = {
        "decay", "[track options]",
        "The decay rate of the rail's vertical vibration along the track (dB/m) per\n"
        "1/3-octave band, for a unit force on the rail at --position (wrsim/decay.h):\n"
        "  decay_wave_dB_m: 8.686 |Im k| of the least attenuated rail wave (continuous track);\n"
        "  decay_sum_dB_m:  4.343 / sum_n |alpha(x_n)|^2/|alpha(x_0)|^2 dx_n over the transfer\n"
        "                   receptances along the rail (any exact track), the summation formula of\n"
        "                   EN 15461 on a uniform grid (--step), band-averaged (--points-per-band),\n"
        "                   until the response is 40 dB down (at most --max-distance).\n"
        "CSV columns f_Hz,decay_wave_dB_m,decay_sum_dB_m (the wave empty off the continuous\n"
        "track); --json: {track, force_position_m, points_per_band, bands: [{f_Hz,\n"
        "decay_wave_dB_m, decay_sum_dB_m, reach_m}]}. The discrete track takes about half a\n"
        "minute (method B at every position).",
        "  wrsim decay --track continuous\n"
        "  wrsim decay --track discrete --pad-stiffness-per-support 150MN/m --json\n"
        "  wrsim decay --track discrete --fmin 500 --fmax 2000 --out tdr.csv"};
    cli_track_opts t;
    cli_track_defaults(&t);
    const char *track = "continuous", *out = NULL, *plot = NULL;
    double fmin = 50.0, fmax = 5000.0;
    int json = 0;
    wr_decay_params dp;
    wr_decay_params_default(&dp);
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"track", OPT_STRING, Q_NUMBER, &track, "MODEL",
                              "continuous (default), discrete or finite: an exact track", NULL});
    cli_opt_add(&s, (cli_opt){"fmin", OPT_DOUBLE, Q_FREQ, &fmin, "HZ",
                              "lowest nominal band centre (default 50 Hz)", NULL});
    cli_opt_add(&s, (cli_opt){"fmax", OPT_DOUBLE, Q_FREQ, &fmax, "HZ",
                              "highest nominal band centre (default 5000 Hz)", NULL});
    cli_opt_add(&s, (cli_opt){"step", OPT_DOUBLE, Q_LENGTH, &dp.step_m, "M",
                              "grid step of the response positions (default d/8 with sleepers, "
                              "0.05 m continuous)", NULL});
    cli_opt_add(&s, (cli_opt){"max-distance", OPT_DOUBLE, Q_LENGTH, &dp.max_m, "M",
                              "the farthest response position from the force (default 200 m)",
                              NULL});
    cli_opt_add(&s, (cli_opt){"points-per-band", OPT_INT, Q_NUMBER, &dp.points_per_band, "N",
                              "frequencies averaged per band, log-spaced over its edges "
                              "(default 5; 1: the centre)", NULL});
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv",
                              "write the table here (default stdout)", NULL});
    cli_opt_add(&s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &json, NULL,
                              "print a JSON summary on stdout", NULL});
    cli_plot_option(&s, &plot, "the decay rates against frequency");
    cli_track_options(&t, &s, 0);
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (plot && (rc = cli_plot_check(plot, out, cmd.name))) return rc;
    if (strcmp(track, "continuous") && strcmp(track, "discrete") && strcmp(track, "finite")) {
        cli_error(cmd.name, "--track %s: the decay rate needs an exact track with transfer "
                  "receptances (continuous, discrete or finite)", track);
        return WR_EXIT_USAGE;
    }
    if ((rc = cli_track_refuse_unused(&t, track, cmd.name))) return rc;
    if (!(fmin > 0) || !(fmax >= fmin) || !isfinite(fmax)) {
        cli_error(cmd.name, "--fmin %g Hz, --fmax %g Hz: need 0 < fmin <= fmax", fmin, fmax);
        return WR_EXIT_USAGE;
    }
    if (out && json) {
        cli_error(cmd.name, "give --out FILE.csv or --json, not both");
        return WR_EXIT_USAGE;
    }
    wr_band bands[WR_MAX_BANDS]; /* the range checked before the track is made */
    int nb = 0;
    wr_error err = {0};
    if ((rc = wr_bands_range(fmin, fmax, 3, bands, WR_MAX_BANDS, &nb, &err)) || nb < 1) {
        cli_error(cmd.name, "--fmin %g Hz .. --fmax %g Hz: %s", fmin, fmax,
                  rc ? err.msg : "no 1/3-octave band");
        return WR_EXIT_USAGE;
    }
    wr_track_spec ts = t;
    ts.model = track;
    wr_track_model tm;
    tm.finite = NULL;
    if ((rc = wr_track_spec_exact(&ts, &tm, &err))) {
        cli_error(cmd.name, "%s", err.msg);
        return cli_exit_code(rc);
    }
    wr_decay_table dt;
    rc = wr_track_decay_table(&tm, fmin, fmax, &dp, &dt, &err);
    wr_finite_track_destroy(tm.finite);
    if (rc) {
        cli_error(cmd.name, "%s", err.msg);
        return cli_exit_code(rc);
    }
    if (plot && (rc = plot_decay(plot, track, &dt, cmd.name))) return rc;
    if (json) {
        printf("{\n  \"track\": ");
        cli_json_str(stdout, track);
        printf(",\n  \"force_position_m\": ");
        cli_json_num(stdout, dt.force_position_m);
        printf(",\n  \"points_per_band\": %d,\n  \"bands\": [", dp.points_per_band);
        for (int i = 0; i < dt.n; i++) {
            printf("%s\n    {\"f_Hz\": ", i ? "," : "");
            cli_json_num(stdout, dt.f_Hz[i]);
            printf(", \"decay_wave_dB_m\": ");
            cli_json_num(stdout, dt.wave_dB_m[i]);
            printf(", \"decay_sum_dB_m\": ");
            cli_json_num(stdout, dt.sum_dB_m[i]);
            printf(", \"reach_m\": ");
            cli_json_num(stdout, dt.reach_m[i]);
            printf("}");
        }
        printf("\n  ]\n}\n");
        return fflush(stdout) || ferror(stdout) ? cli_stdout_failed(cmd.name) : WR_EXIT_OK;
    }
    wr_out o;
    if (cli_out_open(&o, out, cmd.name)) return WR_EXIT_FAIL;
    fprintf(o.fp, "f_Hz,decay_wave_dB_m,decay_sum_dB_m\n");
    for (int i = 0; i < dt.n; i++) {
        fprintf(o.fp, "%g,", dt.f_Hz[i]);
        if (isfinite(dt.wave_dB_m[i])) fprintf(o.fp, "%.6g", dt.wave_dB_m[i]);
        fprintf(o.fp, ",%.6g\n", dt.sum_dB_m[i]);
    }
    return cli_out_commit(&o, cmd.name);
}
