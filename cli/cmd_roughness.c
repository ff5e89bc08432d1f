/* wrsim roughness: a random-phase roughness series (or its band spectrum) from a spectrum. */
#include <math.h>
#include <string.h>

#include "plot.h"
#include "random_cli.h"

const char cli_roughness_summary[] =
    "random-phase roughness time series from a 1/3-octave spectrum (TM 852 §4.1)";

/* The opening fields of a sidecar FILE.meta.json (the object is left open). */
static void meta_head(FILE *f, const char *what, const wr_random_spectrum_info *info,
                      int reconstructed)
{
    fprintf(f, "{\n  \"command\": ");
    cli_json_str(f, what);
    fprintf(f, ",\n  \"wrsim_version\": ");
    cli_json_str(f, WRSIM_VERSION);
    fprintf(f, ",\n  \"spectrum\": ");
    cli_json_str(f, info->name);
    fprintf(f, ",\n  \"speed_m_s\": ");
    cli_json_num(f, info->speed_m_s);
    fprintf(f, ",\n  \"reconstructed_tm852_spectrum\": %s", reconstructed ? "true" : "false");
    if (reconstructed)
        fprintf(f, ",\n  \"note\": \"the paper's Fig. 11 spectra are RECONSTRUCTED (model.md "
                   "5.4), not digitised from TM 852\"");
}

/* --plot of --bands: the band levels against frequency. */
static int plot_bands(const char *path, const wr_band_spectrum *bs,
                      const wr_random_spectrum_info *info, int reconstructed)
{
    cli_plot p;
    char title[200];
    snprintf(title, sizeof title, "roughness spectrum %s%s", info->name,
             reconstructed ? " (RECONSTRUCTED, TM 852 Fig. 11)" : "");
    if (cli_plot_open(&p, path, 800, 500, title, "roughness")) return WR_EXIT_FAIL;
    fprintf(p.csv.fp, "f_Hz,level_dB_re_1um\n");
    for (int b = 0; b < bs->bands.n; b++)
        fprintf(p.csv.fp, "%g,%.4f\n", bs->bands.band[b].nominal_Hz, bs->level_dB[b]);
    fprintf(p.script, "set logscale x\nset xlabel '1/3-octave band (Hz)'\n"
                     "set ylabel 'roughness level (dB re 1 {/Symbol m}m)'\nset key top right\n"
                     "plot '%s' using 'f_Hz':'level_dB_re_1um' with linespoints lt 1 pt 7 title "
                     "'band level'\n", p.csv_name);
    return cli_plot_finish(&p, "roughness");
}

/* --plot of a synthesised series: r(t) over the samples written. */
static int plot_series(const char *path, const wr_rough_series *r, size_t n,
                       const wr_random_spectrum_info *info, uint32_t seed, int reconstructed)
{
    cli_plot p;
    char title[200];
    snprintf(title, sizeof title, "roughness synthesised from %s, seed %u%s", info->name, seed,
             reconstructed ? " (spectrum RECONSTRUCTED)" : "");
    if (cli_plot_open(&p, path, 900, 400, title, "roughness")) return WR_EXIT_FAIL;
    fprintf(p.csv.fp, "t_s,roughness_m\n");
    for (size_t i = 0; i < n; i++)
        fprintf(p.csv.fp, "%.17g,%.10e\n", (double)i / r->fs_Hz, r->r_m[i % r->n]);
    fprintf(p.script, "set xlabel 'time (ms)'\nset ylabel 'roughness ({/Symbol m}m, + = dip)'\n"
                     "set autoscale xfix\nunset key\n"
                     "plot '%s' using (1e3 * column('t_s')):(1e6 * column('roughness_m')) with "
                     "lines lt 1 lw 1\n", p.csv_name);
    return cli_plot_finish(&p, "roughness");
}

/* Commit the data and then its sidecar (if any); a failure of either fails the command. */
static int commit_both(wr_out *o, wr_out *meta, const char *cmd)
{
    if (cli_out_commit(o, cmd)) {
        if (meta) cli_out_abort(meta);
        return WR_EXIT_FAIL;
    }
    return meta && cli_out_commit(meta, cmd) ? WR_EXIT_FAIL : WR_EXIT_OK;
}

/* The options of --analyse (a measured profile's 1/3-octave wavelength spectrum). */
typedef struct analyse_opts {
    const char *file, *out, *average, *format, *plot;
    double lambda_min, lambda_max;
    int resample, json;
} analyse_opts;

static void analyse_json(FILE *f, const analyse_opts *a, const wr_rough_profile *pr,
                         const wr_profile_spectrum *ps)
{
    fprintf(f, "{\n  \"command\": \"roughness --analyse\",\n  \"file\": ");
    cli_json_str(f, a->file);
    fprintf(f, ",\n  \"lines\": %d,\n  \"samples\": %zu,\n  \"dx_m\": ", pr->n_lines, pr->n);
    cli_json_num(f, pr->dx_m);
    fprintf(f, ",\n  \"length_m\": ");
    cli_json_num(f, (double)pr->n * pr->dx_m);
    fprintf(f, ",\n  \"resampled\": %s,\n  \"max_interval_deviation\": ",
            pr->resampled ? "true" : "false");
    cli_json_num(f, pr->max_dev_rel);
    fprintf(f, ",\n  \"average\": ");
    cli_json_str(f, a->average);
    fprintf(f, ",\n  \"line_names\": [");
    for (int l = 0; l < pr->n_lines; l++) {
        fprintf(f, "%s", l ? ", " : "");
        cli_json_str(f, pr->name[l]);
    }
    fprintf(f, "],\n  \"line_rms_um\": [");
    for (int l = 0; l < pr->n_lines; l++) {
        fprintf(f, "%s", l ? ", " : "");
        cli_json_num(f, 1e6 * ps->rms_m[l]);
    }
    fprintf(f, "],\n  \"bands\": [");
    for (int b = 0; b < ps->n_bands; b++) {
        fprintf(f, "%s\n    {\"lambda_mm\": ", b ? "," : "");
        cli_json_num(f, 1e3 * ps->lambda_nominal_m[b]);
        fprintf(f, ", \"lambda_centre_mm\": ");
        cli_json_num(f, 1e3 * ps->lambda_centre_m[b]);
        fprintf(f, ", \"level_dB_re_1um\": ");
        cli_json_num(f, ps->level_dB_re_1um[b]);
        fprintf(f, ", \"lines_dB_re_1um\": [");
        for (int l = 0; l < ps->n_lines; l++) {
            fprintf(f, "%s", l ? ", " : "");
            cli_json_num(f, ps->line_dB_re_1um[l][b]);
        }
        fprintf(f, "]}");
    }
    fprintf(f, "\n  ],\n  \"spike_removal\": false\n}\n");
}

/* --plot of --analyse: every line's band levels and their average against wavelength. */
static int plot_analyse(const analyse_opts *a, const wr_rough_profile *pr,
                        const wr_profile_spectrum *ps)
{
    cli_plot p;
    char title[200];
    snprintf(title, sizeof title, "1/3-octave roughness spectrum of %.80s (%d line(s), %s "
             "average)", a->file, pr->n_lines, a->average);
    if (cli_plot_open(&p, a->plot, 800, 500, title, "roughness")) return WR_EXIT_FAIL;
    fprintf(p.csv.fp, "lambda_mm,level_dB_re_1um");
    for (int l = 0; l < pr->n_lines; l++) fprintf(p.csv.fp, ",%s_dB_re_1um", pr->name[l]);
    fputc('\n', p.csv.fp);
    for (int b = 0; b < ps->n_bands; b++) {
        fprintf(p.csv.fp, "%g,%.4f", 1e3 * ps->lambda_nominal_m[b], ps->level_dB_re_1um[b]);
        for (int l = 0; l < pr->n_lines; l++) fprintf(p.csv.fp, ",%.4f", ps->line_dB_re_1um[l][b]);
        fputc('\n', p.csv.fp);
    }
    fprintf(p.script, "set logscale x\nset xrange [*:*] reverse\nset autoscale xfix\nset xlabel 'wavelength (mm)'\n"
                     "set ylabel 'roughness level (dB re 1 {/Symbol m}m)'\nset key top right\n"
                     "plot '%s' using 'lambda_mm':'level_dB_re_1um' with linespoints lt 7 lw 3 "
                     "pt 7 title 'average'", p.csv_name);
    for (int l = 0; l < pr->n_lines; l++) { /* by column number: a name may be anything */
        fprintf(p.script, ", \\\n     '' using 1:%d with lines lt %d lw 1 noenhanced title ",
                3 + l, 1 + l % 6);
        cli_gp_str(p.script, pr->name[l]);
    }
    fprintf(p.script, "\n");
    return cli_plot_finish(&p, "roughness");
}

static int analyse_cmd(const char *name, const analyse_opts *a)
{
    wr_rough_load_params lp;
    wr_rough_load_params_default(&lp);
    lp.resample = a->resample;
    wr_profile_analysis_params pp;
    wr_profile_analysis_params_default(&pp);
    if (!isnan(a->lambda_min)) pp.lambda_min_m = a->lambda_min;
    if (!isnan(a->lambda_max)) pp.lambda_max_m = a->lambda_max;
    wr_error err = {0};
    int format;
    if (wr_profile_average_parse(a->average, &pp.average, &err) ||
        wr_profile_format_parse(a->format, &format, &err)) {
        cli_error(name, "--%s", err.msg);
        return WR_EXIT_USAGE;
    }
    wr_rough_profile *pr = NULL;
    int rc = wr_rough_profile_load(a->file, &lp, &pr, &err);
    wr_profile_spectrum ps;
    if (!rc) rc = wr_rough_profile_analyse(pr, &pp, &ps, &err);
    if (rc) {
        cli_error(name, "--analyse %s: %s", a->file, err.msg);
        wr_rough_profile_destroy(pr);
        return cli_exit_code(rc);
    }
    if ((!a->json || a->out) && wr_profile_spectrum_check(&ps, &err)) {
        cli_error(name, "--analyse %s: %s", a->file, err.msg);
        wr_rough_profile_destroy(pr);
        return WR_EXIT_USAGE;
    }
    fprintf(stderr, "wrsim roughness: %s: %d line(s), %zu samples at %.6g mm (%.6g m); %d bands "
            "%g .. %g mm, %s average\n", a->file, pr->n_lines, pr->n, 1e3 * pr->dx_m,
            (double)pr->n * pr->dx_m, ps.n_bands, 1e3 * ps.lambda_nominal_m[0],
            1e3 * ps.lambda_nominal_m[ps.n_bands - 1], a->average);
    if (pr->resampled)
        fprintf(stderr, "wrsim roughness: note: %s is not uniformly sampled (intervals up to %.3g "
                "%% off the mean): resampled onto the mean interval by a natural cubic spline\n",
                a->file, 100.0 * pr->max_dev_rel);
    rc = WR_EXIT_OK;
    if (!a->json || a->out) {
        wr_out o;
        if (cli_out_open(&o, a->out, name)) {
            wr_rough_profile_destroy(pr);
            return WR_EXIT_FAIL;
        }
        if (wr_profile_spectrum_write(o.fp, a->file, pr, &ps, pp.average, format, &err)) {
            cli_error(name, "%s", err.msg);
            cli_out_abort(&o);
            wr_rough_profile_destroy(pr);
            return WR_EXIT_FAIL;
        }
        if (cli_out_commit(&o, name)) rc = WR_EXIT_FAIL;
    }
    if (a->json && rc == WR_EXIT_OK) analyse_json(stdout, a, pr, &ps);
    if (rc == WR_EXIT_OK && a->plot) rc = plot_analyse(a, pr, &ps);
    wr_rough_profile_destroy(pr);
    return rc;
}

/* --bands: the band spectrum used (f_Hz,level_dB_re_1um) with its r.m.s. in the sidecar. */
static int bands_cmd(const char *name, const char *out, const char *plot,
                     const wr_band_spectrum *bs, const wr_random_spectrum_info *info,
                     int reconstructed)
{
    wr_out o, om;
    int meta = 0, rc;
    double rms250 = NAN, rmsall = NAN;
    wr_band_spectrum_rms(bs, 250.0, 1e9, &rms250, NULL);
    wr_band_spectrum_rms(bs, 0.0, 1e9, &rmsall, NULL);
    if (cli_out_open(&o, out, name)) return WR_EXIT_FAIL;
    if ((meta = cli_meta_open(&o, &om, name)) < 0) {
        cli_out_abort(&o);
        return WR_EXIT_FAIL;
    }
    fprintf(o.fp, "f_Hz,level_dB_re_1um\n");
    for (int b = 0; b < bs->bands.n; b++)
        fprintf(o.fp, "%g,%.4f\n", bs->bands.band[b].nominal_Hz, bs->level_dB[b]);
    if (meta) {
        meta_head(om.fp, "roughness --bands", info, reconstructed);
        fprintf(om.fp, ",\n  \"rms_250Hz_up_m\": ");
        cli_json_num(om.fp, rms250);
        fprintf(om.fp, ",\n  \"rms_all_bands_m\": ");
        cli_json_num(om.fp, rmsall);
        fprintf(om.fp, ",\n  \"bands_extrapolated\": %d,\n  \"columns\": "
                       "{\"f_Hz\": \"nominal 1/3-octave band centre\", \"level_dB_re_1um\": "
                       "\"band r.m.s. roughness, 20 log10(r_rms / 1 um)\"}\n}\n",
                info->n_extrapolated);
    }
    fprintf(stderr, "wrsim roughness: rms (bands >= 250 Hz) %.4g um, all bands %.4g um%s\n",
            rms250 * 1e6, rmsall * 1e6,
            info->n_extrapolated ? " (some bands extrapolated: end level held)" : "");
    rc = commit_both(&o, meta ? &om : NULL, name);
    if (!rc && plot) rc = plot_bands(plot, bs, info, reconstructed);
    return rc;
}

/* The series: t_s,roughness_m over n samples (0: one period), the provenance in the sidecar. */
static int series_cmd(const char *name, const char *out, const char *plot, const char *low,
                      const wr_band_spectrum *bs, const wr_random_spectrum_info *info,
                      const wr_synth_params *sp, size_t n, int reconstructed)
{
    wr_out o, om;
    int meta = 0, rc;
    wr_error err = {0};
    wr_rough_series *r = NULL;
    if ((rc = wr_rough_synth(bs, sp, &r, &err))) {
        cli_error(name, "%s", err.msg);
        return cli_exit_code(rc);
    }
    fprintf(stderr, "wrsim roughness: spectrum %s, seed %u, %zu lines, period %g s, fs %g Hz\n",
            info->name, sp->seed, r->nlines, r->period_s, r->fs_Hz);
    if (!n) n = r->n;
    if (cli_out_open(&o, out, name)) {
        wr_rough_series_destroy(r);
        return WR_EXIT_FAIL;
    }
    if ((meta = cli_meta_open(&o, &om, name)) < 0) {
        cli_out_abort(&o);
        wr_rough_series_destroy(r);
        return WR_EXIT_FAIL;
    }
    fprintf(o.fp, "t_s,roughness_m\n");
    for (size_t i = 0; i < n; i++)
        fprintf(o.fp, "%.17g,%.10e\n", (double)i / r->fs_Hz, r->r_m[i % r->n]);
    if (meta) {
        meta_head(om.fp, "roughness", info, reconstructed);
        fprintf(om.fp, ",\n  \"seed\": %u,\n  \"lines\": %zu,\n  \"low_mode\": ", sp->seed,
                r->nlines);
        cli_json_str(om.fp, low);
        const struct { const char *k; double v; } f[] = {{"df_Hz", sp->df_Hz}, {"fs_Hz", r->fs_Hz},
                                                          {"period_s", r->period_s},
                                                          {"duration_s", (double)n / r->fs_Hz}};
        for (size_t i = 0; i < sizeof f / sizeof *f; i++) {
            fprintf(om.fp, ",\n  \"%s\": ", f[i].k);
            cli_json_num(om.fp, f[i].v);
        }
        fprintf(om.fp, ",\n  \"columns\": {\"t_s\": \"time\", \"roughness_m\": \"roughness, "
                       "positive = dip\"}\n}\n");
    }
    rc = commit_both(&o, meta ? &om : NULL, name);
    if (!rc && plot) rc = plot_series(plot, r, n, info, sp->seed, reconstructed);
    wr_rough_series_destroy(r);
    return rc;
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "roughness", "--spectrum NAME|FILE.csv [options] | --analyse PROFILE.csv [options]",
    "Converts the spectrum to 1/3-octave frequency bands (--fmin..--fmax; wavelength-domain\n"
    "spectra at --speed, default the file's '# speed_m_s'), then synthesises one period\n"
    "T = 1/df of r(t) = sum_k A_k cos(2 pi k df t + phi_k), equal energy per line, phases\n"
    "uniform in (-pi, pi) from MT19937(--seed), sampled at --fs. Writes CSV t_s,roughness_m\n"
    "over --duration (the periodic series repeated; default one period). With --bands,\n"
    "writes the band spectrum used instead (f_Hz,level_dB_re_1um) and prints its r.m.s.\n"
    "over the bands >= 250 Hz and over all bands. CSVs start with their header row; written\n"
    "to FILE.csv, the provenance (spectrum, speed, seed, df, fs, r.m.s.) goes to a sidecar\n"
    "FILE.meta.json. --speed maps a wavelength spectrum, and also the paper's spectra,\n"
    "which are stated at their own speed: at twice the speed every band level moves up one\n"
    "octave (the same wavelengths). A frequency spectrum stating no speed refuses --speed. The paper's four spectra (tread-braked at 100 km/h,\n"
    "intermediate, corrugated at 140 km/h, extreme) are RECONSTRUCTED (model.md 5.4), not\n"
    "digitised from TM 852 Fig. 11. Built-in names: tread-braked, intermediate, corrugated,\n"
    "extreme, iso3095, cnossos-cast-iron, cnossos-composite, cnossos-disc, cnossos-rail; and\n"
    "any row of the CNOSSOS-EU tables as cnossos-rail:<id> or cnossos-wheel:<id>.\n"
    "With --analyse PROFILE.csv: the 1/3-octave wavelength spectrum of a measured profile\n"
    "(one or several lines as columns): each line detrended, Hann-windowed, analysed into\n"
    "bands of 1/lambda (2000 .. 0.8 mm, those the record resolves), averaged over the lines\n"
    "by energy; spikes are not removed. Written in the layout --spectrum FILE reads (or a\n"
    "CNOSSOS-EU row, --format cnossos), so a measured rail goes into random, study and\n"
    "emission. Sampling must be uniform within the rounding of the printed x (or --resample).",
    "  wrsim roughness --spectrum corrugated --duration 0.4 --seed 3 --out r.csv\n"
    "  wrsim roughness --spectrum iso3095 --speed 100km/h --bands\n"
    "  wrsim roughness --analyse rail.csv --out rail_spectrum.csv --json"};

int cli_roughness(int argc, char **argv)
{
    const char *spec = NULL, *out = NULL, *low = "keep";
    double speed = NAN, duration = NAN, fmin = 50, fmax = 5000;
    int bands = 0;
    analyse_opts an = {NULL, NULL, "energy", "spectrum", NULL, NAN, NAN, 0, 0};
    cli_synth so;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"spectrum", OPT_STRING, Q_NUMBER, &spec, "NAME|FILE.csv", "roughness spectrum (required): a built-in name or a spectrum CSV, or A+B+.. (e.g. cnossos-disc+iso3095: energy sum; +cnossos-filter-50kN-920mm: contact filter added in dB)", NULL});
    cli_opt_add(&s, (cli_opt){"speed", OPT_DOUBLE, Q_SPEED, &speed, "M/S", "train speed for wavelength-domain spectra (default: the file's speed)", NULL});
    cli_opt_add(&s, (cli_opt){"duration", OPT_DOUBLE, Q_TIME, &duration, "S", "length of the series written (default one period, 1/df)", NULL});
    cli_synth_options(&so, &s, 0);
    cli_opt_add(&s, (cli_opt){"low-mode", OPT_STRING, Q_NUMBER, &low, "keep|zero|redistribute", "lines below 50 Hz: keep (default), zero (TM 852 literal), redistribute", NULL});
    cli_opt_add(&s, (cli_opt){"fmin", OPT_DOUBLE, Q_FREQ, &fmin, "HZ", "lowest nominal band (default 50 Hz)", NULL});
    cli_opt_add(&s, (cli_opt){"fmax", OPT_DOUBLE, Q_FREQ, &fmax, "HZ", "highest nominal band (default 5000 Hz)", NULL});
    cli_opt_add(&s, (cli_opt){"bands", OPT_FLAG, Q_NUMBER, &bands, NULL, "write the band spectrum used and its r.m.s. instead of the series", NULL});
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv", "output file (default stdout)", NULL});
    cli_opt_add(&s, (cli_opt){"analyse", OPT_STRING, Q_NUMBER, &an.file, "PROFILE.csv", "instead of synthesising: the 1/3-octave wavelength spectrum of a measured profile (x_m or x_mm, then one column per line NAME_m, NAME_mm or NAME_um), per line and averaged (EN 15610 processing, docs/roughness.md section 6); writes it as --format", NULL});
    cli_opt_add(&s, (cli_opt){"lambda-min", OPT_DOUBLE, Q_LENGTH, &an.lambda_min, "M", "--analyse: shortest nominal band (default 0.8 mm; bands the record cannot resolve are left out)", NULL});
    cli_opt_add(&s, (cli_opt){"lambda-max", OPT_DOUBLE, Q_LENGTH, &an.lambda_max, "M", "--analyse: longest nominal band (default 2 m; a band needs 8 cycles at its longest wavelength in the record)", NULL});
    cli_opt_add(&s, (cli_opt){"average", OPT_STRING, Q_NUMBER, &an.average, "energy|level", "--analyse: average of the lines per band: energy (mean square; default) or level (mean dB)", NULL});
    cli_opt_add(&s, (cli_opt){"format", OPT_STRING, Q_NUMBER, &an.format, "spectrum|cnossos", "--analyse: write wavelength_m,level_dB_re_1um (what --spectrum FILE reads; default) or a CNOSSOS-EU roughness row (what emission --rail-roughness FILE.csv reads)", NULL});
    cli_opt_add(&s, (cli_opt){"resample", OPT_FLAG, Q_NUMBER, &an.resample, NULL, "--analyse: a profile not uniformly sampled is interpolated onto its mean interval (natural cubic spline) instead of refused", NULL});
    cli_plot_option(&s, &an.plot, "the band spectrum (--bands), the series, or (--analyse) each line's spectrum and their average");
    cli_opt_add(&s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &an.json, NULL, "--analyse: print the per-line and averaged bands as JSON on stdout (the CSV then only with --out)", NULL});
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (an.plot && (rc = cli_plot_check(an.plot, out, cmd.name))) return rc;
    static const char *const synth_only[] = {"spectrum", "speed", "duration", "seed", "fs", "df",
                                             "low-mode", "fmin", "fmax", "bands"};
    static const char *const analyse_only[] = {"lambda-min", "lambda-max", "average", "format",
                                               "resample", "json"};
    if (an.file) {
        for (size_t i = 0; i < sizeof synth_only / sizeof *synth_only; i++)
            if (cli_opt_given(&s, synth_only[i])) {
                cli_error(cmd.name, "--%s does not apply to --analyse (a measured profile is "
                             "analysed, not synthesised)", synth_only[i]);
                return WR_EXIT_USAGE;
            }
        an.out = out;
        if (an.json && out && !strcmp(out, "-")) {
            cli_error(cmd.name, "--json and --out - would both write to stdout: give --out "
                         "FILE.csv");
            return WR_EXIT_USAGE;
        }
        return analyse_cmd(cmd.name, &an);
    }
    for (size_t i = 0; i < sizeof analyse_only / sizeof *analyse_only; i++)
        if (cli_opt_given(&s, analyse_only[i])) {
            cli_error(cmd.name, "--%s applies to --analyse PROFILE.csv only", analyse_only[i]);
            return WR_EXIT_USAGE;
        }
    if (!spec) {
        cli_error(cmd.name, "--spectrum is required (a built-in name or a spectrum CSV)");
        return WR_EXIT_USAGE;
    }
    if ((rc = cli_synth_check(&so, cmd.name))) return rc;
    wr_synth_params sp = so.sp;
    wr_error err = {0};
    size_t n; /* samples written (0: one period) */
    if (wr_synth_low_parse(low, &sp.low_mode, &err) ||
        wr_rough_duration_samples(duration, sp.fs_Hz, &n, &err)) {
        cli_error(cmd.name, "--%s", err.msg);
        return WR_EXIT_USAGE;
    }
    wr_band_spectrum bs;
    wr_random_spectrum_info info;
    if ((rc = cli_random_spectrum(cmd.name, spec, speed, fmin, fmax, &bs, &info))) return rc;
    const int reconstructed = wr_random_spectrum_tm852(spec);
    return bands ? bands_cmd(cmd.name, out, an.plot, &bs, &info, reconstructed)
                 : series_cmd(cmd.name, out, an.plot, low, &bs, &info, &sp, n, reconstructed);
}
