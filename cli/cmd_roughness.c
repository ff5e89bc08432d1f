/* wrsim roughness: a random-phase roughness series (or its band spectrum) from a spectrum. */
#include <math.h>
#include <string.h>

#include "random_cli.h"

const char wr_cli_roughness_summary[] =
    "random-phase roughness time series from a 1/3-octave spectrum (TM 852 §4.1)";

/* The opening fields of a sidecar FILE.meta.json (the object is left open). */
static void meta_head(FILE *f, const char *what, const wr_random_spectrum_info *info,
                      int reconstructed)
{
    fprintf(f, "{\n  \"command\": ");
    wr_json_str(f, what);
    fprintf(f, ",\n  \"wrsim_version\": ");
    wr_json_str(f, WRSIM_VERSION);
    fprintf(f, ",\n  \"spectrum\": ");
    wr_json_str(f, info->name);
    fprintf(f, ",\n  \"speed_m_s\": ");
    wr_json_num(f, info->speed_m_s);
    fprintf(f, ",\n  \"reconstructed_tm852_spectrum\": %s", reconstructed ? "true" : "false");
    if (reconstructed)
        fprintf(f, ",\n  \"note\": \"the paper's Fig. 11 spectra are RECONSTRUCTED (model.md "
                   "5.4), not digitised from TM 852\"");
}

/* Commit the data and then its sidecar (if any); a failure of either fails the command. */
static int commit_both(wr_out *o, wr_out *meta, const char *cmd)
{
    if (wr_out_commit(o, cmd)) {
        if (meta) wr_out_abort(meta);
        return WR_EXIT_FAIL;
    }
    return meta && wr_out_commit(meta, cmd) ? WR_EXIT_FAIL : WR_EXIT_OK;
}

int wr_cli_roughness(int argc, char **argv)
{
    static const wr_cmd cmd = {
        "roughness", "--spectrum NAME|FILE.csv [options]",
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
        "extreme, iso3095, cnossos-cast-iron, cnossos-composite, cnossos-disc, cnossos-rail.",
        "  wrsim roughness --spectrum corrugated --duration 0.4 --seed 3 --out r.csv\n"
        "  wrsim roughness --spectrum iso3095 --speed 100km/h --bands"};
    const char *spec = NULL, *out = NULL, *low = "keep";
    double speed = NAN, duration = NAN, fmin = 50, fmax = 5000;
    int bands = 0;
    wr_cli_synth so;
    wr_optset s = {0};
    wr_opt_add(&s, (wr_opt){"spectrum", OPT_STRING, Q_NUMBER, &spec, "NAME|FILE.csv", "roughness spectrum (required): a built-in name or a spectrum CSV, or A+B+.. (e.g. cnossos-disc+iso3095: energy sum; +cnossos-filter-50kN-920mm: contact filter added in dB)", NULL});
    wr_opt_add(&s, (wr_opt){"speed", OPT_DOUBLE, Q_SPEED, &speed, "M/S", "train speed for wavelength-domain spectra (default: the file's speed)", NULL});
    wr_opt_add(&s, (wr_opt){"duration", OPT_DOUBLE, Q_TIME, &duration, "S", "length of the series written (default one period, 1/df)", NULL});
    wr_cli_synth_options(&so, &s, 0);
    wr_opt_add(&s, (wr_opt){"low-mode", OPT_STRING, Q_NUMBER, &low, "keep|zero|redistribute", "lines below 50 Hz: keep (default), zero (TM 852 literal), redistribute", NULL});
    wr_opt_add(&s, (wr_opt){"fmin", OPT_DOUBLE, Q_FREQ, &fmin, "HZ", "lowest nominal band (default 50 Hz)", NULL});
    wr_opt_add(&s, (wr_opt){"fmax", OPT_DOUBLE, Q_FREQ, &fmax, "HZ", "highest nominal band (default 5000 Hz)", NULL});
    wr_opt_add(&s, (wr_opt){"bands", OPT_FLAG, Q_NUMBER, &bands, NULL, "write the band spectrum used and its r.m.s. instead of the series", NULL});
    wr_opt_add(&s, (wr_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv", "output file (default stdout)", NULL});
    int ex, rc = wr_cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (!spec) {
        wr_cli_error(cmd.name, "--spectrum is required (a built-in name or a spectrum CSV)");
        return WR_EXIT_USAGE;
    }
    if ((rc = wr_cli_synth_check(&so, cmd.name))) return rc;
    wr_synth_params sp = so.sp;
    if (!strcmp(low, "keep")) sp.low_mode = WR_SYNTH_LOW_KEEP;
    else if (!strcmp(low, "zero")) sp.low_mode = WR_SYNTH_LOW_ZERO;
    else if (!strcmp(low, "redistribute")) sp.low_mode = WR_SYNTH_LOW_REDISTRIBUTE;
    else {
        wr_cli_error(cmd.name, "--low-mode %s: unknown (keep, zero or redistribute)", low);
        return WR_EXIT_USAGE;
    }
    if (!isnan(duration) && !(duration > 0 && isfinite(duration))) {
        wr_cli_error(cmd.name, "--duration %g s: must be positive", duration);
        return WR_EXIT_USAGE;
    }
    if (!isnan(duration) && duration * sp.fs_Hz > 5e7) {
        wr_cli_error(cmd.name, "--duration %g s: %.3g samples at %g Hz, more than the 5e7 (about "
                     "1.5 GB of CSV) wrsim writes", duration, duration * sp.fs_Hz, sp.fs_Hz);
        return WR_EXIT_USAGE;
    }
    wr_band_spectrum bs;
    wr_random_spectrum_info info;
    wr_error err = {0};
    if ((rc = wr_cli_random_spectrum(cmd.name, spec, speed, fmin, fmax, &bs, &info))) return rc;
    const int reconstructed = wr_random_spectrum_tm852(spec);
    wr_out o, om;
    int meta = 0;
    if (bands) {
        double rms250 = NAN, rmsall = NAN;
        wr_band_spectrum_rms(&bs, 250.0, 1e9, &rms250, NULL);
        wr_band_spectrum_rms(&bs, 0.0, 1e9, &rmsall, NULL);
        if (wr_out_open(&o, out, cmd.name)) return WR_EXIT_FAIL;
        if ((meta = wr_cli_meta_open(&o, &om, cmd.name)) < 0) {
            wr_out_abort(&o);
            return WR_EXIT_FAIL;
        }
        fprintf(o.fp, "f_Hz,level_dB_re_1um\n");
        for (int b = 0; b < bs.bands.n; b++)
            fprintf(o.fp, "%g,%.4f\n", bs.bands.band[b].nominal_Hz, bs.level_dB[b]);
        if (meta) {
            meta_head(om.fp, "roughness --bands", &info, reconstructed);
            fprintf(om.fp, ",\n  \"rms_250Hz_up_m\": ");
            wr_json_num(om.fp, rms250);
            fprintf(om.fp, ",\n  \"rms_all_bands_m\": ");
            wr_json_num(om.fp, rmsall);
            fprintf(om.fp, ",\n  \"bands_extrapolated\": %d,\n  \"columns\": "
                           "{\"f_Hz\": \"nominal 1/3-octave band centre\", \"level_dB_re_1um\": "
                           "\"band r.m.s. roughness, 20 log10(r_rms / 1 um)\"}\n}\n",
                    info.n_extrapolated);
        }
        fprintf(stderr, "wrsim roughness: rms (bands >= 250 Hz) %.4g um, all bands %.4g um%s\n",
                rms250 * 1e6, rmsall * 1e6,
                info.n_extrapolated ? " (some bands extrapolated: end level held)" : "");
        return commit_both(&o, meta ? &om : NULL, cmd.name);
    }
    wr_rough_series *r = NULL;
    if ((rc = wr_rough_synth(&bs, &sp, &r, &err))) {
        wr_cli_error(cmd.name, "%s", err.msg);
        return wr_cli_exit_code(rc);
    }
    fprintf(stderr, "wrsim roughness: spectrum %s, seed %u, %zu lines, period %g s, fs %g Hz\n",
            info.name, sp.seed, r->nlines, r->period_s, r->fs_Hz);
    size_t n = isnan(duration) ? r->n : (size_t)llround(duration * r->fs_Hz);
    if (n < 1) n = 1;
    if (wr_out_open(&o, out, cmd.name)) {
        wr_rough_series_destroy(r);
        return WR_EXIT_FAIL;
    }
    if ((meta = wr_cli_meta_open(&o, &om, cmd.name)) < 0) {
        wr_out_abort(&o);
        wr_rough_series_destroy(r);
        return WR_EXIT_FAIL;
    }
    fprintf(o.fp, "t_s,roughness_m\n");
    for (size_t i = 0; i < n; i++)
        fprintf(o.fp, "%.17g,%.10e\n", (double)i / r->fs_Hz, r->r_m[i % r->n]);
    if (meta) {
        meta_head(om.fp, "roughness", &info, reconstructed);
        fprintf(om.fp, ",\n  \"seed\": %u,\n  \"lines\": %zu,\n  \"low_mode\": ", sp.seed,
                r->nlines);
        wr_json_str(om.fp, low);
        const struct { const char *k; double v; } f[] = {{"df_Hz", sp.df_Hz}, {"fs_Hz", r->fs_Hz},
                                                          {"period_s", r->period_s},
                                                          {"duration_s", (double)n / r->fs_Hz}};
        for (size_t i = 0; i < sizeof f / sizeof *f; i++) {
            fprintf(om.fp, ",\n  \"%s\": ", f[i].k);
            wr_json_num(om.fp, f[i].v);
        }
        fprintf(om.fp, ",\n  \"columns\": {\"t_s\": \"time\", \"roughness_m\": \"roughness, "
                       "positive = dip\"}\n}\n");
    }
    wr_rough_series_destroy(r);
    return commit_both(&o, meta ? &om : NULL, cmd.name);
}
