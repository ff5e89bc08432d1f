/*
 * wrsim/spectrum.h: fractional-octave band analysis of uniformly sampled time series
 * (model.md 8.3; docs/roughness.md).
 *
 * DFT (FFTW r2c, unnormalised): X_k = sum_{n=0}^{N-1} w_n x_n e^{-2 pi i k n / N}, f_k = k fs/N.
 * Bin mean-square (one-sided, energy-scaled):
 *     ms_k = 2 |X_k|^2 / (N S2),  0 < k < N/2;   ms_k = |X_k|^2 / (N S2),  k = 0 and k = N/2,
 * with S2 = sum_n w_n^2 (S2 = N for the rectangular window, giving 2|X_k|^2/N^2).
 * Band mean-square: sum of ms_k over lower <= f_k < upper. Level: 10 log10(ms / ref^2).
 *
 * Rectangular window: one DFT over the whole record, which must hold exactly nfft samples
 * (an integer number of periods of periodic data: then there is no leakage and the result is
 * exact). Hann window (Welch): segments of nfft samples with 50 % overlap, averaged; samples
 * after the last whole segment are ignored.
 *
 * An analysis object owns its FFTW plan and work space: create once, execute many times;
 * execute never allocates. Not thread-safe per object (use one object per thread); creating
 * and destroying objects from several threads is safe (the FFTW planner calls are serialised).
 */
#ifndef WRSIM_SPECTRUM_H
#define WRSIM_SPECTRUM_H

#include <stddef.h>

#include "wrsim/bands.h"
#include "wrsim/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wr_window {
    WR_WINDOW_RECT = 0, /* periodic data, record = nfft samples */
    WR_WINDOW_HANN = 1  /* Welch, periodic Hann w_n = 0.5 - 0.5 cos(2 pi n / N), 50 % overlap */
} wr_window;

typedef struct wr_analysis_params {
    size_t nfft;      /* DFT / segment length N, >= 2 */
    double fs_Hz;     /* sampling rate */
    int window;       /* wr_window. Default WR_WINDOW_RECT */
    int remove_mean;  /* subtract the record (rect) or segment (Hann) mean first. Default 1 */
    wr_band_set bands; /* bands to report, 0..WR_MAX_BANDS of them */
} wr_analysis_params;

/* nfft and fs given; rectangular window, mean removed, the 21 TM 852 bands (50..5000 Hz). */
WR_API void wr_analysis_params_default(wr_analysis_params *p, size_t nfft, double fs_Hz);

typedef struct wr_analysis wr_analysis;

WR_API int wr_analysis_create(const wr_analysis_params *p, wr_analysis **out, wr_error *err);
WR_API void wr_analysis_destroy(wr_analysis *a);

/* Analyse x[0..n-1]: band_ms[b] receives the band mean-square (units of x squared) for each of
 * the p->bands.n bands. Rect: n must equal nfft. Hann: n >= nfft. Never allocates. */
WR_API int wr_analysis_execute(wr_analysis *a, const double *x, size_t n, double *band_ms,
                        wr_error *err);

/* After execute: the nfft/2 + 1 bin mean-squares (f_k = k fs/nfft), owned by a. */
WR_API const double *wr_analysis_bins(const wr_analysis *a, size_t *nbins);

/* After execute: Parseval check. *bins_sum = sum of all bin mean-squares; *time_ms = the
 * time-domain mean-square of the analysed (mean-removed, windowed, S2-normalised) data,
 * averaged over segments. The two agree to rounding; for the rectangular window time_ms is
 * the variance of the record (mean removed) or its mean square. */
WR_API void wr_analysis_parseval(const wr_analysis *a, double *bins_sum, double *time_ms);

/* Number of Welch segments used by the last execute (1 for rect). */
WR_API size_t wr_analysis_segments(const wr_analysis *a);

/* Level in dB of a mean-square ms against a reference amplitude ref (e.g. 1 N, 1e-6 m):
 * 10 log10(ms / ref^2); -INFINITY for ms = 0. */
WR_API double wr_level_dB(double ms, double ref);

/* Band mean-squares of a line spectrum passed through H (model.md 8.4, eq. (1) line sums):
 *   ms_b = sum_{k: lower_b <= f_k < upper_b} |H(f_k)|^2 A_k^2 / 2.
 * H (the callback type of wrsim/common.h; here any response, e.g. F/R in N/m) may be NULL
 * (H = 1). Lines outside every band are ignored. */
WR_API int wr_lines_band_ms(const double *f_Hz, const double *amp, size_t nlines, wr_receptance_fn H,
                     const void *ctx, const wr_band *bands, int nbands, double *band_ms,
                     wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
