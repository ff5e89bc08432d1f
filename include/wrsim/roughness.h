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

#ifdef __cplusplus
}
#endif
#endif
