/*
 * wrsim/decay.h: the track decay rate (issue 22 section 1; docs/track.md "Track decay rate").
 *
 * The decay rate Delta (dB/m) of the rail's vertical vibration along the track, per
 * frequency band, two ways:
 *   wave (continuous track): Delta = 20 log10(e) |Im k| = 8.686 |Im k| (k in 1/m) of the
 *     least attenuated of the rail's two waves on its foundation (the propagating one where
 *     there is one): the far-field decay of the exact model;
 *   summation (any track model): Delta = 10 log10(e) / S,  S = sum over response positions
 *     x_n >= x_F of |alpha(x_n <- x_F)|^2 / |alpha(x_F <- x_F)|^2 dx_n (m), the formula of
 *     EN 15461 and TWINS (Thompson, Railway Noise and Vibration, 2009, section 3.6), here on a
 *     uniform grid from the force position, the squared magnitudes averaged over each band
 *     first (as a measurement's band levels are), continued until the response is 40 dB down
 *     and closed by the exponential tail of the last step. (EN 15461's own sparse grid of
 *     distances is not reproduced: its summation approximates this integral.)
 * For a single decaying wave |alpha(x)|^2 = |alpha(0)|^2 e^{-2 Im|k| x}, S = 1/(2|Im k|) and
 * the two agree exactly; the near-field wave makes them differ near the point of excitation.
 *
 * Thread safety: no state; a finite track model's work space (wr_finite_track) must not be
 * shared between threads (as for every receptance).
 */
#ifndef WRSIM_DECAY_H
#define WRSIM_DECAY_H

#include "wrsim/bands.h"
#include "wrsim/common.h"
#include "wrsim/track.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_decay_params {
    double step_m;      /* grid step of the response positions (0: d/8 on a track with
                           sleepers, 0.05 m otherwise) */
    double max_m;       /* the farthest response position from the force (default 200 m) */
    double down_dB;     /* stop once |alpha|^2 is this far below the point's (default 40 dB) */
    int points_per_band;/* frequencies averaged per 1/3-octave band, log-spaced over its
                           edges f_c 2^(+-1/6) (default 5; 1: the centre only) */
} wr_decay_params;

WR_API void wr_decay_params_default(wr_decay_params *p);

/* The wave decay rate (dB/m) of the continuous track tm at f_Hz > 0, and the wavenumber of
 * that wave (1/m, Im < 0; may be NULL). WR_EINVAL for another track kind. */
WR_API int wr_track_decay_wave(const wr_track_model *tm, double f_Hz, double *decay_dB_m,
                               wr_complex *k_1_m, wr_error *err);

/* The summation decay rate (dB/m) of any track model with transfer receptances (continuous,
 * discrete, finite) in the 1/3-octave band of centre fc_Hz (nominal or exact), force at
 * tm->x_m (continuous: 0). *reach_m (may be NULL): how far the sum went. */
WR_API int wr_track_decay_sum(const wr_track_model *tm, double fc_Hz, const wr_decay_params *p,
                              double *decay_dB_m, double *reach_m, wr_error *err);

/* Both rates at the n 1/3-octave centres fc_Hz[] (the wave's NAN off the continuous track);
 * bands in parallel (OpenMP) except on a finite track, whose work space is single-threaded.
 * reach_m may be NULL. */
WR_API int wr_track_decay_bands(const wr_track_model *tm, int n, const double *fc_Hz,
                                const wr_decay_params *p, double *wave_dB_m, double *sum_dB_m,
                                double *reach_m, wr_error *err);

/* The table of `wrsim decay`: both rates in every 1/3-octave band (base 10) of nominal centre
 * fmin_Hz..fmax_Hz. */
typedef struct wr_decay_table {
    int n;                           /* bands */
    double f_Hz[WR_MAX_BANDS];       /* nominal centres */
    double fc_Hz[WR_MAX_BANDS];      /* exact centres, where the rates are computed */
    double wave_dB_m[WR_MAX_BANDS];  /* NAN off the continuous track */
    double sum_dB_m[WR_MAX_BANDS];
    double reach_m[WR_MAX_BANDS];    /* how far each sum went from the force */
    double force_position_m;         /* x_F: 0 on the continuous track, else tm->x_m */
} wr_decay_table;

/* wr_track_decay_bands over the bands of fmin_Hz..fmax_Hz (wr_bands_range, 3 per octave) of
 * the exact track tm (continuous, discrete or finite) into *out. WR_EINVAL for another track
 * kind, fmin/fmax not 0 < fmin <= fmax finite ("fmin F Hz, fmax F Hz: need 0 < fmin <=
 * fmax"), a range without a band or with more than WR_MAX_BANDS, or a bad parameter of p. */
WR_API int wr_track_decay_table(const wr_track_model *tm, double fmin_Hz, double fmax_Hz,
                                const wr_decay_params *p, wr_decay_table *out, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
