/*
 * wrsim/roughness.h: roughness spectra, their conversion to 1/3-octave frequency bands, and
 * narrow-band random-phase synthesis of a roughness time series (TM 852 section 4.1;
 * model.md sections 5, 6 and 8.2; docs/roughness.md).
 *
 * Levels are band r.m.s. roughness in dB re 1 um: L = 20 log10(r_rms / 1e-6 m) (EN 15610).
 * Inside the library everything is SI (m, Hz, m/s); names at the boundary carry units.
 *
 * Ownership: every object returned through an `out` pointer is owned by the caller and freed
 * by its _destroy function; destroy(NULL) is a no-op. Band spectra (wr_band_spectrum) are plain
 * values with a fixed capacity and need no freeing.
 *
 * Thread safety: loading, conversion and synthesis keep no state and are safe from any thread
 * for distinct outputs. wr_rough_synth plans an FFT: the library serialises its own FFTW planner
 * calls (OpenMP critical wr_fftw_planner), but an application planning FFTW itself on other
 * threads at the same time must serialise with it or call fftw_make_planner_thread_safe().
 * wr_rough_builtin_path reads $WRSIM_DATA: do not setenv() it while other threads call it.
 */
#ifndef WRSIM_ROUGHNESS_H
#define WRSIM_ROUGHNESS_H

#include <stddef.h>
#include <stdint.h>

#include "wrsim/bands.h"
#include "wrsim/common.h"
#include "wrsim/roughness_input.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------- */
/* Spectra as data                                                                           */
/* ---------------------------------------------------------------------------------------- */

typedef enum wr_rough_domain {
    WR_ROUGH_WAVELENGTH = 0, /* x = wavelength in m   (CSV header wavelength_m,level_dB_re_1um) */
    WR_ROUGH_FREQUENCY = 1   /* x = frequency in Hz   (CSV header f_Hz,level_dB_re_1um) */
} wr_rough_domain;

/* A tabulated roughness spectrum (points are band labels with band levels). */
typedef struct wr_rough_spectrum {
    int domain;              /* wr_rough_domain */
    size_t n;                /* number of points, >= 1 */
    double *x;               /* n abscissae, strictly ascending (m or Hz), owned */
    double *level_dB_re_1um; /* n band levels, owned */
    double speed_m_s;        /* from a "# speed_m_s: V" comment line, else NAN */
    int is_filter;           /* 1 if the second column is "filter_dB": a level change (dB) to
                                add to a roughness level, e.g. a CNOSSOS contact filter */
    char name[64];           /* file name without directory and ".csv" */
} wr_rough_spectrum;

/* Read a spectrum CSV: lines starting with '#' (and blank lines) are comments; the first
 * other line is the header, exactly "wavelength_m,level_dB_re_1um" or
 * "f_Hz,level_dB_re_1um" (or "...,filter_dB" for a filter, which sets is_filter); then one "x,level" pair per line. The abscissae must be finite,
 * positive and strictly monotonic (ascending or descending; stored ascending). Errors:
 * WR_EIO (cannot open), WR_EFORMAT (bad header, non-numeric/non-finite value, unsorted or
 * duplicate abscissa, no data) with the line number and the offending text in err. */
WR_API int wr_rough_spectrum_load(const char *path, wr_rough_spectrum **out, wr_error *err);
WR_API void wr_rough_spectrum_destroy(wr_rough_spectrum *s);

/* Built-in names: "tread-braked", "intermediate", "corrugated", "extreme" (TM 852 Fig. 11,
 * RECONSTRUCTED per model.md 5.4, frequency domain), "iso3095", "cnossos-cast-iron",
 * "cnossos-composite", "cnossos-disc", "cnossos-rail" (wavelength domain), and the CNOSSOS
 * Table G-3 contact filters "cnossos-filter-25kN-920mm", "cnossos-filter-50kN-920mm"
 * (wavelength domain, is_filter = 1). */
extern WR_API const char *const wr_rough_builtin_names[];
#define WR_ROUGH_NBUILTIN 11

/* The data directory: data_dir if not NULL/empty, else $WRSIM_DATA, else the installed
 * share/wrsim (if it holds roughness/), else the source tree's data/ (compile-time
 * WRSIM_DATA_DIR). Spectrum files live in <dir>/roughness/<name>.csv. Writes the path of the
 * built-in spectrum name into path (WR_EINVAL for an unknown name or a too-small buffer). */
WR_API int wr_rough_builtin_path(const char *name, const char *data_dir, char *path, size_t path_size,
                          wr_error *err);
/* wr_rough_builtin_path + wr_rough_spectrum_load. */
WR_API int wr_rough_spectrum_builtin(const char *name, const char *data_dir, wr_rough_spectrum **out,
                              wr_error *err);

/* ---------------------------------------------------------------------------------------- */
/* 1/3-octave frequency-band spectra                                                         */
/* ---------------------------------------------------------------------------------------- */

#define WR_BANDSPEC_MAX 64

/* Levels in consecutive fractional-octave frequency bands. */
typedef struct wr_band_spectrum {
    int nbands;
    wr_band bands[WR_BANDSPEC_MAX];
    double level_dB[WR_BANDSPEC_MAX]; /* dB re 1 um for roughness */
} wr_band_spectrum;

/* The spectrum s in the 1/3-octave bands with nominal centres fmin_Hz..fmax_Hz (e.g. 50..5000).
 * Wavelength domain: band b takes L(lambda_b), lambda_b = speed / f_centre(b) (f = V/lambda),
 *   L interpolated linearly in log lambda between the tabulated points.
 * Frequency domain (speed ignored, may be 0): a tabulated point within 2 % of the band's exact
 *   centre (i.e. a nominal label) gives the level directly; otherwise L is interpolated
 *   linearly in log f.
 * Outside the tabulated range the end level is held (constant extrapolation); the number of
 * bands that needed it goes to *n_extrapolated if not NULL. */
WR_API int wr_rough_to_bands(const wr_rough_spectrum *s, double speed_m_s, double fmin_Hz,
                      double fmax_Hz, wr_band_spectrum *out, int *n_extrapolated,
                      wr_error *err);

/* Incoherent (energy) sum, band by band: L = 10 log10(10^(La/10) + 10^(Lb/10)) (model.md 5.1).
 * a and b must have the same bands; out may alias a or b. */
WR_API int wr_band_spectrum_energy_sum(const wr_band_spectrum *a, const wr_band_spectrum *b,
                                wr_band_spectrum *out, wr_error *err);

/* s->level_dB[b] += d->level_dB[b] (apply a filter converted with wr_rough_to_bands at the
 * same speed); the bands must match. */
WR_API int wr_band_spectrum_add_dB(wr_band_spectrum *s, const wr_band_spectrum *d, wr_error *err);

/* r.m.s. over the bands whose NOMINAL centre lies in [fmin_Hz, fmax_Hz]:
 * r_rms = 1e-6 m * sqrt(sum_b 10^(L_b/10)). WR_EINVAL if no band is selected. */
WR_API int wr_band_spectrum_rms(const wr_band_spectrum *s, double fmin_Hz, double fmax_Hz,
                         double *rms_m, wr_error *err);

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
} wr_rough_series;

/* Synthesise one period of r(t) from the band spectrum spec (levels dB re 1 um):
 *   R_b = 1e-6 * 10^(L_b/20) m, A_k = sqrt(2 R_b^2 / N_b) for the N_b lines f_k = k df
 *   with lower_b <= f_k < upper_b, phi_k ~ U(-pi, pi), r(t) = sum_k A_k cos(2 pi f_k t + phi_k),
 * evaluated by an inverse real FFT (FFTW c2r, FFTW_ESTIMATE). WR_EINVAL if
 * fs <= 2 f_upper(top band), or a band has no line. */
WR_API int wr_rough_synth(const wr_band_spectrum *spec, const wr_synth_params *p,
                   wr_rough_series **out, wr_error *err);

/* Read a CSV "t_s,roughness_m" ('#' comments allowed). Sampling must be uniform: every
 * interval within rel_tol (e.g. 1e-6) of the mean interval; at least 2 samples. */
WR_API int wr_rough_series_load(const char *path, double rel_tol, wr_rough_series **out,
                         wr_error *err);
/* The same, also reading distance-sampled files: header t_s,roughness_m | t_s,roughness_um
 * (time) or x_m,roughness_m | x_m,roughness_um (distance, converted to time at speed_m_s:
 * t = x / V). speed_m_s is NAN for none: required (WR_EINVAL) for a distance-sampled file and
 * refused for a time-sampled one. A non-uniform abscissa is refused (WR_EFORMAT) naming its
 * line. Input limits (line length, lines, bytes, binary data): see docs/bad-input.md. */
WR_API int wr_rough_series_load_speed(const char *path, double speed_m_s, double rel_tol,
                                      wr_rough_series **out, wr_error *err);
WR_API void wr_rough_series_destroy(wr_rough_series *s);

/* Borrow the series as a simulation input (samples, linear interpolation; periodic flag). */
WR_API void wr_rough_series_input(const wr_rough_series *s, wr_roughness_input *in);

/* ---------------------------------------------------------------------------------------- */
/* Contact filter (model.md 6; optional, TM 852 applies none)                               */
/* ---------------------------------------------------------------------------------------- */

typedef struct wr_hertz_patch_params {
    double load_N;      /* W. Default 25 kN */
    double E_Pa;        /* Young's modulus of wheel and rail. Default 2.1e11 Pa */
    double poisson;     /* Default 0.3 */
    double R_x_m;       /* longitudinal radius (wheel rolling radius). Default 0.46 m */
    double R_y_m;       /* lateral radius (rail crown). Default 0.30 m */
} wr_hertz_patch_params;

WR_API void wr_hertz_patch_params_default(wr_hertz_patch_params *p);

/* Hertz contact patch: c = (3 W R_e / (4 E*))^(1/3), R_e = sqrt(R_x R_y), E* = E/(2(1-nu^2));
 * a = c (R_x/R_y)^(1/3) (longitudinal half-length), b = c^2/a. Any output may be NULL. */
WR_API int wr_hertz_patch(const wr_hertz_patch_params *p, double *a_m, double *b_m, double *c_m,
                   wr_error *err);

/* Band-averaged 1-D Hertz filter in dB for the band [lower_Hz, upper_Hz) at speed V:
 *   10 log10( (1/ln(k2/k1)) int_{k1}^{k2} |2 J1(k a)/(k a)|^2 d ln k ),  k = 2 pi f / V. */
WR_API int wr_contact_filter_band_dB(double lower_Hz, double upper_Hz, double speed_m_s,
                              double a_m, double *filter_dB, wr_error *err);

/* Apply the band-averaged 1-D filter to every band of s (in place). */
WR_API int wr_contact_filter_apply(wr_band_spectrum *s, double speed_m_s, double a_m, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
