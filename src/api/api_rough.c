/*
 * The binding interface's roughness studies (wrsim/api.h, "roughness, measured roughness,
 * decay"): `wrsim roughness` (a synthesised series, --bands, --analyse of a measured
 * profile), `wrsim random --roughness-file` (a measured series) and `--contact-filter`, and
 * `wrsim decay`, each the library routine the CLI calls (wr_rough_synth, wr_band_spectrum_rms,
 * wr_rough_profile_analyse and wr_profile_spectrum_save, wr_model_random_run,
 * wr_contact_filter_hertz_load, wr_track_decay_table) on the handle's settings, with the CLI's
 * refusals naming the settings (the CLI's option names without "--").
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim/api.h"
#include "api/api_internal.h"
#include "api/api_rough.h"

_Static_assert(WR_API_ANALYSE_COLS == 3 + WR_PROFILE_MAX_LINES, "analyse rows: 3 + lines");
_Static_assert(WR_API_LINE_NAME == sizeof(((wr_rough_profile *)0)->name[0]), "line names");

/* ---- the settings given and the CLI's rules ------------------------------------------------ */

static const struct { const char *name; unsigned bit; } GIVEN[] = {
    {"seed", WR_RANDOM_GIVEN_SEED}, {"fs", WR_RANDOM_GIVEN_FS}, {"df", WR_RANDOM_GIVEN_DF},
    {"realisations", WR_RANDOM_GIVEN_REALISATIONS}, {"tol-dB", WR_RANDOM_GIVEN_TOL},
    {"max-transient-periods", WR_RANDOM_GIVEN_MAX_TRANSIENT},
    {"transient", WR_RANDOM_GIVEN_TRANSIENT}, {"welch-segment", WR_RANDOM_GIVEN_WELCH},
    {"period", WR_RANDOM_GIVEN_PERIOD}, {"contact-filter", WR_RANDOM_GIVEN_CONTACT_FILTER}};
#define NGIVEN (sizeof GIVEN / sizeof *GIVEN)

unsigned wr_api_rough_given_bit(const char *name)
{
    for (size_t i = 0; name && i < NGIVEN; i++)
        if (!strcmp(name, GIVEN[i].name)) return GIVEN[i].bit;
    return 0;
}

int wr_api_rough_rules(const wr_api_rough *ro, const char *spectrum, int wheel_spectra,
                       int wheels_given, double duration_s, wr_error *err)
{
    wr_random_input in; /* the CLI's rules, the library's (wr_random_input_check) */
    wr_random_input_default(&in);
    in.spectrum = spectrum && spectrum[0];
    in.wheel_spectra = wheel_spectra;
    in.file = ro->file[0] ? ro->file : NULL;
    in.contact_filter = ro->contact_filter[0] ? ro->contact_filter : NULL;
    in.given = ro->given | (ro->contact_filter[0] ? WR_RANDOM_GIVEN_CONTACT_FILTER : 0u);
    in.duration_s = duration_s;
    in.wheels = wheels_given;
    return wr_random_input_check(&in, err);
}

int wr_api_rough_filter(const wr_api_rough *ro, wr_band_spectrum *bs, double load_N, double V,
                        wr_error *err)
{
    if (strcmp(ro->contact_filter, "hertz")) return WR_OK; /* none, or not given */
    if (!(V > 0))
        return wr_error_set(err, WR_EINVAL, "contact-filter hertz: needs a train speed (speed)");
    wr_error e = {0};
    if (wr_contact_filter_hertz_load(bs, load_N, V, NULL, &e))
        return wr_error_set(err, e.status, "contact-filter hertz: %s", e.msg);
    return WR_OK;
}

/* ---- random on a measured series --------------------------------------------------------- */

/* The file's series at train speed V, resampled if asked, periodic with period if given. */
static int file_series(const wr_api_rough *ro, double V, wr_rough_series **r, wr_error *err)
{
    wr_rough_load_params lp;
    wr_rough_load_params_default(&lp);
    lp.speed_m_s = V;
    lp.resample = ro->resample;
    wr_error e = {0};
    int rc = wr_rough_series_load_params(ro->file, &lp, r, &e);
    if (!rc && (ro->given & WR_RANDOM_GIVEN_PERIOD)) rc = wr_random_series_set_period(*r, ro->period_s, 1e-6, &e);
    return rc ? wr_error_set(err, rc, "roughness-file %s: %s", ro->file, e.msg) : WR_OK;
}

/* duration_s (NAN: none) as the CLI's: whole periods of a periodic series (at most
 * WR_RANDOM_MAX_ANALYSIS_PERIODS), else the record length simulated. */
static int file_duration(const wr_rough_series *r, double duration_s, wr_random_params *rp,
                         wr_error *err)
{
    if (isnan(duration_s)) return WR_OK;
    if (!(duration_s > 0 && isfinite(duration_s)))
        return wr_error_set(err, WR_EINVAL, "duration %g s: must be positive", duration_s);
    if (!r->periodic) {
        rp->record_s = duration_s;
        return WR_OK;
    }
    const double np = wr_random_analysis_periods(duration_s, r->period_s);
    if (np > WR_RANDOM_MAX_ANALYSIS_PERIODS)
        return wr_error_set(err, WR_EINVAL, "duration %g s: %.0f periods of %g s, more than the "
                            "%.0f analysed in one run", duration_s, np, r->period_s,
                            WR_RANDOM_MAX_ANALYSIS_PERIODS);
    rp->analysis_periods = np;
    return WR_OK;
}

/* wr_random_result_check, the library's welch_segment_s named as the setting. */
static int file_check(const wr_random_result *q, double W, wr_error *err)
{
    wr_error e = {0};
    int rc = wr_random_result_check(q, W, &e);
    if (!rc) return WR_OK;
    const char *p = strstr(e.msg, "welch_segment_s");
    if (!q->periodic && p)
        return wr_error_set(err, rc, "%.*swelch-segment%s", (int)(p - e.msg), e.msg,
                            p + strlen("welch_segment_s"));
    return wr_error_set(err, rc, "%s", e.msg);
}

int wr_api_rough_random_file(wr_api *a, wr_api_rough *ro, double V, double *values,
                             double *bands, int max_bands, int *nbands, wr_error *err)
{
    wr_api_random_settings rs;
    wr_rough_series *r = NULL;
    const wr_model *m = NULL;
    wr_random_result *res = calloc(1, sizeof *res);
    double delay = 0.0;
    wr_model_sleeper_passing sl;
    memset(&sl, 0, sizeof sl);
    int rc = res ? WR_OK : wr_error_set(err, WR_ENOMEM, "out of memory for a random result");
    if (rc || (rc = wr_api_random_settings_get(a, &rs, err)) ||
        (rc = file_series(ro, V, &r, err)) || (rc = file_duration(r, rs.duration_s, &rs.rp, err)) ||
        (rc = wr_api_model_get(a, V, &m, err)))
        goto done;
    const wr_rough_series *ws[1] = {r};
    if ((rc = wr_model_random_run(m, &rs.rp, NULL, ws, res, &delay, &sl, NULL, err)) ||
        (rc = file_check(res, wr_model_get_spec(m)->load_N[0], err)) ||
        (rc = wr_api_random_keep(a, res, NULL, 1, NAN, 0, r->speed_m_s, &delay, &sl, max_bands,
                                 err)))
        goto done;
    ro->from_file = 1;
    ro->distance = isfinite(r->speed_m_s);
    ro->resampled = r->resampled;
    ro->max_dev_rel = r->max_dev_rel;
    ro->welch_segments = res->periodic ? (double)NAN : (double)res->welch_segments;
    rc = wr_api_random_wheel(a, 0, values, bands, max_bands, nbands, err);
done:
    wr_rough_series_destroy(r);
    free(res);
    return rc;
}

int wr_api_random_from_file(wr_api *a) { return wr_api_rough_of(a)->file[0] != 0; }

static const char *const FILE_KEYS[] = {"distance_sampled", "resampled",
                                        "max_interval_deviation", "welch_segments"};

const char *wr_api_random_file_key(int i)
{
    return i >= 0 && i < (int)(sizeof FILE_KEYS / sizeof *FILE_KEYS) ? FILE_KEYS[i] : NULL;
}

int wr_api_random_file_info(wr_api *a, double *values, char *file, size_t cap, wr_error *err)
{
    const wr_api_rough *ro = wr_api_rough_of(a);
    if (!ro->from_file)
        return wr_error_set(err, WR_EINVAL, "random file info: the last random run on this "
                            "handle was not on a roughness-file");
    const double v[] = {ro->distance, ro->resampled, ro->max_dev_rel, ro->welch_segments};
    memcpy(values, v, sizeof v);
    if (file && cap) snprintf(file, cap, "%s", ro->file);
    return WR_OK;
}

/* ---- wrsim roughness: the series and --bands ---------------------------------------------- */

/* The spectrum's bands fmin..fmax at speed_m_s, checked, with the CLI's additions. */
static int spectrum_bands(const char *spectrum, double speed_m_s, double fmin_Hz,
                          double fmax_Hz, wr_band_spectrum *bs, wr_random_spectrum_info *info,
                          wr_error *err)
{
    wr_error e = {0};
    memset(info, 0, sizeof *info);
    int rc = wr_random_spectrum_bands(spectrum, NULL, speed_m_s, fmin_Hz, fmax_Hz, bs, info, &e);
    if (rc)
        return wr_error_set(err, rc, "%s%s", e.msg, info->needs_speed ? " (give speed M/S)" : "");
    if ((rc = wr_band_spectrum_check(bs, &e)))
        return wr_error_set(err, rc, "spectrum '%s': %s", spectrum, e.msg);
    return WR_OK;
}

/* n samples of the series of the handle's seed, fs and df into r_m. */
static int synth_into(wr_api *a, const char *spectrum, double speed_m_s, double fmin_Hz,
                      double fmax_Hz, const char *low_mode, size_t n, double *r_m,
                      wr_error *err)
{
    wr_api_random_settings rs;
    wr_band_spectrum bs;
    wr_random_spectrum_info info;
    wr_rough_series *r = NULL;
    int rc;
    if ((rc = wr_api_random_settings_get(a, &rs, err)) ||
        (low_mode && (rc = wr_synth_low_parse(low_mode, &rs.synth.low_mode, err))) ||
        (rc = spectrum_bands(spectrum, speed_m_s, fmin_Hz, fmax_Hz, &bs, &info, err)) ||
        (rc = wr_rough_synth(&bs, &rs.synth, &r, err)))
        return rc;
    for (size_t i = 0; i < n; i++) r_m[i] = r->r_m[i % r->n];
    wr_rough_series_destroy(r);
    return WR_OK;
}

int wr_api_roughness(wr_api *a, const char *spectrum, double speed_m_s, size_t n, double *r_m,
                     wr_error *err)
{
    return synth_into(a, spectrum, speed_m_s, 50, 5000, NULL, n, r_m, err);
}

int wr_api_roughness_synth(wr_api *a, const char *spectrum, double speed_m_s, double fmin_Hz,
                           double fmax_Hz, const char *low_mode, double duration_s,
                           double *r_m, size_t cap, size_t *n, wr_error *err)
{
    wr_api_random_settings rs;
    int rc = wr_api_random_settings_get(a, &rs, err);
    if (rc || (rc = wr_rough_duration_samples(duration_s, rs.synth.fs_Hz, n, err))) return rc;
    if (!*n) *n = (size_t)llround(rs.synth.fs_Hz / rs.synth.df_Hz); /* one period */
    if (!r_m) return WR_OK;
    if (cap < *n)
        return wr_error_set(err, WR_EINVAL, "roughness: %zu samples, room for %zu", *n, cap);
    return synth_into(a, spectrum, speed_m_s, fmin_Hz, fmax_Hz, low_mode, *n, r_m, err);
}

static const char *const BANDS_KEYS[] = {"rms_250Hz_up_m", "rms_all_bands_m",
                                         "bands_extrapolated", "speed_m_s",
                                         "reconstructed_tm852_spectrum"};

const char *wr_api_roughness_bands_key(int i)
{
    return i >= 0 && i < (int)(sizeof BANDS_KEYS / sizeof *BANDS_KEYS) ? BANDS_KEYS[i] : NULL;
}

int wr_api_roughness_bands(wr_api *a, const char *spectrum, double speed_m_s, double fmin_Hz,
                           double fmax_Hz, double *bands, int max_bands, int *n_bands,
                           double *values, char *name, size_t name_cap, wr_error *err)
{
    (void)a; /* no setting of the handle is used: the spectrum alone */
    wr_band_spectrum bs;
    wr_random_spectrum_info info;
    double rms250 = NAN, rmsall = NAN;
    int rc = spectrum_bands(spectrum, speed_m_s, fmin_Hz, fmax_Hz, &bs, &info, err);
    if (rc) return rc;
    *n_bands = bs.bands.n;
    if (bs.bands.n > max_bands)
        return wr_error_set(err, WR_EINVAL, "%d bands, room for %d", bs.bands.n, max_bands);
    wr_band_spectrum_rms(&bs, 250.0, 1e9, &rms250, NULL); /* NAN when no band is selected */
    wr_band_spectrum_rms(&bs, 0.0, 1e9, &rmsall, NULL);
    for (int b = 0; b < bs.bands.n; b++) {
        bands[2 * b] = bs.bands.band[b].nominal_Hz;
        bands[2 * b + 1] = bs.level_dB[b];
    }
    const double v[] = {rms250, rmsall, info.n_extrapolated, info.speed_m_s,
                        wr_random_spectrum_tm852(spectrum)};
    memcpy(values, v, sizeof v);
    if (name && name_cap) snprintf(name, name_cap, "%s", info.name);
    return WR_OK;
}

/* ---- wrsim roughness --analyse --------------------------------------------------------------- */

static const char *const ANALYSE_KEYS[] = {"lines", "samples", "dx_m", "length_m", "resampled",
                                           "max_interval_deviation"};

const char *wr_api_roughness_analyse_key(int i)
{
    return i >= 0 && i < (int)(sizeof ANALYSE_KEYS / sizeof *ANALYSE_KEYS) ? ANALYSE_KEYS[i]
                                                                           : NULL;
}

/* The analysis of pr into the caller's arrays (analyse's layout). */
static void analyse_out(const wr_rough_profile *pr, const wr_profile_spectrum *ps,
                        double *values, double *bands, double *line_rms_m, char *line_names)
{
    const double v[] = {pr->n_lines, (double)pr->n, pr->dx_m, (double)pr->n * pr->dx_m,
                        pr->resampled, pr->max_dev_rel};
    memcpy(values, v, sizeof v);
    for (int b = 0; b < ps->n_bands; b++) {
        double *row = bands + (size_t)b * WR_API_ANALYSE_COLS;
        row[0] = ps->lambda_nominal_m[b];
        row[1] = ps->lambda_centre_m[b];
        row[2] = ps->level_dB_re_1um[b];
        for (int l = 0; l < WR_PROFILE_MAX_LINES; l++)
            row[3 + l] = l < pr->n_lines ? ps->line_dB_re_1um[l][b] : (double)NAN;
    }
    for (int l = 0; l < pr->n_lines; l++) {
        if (line_rms_m) line_rms_m[l] = ps->rms_m[l];
        if (line_names) memcpy(line_names + (size_t)l * WR_API_LINE_NAME, pr->name[l],
                               WR_API_LINE_NAME);
    }
}

int wr_api_roughness_analyse(wr_api *a, const char *file, double lambda_min_m,
                             double lambda_max_m, const char *average, const char *format,
                             int resample, const char *save, double *values, double *bands,
                             int max_bands, int *n_bands, double *line_rms_m, char *line_names,
                             wr_error *err)
{
    (void)a; /* the profile and the arguments alone */
    wr_rough_load_params lp;
    wr_rough_load_params_default(&lp);
    lp.resample = resample != 0;
    wr_profile_analysis_params pp;
    wr_profile_analysis_params_default(&pp);
    if (!isnan(lambda_min_m)) pp.lambda_min_m = lambda_min_m;
    if (!isnan(lambda_max_m)) pp.lambda_max_m = lambda_max_m;
    int fmt = WR_PROFILE_FORMAT_SPECTRUM, rc;
    if ((average && (rc = wr_profile_average_parse(average, &pp.average, err))) ||
        (format && (rc = wr_profile_format_parse(format, &fmt, err))))
        return rc;
    if (!file) return wr_error_set(err, WR_EINVAL, "analyse: no profile file");
    wr_rough_profile *pr = NULL;
    wr_profile_spectrum *ps = malloc(sizeof *ps);
    wr_error e = {0};
    if (!ps) return wr_error_set(err, WR_ENOMEM, "out of memory for a profile spectrum");
    if ((rc = wr_rough_profile_load(file, &lp, &pr, &e)) ||
        (rc = wr_rough_profile_analyse(pr, &pp, ps, &e))) {
        rc = wr_error_set(err, rc, "analyse %s: %s", file, e.msg);
        goto done;
    }
    *n_bands = ps->n_bands;
    if (ps->n_bands > max_bands) {
        rc = wr_error_set(err, WR_EINVAL, "%d bands, room for %d", ps->n_bands, max_bands);
        goto done;
    }
    if (save && (rc = wr_profile_spectrum_check(ps, &e))) { /* the CLI's words: nothing written */
        rc = wr_error_set(err, rc, "analyse %s: %s", file, e.msg);
        goto done;
    }
    if (save && (rc = wr_profile_spectrum_save(save, file, pr, ps, pp.average, fmt, err))) goto done;
    analyse_out(pr, ps, values, bands, line_rms_m, line_names);
done:
    wr_rough_profile_destroy(pr);
    free(ps);
    return rc;
}

/* ---- wrsim decay ------------------------------------------------------------------------------ */

int wr_api_decay(wr_api *a, double fmin_Hz, double fmax_Hz, double step_m,
                 double max_distance_m, double points_per_band, double *rows, int max_bands,
                 int *n_bands, double *force_position_m, wr_error *err)
{
    wr_track_spec ts;
    wr_decay_params dp;
    wr_decay_params_default(&dp);
    int rc = wr_api_track_spec_get(a, &ts, err);
    if (rc) return rc;
    if (strcmp(ts.model, "continuous") && strcmp(ts.model, "discrete") && strcmp(ts.model, "finite"))
        return wr_error_set(err, WR_EINVAL, "track %s: the decay rate needs an exact track with "
                            "transfer receptances (continuous, discrete or finite)", ts.model);
    if (!isnan(step_m)) dp.step_m = step_m;
    if (!isnan(max_distance_m)) dp.max_m = max_distance_m;
    if (!isnan(points_per_band)) {
        if (!(points_per_band == floor(points_per_band) && fabs(points_per_band) <= 1e6))
            return wr_error_set(err, WR_EINVAL, "points-per-band %g: must be an integer",
                                points_per_band);
        dp.points_per_band = (int)points_per_band;
    }
    wr_track_model tm;
    tm.finite = NULL;
    wr_decay_table *t = malloc(sizeof *t);
    if (!t) return wr_error_set(err, WR_ENOMEM, "out of memory for a decay table");
    if (!(rc = wr_track_spec_exact(&ts, &tm, err)))
        rc = wr_track_decay_table(&tm, fmin_Hz, fmax_Hz, &dp, t, err);
    wr_finite_track_destroy(tm.finite);
    if (!rc) {
        *n_bands = t->n;
        *force_position_m = t->force_position_m;
        if (t->n > max_bands)
            rc = wr_error_set(err, WR_EINVAL, "%d bands, room for %d", t->n, max_bands);
    }
    for (int i = 0; !rc && i < t->n; i++) {
        const double r[4] = {t->f_Hz[i], t->wave_dB_m[i], t->sum_dB_m[i], t->reach_m[i]};
        memcpy(rows + 4 * (size_t)i, r, sizeof r);
    }
    free(t);
    return rc;
}
