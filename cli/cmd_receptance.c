/* wrsim receptance: point receptance of a track model (TM 852 Figs 2, 3). */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include "plot.h"
#include "progress.h"

const char cli_receptance_summary[] = "track point receptance: continuous, discrete, MDOF (Figs 2-3)";

/* wr_receptance_extrema of the sampled grid, printed in m/N. */
static void print_extrema(const double *f, const double complex *a, int n, FILE *out)
{
    int m = n > 2 ? n - 2 : 0, k = 0;
    wr_extremum *x = malloc(sizeof *x * (size_t)(m > 0 ? m : 1));
    wr_error err = {0};
    if (!x || wr_receptance_extrema(f, a, n, x, m, &k, &err)) {
        free(x);
        return;
    }
    for (int i = 0; i < k && i < m; i++)
        fprintf(out, "%s at %.1f Hz: |alpha| = %.4g m/N\n", x[i].is_peak ? "peak   " : "minimum",
                x[i].x_fit, pow(10, x[i].y_fit / 20));
    free(x);
}

/* --freqs: a list F1,F2,... (unit suffixes allowed) or a CSV file with a column f_Hz (a value
 * ending in .csv or containing '/'). Strictly increasing, finite, > 0. *f is allocated. */
static int parse_freqs(const char *text, double **f, int *n, const char *cmd)
{
    *f = NULL;
    *n = 0;
    size_t len = strlen(text);
    if ((len > 4 && !strcasecmp(text + len - 4, ".csv")) || strchr(text, '/')) {
        wr_error err = {0};
        if (wr_freq_list_load_csv(text, f, n, &err)) {
            cli_error(cmd, "--freqs %s: %s", text, err.msg);
            return err.status == WR_EIO ? WR_EXIT_FAIL : WR_EXIT_USAGE;
        }
        return WR_EXIT_OK;
    }
    int cap = 1;
    for (const char *c = text; *c; c++) cap += *c == ',';
    char *buf = strdup(text);
    double *v = malloc(sizeof(double) * (size_t)cap);
    int rc = WR_EXIT_OK, k = 0;
    if (!buf || !v) {
        cli_error(cmd, "out of memory");
        rc = WR_EXIT_FAIL;
        goto done;
    }
    char *p = buf;
    for (int i = 0; i < cap; i++) {
        char *comma = strchr(p, ',');
        if (comma) *comma = '\0';
        char msg[512];
        if (cli_quantity(p, Q_FREQ, &v[k], msg, sizeof msg)) {
            cli_error(cmd, "--freqs: item %d: %s", i + 1, msg);
            rc = WR_EXIT_USAGE;
            goto done;
        }
        if (!(v[k] > 0) || !isfinite(v[k]) || (k > 0 && !(v[k] > v[k - 1]))) {
            cli_error(cmd, "--freqs: item %d = %g Hz: frequencies must be finite, > 0 and "
                         "strictly increasing", i + 1, v[k]);
            rc = WR_EXIT_USAGE;
            goto done;
        }
        k++;
        p = comma ? comma + 1 : p + strlen(p);
    }
    *f = v;
    *n = k;
    v = NULL;
done:
    free(buf);
    free(v);
    return rc;
}

/* The grid of the transfer, wheel and effective receptances: f given (--freqs), else the
 * library's (--thirds: at most *n bands; --grid lin or log: *n points). */
static int make_grid(int thirds, int given, int lin, double fmin, double fmax, double *f, int *n,
                     wr_error *err)
{
    if (given) return WR_OK;
    return wr_freq_grid(thirds ? WR_FREQ_THIRDS : lin ? WR_FREQ_LIN : WR_FREQ_LOG, fmin, fmax, *n,
                        f, n, err);
}

/* wr_track_effective_receptance over f[0..n-1] in about 20 chunks, reporting the frequencies
 * done (cli/progress.h; 16 wheels take minutes). Each frequency is computed on its own, so the
 * result is the one call's bit for bit. */
static int effective_progress(const wr_track_model *tm, const cli_mb *mb,
                              const wr_wheel_params *wp, const wr_contact *hz, int n,
                              const double *f, double complex *a, wr_error *err)
{
    cli_progress prog;
    cli_progress_start(&prog, "receptance", "frequencies");
    const int chunk = n / 20 > 1 ? n / 20 : 1;
    int rc = WR_OK;
    for (int i = 0; i < n && !rc; i += chunk) {
        cli_progress_update(&prog, i, n, NULL);
        rc = wr_track_effective_receptance(tm, mb->wheels, mb->pos, wp,
                                           mb->loads.n ? mb->loads.v : NULL, hz,
                                           i + chunk < n ? chunk : n - i, f + i, a + i, err);
    }
    if (!rc) cli_progress_end(&prog, n, n, NULL);
    return rc;
}

/* --plot: |alpha| (log-log) over its phase, the data the table's. */
static int plot_receptance(const char *path, const double *f, const double complex *a, int n,
                           const char *what, const char *cmd)
{
    cli_plot p;
    char title[128];
    snprintf(title, sizeof title, "%s receptance", what);
    if (cli_plot_open(&p, path, 800, 700, title, cmd)) return WR_EXIT_FAIL;
    fprintf(p.csv.fp, "f_Hz,re_m_N,im_m_N,mag_m_N,phase_deg\n");
    for (int i = 0; i < n; i++)
        fprintf(p.csv.fp, "%.6f,%.8e,%.8e,%.8e,%.4f\n", f[i], creal(a[i]), cimag(a[i]),
                cabs(a[i]), carg(a[i]) * 180 / M_PI);
    fprintf(p.script,
            "set multiplot layout 2,1\n"
            "set logscale xy\nset format y '10^{%%L}'\nset ylabel '|{/Symbol a}| (m/N)'\n"
            "unset xlabel\nset key top right\n"
            "plot '%s' using 'f_Hz':'mag_m_N' with lines lt 1 title '|{/Symbol a}|'\n"
            "unset logscale y\nset format y '%%g'\nunset title\n"
            "set xlabel 'frequency (Hz)'\nset ylabel 'phase (degrees)'\nset yrange [-180:180]\n"
            "set ytics 45\n"
            "plot '%s' using 'f_Hz':'phase_deg' with lines lt 1 title 'phase'\n"
            "unset multiplot\n", p.csv_name, p.csv_name);
    return cli_plot_finish(&p, cmd);
}

/* The options of cli_mb_options that place the wheels: only with --effective. */
static const char *const mb_vehicle[] = {"wheels", "axle-spacing", "wheel-positions", "loads"};

/* --wheel: no track option may be given (options tk0..tk1-1 of s, --transfer), the wheel
 * options only with --wheel; the wheel described (mass wp->mass_kg, modes, suspension and
 * bogie from mb) is checked and completed in wp. */
static int check_wheel(const cli_optset *s, int wheel, int effective, int tk0, int tk1,
                       cli_mb *mb, wr_wheel_params *wp, const char *cmd)
{
    static const char *const wheel_opts[] = {"wheel-mass", "wheel-modes", "suspension-stiffness",
                                             "suspension-damping", "bogie-mass"};
    static const char *const contact_opts[] = {"load", "hertz-constant"};
    for (size_t i = 0; !effective && i < sizeof mb_vehicle / sizeof *mb_vehicle; i++)
        if (cli_opt_given(s, mb_vehicle[i])) {
            cli_error(cmd, "--%s places the wheels of --effective; give --effective to print "
                         "the receptance at wheel 1 with the others present", mb_vehicle[i]);
            return WR_EXIT_USAGE;
        }
    for (size_t i = 0; !effective && i < sizeof contact_opts / sizeof *contact_opts; i++)
        if (cli_opt_given(s, contact_opts[i])) {
            cli_error(cmd, "--%s sets the contact stiffness of the wheels of --effective; "
                         "give --effective", contact_opts[i]);
            return WR_EXIT_USAGE;
        }
    if (effective && wheel) {
        cli_error(cmd, "give --wheel (the wheel's receptance) or --effective (the rail's at "
                     "wheel 1 with the other wheels present), not both");
        return WR_EXIT_USAGE;
    }
    if (effective && cli_opt_given(s, "transfer")) {
        cli_error(cmd, "give --transfer X or --effective, not both (--effective: the point "
                     "receptance at wheel 1 with the other wheels present)");
        return WR_EXIT_USAGE;
    }
    if (!wheel && !effective) {
        for (size_t i = 0; i < sizeof wheel_opts / sizeof *wheel_opts; i++)
            if (cli_opt_given(s, wheel_opts[i])) {
                cli_error(cmd, "--%s describes the wheel of --wheel or --effective: give --wheel "
                             "to print its receptance", wheel_opts[i]);
                return WR_EXIT_USAGE;
            }
        return WR_EXIT_OK;
    }
    for (int i = tk0; !effective && i < tk1; i++)
        if (s->given[i]) {
            cli_error(cmd, "--wheel prints the wheel's receptance alone: --%s (a track "
                         "option) is not used", s->o[i].name);
            return WR_EXIT_USAGE;
        }
    if (cli_opt_given(s, "transfer")) {
        cli_error(cmd, "--wheel prints the wheel's receptance: --transfer (a track transfer "
                     "receptance) is not used");
        return WR_EXIT_USAGE;
    }
    int rc = cli_mb_check(mb, s, NAN, cmd);
    if (rc) return rc;
    if (effective && !(wp->load_N > 0 && isfinite(wp->load_N))) {
        cli_error(cmd, "--load %g N: must be positive", wp->load_N);
        return WR_EXIT_USAGE;
    }
    wr_error err = {0};
    wp->k_susp_N_m = mb->k_s;
    wp->c_susp_N_s_m = mb->c_s;
    wp->bogie_mass_kg = mb->M_b;
    if (mb->wheel_modes && (rc = wr_wheel_modes_load_csv(mb->wheel_modes, wp, &err))) {
        cli_error(cmd, "--wheel-modes %s: %s", mb->wheel_modes, err.msg);
        return cli_exit_code(rc);
    }
    if (wr_wheel_params_check(wp, &err)) {
        cli_error(cmd, "wheel: %s", err.msg);
        return WR_EXIT_USAGE;
    }
    return WR_EXIT_OK;
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "receptance", "[--track continuous|discrete|finite|mdof|FILE.json] [options]",
    "Point receptance alpha = w/F (m/N, e^{+i omega t}, downward positive) of an infinite\n"
    "track: continuous support (exact Timoshenko or Euler-Bernoulli rail on a one- or\n"
    "two-layer foundation), discrete supports (exact periodic model, method B, force at\n"
    "--position), a finite set of --n-supports supports on an infinite rail (method A), or\n"
    "the rational MDOF model H(i omega) (Table 2 unless --track-a/-b, or a saved fit).\n"
    "Frequencies: --points on a log (default) or --grid lin grid over --fmin..--fmax,\n"
    "--thirds (exact 1/3-octave centres), or --freqs (a list, or a CSV with a column f_Hz).\n"
    "CSV columns f_Hz,re_m_N,im_m_N,mag_m_N,phase_deg. --peaks lists the resonances and\n"
    "anti-resonances of |alpha| on stderr. A track option the model does not use is an error.\n"
    "--transfer X: the transfer receptance alpha(x0 + X <- x0) = w(x0 + X)/F instead, the\n"
    "response X m from the force (same columns; continuous: closed form; discrete:\n"
    "method B across bays, force at --position; finite: method A). Reciprocal:\n"
    "alpha(x0 + X <- x0) = alpha(x0 <- x0 + X). The mdof and fitted (FILE.json) tracks are\n"
    "point models and refuse it.\n"
    "--wheel: the wheel receptance alpha_W(omega) = x_W/F (m/N) at the contact instead, of\n"
    "the wheel described by --wheel-mass, --wheel-modes, --suspension-stiffness,\n"
    "--suspension-damping and --bogie-mass (the wheel of harmonic, sweep, random, ...):\n"
    "alpha_W = 1/D + sum_n 1/(m_n (w_n^2 - w^2 + 2 i zeta_n w_n w)), D = -M_w w^2 (rigid)\n"
    "or -M_w w^2 + Z_s (-M_b w^2)/(Z_s - M_b w^2), Z_s = k_s + i w c_s (docs/multibody.md).\n"
    "No track option is used with it.\n"
    "--effective: the rail receptance X_r,1/F_1 at wheel 1 with the other wheels of\n"
    "--wheels N (--axle-spacing L or --wheel-positions, wheel 1 at --position) standing on\n"
    "the rail, unexcited: alpha_11 - a_1^T (A_W + A_C + A_R)_rest^-1 a_1 of eq. (1) for N\n"
    "contacts, exact transfer receptances (continuous, discrete, finite), the wheels of\n"
    "--wheel-mass/--wheel-modes/--suspension-*/--bogie-mass, Hertz contacts (--hertz-constant)\n"
    "at --load (or --loads). The neighbouring wheels lower the pinned-pinned peak (Wu &\n"
    "Thompson, JSV 239 (2001)). --wheels 1 gives the point receptance.",
    "  wrsim receptance --track discrete --position midspan --peaks --out fig2_discrete.csv\n"
    "  wrsim receptance --track continuous --thirds\n"
    "  wrsim receptance --track discrete --rail UIC60 --pad-stiffness-per-support 1e8 --freqs 100,500,1kHz\n"
    "  wrsim receptance --track finite --n-supports 101 --grid lin --fmin 100 --fmax 2000 --points 20\n"
    "  wrsim receptance --track discrete --position sleeper --transfer 2.5 --thirds\n"
    "  wrsim receptance --wheel --wheel-modes modes.csv --suspension-stiffness 1.2MN/m --bogie-mass 1200 --thirds\n"
    "  wrsim receptance --track discrete --wheels 2 --axle-spacing 2.5 --effective --peaks"};

/* H(s) of the track options: Table 2, a saved fit FILE.json, or --track-a/-b (*kind: mdof
 * for a rational model, else the track's name). */
static int track_tf(const char *track, const cli_dlist *ta, const cli_dlist *tb, wr_tf *tf,
                    const char **kind)
{
    wr_error err = {0};
    const size_t len = strlen(track);
    wr_tf_table2(tf);
    if ((ta->n || tb->n) && strcmp(track, "mdof") != 0) {
        cli_error(cmd.name, "--%s is a parameter of --track mdof; --track %s does not use it",
                     ta->n ? "track-a" : "track-b", track);
        return WR_EXIT_USAGE;
    }
    if (len > 5 && !strcmp(track + len - 5, ".json")) {
        if (wr_fit_load_tf_json(track, tf, &err)) {
            cli_error(cmd.name, "--track %s: %s", track, err.msg);
            return WR_EXIT_USAGE;
        }
        *kind = "mdof";
    } else if (ta->n || tb->n) {
        if (!ta->n || !tb->n) {
            cli_error(cmd.name, "--track-a and --track-b go together");
            return WR_EXIT_USAGE;
        }
        if (ta->n > WR_TF_MAX_ORDER || tb->n > WR_TF_MAX_ORDER) {
            cli_error(cmd.name, "--track-a/-b: %d and %d coefficients, at most %d each",
                         ta->n, tb->n, WR_TF_MAX_ORDER);
            return WR_EXIT_USAGE;
        }
        memset(tf, 0, sizeof *tf);
        tf->n = ta->n;
        tf->m = tb->n - 1;
        memcpy(tf->a, ta->v, sizeof(double) * (size_t)tf->n);
        memcpy(tf->b, tb->v, sizeof(double) * (size_t)tb->n);
    }
    return WR_EXIT_OK;
}

/* --effective and --transfer need the exact track, not a point model. */
static int point_model_refusals(const char *track, const char *kind, int effective,
                                double transfer)
{
    const size_t len = strlen(track);
    const int point = !strcmp(kind, "mdof") || (len > 4 && !strcasecmp(track + len - 4, ".csv"));
    if (!isnan(transfer) && !isfinite(transfer)) {
        cli_error(cmd.name, "--transfer %g m: must be finite", transfer);
        return WR_EXIT_USAGE;
    }
    if (effective && point) {
        cli_error(cmd.name, "--effective: --track %s is a point model; the wheels' transfer "
                     "receptances are defined for --track continuous, discrete and finite", track);
        return WR_EXIT_USAGE;
    }
    if (!isnan(transfer) && point) {
        cli_error(cmd.name, "--transfer %g m: --track %s is a point model (%s); the transfer "
                     "receptance is defined for --track continuous, discrete and finite",
                     transfer, track,
                     strcmp(kind, "mdof") ? "a measured point receptance"
                     : kind != track      ? "a fitted rational receptance"
                                          : "the rational MDOF receptance H(i omega)");
        return WR_EXIT_USAGE;
    }
    return WR_EXIT_OK;
}

/* The frequency options: --freqs, or a grid (--fmin, --fmax, --points, --grid) or --thirds;
 * the defaults 10 Hz .. 10 kHz, 400 points; *lin the linear grid. */
static int grid_check(const char *freqs, const char *grid, int thirds, double *fmin,
                      double *fmax, int *points, int *lin)
{
    const char *grid_opts[] = {!isnan(*fmin) ? "--fmin" : NULL, !isnan(*fmax) ? "--fmax" : NULL,
                               *points != INT_MIN ? "--points" : NULL,
                               grid ? "--grid" : NULL, thirds ? "--thirds" : NULL};
    for (int i = 0; freqs && i < 5; i++)
        if (grid_opts[i]) {
            cli_error(cmd.name, "--freqs gives the frequencies: %s would be ignored; give one "
                         "or the other", grid_opts[i]);
            return WR_EXIT_USAGE;
        }
    if (thirds && (*points != INT_MIN || grid)) {
        cli_error(cmd.name, "give --points N (or --grid) or --thirds, not both");
        return WR_EXIT_USAGE;
    }
    if (grid && !(*lin = !strcmp(grid, "lin")) && strcmp(grid, "log") != 0) {
        cli_error(cmd.name, "--grid %s: unknown (log or lin)", grid);
        return WR_EXIT_USAGE;
    }
    if (isnan(*fmin)) *fmin = 10;
    if (isnan(*fmax)) *fmax = 10000;
    if (*points == INT_MIN) *points = 400;
    if (!(*fmin > 0 && *fmax > *fmin && isfinite(*fmax))) {
        cli_error(cmd.name, "--fmin %g Hz, --fmax %g Hz: need 0 < fmin < fmax", *fmin, *fmax);
        return WR_EXIT_USAGE;
    }
    if (!thirds && !freqs && (*points < 2 || *points > 1000000)) {
        cli_error(cmd.name, "--points %d: must be 2..1000000", *points);
        return WR_EXIT_USAGE;
    }
    return WR_EXIT_OK;
}

int cli_receptance(int argc, char **argv)
{
    cli_track_opts t;
    cli_track_defaults(&t);
    const char *track = "continuous", *out = NULL, *grid = NULL, *freqs = NULL, *plot = NULL;
    double fmin = NAN, fmax = NAN, transfer = NAN; /* NAN, INT_MIN, NULL: not given */
    int points = INT_MIN, thirds = 0, peaks = 0, wheel = 0, effective = 0;
    double C_H = WR_TABLE1_C_H;
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    cli_dlist ta = {0}, tb = {0};
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"track", OPT_STRING, Q_NUMBER, &track, "MODEL", "continuous (default), discrete, finite, mdof, or FILE.json (saved fit). (The simulating commands default to mdof, the paper's Table 2 rational track)", NULL});
    int tk0 = s.n - 1; /* --track and the track options, through --track-b */
    cli_track_options(&t, &s, 0);
    cli_opt_add(&s, (cli_opt){"track-a", OPT_DLIST, Q_NUMBER, &ta, "a1,..,an", "mdof: denominator coefficients (default Table 2)", NULL});
    cli_opt_add(&s, (cli_opt){"track-b", OPT_DLIST, Q_NUMBER, &tb, "b1,..,bm+1", "mdof: numerator coefficients (default Table 2)", NULL});
    int tk1 = s.n;
    cli_opt_add(&s, (cli_opt){"fmin", OPT_DOUBLE, Q_FREQ, &fmin, "HZ", "lowest frequency (default 10 Hz)", NULL});
    cli_opt_add(&s, (cli_opt){"fmax", OPT_DOUBLE, Q_FREQ, &fmax, "HZ", "highest frequency (default 10000 Hz)", NULL});
    cli_opt_add(&s, (cli_opt){"points", OPT_INT, Q_NUMBER, &points, "N", "points of the grid, fmin and fmax included (default 400)", NULL});
    cli_opt_add(&s, (cli_opt){"grid", OPT_STRING, Q_NUMBER, &grid, "log|lin", "spacing of the --points grid: log (default) or lin", NULL});
    cli_opt_add(&s, (cli_opt){"thirds", OPT_FLAG, Q_NUMBER, &thirds, NULL, "exact 1/3-octave centres in fmin..fmax instead of a grid", NULL});
    cli_opt_add(&s, (cli_opt){"freqs", OPT_STRING, Q_NUMBER, &freqs, "F1,F2,..|FILE.csv", "these frequencies (increasing; a list with units, or a CSV, path ending .csv or containing '/', with a column f_Hz) instead of a grid", NULL});
    cli_opt_add(&s, (cli_opt){"transfer", OPT_DOUBLE, Q_LENGTH, &transfer, "X", "transfer receptance to a point X m from the force (continuous, discrete, finite)", NULL});
    cli_opt_add(&s, (cli_opt){"wheel", OPT_FLAG, Q_NUMBER, &wheel, NULL, "print the wheel receptance alpha_W instead (no track)", NULL});
    cli_opt_add(&s, (cli_opt){"effective", OPT_FLAG, Q_NUMBER, &effective, NULL, "the rail receptance at wheel 1 with the other --wheels present, unexcited (continuous, discrete, finite)", NULL});
    cli_opt_add(&s, (cli_opt){"wheel-mass", OPT_DOUBLE, Q_MASS, &wp.mass_kg, "KG", "--wheel, --effective: wheel (unsprung) mass M_w (default 600 kg, Table 1)", NULL});
    cli_opt_add(&s, (cli_opt){"load", OPT_DOUBLE, Q_FORCE, &wp.load_N, "N", "--effective: static load of every wheel (default 25000 N)", NULL});
    cli_opt_add(&s, (cli_opt){"hertz-constant", OPT_DOUBLE, Q_HERTZ, &C_H, "N/m^1.5", "--effective: Hertz constant C_H (default 9.37e10 N/m^1.5, Table 1)", NULL});
    cli_mb mb; /* the wheel options of the simulating commands: wheels, modes, suspension, bogie */
    cli_mb_options(&mb, &s, 0);
    cli_opt_add(&s, (cli_opt){"peaks", OPT_FLAG, Q_NUMBER, &peaks, NULL, "list the peaks and minima of |alpha| on stderr", NULL});
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv", "write here (default stdout)", NULL});
    cli_plot_option(&s, &plot, "the receptance's magnitude and phase");
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (plot && (rc = cli_plot_check(plot, out, cmd.name))) return rc;
    if ((rc = check_wheel(&s, wheel, effective, tk0, tk1, &mb, &wp, cmd.name))) return rc;
    if (effective && !(C_H > 0 && isfinite(C_H))) {
        cli_error(cmd.name, "--hertz-constant %g N/m^1.5: must be positive", C_H);
        return WR_EXIT_USAGE;
    }
    wr_tf tf;
    wr_error err = {0};
    const char *kind = track;
    if (!wheel && (rc = cli_track_refuse_unused(&t, track, cmd.name))) return rc;
    if ((rc = track_tf(track, &ta, &tb, &tf, &kind)) ||
        (rc = point_model_refusals(track, kind, effective, transfer)))
        return rc;
    int lin = 0;
    if ((rc = grid_check(freqs, grid, thirds, &fmin, &fmax, &points, &lin))) return rc;
    double *f = NULL;
    double complex *a = NULL;
    int n = thirds ? 200 : points;
    if (freqs && (rc = parse_freqs(freqs, &f, &n, cmd.name))) return rc;
    wr_track_model tm;
    tm.finite = NULL;
    wr_track_spec ts = t; /* the exact model (or H(s) of mdof, a saved fit, --track-a/-b) */
    ts.model = kind;
    ts.tf = tf;
    if (!wheel && (rc = wr_track_spec_exact(&ts, &tm, &err))) {
        cli_error(cmd.name, "%s", err.msg);
        free(f);
        return cli_exit_code(rc);
    }
    if (!f) f = malloc(sizeof(double) * (size_t)n);
    a = malloc(sizeof(double complex) * (size_t)n);
    if (!f || !a) {
        cli_error(cmd.name, "out of memory");
        rc = WR_EXIT_FAIL;
        goto done;
    }
    if (wheel) {
        if (!(rc = make_grid(thirds, freqs != NULL, lin, fmin, fmax, f, &n, &err)))
            for (int i = 0; i < n; i++) a[i] = wr_wheel_receptance(&wp, 2 * M_PI * f[i]);
    } else if (effective) {
        wr_contact hz; /* the wheels of --wheels on Hertz contacts at their loads */
        if (!(rc = make_grid(thirds, freqs != NULL, lin, fmin, fmax, f, &n, &err)) &&
            !(rc = wr_contact_hertz(C_H, &hz, &err)))
            rc = effective_progress(&tm, &mb, &wp, &hz, n, f, a, &err);
    } else if (!isnan(transfer)) {
        /* alpha(x0 + X <- x0), force at x0 = tm.x_m (continuous: 0; discrete/finite: --position) */
        double x0 = tm.kind == WR_TRACK_CONTINUOUS ? 0.0 : tm.x_m;
        if (!(rc = make_grid(thirds, freqs != NULL, lin, fmin, fmax, f, &n, &err)))
            rc = wr_track_transfer_sample(&tm, x0, x0 + transfer, n, f, a, &err);
    } else if (thirds) {
        rc = wr_track_sample_bands(&tm, fmin, fmax, n, f, a, &n, &err);
    } else if (freqs) {
        rc = wr_track_sample(&tm, n, f, a, &err);
    } else if (lin) {
        if (!(rc = wr_freq_grid(WR_FREQ_LIN, fmin, fmax, n, f, &n, &err)))
            rc = wr_track_sample(&tm, n, f, a, &err);
    } else {
        rc = wr_track_sample_log(&tm, fmin, fmax, n, f, a, &err);
    }
    if (rc) {
        cli_error(cmd.name, "%s", err.msg);
        rc = rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
        goto done;
    }
    wr_out o;
    if (cli_out_open(&o, out, cmd.name)) {
        rc = WR_EXIT_FAIL;
        goto done;
    }
    fprintf(o.fp, "f_Hz,re_m_N,im_m_N,mag_m_N,phase_deg\n");
    for (int i = 0; i < n; i++)
        fprintf(o.fp, "%.6f,%.8e,%.8e,%.8e,%.4f\n", f[i], creal(a[i]), cimag(a[i]), cabs(a[i]),
                carg(a[i]) * 180 / M_PI);
    if (peaks) print_extrema(f, a, n, stderr);
    rc = cli_out_commit(&o, cmd.name) ? WR_EXIT_FAIL : WR_EXIT_OK;
    if (!rc && plot) rc = plot_receptance(plot, f, a, n, wheel ? "wheel" : effective ? "effective rail" : !isnan(transfer) ? "transfer" : "rail", cmd.name);
done:
    wr_finite_track_destroy(tm.finite);
    free(f);
    free(a);
    return rc;
}
