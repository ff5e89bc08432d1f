/*
 * api/api_rough.h: the binding interface's measured roughness (src/api/api_rough.c): the
 * settings of `wrsim random --roughness-file` and `--contact-filter`, kept on the handle in a
 * wr_api_rough (a member of the handle's private struct, src/api/api.c), the CLI's rules for
 * them, and what api_rough.c takes from api.c. The studies run on the handle's model and
 * settings exactly as the studies of api.c do.
 */
#ifndef WRSIM_API_ROUGH_H
#define WRSIM_API_ROUGH_H

#include "wrsim.h"

#define WR_API_ROUGH_PATH_MAX 4096

/* The settings of a random study on a measured series (the CLI's names) and what the last
 * random run on a file read. */
typedef struct wr_api_rough {
    char file[WR_API_ROUGH_PATH_MAX]; /* roughness-file ("": a synthesised spectrum) */
    char contact_filter[16];          /* contact-filter: none | hertz ("": not given) */
    int resample;                     /* resample (0/1) */
    double period_s;                  /* period, when given */
    unsigned given;                   /* the settings given (wr_api_rough_given_bit) */
    /* the last random run: from a file, and the file's sampling and analysis */
    int from_file, distance, resampled;
    double max_dev_rel, welch_segments;
} wr_api_rough;

/* The WR_RANDOM_GIVEN_* bit of a setting (seed, fs, df, realisations, tol-dB,
 * max-transient-periods, transient, welch-segment, period, contact-filter), else 0: api.c's
 * wr_api_set records it. */
unsigned wr_api_rough_given_bit(const char *name);

/* The rules of the random input (wr_random_input_check, the CLI's) for the handle's settings
 * and the study's spectrum argument (NULL or "" when none): wheel_spectra, rail-spectrum or
 * wheel-spectrum set; duration_s the duration setting (NAN: none). */
int wr_api_rough_rules(const wr_api_rough *ro, const char *spectrum, int wheel_spectra,
                       int wheels_given, double duration_s, wr_error *err);

/* The contact filter of the settings on the band spectrum bs of a wheel at load_N and train
 * speed V (m/s; NAN: none): nothing for none or not given, else wr_contact_filter_hertz_load. */
int wr_api_rough_filter(const wr_api_rough *ro, wr_band_spectrum *bs, double load_N, double V,
                        wr_error *err);

/* wr_api_random on the roughness-file setting at train speed V (a distance record's; NAN:
 * none): the series loaded (resample, period), analysed as the CLI's (duration, transient,
 * welch-segment, tol-dB), run on the handle's model (wr_model_random_run), checked, kept. */
int wr_api_rough_random_file(wr_api *a, wr_api_rough *ro, double V, double *values,
                             double *bands, int max_bands, int *nbands, wr_error *err);

/* ---- from src/api/api.c ------------------------------------------------------------------ */

/* The handle's measured-roughness settings. */
wr_api_rough *wr_api_rough_of(wr_api *a);

/* The track spec of the settings (track, its parameters and text parameters), unbuilt. */
int wr_api_track_spec_get(const wr_api *a, wr_track_spec *ts, wr_error *err);

/* Keep a random run's results on the handle (wr_api_random_wheel reads them): res[j] wheel j
 * of the seed's realisation of the handle's built model, st[j] their spreads over nreal
 * realisations (NULL: one), seed (NAN: a measured record), tm852 (reconstructed spectrum),
 * the speed (m/s, NAN: none), delay_s[j] and sl[j] every wheel's; WR_EINVAL for more bands
 * than max_bands. */
int wr_api_random_keep(wr_api *a, const wr_random_result *res, const wr_random_stats *st,
                       int nreal, double seed, int tm852, double speed_m_s,
                       const double *delay_s, const wr_model_sleeper_passing *sl,
                       int max_bands, wr_error *err);

#endif
