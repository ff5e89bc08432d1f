/* wrsim emission: CNOSSOS-EU rolling and impact noise per vehicle, with wrsim's non-linear
 * correction (docs/noise.md). */
#include <math.h>
#include <stdlib.h>

#include "plot.h"
#include "random_cli.h"

const char cli_emission_summary[] =
    "CNOSSOS-EU rolling/impact noise sound power, optionally corrected by the non-linear contact";


static void json_key_num(const char *key, double v, int comma)
{
    printf("\"%s\": ", key);
    cli_json_num(stdout, v);
    if (comma) printf(", ");
}

static void json_row(const char *key, const wr_cnossos_row *r)
{
    printf("  \"%s\": {\"source\": \"%s\", \"description\": \"", key, r->source);
    for (const char *c = r->description; *c; c++) {
        if (*c == '"' || *c == '\\') putchar('\\');
        putchar(*c);
    }
    printf("\"},\n");
}

/* The per-band CSV: every level with its reference in the header (sound power dB re 1 pW, per
 * metre re 1 pW/m, roughness re 1 um), the A-weighted band levels (L + A(f), IEC 61672-1) of
 * each sound power, and a last row "total" holding the A-weighted totals in those columns. */
static void write_csv(FILE *fp, const wr_cnossos_result *r, const wr_cnossos_result *lin,
                      const wr_noise_nl_result *nl)
{
    /* the sound powers: name, per-band levels, total dB(A), reference */
    typedef struct lw_col { const char *name; const double *L; double tot; const char *ref; } lw_col;
    lw_col w[8];
    int nw = 0;
    w[nw++] = (lw_col){"lw_track", r->lw_track_dB, r->lw_track_dBA, "1pW"};
    w[nw++] = (lw_col){"lw_vehicle", r->lw_vehicle_dB, r->lw_vehicle_dBA, "1pW"};
    if (r->has_superstructure)
        w[nw++] = (lw_col){"lw_superstructure", r->lw_superstructure_dB, r->lw_superstructure_dBA, "1pW"};
    if (r->has_bridge) w[nw++] = (lw_col){"lw_bridge", r->lw_bridge_dB, r->lw_bridge_dBA, "1pW"};
    w[nw++] = (lw_col){"lw_rolling", r->lw_rolling_dB, r->lw_rolling_dBA, "1pW"};
    if (r->has_flow)
        w[nw++] = (lw_col){"lw_per_metre", r->lw_per_metre_dB, r->lw_per_metre_dBA, "1pW_m"};
    if (nl) w[nw++] = (lw_col){"lw_rolling_linear", lin->lw_rolling_dB, lin->lw_rolling_dBA, "1pW"};
    fprintf(fp, "f_Hz,f_centre_Hz,roughness_total_dB_re_1um");
    for (int k = 0; k < nw; k++) fprintf(fp, ",%s_dB_re_%s", w[k].name, w[k].ref);
    if (nl) fprintf(fp, ",delta_LF_dB,delta_LF_p05_dB,delta_LF_p95_dB");
    for (int k = 0; k < nw; k++) fprintf(fp, ",%s_dBA_re_%s", w[k].name, w[k].ref);
    fprintf(fp, "\n");
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        const double A = wr_noise_a_weighting_dB(r->f_nominal_Hz[j]);
        fprintf(fp, "%g,%.4f,%.4f", r->f_nominal_Hz[j], r->f_centre_Hz[j], r->roughness_total_dB[j]);
        for (int k = 0; k < nw; k++) fprintf(fp, ",%.4f", w[k].L[j]);
        if (nl) {
            if (j < nl->nsim)
                fprintf(fp, ",%.4f,%.4f,%.4f", nl->delta_dB[j], nl->delta_spread_dB[j].p05,
                        nl->delta_spread_dB[j].p95);
            else
                fprintf(fp, ",,,");
        }
        for (int k = 0; k < nw; k++) fprintf(fp, ",%.4f", w[k].L[j] + A);
        fprintf(fp, "\n");
    }
    fprintf(fp, "total,,");
    for (int k = 0; k < nw + (nl ? 3 : 0); k++) fprintf(fp, ",");
    for (int k = 0; k < nw; k++) fprintf(fp, ",%.4f", w[k].tot);
    fprintf(fp, "\n");
}

/* --plot: the sound power of each source per band (the --out table's data), the A-weighted
 * totals in the key. */
static int plot_emission(const char *path, const wr_cnossos_input *in, const wr_cnossos_result *r,
                         const wr_cnossos_result *lin, const wr_noise_nl_result *nl)
{
    char *buf = NULL, title[200], script[2400];
    size_t len = 0;
    FILE *t = open_memstream(&buf, &len);
    if (!t) return WR_EXIT_FAIL;
    write_csv(t, r, lin, nl);
    fclose(t);
    snprintf(title, sizeof title, "CNOSSOS-EU sound power per source, %.4g km/h, %g axles (per "
             "vehicle)", 3.6 * in->speed_m_s, in->axles);
    int n = snprintf(script, sizeof script,
                     "set logscale x\nset xrange [40:12500]\nset xlabel '1/3-octave band (Hz)'\n"
                     "set ylabel 'sound power level (dB re 1 pW)'\nset key bottom center\n"
                     "plot @CSV@ using 'f_Hz':'lw_track_dB_re_1pW' with linespoints lt 1 pt 7 "
                     "ps 0.5 title 'track (rail, sleepers): %.1f dB(A)', \\\n"
                     "     '' using 'f_Hz':'lw_vehicle_dB_re_1pW' with linespoints lt 3 pt 5 "
                     "ps 0.5 title 'vehicle (wheels): %.1f dB(A)', \\\n"
                     "     '' using 'f_Hz':'lw_rolling_dB_re_1pW' with lines lt 7 lw 3 title "
                     "'rolling%s: %.1f dB(A)'",
                     r->lw_track_dBA, r->lw_vehicle_dBA, nl ? ", non-linear correction" : "",
                     r->lw_rolling_dBA);
    if (nl)
        n += snprintf(script + n, sizeof script - (size_t)n, ", \\\n     '' using 'f_Hz':"
                      "'lw_rolling_linear_dB_re_1pW' with lines lt 2 title 'rolling, linear: "
                      "%.1f dB(A)'", lin->lw_rolling_dBA);
    if (r->has_bridge)
        n += snprintf(script + n, sizeof script - (size_t)n, ", \\\n     '' using 'f_Hz':"
                      "'lw_bridge_dB_re_1pW' with linespoints lt 4 pt 9 ps 0.5 title 'bridge: "
                      "%.1f dB(A)'", r->lw_bridge_dBA);
    snprintf(script + n, sizeof script - (size_t)n, "\n");
    int rc = cli_plot_table(path, 800, 500, title, buf, len, script, "emission");
    free(buf);
    return rc;
}

static void print_json(const wr_cnossos_input *in, const wr_cnossos_result *r,
                       const wr_cnossos_result *lin, const wr_noise_nl_result *nl)
{
    printf("{\n  \"speed_m_s\": %.17g,\n  \"speed_km_h\": %.17g,\n  \"axles\": %.17g,\n",
           in->speed_m_s, 3.6 * in->speed_m_s, in->axles);
    printf("  \"interpolation\": \"%s\",\n",
           in->interp == WR_CNOSSOS_INTERP_LEVEL ? "level" : "energy");
    json_row("wheel_roughness", in->wheel_roughness);
    json_row("rail_roughness", in->rail_roughness);
    json_row("contact_filter", in->contact_filter);
    json_row("vehicle_transfer", in->vehicle_transfer);
    json_row("track_transfer", in->track_transfer);
    if (in->impact) {
        json_row("impact", in->impact);
        printf("  \"impact_joint_density_per_100m\": %.17g,\n", r->impact_joint_density_per_100m);
    }
    if (in->superstructure) json_row("superstructure_transfer", in->superstructure);
    if (in->bridge) json_row("bridge", in->bridge);
    if (r->has_flow) printf("  \"flow_veh_h\": %.17g,\n", in->flow_veh_h);
    printf("  \"bands\": [\n");
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        printf("    {");
        json_key_num("f_Hz", r->f_nominal_Hz[j], 1);
        json_key_num("roughness_total_dB_re_1um", r->roughness_total_dB[j], 1);
        json_key_num("lw_track_dB_re_1pW", r->lw_track_dB[j], 1);
        json_key_num("lw_vehicle_dB_re_1pW", r->lw_vehicle_dB[j], 1);
        if (r->has_superstructure) json_key_num("lw_superstructure_dB_re_1pW", r->lw_superstructure_dB[j], 1);
        if (r->has_bridge) json_key_num("lw_bridge_dB_re_1pW", r->lw_bridge_dB[j], 1);
        if (r->has_flow) json_key_num("lw_per_metre_dB_re_1pW_m", r->lw_per_metre_dB[j], 1);
        if (nl) {
            json_key_num("roughness_linear_dB_re_1um", lin->roughness_total_dB[j], 1);
            json_key_num("lw_rolling_linear_dB_re_1pW", lin->lw_rolling_dB[j], 1);
            json_key_num("delta_LF_dB", nl->delta_dB[j], 1);
            json_key_num("delta_LF_p05_dB", nl->delta_spread_dB[j].p05, 1);
            json_key_num("delta_LF_p95_dB", nl->delta_spread_dB[j].p95, 1);
        }
        json_key_num("lw_rolling_dB_re_1pW", r->lw_rolling_dB[j], 0);
        printf("}%s\n", j + 1 < WR_CNOSSOS_NFREQ ? "," : "");
    }
    printf("  ],\n  ");
    json_key_num("lw_track_dBA_re_1pW", r->lw_track_dBA, 0);
    printf(",\n  ");
    json_key_num("lw_vehicle_dBA_re_1pW", r->lw_vehicle_dBA, 0);
    if (r->has_superstructure) {
        printf(",\n  ");
        json_key_num("lw_superstructure_dBA_re_1pW", r->lw_superstructure_dBA, 0);
    }
    if (r->has_bridge) {
        printf(",\n  ");
        json_key_num("lw_bridge_dBA_re_1pW", r->lw_bridge_dBA, 0);
    }
    if (r->has_flow) {
        printf(",\n  ");
        json_key_num("lw_per_metre_dBA_re_1pW_m", r->lw_per_metre_dBA, 0);
    }
    if (nl) {
        printf(",\n  ");
        json_key_num("lw_rolling_linear_dBA_re_1pW", lin->lw_rolling_dBA, 0);
        printf(",\n  \"nonlinear\": {\"wheels_per_rail\": 1, ");
        json_key_num("load_N", nl->load_N, 1);
        printf("\"realisations\": %d, \"first_seed\": %u, ", nl->nreal, (unsigned)nl->first_seed);
        json_key_num("max_abs_delta_LF_dB", nl->max_abs_delta_dB, 1);
        json_key_num("max_abs_delta_LF_f_Hz", nl->max_abs_delta_f_Hz, 1);
        json_key_num("threshold_dB", nl->threshold_dB, 1);
        printf("\"linear_adequate\": %s, ", nl->linear_adequate ? "true" : "false");
        json_key_num("rms_roughness_m", nl->rms_roughness_m, 1);
        json_key_num("u0_m", nl->u0_m, 1);
        json_key_num("rms_over_u0", nl->rms_over_u0, 1);
        json_key_num("rms_u0_threshold", nl->rms_u0_threshold, 1);
        printf("\"rms_criterion_linear\": %s, ", nl->rms_criterion_linear ? "true" : "false");
        json_key_num("loss_of_contact_percent", nl->loss_of_contact_percent, 1);
        json_key_num("max_force_over_load", nl->max_force_over_load, 0);
        printf("}");
    }
    printf(",\n  ");
    json_key_num("lw_rolling_dBA_re_1pW", r->lw_rolling_dBA, 0);
    printf("\n}\n");
}

static void print_text(const wr_cnossos_input *in, const wr_cnossos_result *r,
                       const wr_cnossos_result *lin, const wr_noise_nl_result *nl)
{
    printf("CNOSSOS-EU rolling noise, %.4g km/h, %g axles; per vehicle, dB re 1 pW\n",
           3.6 * in->speed_m_s, in->axles);
    printf("  f_Hz  L_R_dB  LW_track LW_vehicle%s%s LW_rolling%s\n",
           r->has_superstructure ? "   LW_sup" : "", r->has_bridge ? " LW_bridge" : "",
           nl ? "  LW_linear   dL_F [5-95 %]" : "");
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        printf("%6g %7.2f %9.2f %10.2f", r->f_nominal_Hz[j], r->roughness_total_dB[j],
               r->lw_track_dB[j], r->lw_vehicle_dB[j]);
        if (r->has_superstructure) printf(" %8.2f", r->lw_superstructure_dB[j]);
        if (r->has_bridge) printf(" %9.2f", r->lw_bridge_dB[j]);
        printf(" %10.2f", r->lw_rolling_dB[j]);
        if (nl && j < nl->nsim)
            printf(" %10.2f %6.2f [%.2f, %.2f]", lin->lw_rolling_dB[j], nl->delta_dB[j],
                   nl->delta_spread_dB[j].p05, nl->delta_spread_dB[j].p95);
        else if (nl)
            printf(" %10.2f      - (above the simulated range)", lin->lw_rolling_dB[j]);
        printf("\n");
    }
    printf("A-weighted: track %.1f, vehicle %.1f", r->lw_track_dBA, r->lw_vehicle_dBA);
    if (r->has_superstructure) printf(", superstructure %.1f", r->lw_superstructure_dBA);
    printf(", rolling %.1f dB(A)", r->lw_rolling_dBA);
    if (r->has_bridge) printf(", bridge %.1f dB(A)", r->lw_bridge_dBA);
    printf(" re 1 pW per vehicle\n");
    if (r->has_flow)
        printf("per metre of line (Q = %g vehicles/h): %.1f dB(A) re 1 pW/m\n", in->flow_veh_h,
               r->lw_per_metre_dBA);
    if (nl) {
        printf("non-linear correction (one wheel, %.4g kN, %d realisations from seed %u): "
               "linear %.1f -> corrected %.1f dB(A); max |dL_F| = %.2f dB at %g Hz; rms/u0 = "
               "%.2f; loss of contact %.2f %% of the time\n",
               1e-3 * nl->load_N, nl->nreal, (unsigned)nl->first_seed, lin->lw_rolling_dBA,
               r->lw_rolling_dBA, nl->max_abs_delta_dB, nl->max_abs_delta_f_Hz, nl->rms_over_u0,
               nl->loss_of_contact_percent);
        printf("verdict: the linear method is %s (max |dL_F| %s %.2g dB); TM 852's criterion "
               "rms/u0 %s %.2g %s\n",
               nl->linear_adequate ? "ADEQUATE" : "NOT adequate",
               nl->linear_adequate ? "<" : ">=", nl->threshold_dB,
               nl->rms_criterion_linear ? "<" : ">=", nl->rms_u0_threshold,
               nl->rms_criterion_linear == nl->linear_adequate ? "agrees" : "DISAGREES");
    }
}

/* --nonlinear: the correction on the command's one-wheel model (the library's, on its law,
 * track and eq. 1), its synthesis options, --threshold and --fmax; WR_EXIT_*. */
static int correct(cli_model *m, const cli_synth *so, double threshold, double fmax,
                   const wr_cnossos_input *in, const wr_cnossos_result *lin,
                   wr_cnossos_result *res, wr_noise_nl_result *nl, const char *cmd)
{
    int rc = cli_model_build(m, cmd);
    if (rc) return rc;
    wr_noise_nl_params np;
    wr_noise_nl_params_default(&np);
    np.random.sim.dt_s = m->sim.dt_s;
    np.synth = so->sp;
    np.nreal = so->nreal;
    np.threshold_dB = threshold;
    np.fmax_Hz = fmax;
    wr_error err = {0};
    rc = wr_model_emission_corrected(m->model, in, lin, &np, res, nl, &err);
    cli_model_free(m);
    if (rc) cli_error(cmd, "%s", err.msg);
    return rc == WR_OK ? WR_EXIT_OK : rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "emission", "--speed V [--axles N] [table rows] [--nonlinear --load W] [options]",
    "The CNOSSOS-EU railway rolling and impact noise source (Directive (EU) 2015/996 Annex II\n"
    "2.3.2, amended by (EU) 2021/1226) from its tables (data/cnossos-eu/). Rows are chosen as\n"
    "cnossos:<id> or FILE.csv[:<id>] (a user table in the same layout, e.g. from 'wrsim impact').\n"
    "The wheel and rail roughness also take a roughness spectrum as 'random --spectrum' does: a\n"
    "built-in name (iso3095, cnossos-rail, cnossos-cast-iron, ...), cnossos-rail:<id> or\n"
    "cnossos-wheel:<id>, or a wavelength_m spectrum FILE.csv (e.g. from 'roughness --analyse').\n"
    "Total roughness per wavelength band = wheel (+) rail (energy sum) (+) impact (x joint density)\n"
    "+ contact filter; mapped to the 24 bands 50 Hz..10 kHz at the speed, f = v/lambda\n"
    "(--interp energy: band energy linear in log f, default; level: dB linear in log f). Sound\n"
    "power per vehicle: L_R + L_H,TR + 10 lg N_a (track), L_R + L_H,VEH + 10 lg N_a (vehicle),\n"
    "superstructure likewise, their sum (rolling); bridge: L_R + L_H,BRIDGE + 10 lg N_a (spectrum\n"
    "rows) or track part + C_bridge (constant rows). --flow Q adds per-metre levels\n"
    "L_W' = L_W,0 + 10 lg(Q/(1000 v)), v in km/h. --nonlinear runs wrsim's non-linear and\n"
    "linearised contact (one wheel on the rail) on the total\n"
    "roughness synthesised at that speed (--realisations, default 5), adds dL_F = L_F,NL - L_F,L\n"
    "per band (50 Hz..--fmax) to the roughness, and gives a verdict: linear adequate when\n"
    "max |dL_F| < --threshold (1 dB); TM 852's rms/u0 < 0.35 as a cross-check.\n"
    "Defaults: wheel cnossos:3, rail cnossos:3, contact filter cnossos:6, vehicle cnossos:6,\n"
    "track cnossos:7, 4 axles.",
    "  wrsim emission --speed 80km/h --axles 4 --wheel-roughness cnossos:3 --contact-filter cnossos:6 \\\n"
    "      --vehicle-transfer cnossos:6 --track-transfer cnossos:7 --rail-roughness cnossos:3 --json\n"
    "  wrsim emission --speed 140km/h --nonlinear --load 25kN --realisations 5"};

int cli_emission(int argc, char **argv)
{
    cli_model m;
    cli_model_defaults(&m);
    cli_synth so;
    wr_cnossos_input in;
    wr_cnossos_input_default(&in);
    in.speed_m_s = NAN;
    wr_emission_spec es; /* the rows by spec (the library loads them) */
    wr_emission_spec_default(&es);
    const char *out = NULL, *plot = NULL;
    int json = 0, nonlinear = 0;
    double threshold = 1.0, fmax = 5000.0;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"speed", OPT_DOUBLE, Q_SPEED, &in.speed_m_s, "V", "vehicle speed (required; e.g. 80km/h)", NULL});
    cli_opt_add(&s, (cli_opt){"axles", OPT_DOUBLE, Q_NUMBER, &in.axles, "N", "axles per vehicle N_a (default 4)", NULL});
    cli_opt_add(&s, (cli_opt){"wheel-roughness", OPT_STRING, Q_NUMBER, &es.wheel_roughness, "ROW", "wheel roughness L_r,VEH: a row or a roughness spectrum (default cnossos:3, cast iron tread)", NULL});
    cli_opt_add(&s, (cli_opt){"rail-roughness", OPT_STRING, Q_NUMBER, &es.rail_roughness, "ROW", "rail roughness L_r,TR: a row or a roughness spectrum (default cnossos:3, EN ISO 3095)", NULL});
    cli_opt_add(&s, (cli_opt){"contact-filter", OPT_STRING, Q_NUMBER, &es.contact_filter, "ROW", "contact filter A_3 (default cnossos:6, 50 kN, 920 mm)", NULL});
    cli_opt_add(&s, (cli_opt){"vehicle-transfer", OPT_STRING, Q_NUMBER, &es.vehicle_transfer, "ROW", "vehicle transfer L_H,VEH (default cnossos:6, 1200 mm wheel)", NULL});
    cli_opt_add(&s, (cli_opt){"track-transfer", OPT_STRING, Q_NUMBER, &es.track_transfer, "ROW", "track transfer L_H,TR (default cnossos:7, bi-block, medium pad)", NULL});
    cli_opt_add(&s, (cli_opt){"impact", OPT_STRING, Q_NUMBER, &es.impact, "ROW", "impact roughness L_r,IMPACT (cnossos:N or the CSV of 'wrsim impact'; default none)", NULL});
    cli_opt_add(&s, (cli_opt){"joint-density", OPT_DOUBLE, Q_NUMBER, &in.joint_density_per_100m, "N", "joints per 100 m for --impact (default: the row's JoinDensity, else 1)", NULL});
    cli_opt_add(&s, (cli_opt){"superstructure-transfer", OPT_STRING, Q_NUMBER, &es.superstructure_transfer, "ROW", "superstructure transfer L_H,VEH,SUP (default none)", NULL});
    cli_opt_add(&s, (cli_opt){"bridge", OPT_STRING, Q_NUMBER, &es.bridge, "ROW", "bridge constant or transfer (default none)", NULL});
    cli_opt_add(&s, (cli_opt){"flow", OPT_DOUBLE, Q_NUMBER, &in.flow_veh_h, "Q", "traffic flow, vehicles per hour: per-metre levels", NULL});
    cli_opt_add(&s, (cli_opt){"interp", OPT_STRING, Q_NUMBER, &es.interp, "energy|level", "wavelength-to-frequency interpolation (default energy)", NULL});
    cli_opt_add(&s, (cli_opt){"nonlinear", OPT_FLAG, Q_NUMBER, &nonlinear, NULL, "apply wrsim's non-linear correction (needs --load)", NULL});
    int nl_first = s.n; /* --threshold .. the synthesis options: only with --nonlinear */
    cli_opt_add(&s, (cli_opt){"threshold", OPT_DOUBLE, Q_NUMBER, &threshold, "DB", "verdict threshold on max |dL_F| (default 1 dB)", NULL});
    cli_opt_add(&s, (cli_opt){"fmax", OPT_DOUBLE, Q_FREQ, &fmax, "HZ", "top band of the non-linear simulation (default 5000 Hz)", NULL});
    cli_model_options(&m, &s);
    cli_opt_remove(&s, "contact"); /* both contact models run */
    cli_synth_options(&so, &s, 5);
    int nl_end = s.n;
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv", "write the band table here", NULL});
    cli_plot_option(&s, &plot, "the sound power per source and band (and the non-linear correction's rolling noise with --nonlinear)");
    cli_opt_add(&s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &json, NULL, "print a JSON summary", NULL});
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (plot && (rc = cli_plot_check(plot, out, cmd.name))) return rc;
    for (int i = nl_first; i < nl_end && !nonlinear; i++)
        if (s.given[i]) {
            cli_error(cmd.name, "--%s applies to the non-linear correction: give --nonlinear "
                                   "(without it the CNOSSOS tables alone are used)", s.o[i].name);
            return WR_EXIT_USAGE;
        }
    if (isnan(in.speed_m_s)) {
        cli_error(cmd.name, "--speed is required (e.g. --speed 80km/h)");
        return WR_EXIT_USAGE;
    }
    if ((rc = cli_synth_check(&so, cmd.name))) return rc;
    wr_error err = {0};
    wr_cnossos_row rows[WR_CNOSSOS_NTABLES];
    if ((rc = wr_emission_rows_load(&es, rows, &in, &err))) {
        cli_error(cmd.name, "%s", err.msg);
        return cli_exit_code(rc) /* malformed content: 1, unreadable: 2 */;
    }
    wr_cnossos_result lin, res;
    if ((rc = wr_cnossos_emission(&in, &lin, &err))) {
        cli_error(cmd.name, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    if (lin.n_held)
        fprintf(stderr, "wrsim emission: %d frequency band(s) lie beyond the wavelength table at "
                        "%.4g km/h: end values held\n", lin.n_held, 3.6 * in.speed_m_s);
    res = lin;
    wr_noise_nl_result nl;
    if (nonlinear && (rc = correct(&m, &so, threshold, fmax, &in, &lin, &res, &nl, cmd.name)))
        return rc;
    const wr_noise_nl_result *pnl = nonlinear ? &nl : NULL;
    if (out) {
        wr_out o;
        if (cli_out_open(&o, out, cmd.name)) return WR_EXIT_FAIL;
        write_csv(o.fp, &res, &lin, pnl);
        if (cli_out_commit(&o, cmd.name)) return WR_EXIT_FAIL;
    }
    if (json)
        print_json(&in, &res, &lin, pnl);
    else
        print_text(&in, &res, &lin, pnl);
    return plot ? plot_emission(plot, &in, &res, &lin, pnl) : WR_EXIT_OK;
}
