/*
 * wrsim/bands.h: fractional-octave frequency bands, base-10 (IEC 61260-1:2014).
 *
 * For N bands per octave the exact mid-band frequencies are
 *     f_m = 1000 Hz * G^(k/N),  G = 10^(3/10),  k integer,
 * with edges f_m G^(-1/(2N)) and f_m G^(+1/(2N)). For N = 3 these are the 1/3-octave
 * bands f_m = 1000 * 10^(k/10) (model.md 8.1); nominal labels follow IEC 61260 (50, 63, 80,
 * ... 5000). Always compute with the exact values; the nominal value is only a label.
 * A line f belongs to a band when lower <= f < upper.
 *
 * Thread safety: every function is pure (no state); call from any thread.
 */
#ifndef WRSIM_BANDS_H
#define WRSIM_BANDS_H

#include "wrsim/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_band {
    int k;             /* band index: f_m = 1000 G^(k/N) */
    int per_octave;    /* N */
    double centre_Hz;  /* exact mid-band frequency */
    double lower_Hz;
    double upper_Hz;
    double nominal_Hz; /* label */
} wr_band;

/* The band (of N per octave) whose exact centre is nearest to f_Hz (in log frequency). */
WR_API int wr_band_nearest(double f_Hz, int per_octave, wr_band *band, wr_error *err);

/* All bands from the one nearest fmin_Hz to the one nearest fmax_Hz (both included).
 * Writes at most max_bands; *count receives the number of bands in the range (an error if
 * it exceeds max_bands). fmin/fmax may be nominal values, e.g. 50 and 5000. */
WR_API int wr_bands_range(double fmin_Hz, double fmax_Hz, int per_octave, wr_band *bands,
                   int max_bands, int *count, wr_error *err);

/* The 21 TM 852 1/3-octave bands, 50 Hz .. 5000 Hz. bands must hold 21 entries. */
WR_API void wr_bands_tm852(wr_band *bands);

#define WR_TM852_NBANDS 21

/* The most bands any band set, band spectrum, analysis, fit or random study holds: 64 bands,
 * 21 1/3 octaves (about 1 Hz .. 100 kHz for 1/3-octave bands). Per-band value arrays
 * (level_dB[...]) have this size too. */
#define WR_MAX_BANDS 64

/* A set of consecutive fractional-octave bands, band[0..n-1] (a plain value, no freeing). */
typedef struct wr_band_set {
    int n;                     /* number of bands, 0..WR_MAX_BANDS */
    wr_band band[WR_MAX_BANDS];
} wr_band_set;

/* The 1/3-octave bands from the one nearest fmin_Hz to the one nearest fmax_Hz (both included;
 * nominal values such as 50 and 5000 may be given), as wr_bands_range with N = 3. WR_EINVAL
 * naming fmin and fmax in Hz if the range needs more than WR_MAX_BANDS bands (set->n is then
 * 0); the checks of wr_bands_range otherwise. */
WR_API int wr_band_set_thirds(wr_band_set *set, double fmin_Hz, double fmax_Hz, wr_error *err);

/* The 21 TM 852 1/3-octave bands, 50 Hz .. 5000 Hz (wr_bands_tm852). */
WR_API void wr_band_set_tm852(wr_band_set *set);

#ifdef __cplusplus
}
#endif
#endif
