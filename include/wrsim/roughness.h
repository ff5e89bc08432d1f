/*
 * wrsim/roughness.h: roughness time series: narrow-band random-phase synthesis from a band
 * spectrum (TM 852 section 4.1; model.md 8.2; docs/roughness.md) and loaded series, and their
 * use as a simulation input. Roughness spectra, band spectra, spectrum expressions and the
 * contact filter are in wrsim/roughness_spectrum.h (module spectra), included here so that
 * users of this header see them too.
 *
 * Levels are band r.m.s. roughness in dB re 1 um: L = 20 log10(r_rms / 1e-6 m) (EN 15610).
 * Inside the library everything is SI (m, Hz, m/s); names at the boundary carry units.
 *
 * Ownership: every object returned through an `out` pointer is owned by the caller and freed
 * by its _destroy function; destroy(NULL) is a no-op.
 *
 * Thread safety: loading and synthesis keep no state and are safe from any thread for
 * distinct outputs. wr_rough_synth plans an FFT: the library serialises its own FFTW planner
 * calls (OpenMP critical wr_fftw_planner), but an application planning FFTW itself on other
 * threads at the same time must serialise with it or call fftw_make_planner_thread_safe().
 */
#ifndef WRSIM_ROUGHNESS_H
#define WRSIM_ROUGHNESS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "wrsim/bands.h"
#include "wrsim/common.h"
#include "wrsim/roughness_input.h"
#include "wrsim/roughness_spectrum.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------- */
/* Synthesis (model.md 8.2; TM 852 4.1)                                                      */
/* ---------------------------------------------------------------------------------------- */

/* What to do with lines below low_cutoff_Hz (the 50 Hz band holds a 45 Hz line). */
typedef enum wr_synth_low {
    WR_SYNTH_LOW_KEEP = 0,       /* keep them: every band's energy exact (default) */
    WR_SYNTH_LOW_ZERO = 1,       /* set them to zero (TM 852 literal); band energy is lost */
    WR_SYNTH_LOW_REDISTRIBUTE = 2 /* zero them and share the band's energy over its other lines */
} wr_synth_low;

typedef struct wr_synth_params {
    double df_Hz;         /* line spacing; period T = 1/df. Default 5 Hz */
    double fs_Hz;         /* sampling rate; fs/df must be an integer N. Default 204800 Hz */
    uint32_t seed;        /* MT19937 seed (gsl_rng_mt19937; GSL maps 0 to 4357). Default 1 */
    int low_mode;         /* wr_synth_low. Default WR_SYNTH_LOW_KEEP */
    double low_cutoff_Hz; /* Default 50 Hz */
} wr_synth_params;

WR_API void wr_synth_params_default(wr_synth_params *p);
WR_API int wr_synth_params_check(const wr_synth_params *p, wr_error *err);

/* A uniformly sampled roughness series. Synthesised series are exactly periodic with period
 * period_s = n dt_s and also carry their lines; loaded series have nlines = 0. */
typedef struct wr_rough_series {
    size_t n;         /* number of samples (one period if periodic) */
    double *r_m;      /* r(t0 + i dt), m, positive = dip; owned */
    double t0_s;
    double dt_s;      /* 1/fs */
    double fs_Hz;
    double period_s;  /* n dt */
    int periodic;     /* 1 for synthesised series */
    uint32_t seed;
    double df_Hz;     /* line spacing (0 for a loaded series) */
    size_t nlines;    /* lines f_k = bin_k df, r = sum A_k cos(2 pi f_k t + phi_k) */
    double *f_Hz;     /* owned, nlines each */
    double *amp_m;
    double *phase_rad;
    size_t *bin;      /* DFT bin index of each line: f_k = bin_k df */
    double speed_m_s; /* a distance-sampled file: the speed x was converted at; else NAN */
    int resampled;      /* loaded with resample = 1 from a non-uniform record */
    double max_dev_rel; /* loaded: the largest |interval - mean interval| / mean interval */
} wr_rough_series;

/* Synthesise one period of r(t) from the band spectrum spec (levels dB re 1 um):
 *   R_b = 1e-6 * 10^(L_b/20) m, A_k = sqrt(2 R_b^2 / N_b) for the N_b lines f_k = k df
 *   with lower_b <= f_k < upper_b, phi_k ~ U(-pi, pi), r(t) = sum_k A_k cos(2 pi f_k t + phi_k),
 * evaluated by an inverse real FFT (FFTW c2r, FFTW_ESTIMATE). WR_EINVAL if
 * fs <= 2 f_upper(top band), or a band has no line. */
WR_API int wr_rough_synth(const wr_band_spectrum *spec, const wr_synth_params *p,
                   wr_rough_series **out, wr_error *err);

/* The low-frequency switch by name, as `wrsim roughness --low-mode` takes it: "keep",
 * "zero" or "redistribute" into *mode (wr_synth_low). WR_EINVAL otherwise ("low-mode X:
 * unknown (keep, zero or redistribute)"). */
WR_API int wr_synth_low_parse(const char *name, int *mode, wr_error *err);

/* The most samples of a series wrsim writes (`wrsim roughness --duration`): about 1.5 GB of
 * CSV. */
#define WR_ROUGH_MAX_WRITE_SAMPLES 5e7
/* The samples of duration_s of a series sampled at fs_Hz, as `wrsim roughness --duration`
 * writes them: llround(duration_s fs_Hz), at least 1; duration_s NAN: *n = 0 (one period,
 * the caller's). WR_EINVAL for a duration that is not positive and finite ("duration D s:
 * must be positive") or more than WR_ROUGH_MAX_WRITE_SAMPLES samples. */
WR_API int wr_rough_duration_samples(double duration_s, double fs_Hz, size_t *n, wr_error *err);

/* ---------------------------------------------------------------------------------------- */
/* Measured roughness: series, multi-line profiles (docs/roughness.md section 6)             */
/* ---------------------------------------------------------------------------------------- */

/* Reading a measured record. The abscissa (t_s, t_ms, x_m or x_mm) is uniform when every
 * interval d_i = a_i - a_{i-1} agrees with the mean interval h = (a_{n-1} - a_0) / (n - 1)
 * within the rounding of the printed numbers:
 *     |d_i - h| <= rel_tol h + e_i + e_{i-1} + (e_0 + e_{n-1}) / (n - 1),
 * e_i half a unit of the last digit a_i is written with (0.0002712669: 5e-11; 0.0003: 5e-5;
 * an exact 0: 0). An interval within rel_tol h of h needs no allowance; one that needs it
 * from numbers written to more than a quarter of the interval (e_i > h / 4: e.g. "0.001" at a
 * 1 mm step, whose trailing digits may have been dropped) cannot show whether the record is
 * uniform and is refused (resampled with resample = 1). A record that is not uniform is refused
 * naming its first offending line, or with resample = 1 interpolated onto the uniform grid
 * a_0 + i h, i = 0..n-1, by a natural cubic spline through every sample (GSL
 * gsl_interp_cspline); an interval longer than 2 h (a gap) is refused first, either way. */
typedef struct wr_rough_load_params {
    double speed_m_s; /* a distance record's train speed (t = x / V); NAN for a time record */
    double rel_tol;   /* interval tolerance beyond the printed rounding. Default 1e-6 */
    int resample;     /* 1: a non-uniform record is resampled (above); 0: refused. Default 0 */
} wr_rough_load_params;

WR_API void wr_rough_load_params_default(wr_rough_load_params *p);

/* Read a series "ABSCISSA,ROUGHNESS" ('#' comments allowed), ABSCISSA t_s or t_ms (time) or
 * x_m or x_mm (distance, converted to time at p->speed_m_s: t = x / V), ROUGHNESS roughness_m,
 * roughness_mm or roughness_um; at least 2 samples. speed_m_s is required (WR_EINVAL) for a
 * distance record and refused for a time record. Bad headers, values and sampling are
 * WR_EFORMAT naming the file and line. Input limits (line length, lines, bytes, binary data):
 * docs/bad-input.md. A resampled series has resampled = 1 and max_dev_rel its largest
 * |d_i - h| / h. */
WR_API int wr_rough_series_load_params(const char *path, const wr_rough_load_params *p,
                                       wr_rough_series **out, wr_error *err);
/* The same with resample = 0: wr_rough_series_load reads time records only (speed NAN). */
WR_API int wr_rough_series_load(const char *path, double rel_tol, wr_rough_series **out,
                         wr_error *err);
WR_API int wr_rough_series_load_speed(const char *path, double speed_m_s, double rel_tol,
                                      wr_rough_series **out, wr_error *err);
WR_API void wr_rough_series_destroy(wr_rough_series *s);

/* Borrow the series as a simulation input (samples, linear interpolation; periodic flag). */
WR_API void wr_rough_series_input(const wr_rough_series *s, wr_roughness_input *in);

/* A measured roughness profile: n_lines lines (lateral positions on the rail head, or wheel
 * circumferences) sampled at the same uniform positions x_i = x0 + i dx. CSV: first column
 * x_m or x_mm, then one column per line named NAME_m, NAME_mm or NAME_um (at most
 * WR_PROFILE_MAX_LINES; '#' comments allowed); the sampling rules of wr_rough_load_params
 * (speed_m_s unused). Values in m, positive = dip (the sign does not change a spectrum). */
#define WR_PROFILE_MAX_LINES 32
typedef struct wr_rough_profile {
    size_t n;                 /* samples per line */
    double x0_m, dx_m;        /* the uniform grid */
    int n_lines;
    char name[WR_PROFILE_MAX_LINES][48]; /* column names without the unit */
    double *r_m[WR_PROFILE_MAX_LINES];   /* n samples each, owned */
    int resampled;            /* see wr_rough_series */
    double max_dev_rel;
} wr_rough_profile;

WR_API int wr_rough_profile_load(const char *path, const wr_rough_load_params *p,
                                 wr_rough_profile **out, wr_error *err);
WR_API void wr_rough_profile_destroy(wr_rough_profile *prof);

/* The 1/3-octave wavelength spectrum of each line and of the profile (EN 15610's data
 * processing, the steps docs/roughness.md section 6 lists):
 *   1. per line, the least-squares straight line a + b x is subtracted;
 *   2. a Hann window over the whole line, w_i = 0.5 - 0.5 cos(2 pi i / n), and the one-sided
 *      energy-scaled DFT (wrsim/spectrum.h, fs = 1/dx in 1/m): bin mean-squares ms_k at the
 *      wavenumbers k / (n dx);
 *   3. band b (1/3-octave in wavenumber 1/lambda, IEC 61260 base 10: exact centre
 *      10^(j/10) 1/m, nominal wavelength the IEC label of 1000 / centre in mm, 2000 mm .. 0.8
 *      mm as the CNOSSOS tables) holds the bins in [lower, upper); L_b = 10 lg(ms_b / (1 um)^2);
 *   4. the profile's level per band is the energy average of its lines,
 *      L_b = 10 lg((1/N) sum_l 10^(L_b,l / 10)) (average = WR_PROFILE_AVERAGE_ENERGY), or the
 *      arithmetic mean of the levels (WR_PROFILE_AVERAGE_LEVEL).
 * A band is analysed when its lower wavenumber edge holds at least 8 cycles of the record
 * (lower >= 8 / (n dx)) and its upper edge is below the Nyquist wavenumber 1/(2 dx); the bands
 * within [lambda_min_m, lambda_max_m] (nominal labels) that are are returned, longest first.
 * Spikes and pits are not removed (EN 15610's spike removal is not implemented): give a record
 * that is already free of them. */
enum { WR_PROFILE_AVERAGE_ENERGY = 0, WR_PROFILE_AVERAGE_LEVEL = 1 };
typedef struct wr_profile_analysis_params {
    double lambda_min_m;  /* shortest nominal band. Default 0.8e-3 m */
    double lambda_max_m;  /* longest nominal band. Default 2 m */
    int average;          /* WR_PROFILE_AVERAGE_*. Default energy */
} wr_profile_analysis_params;
WR_API void wr_profile_analysis_params_default(wr_profile_analysis_params *p);

typedef struct wr_profile_spectrum {
    int n_bands, n_lines;
    double lambda_nominal_m[WR_MAX_BANDS];  /* band labels, longest first */
    double lambda_centre_m[WR_MAX_BANDS];   /* 1 / exact centre wavenumber */
    double level_dB_re_1um[WR_MAX_BANDS];   /* the profile's (averaged) level */
    double line_dB_re_1um[WR_PROFILE_MAX_LINES][WR_MAX_BANDS];
    double rms_m[WR_PROFILE_MAX_LINES];     /* each detrended line's r.m.s. (all wavelengths) */
} wr_profile_spectrum;

/* WR_EINVAL naming the parameter if a parameter is out of range or no band can be analysed
 * (the record too short or too coarse for [lambda_min, lambda_max]). */
WR_API int wr_rough_profile_analyse(const wr_rough_profile *prof,
                                    const wr_profile_analysis_params *p,
                                    wr_profile_spectrum *out, wr_error *err);
/* The analysed spectrum as a wavelength-domain roughness spectrum (wrsim/roughness_spectrum.h,
 * what --spectrum FILE reads), named name. */
WR_API int wr_profile_spectrum_to_spectrum(const wr_profile_spectrum *ps, const char *name,
                                           wr_rough_spectrum **out, wr_error *err);

/* The averages and the output formats by name, as `wrsim roughness --average` and `--format`
 * take them: "energy" | "level" (WR_PROFILE_AVERAGE_*), "spectrum" | "cnossos"
 * (WR_PROFILE_FORMAT_*). WR_EINVAL otherwise ("average X: unknown (energy or level)",
 * "format X: unknown (spectrum or cnossos)"). wr_profile_average_name: the name of an average. */
enum { WR_PROFILE_FORMAT_SPECTRUM = 0, WR_PROFILE_FORMAT_CNOSSOS = 1 };
WR_API int wr_profile_average_parse(const char *name, int *average, wr_error *err);
WR_API int wr_profile_format_parse(const char *name, int *format, wr_error *err);
WR_API const char *wr_profile_average_name(int average);

/* Every band of ps has a finite level (a file can be written): WR_EINVAL naming the first band
 * without one ("the 1.6 mm band has no level (a line of zeros, or exactly straight): nothing
 * written"). */
WR_API int wr_profile_spectrum_check(const wr_profile_spectrum *ps, wr_error *err);

/* Write the averaged spectrum ps of the profile pr read from file (the name the comments and
 * the CNOSSOS description give), analysed with average (WR_PROFILE_AVERAGE_*), to fp as
 * `wrsim roughness --analyse` writes it: format WR_PROFILE_FORMAT_SPECTRUM, comment lines then
 * wavelength_m,level_dB_re_1um (nominal band labels, %.4f levels; what a spectrum FILE.csv
 * reads), or WR_PROFILE_FORMAT_CNOSSOS, a CNOSSOS-EU rail roughness row (wrsim/noise.h
 * wr_cnossos_row_from_spectrum and wr_cnossos_row_write: what `emission --rail-roughness`
 * reads). Check ps first (wr_profile_spectrum_check): nothing is written for a band without a
 * level. wr_profile_spectrum_save: the same into path, written atomically (wrsim/atomic.h). */
WR_API int wr_profile_spectrum_write(FILE *fp, const char *file, const wr_rough_profile *pr,
                                     const wr_profile_spectrum *ps, int average, int format,
                                     wr_error *err);
WR_API int wr_profile_spectrum_save(const char *path, const char *file,
                                    const wr_rough_profile *pr, const wr_profile_spectrum *ps,
                                    int average, int format, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
