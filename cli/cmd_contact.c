/* wrsim contact: the Fig. 9 curves, Hertz force-deflection, tangents and NL/L ratios. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

const char cli_contact_summary[] = "contact force-deflection curves and tangents (TM 852 Fig. 9)";

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "contact", "[options]",
    "Writes the Hertz law f = C_H u^1.5 against deflection u, the tangent (linearised)\n"
    "laws f = W + K_t (u - u0) at each load, and the ratio of the non-linear to the linear\n"
    "force (TM 852 Fig. 9a and 9b). CSV columns: deflection_m,force_hertz_N, then per load\n"
    "W: force_lin_<W>N_N,ratio_nl_lin_<W>N. The ratio is empty where the linear force <= 0.",
    "  wrsim contact --loads 25000,50000 --out fig9.csv"};

int cli_contact(int argc, char **argv)
{
    double C_H = WR_TABLE1_C_H, umax = 150e-6, load = NAN;
    int points = 301;
    cli_dlist loads = {2, {25e3, 50e3}};
    const char *out = NULL, *plot = NULL;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"loads", OPT_DLIST, Q_FORCE, &loads, "W1,W2,..", "static loads for the tangents (default 25000,50000 N)", NULL});
    cli_opt_add(&s, (cli_opt){"load", OPT_DOUBLE, Q_FORCE, &load, "N", "a single static load (replaces --loads)", NULL});
    cli_opt_add(&s, (cli_opt){"hertz-constant", OPT_DOUBLE, Q_HERTZ, &C_H, "N/m^1.5", "Hertz constant C_H (default 9.37e10)", NULL});
    cli_opt_add(&s, (cli_opt){"umax", OPT_DOUBLE, Q_LENGTH, &umax, "M", "largest deflection (default 150e-6 m)", NULL});
    cli_opt_add(&s, (cli_opt){"points", OPT_INT, Q_NUMBER, &points, "N", "number of deflection points (default 301)", NULL});
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv", "write here (default stdout)", NULL});
    cli_plot_option(&s, &plot, "the Hertz law and its tangents (TM 852 Fig. 9a)");
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (plot && (rc = cli_plot_check(plot, out, cmd.name))) return rc;
    if (!isnan(load) && cli_opt_given(&s, "loads")) {
        cli_error(cmd.name, "give --load W or --loads W1,W2,.., not both");
        return WR_EXIT_USAGE;
    }
    if (!isnan(load)) {
        loads.n = 1;
        loads.v[0] = load;
    }
    wr_error err = {0};
    wr_contact hz, lin[WR_DLIST_MAX];
    if (wr_contact_hertz(C_H, &hz, &err) ||
        wr_check_positive(&err, "largest deflection umax", umax, "m")) {
        cli_error(cmd.name, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    if (points < 2 || points > 1000000) {
        cli_error(cmd.name, "--points %d: must be 2..1000000", points);
        return WR_EXIT_USAGE;
    }
    for (int j = 0; j < loads.n; j++)
        for (int k = 0; k < j; k++)
            if (loads.v[j] == loads.v[k]) {
                cli_error(cmd.name, "--loads: %g N given twice", loads.v[j]);
                return WR_EXIT_USAGE;
            }
    for (int j = 0; j < loads.n; j++)
        if (wr_contact_linearise(&hz, loads.v[j], &lin[j], &err)) {
            cli_error(cmd.name, "%s", err.msg);
            return WR_EXIT_USAGE;
        }
    /* the largest force written must be a number: C_H umax^1.5 and the tangents at umax */
    double fmax_N = wr_contact_force(&hz, umax, NULL);
    for (int j = 0; j < loads.n; j++) fmax_N += fabs(wr_contact_force(&lin[j], umax, NULL));
    if (!isfinite(fmax_N) || !isfinite(C_H * umax)) {
        cli_error(cmd.name, "--umax %g m: the Hertz force C_H u^1.5 at it overflows (C_H = %g "
                     "N/m^1.5)", umax, C_H);
        return WR_EXIT_USAGE;
    }
    char *buf = NULL;
    size_t len = 0;
    wr_out o;
    if (cli_out_open(&o, out, cmd.name)) return WR_EXIT_FAIL;
    FILE *t = plot ? open_memstream(&buf, &len) : o.fp; /* the table, kept for --plot */
    if (!t) {
        cli_out_abort(&o);
        return WR_EXIT_FAIL;
    }
    fprintf(t, "deflection_m,force_hertz_N");
    for (int j = 0; j < loads.n; j++)
        fprintf(t, ",force_lin_%gN_N,ratio_nl_lin_%gN", loads.v[j], loads.v[j]);
    fprintf(t, "\n");
    for (int i = 0; i < points; i++) {
        double u = umax * i / (points - 1);
        double f = wr_contact_force(&hz, u, NULL);
        fprintf(t, "%.6e,%.6e", u, f);
        for (int j = 0; j < loads.n; j++) {
            double fl = wr_contact_force(&lin[j], u, NULL);
            fprintf(t, ",%.6e,", fl);
            if (fl > 0) fprintf(t, "%.6f", f / fl);
        }
        fprintf(t, "\n");
    }
    if (plot) {
        fclose(t);
        fwrite(buf, 1, len, o.fp);
    }
    rc = cli_out_commit(&o, cmd.name) ? WR_EXIT_FAIL : WR_EXIT_OK;
    if (!rc && plot) {
        char script[1200];
        int n = snprintf(script, sizeof script,
                         "set xlabel 'deflection u ({/Symbol m}m)'\nset ylabel 'contact force (kN)'\n"
                         "set key top left\nset yrange [0:*]\n"
                         "plot @CSV@ using (1e6 * column('deflection_m')):(1e-3 * "
                         "column('force_hertz_N')) with lines lt 1 title 'Hertz, C_H u^{1.5}'");
        for (int j = 0; j < loads.n; j++)
            n += snprintf(script + n, sizeof script - (size_t)n, ", \\\n     '' using (1e6 * "
                          "column('deflection_m')):(1e-3 * column('force_lin_%gN_N')) with lines "
                          "lt %d title 'tangent at %g kN'", loads.v[j], 2 + j % 5, 1e-3 * loads.v[j]);
        snprintf(script + n, sizeof script - (size_t)n, "\n");
        rc = cli_plot_table(plot, 800, 500, "the Hertz contact law and its linearisations (TM 852 "
                            "Fig. 9a)", buf, len, script, cmd.name);
    }
    free(buf);
    return rc;
}
