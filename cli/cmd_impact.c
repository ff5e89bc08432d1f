/* wrsim impact: the impact force of a wheel flat, a rail joint or a dipped joint, its
 * spectrum and the equivalent roughness in the CNOSSOS impact-roughness layout
 * (docs/noise.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

const char cli_impact_summary[] =
    "impact force of a flat or rail joint, as equivalent roughness for CNOSSOS (beyond TM 852)";




/* --plot: the impact's equivalent roughness per band beside the rolling roughness of the
 * CNOSSOS-EU defaults (wheel cnossos:3 (+) rail cnossos:3, at the speed), over the impact's force
 * level. */
static int plot_impact(const char *path, const wr_impact_result *r, const char *desc)
{
    wr_cnossos_row w, ra;
    wr_error err = {0};
    double lam[WR_CNOSSOS_NLAMBDA], roll[WR_CNOSSOS_NFREQ];
    if (wr_cnossos_row_load(WR_CNOSSOS_WHEEL_ROUGHNESS, "cnossos:3", NULL, &w, &err) ||
        wr_cnossos_row_load(WR_CNOSSOS_RAIL_ROUGHNESS, "cnossos:3", NULL, &ra, &err)) {
        cli_error("impact", "--plot: %s", err.msg);
        return WR_EXIT_FAIL;
    }
    for (int i = 0; i < WR_CNOSSOS_NLAMBDA; i++)
        lam[i] = 10 * log10(pow(10, w.value_dB[i] / 10) + pow(10, ra.value_dB[i] / 10));
    if (wr_cnossos_lambda_to_freq(lam, r->speed_m_s, WR_CNOSSOS_INTERP_ENERGY, roll, NULL, &err)) {
        cli_error("impact", "--plot: %s", err.msg);
        return WR_EXIT_FAIL;
    }
    cli_plot p;
    if (cli_plot_open(&p, path, 800, 700, desc, "impact")) return WR_EXIT_FAIL;
    fprintf(p.csv.fp, "f_Hz,roughness_eq_dB_re_1um,rolling_roughness_dB_re_1um,"
                      "force_level_dB_re_1N\n");
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        fprintf(p.csv.fp, "%g,", r->f_nominal_Hz[j]);
        if (isfinite(r->roughness_eq_dB[j])) fprintf(p.csv.fp, "%.4f", r->roughness_eq_dB[j]);
        fprintf(p.csv.fp, ",%.4f,", roll[j]);
        if (isfinite(r->force_level_dB[j])) fprintf(p.csv.fp, "%.4f", r->force_level_dB[j]);
        fputc('\n', p.csv.fp);
    }
    fprintf(p.script,
            "set multiplot layout 2,1\nset logscale x\nset xrange [40:12500]\nunset xlabel\n"
            "set ylabel 'roughness (dB re 1 {/Symbol m}m)'\nset key bottom left\n"
            "plot '%s' using 'f_Hz':'roughness_eq_dB_re_1um' with linespoints lt 2 pt 7 ps 0.5 "
            "title 'impact, equivalent roughness', \\\n"
            "     '' using 'f_Hz':'rolling_roughness_dB_re_1um' with linespoints lt 1 pt 5 ps 0.5 "
            "title 'rolling: CNOSSOS wheel 3 (+) rail 3'\n"
            "unset title\nset xlabel '1/3-octave band (Hz)'\nset ylabel 'force level (dB re 1 N)'\n"
            "plot '%s' using 'f_Hz':'force_level_dB_re_1N' with linespoints lt 4 pt 7 ps 0.5 "
            "title 'impact force'\nunset multiplot\n", p.csv_name, p.csv_name);
    return cli_plot_finish(&p, "impact");
}

/* --json: the run's summary, its frequency bands and its wavelength bands. */
static void write_json(const wr_impact_result *r, const char *desc)
{
    printf("{\n  \"description\": \"%s\",\n  \"speed_m_s\": ", desc);
    cli_json_num(stdout, r->speed_m_s);
    printf(",\n  \"load_N\": ");
    cli_json_num(stdout, r->load_N);
    printf(",\n  \"impacts_per_100m\": ");
    cli_json_num(stdout, r->density_per_100m);
    printf(",\n  \"rate_per_s\": ");
    cli_json_num(stdout, r->rate_per_s);
    printf(",\n  \"max_force_N\": ");
    cli_json_num(stdout, r->max_force_N);
    printf(",\n  \"max_force_over_load\": ");
    cli_json_num(stdout, r->max_force_over_load);
    printf(",\n  \"min_force_N\": ");
    cli_json_num(stdout, r->min_force_N);
    printf(",\n  \"loss_of_contact_s\": ");
    cli_json_num(stdout, r->loss_of_contact_s);
    printf(",\n  \"separations\": %zu,\n  \"dt_s\": ", r->separations);
    cli_json_num(stdout, r->dt_s);
    printf(",\n  \"bands\": [\n");
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        printf("    {\"f_Hz\": %g, \"force_level_dB_re_1N\": ", r->f_nominal_Hz[j]);
        cli_json_num(stdout, r->force_level_dB[j]);
        printf(", \"energy_N2s\": ");
        cli_json_num(stdout, r->energy_N2s[j]);
        printf(", \"transfer_dB_re_1N_m\": ");
        cli_json_num(stdout, r->transfer_dB[j]);
        printf(", \"roughness_eq_dB_re_1um\": ");
        cli_json_num(stdout, r->roughness_eq_dB[j]);
        printf("}%s\n", j + 1 < WR_CNOSSOS_NFREQ ? "," : "");
    }
    printf("  ],\n  \"wavelength_bands\": [\n");
    for (int i = 0; i < WR_CNOSSOS_NLAMBDA; i++) {
        printf("    {\"lambda_mm\": %g, \"f_image_Hz\": ", wr_cnossos_lambda_nominal_mm(i));
        cli_json_num(stdout, r->speed_m_s / wr_cnossos_lambda_m(i));
        printf(", \"roughness_eq_single_dB_re_1um\": ");
        cli_json_num(stdout, r->roughness_eq_lambda_dB[i]);
        printf(", \"computed\": %s}%s\n", r->lambda_computed[i] ? "true" : "false",
               i + 1 < WR_CNOSSOS_NLAMBDA ? "," : "");
    }
    printf("  ]\n}\n");
}

/* The text summary and its table per frequency band. */
static void write_text(const wr_impact_result *r, const char *desc)
{
    printf("%s: peak force %.6g N (%.3f W), min %.6g N, loss of contact %.4g ms in %zu "
           "separation(s); %.4g impacts per 100 m (%.4g per s)\n",
           desc, r->max_force_N, r->max_force_over_load, r->min_force_N,
           1e3 * r->loss_of_contact_s, r->separations, r->density_per_100m, r->rate_per_s);
    printf("  f_Hz  L_F_dB  |F/R|^2_dB  L_R,eq_dB_re_1um\n");
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++)
        printf("%6g %7.2f %10.2f %8.2f\n", r->f_nominal_Hz[j], r->force_level_dB[j],
               r->transfer_dB[j], r->roughness_eq_dB[j]);
}

/* --out: the CNOSSOS impact-roughness row (A3 removed when a contact filter was given). */
static int write_row(const char *out, const wr_impact_result *r, const char *desc, int filtered)
{
    wr_cnossos_row row;
    wr_impact_to_cnossos_row(r, 1, desc, &row);
    wr_out o;
    wr_error err = {0};
    if (cli_out_open(&o, out, "impact")) return WR_EXIT_FAIL;
    if (wr_cnossos_row_write(o.fp, &row, filtered ? "wrsim (A3 removed)" : "wrsim", &err)) {
        cli_error("impact", "%s", err.msg);
        cli_out_abort(&o);
        return WR_EXIT_FAIL;
    }
    return cli_out_commit(&o, "impact") ? WR_EXIT_FAIL : WR_EXIT_OK;
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "impact", "(--flat L | --joint step:H[:GAP] | --dip D:L) --speed V [--load W] [options]",
    "Simulates one passage of an impact at --speed with the non-linear Hertz contact (loss of\n"
    "contact allowed), from static equilibrium: a wheel flat (new, or --rounded, as 'wrsim\n"
    "flat'), a step joint (the rail surface beyond a gap GAP (default 5 mm) lies H lower; H < 0:\n"
    "a step up) or a dipped joint (1 - cos dip of depth D over length L; with --joint too, the\n"
    "step sits at its centre), each as the wheel-centre trajectory it imposes. The force energy\n"
    "per passage in each 1/3-octave band times the passage rate (V/(2 pi R) for a flat, V n/100 m\n"
    "for --joint-density n joints per 100 m) is the force spectrum; divided by the band-averaged\n"
    "linear transfer |F/R|^2 of eq. (1) it gives the EQUIVALENT ROUGHNESS (the roughness that,\n"
    "through the linear model, gives the same force). Per CNOSSOS wavelength band (image band\n"
    "f = V/lambda), for one impact per 100 m, in the layout of data/cnossos-eu/impact_roughness.csv\n"
    "(JoinDensity = impacts per 100 m), so that 'wrsim emission --impact FILE.csv' uses it. Bands\n"
    "whose image lies outside 50 Hz..10 kHz hold the nearest computed value. --contact-filter ROW\n"
    "subtracts that CNOSSOS A_3 so that an emission using the same filter is not filtered twice.",
    "  wrsim impact --flat 50mm --speed 80km/h --load 50kN --out flat50.csv\n"
    "  wrsim impact --joint step:2mm --speed 100km/h --joint-density 2 --json\n"
    "  wrsim emission --speed 80km/h --impact flat50.csv"};

int cli_impact(int argc, char **argv)
{
    cli_model m;
    cli_model_defaults(&m);
    wr_impact_options io; /* the impact as the options give it (NAN, NULL: not given) */
    wr_impact_options_default(&io);
    wr_impact_params ip;
    wr_impact_params_default(&ip);
    const char *out = NULL, *cf = NULL, *plot = NULL;
    int json = 0;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"flat", OPT_DOUBLE, Q_LENGTH, &io.flat_m, "L", "wheel flat of length L (e.g. 50mm)", NULL});
    cli_opt_add(&s, (cli_opt){"rounded", OPT_FLAG, Q_NUMBER, &io.rounded, NULL, "the flat is rounded (1 - cos, as 'wrsim flat --rounded')", NULL});
    cli_opt_add(&s, (cli_opt){"depth", OPT_DOUBLE, Q_LENGTH, &io.depth_m, "M", "rounded flat depth (default: that of a new flat of length L/sqrt 2)", NULL});
    cli_opt_add(&s, (cli_opt){"joint", OPT_STRING, Q_NUMBER, &io.joint, "step:H[:GAP]", "step joint: height H (down > 0, up < 0), gap GAP (default 5 mm)", NULL});
    cli_opt_add(&s, (cli_opt){"dip", OPT_STRING, Q_NUMBER, &io.dip, "D:L", "dipped joint: depth D over length L (e.g. 1mm:0.6m)", NULL});
    cli_opt_add(&s, (cli_opt){"joint-density", OPT_DOUBLE, Q_NUMBER, &io.joint_density_per_100m, "N", "joints per 100 m (joints, dips; default 1)", NULL});
    cli_opt_add(&s, (cli_opt){"wheel-radius", OPT_DOUBLE, Q_LENGTH, &io.wheel_radius_m, "M", "wheel rolling radius R (default 0.46 m)", NULL});
    cli_opt_add(&s, (cli_opt){"speed", OPT_DOUBLE, Q_SPEED, &io.speed_m_s, "V", "train speed (required)", NULL});
    cli_opt_add(&s, (cli_opt){"tail", OPT_DOUBLE, Q_TIME, &ip.tail_s, "S", "simulated time after the impact (default 0.1 s)", NULL});
    cli_opt_add(&s, (cli_opt){"contact-filter", OPT_STRING, Q_NUMBER, &cf, "ROW", "CNOSSOS contact filter to subtract from the wavelength-band values (default none)", NULL});
    cli_model_options(&m, &s);
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv", "write the CNOSSOS impact-roughness row here", NULL});
    cli_plot_option(&s, &plot, "the impact's equivalent roughness per band against the rolling roughness of the CNOSSOS-EU default wheel and rail (cnossos:3 each), and its force level");
    cli_opt_add(&s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &json, NULL, "print a JSON summary with the band spectra", NULL});
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (plot && (rc = cli_plot_check(plot, out, cmd.name))) return rc;
    wr_error err = {0};
    wr_impact imp;
    if (wr_impact_from_options(&io, &imp, &err)) {
        cli_error(cmd.name, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    if (cf && !out && !json) {
        cli_error(cmd.name, "--contact-filter %s changes only the wavelength-band values, which "
                               "--out and --json give (the text table is per frequency band): "
                               "give one of them", cf);
        return WR_EXIT_USAGE;
    }
    wr_cnossos_row A3;
    if (cf && (rc = wr_cnossos_row_load(WR_CNOSSOS_CONTACT_FILTER, cf, NULL, &A3, &err))) {
        cli_error(cmd.name, "--contact-filter: %s", err.msg);
        return cli_exit_code(rc) /* malformed content: 1, unreadable: 2 */;
    }
    if ((rc = cli_model_build(&m, cmd.name))) return rc;
    wr_impact_result r;
    ip.sim.dt_s = m.sim.dt_s;
    rc = wr_model_impact_run(m.model, !strcmp(m.contact, "linear"), &ip, &imp,
                             cf ? A3.value_dB : NULL, &r, &err);
    cli_model_free(&m);
    if (rc) {
        cli_error(cmd.name, "%s", err.msg);
        return rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
    }
    char desc[160];
    wr_impact_description(&imp, r.load_N, desc, sizeof desc);
    if (out && (rc = write_row(out, &r, desc, cf != NULL))) return rc;
    if (json)
        write_json(&r, desc);
    else
        write_text(&r, desc);
    return plot ? plot_impact(plot, &r, desc) : WR_EXIT_OK;
}
