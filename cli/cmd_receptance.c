/* wrsim receptance: point receptance of a track model (TM 852 Figs 2, 3). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

const char wr_cli_receptance_summary[] = "track point receptance: continuous, discrete, MDOF (Figs 2-3)";

/* Local extrema of |alpha| on the sampled grid, refined by a parabola in (log f, dB). */
static void print_extrema(const double *f, const double complex *a, int n, FILE *out)
{
    for (int i = 1; i + 1 < n; i++) {
        double y0 = 20 * log10(cabs(a[i - 1])), y1 = 20 * log10(cabs(a[i])),
               y2 = 20 * log10(cabs(a[i + 1]));
        int peak = y1 > y0 && y1 >= y2, dip = y1 < y0 && y1 <= y2;
        if (!peak && !dip) continue;
        double x0 = log(f[i - 1]), x1 = log(f[i]), x2 = log(f[i + 1]);
        double den = (x0 - x1) * (x0 - x2) * (x1 - x2);
        double A = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den;
        double B = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den;
        double xv = A != 0 ? -B / (2 * A) : x1;
        if (xv < x0 || xv > x2) xv = x1;
        double C = y1 - A * x1 * x1 - B * x1;
        double yv = A * xv * xv + B * xv + C;
        fprintf(out, "%s at %.1f Hz: |alpha| = %.4g m/N\n", peak ? "peak   " : "minimum", exp(xv),
                pow(10, yv / 20));
    }
}

int wr_cli_receptance(int argc, char **argv)
{
    static const wr_cmd cmd = {
        "receptance", "[--track continuous|discrete|mdof|FILE.json] [options]",
        "Point receptance alpha = w/F (m/N, e^{+i omega t}, downward positive) of an infinite\n"
        "track: continuous support (exact Timoshenko or Euler-Bernoulli rail on a one- or\n"
        "two-layer foundation), discrete supports (exact periodic model, force at --position),\n"
        "or the rational MDOF model H(i omega) (Table 2 unless --track-a/-b, or a saved fit).\n"
        "CSV columns f_Hz,re_m_N,im_m_N,mag_m_N,phase_deg. --peaks lists the resonances and\n"
        "anti-resonances of |alpha| on stderr.",
        "  wrsim receptance --track discrete --position midspan --peaks --out fig2_discrete.csv\n"
        "  wrsim receptance --track continuous --thirds"};
    wr_cli_track_opts t;
    wr_cli_track_defaults(&t);
    const char *track = "continuous", *out = NULL;
    double fmin = 10, fmax = 10000;
    int points = 400, thirds = 0, peaks = 0;
    wr_dlist ta = {0}, tb = {0};
    wr_optset s = {0};
    wr_opt_add(&s, (wr_opt){"track", OPT_STRING, Q_NUMBER, &track, "MODEL", "continuous (default), discrete, mdof, or FILE.json (saved fit)", NULL});
    wr_cli_track_options(&t, &s, 0);
    wr_opt_add(&s, (wr_opt){"track-a", OPT_DLIST, Q_NUMBER, &ta, "a1,..,an", "mdof: denominator coefficients (default Table 2)", NULL});
    wr_opt_add(&s, (wr_opt){"track-b", OPT_DLIST, Q_NUMBER, &tb, "b1,..,bm+1", "mdof: numerator coefficients (default Table 2)", NULL});
    wr_opt_add(&s, (wr_opt){"fmin", OPT_DOUBLE, Q_FREQ, &fmin, "HZ", "lowest frequency (default 10 Hz)", NULL});
    wr_opt_add(&s, (wr_opt){"fmax", OPT_DOUBLE, Q_FREQ, &fmax, "HZ", "highest frequency (default 10000 Hz)", NULL});
    wr_opt_add(&s, (wr_opt){"points", OPT_INT, Q_NUMBER, &points, "N", "log-spaced points (default 400)", NULL});
    wr_opt_add(&s, (wr_opt){"thirds", OPT_FLAG, Q_NUMBER, &thirds, NULL, "exact 1/3-octave centres instead of log-spaced points", NULL});
    wr_opt_add(&s, (wr_opt){"peaks", OPT_FLAG, Q_NUMBER, &peaks, NULL, "list the peaks and minima of |alpha| on stderr", NULL});
    wr_opt_add(&s, (wr_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv", "write here (default stdout)", NULL});
    int ex, rc = wr_cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    wr_tf tf;
    wr_tf_table2(&tf);
    wr_error err = {0};
    const char *kind = track;
    size_t len = strlen(track);
    if (len > 5 && !strcmp(track + len - 5, ".json")) {
        if (wr_fit_load_tf_json(track, &tf, &err)) {
            wr_cli_error(cmd.name, "--track %s: %s", track, err.msg);
            return WR_EXIT_USAGE;
        }
        kind = "mdof";
    } else if (ta.n || tb.n) {
        if (!ta.n || !tb.n) {
            wr_cli_error(cmd.name, "--track-a and --track-b go together");
            return WR_EXIT_USAGE;
        }
        memset(&tf, 0, sizeof tf);
        tf.n = ta.n < WR_TF_MAX_ORDER ? ta.n : WR_TF_MAX_ORDER;
        tf.m = tb.n - 1;
        memcpy(tf.a, ta.v, sizeof(double) * (size_t)tf.n);
        memcpy(tf.b, tb.v, sizeof(double) * (size_t)(tb.n < WR_TF_MAX_ORDER ? tb.n : WR_TF_MAX_ORDER));
    }
    if (strcmp(kind, "discrete") != 0 && strcmp(t.position, "midspan") != 0) {
        wr_cli_error(cmd.name, "--position %s applies to the discrete track only", t.position);
        return WR_EXIT_USAGE;
    }
    if (thirds && wr_opt_given(&s, "points")) { /* even --points 400, the default */
        wr_cli_error(cmd.name, "give --points N or --thirds, not both");
        return WR_EXIT_USAGE;
    }
    wr_track_model tm;
    if ((rc = wr_cli_track_exact(&t, kind, &tf, &tm, cmd.name))) return rc;
    if (!(fmin > 0 && fmax > fmin && isfinite(fmax))) {
        wr_cli_error(cmd.name, "--fmin %g Hz, --fmax %g Hz: need 0 < fmin < fmax", fmin, fmax);
        return WR_EXIT_USAGE;
    }
    if (!thirds && (points < 2 || points > 1000000)) {
        wr_cli_error(cmd.name, "--points %d: must be 2..1000000", points);
        return WR_EXIT_USAGE;
    }
    int n = thirds ? 200 : points;
    double *f = malloc(sizeof(double) * (size_t)n);
    double complex *a = malloc(sizeof(double complex) * (size_t)n);
    if (!f || !a) {
        free(f);
        free(a);
        wr_cli_error(cmd.name, "out of memory");
        return WR_EXIT_FAIL;
    }
    rc = thirds ? wr_track_sample_bands(&tm, fmin, fmax, n, f, a, &n, &err)
                : wr_track_sample_log(&tm, fmin, fmax, n, f, a, &err);
    if (rc) {
        wr_cli_error(cmd.name, "%s", err.msg);
        free(f);
        free(a);
        return rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
    }
    wr_out o;
    if (wr_out_open(&o, out, cmd.name)) {
        free(f);
        free(a);
        return WR_EXIT_FAIL;
    }
    fprintf(o.fp, "f_Hz,re_m_N,im_m_N,mag_m_N,phase_deg\n");
    for (int i = 0; i < n; i++)
        fprintf(o.fp, "%.6f,%.8e,%.8e,%.8e,%.4f\n", f[i], creal(a[i]), cimag(a[i]), cabs(a[i]),
                carg(a[i]) * 180 / M_PI);
    if (peaks) print_extrema(f, a, n, stderr);
    free(f);
    free(a);
    return wr_out_commit(&o, cmd.name) ? WR_EXIT_FAIL : WR_EXIT_OK;
}
