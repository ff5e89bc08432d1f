/*
 * wrsim/fit.h: rational fitting of a sampled receptance h_k = h(i omega_k) by
 *     H(s) = B(s)/A(s) = (b1 s^m + ... + b_(m+1)) / (s^n + a1 s^(n-1) + ... + a_n)
 * (TM 852 eq. 3; model.md 4; docs/track.md).
 *
 * Methods:
 *   WR_FIT_INVFREQS: MATLAB-invfreqs-style. Levy equation-error start, Sanathanan-Koerner
 *     re-weighting (sk_iter passes), then damped Gauss-Newton on the output error with step
 *     halving (gn_iter iterations, 0 = none); every iterate is stabilised by reflecting
 *     right-half-plane roots of A. Any m < n.
 *   WR_FIT_VECTOR: relaxed vector fitting (Gustavsen 1999, 2006) with real and complex
 *     poles, unstable poles flipped at every iteration; strictly proper (d = e = 0), so
 *     m = n - 1. The pole-residue model is expanded into the monic polynomial form. With
 *     pole_max_rad_s > 0 a converged pole beyond it is moved onto |p| = pole_max_rad_s along
 *     its ray (a strictly proper model fits the receptance's flat residual flexibility with a
 *     fast real pole, which the time step must then resolve: issue 17/18); the residues are
 *     then fitted to those poles, and the errors say what it cost.
 * Both work on omega / omega_ref and h / h_ref internally (frequency and magnitude scaling)
 * and solve every linear least-squares problem by SVD (LAPACKE dgelsd) of the stacked real
 * system with equilibrated columns; a rank-deficient problem (singular values below
 * WR_FIT_RCOND relative) is WR_ENUMERIC, an unstable final model WR_EUNSTABLE.
 *
 * Errors reported over the fit points, with the fitted model evaluated from its pole-residue
 * form: e_dB = 20 log10 |H/h|, e_deg = arg(H/h) in degrees; rms and max of |e|, and per
 * 1/3-octave band (the bands whose centres are nearest the first and last points, and every
 * band between; a band without points has npts = 0 and zero errors).
 *
 * Thread safety: wr_fit and wr_fit_assess keep no state (work space per call): safe from any
 * thread for distinct outputs. The JSON save/load are safe for distinct paths.
 */
#ifndef WRSIM_FIT_H
#define WRSIM_FIT_H

#include "wrsim/bands.h"
#include "wrsim/common.h"
#include "wrsim/lti.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WR_FIT_RCOND 1e-13

/* wrsim's track fits (the one-wheel fit, the N x N fits and the moving track's) hold their
 * poles within this factor of the fit's top frequency (pole_max_rad_s = 2 pi factor f_max):
 * 20 kHz for the default 5 kHz. The default fits' fastest pole is 10-11 kHz (unchanged); a
 * UIC60 rail on 500 MN/m pads put a real pole at 61 kHz, which RK4 at the paper's step
 * cannot integrate (docs/track.md "Rational fitting"). */
#define WR_FIT_POLE_MAX_FACTOR 4.0

typedef enum wr_fit_method { WR_FIT_INVFREQS = 0, WR_FIT_VECTOR = 1 } wr_fit_method;

typedef struct wr_fit_params {
    wr_fit_method method;
    int n;                  /* number of poles, 1..WR_TF_MAX_ORDER */
    int m;                  /* numerator order, 0..n-1 (vector fitting: must be n - 1) */
    double omega_ref_rad_s; /* frequency scale; <= 0: 2 pi x geometric mean of the range */
    const double *weights;  /* per point, > 0; NULL: 1/|h|^2 (relative error) */
    int sk_iter;            /* invfreqs: Sanathanan-Koerner passes after Levy (default 5) */
    int gn_iter;            /* invfreqs: Gauss-Newton iterations (default 30, 0 = none) */
    double gn_tol;          /* invfreqs: stop when the relative decrease of V is below */
    int vf_iter;            /* vector fitting: pole relocation iterations (default 20) */
    double vf_tol;          /* vector fitting: stop when poles move less (relative) */
    double pole_max_rad_s;  /* vector fitting: every converged pole held at |p| <= this, rad/s,
                               before the residues are fitted (0, default: no limit) */
} wr_fit_params;

typedef struct wr_fit_band_error {
    wr_band band;
    int npts;
    double rms_dB, max_dB, rms_deg, max_deg;
} wr_fit_band_error;

typedef struct wr_fit_result {
    wr_tf tf;                               /* monic polynomial form */
    int n_poles;
    wr_complex poles[WR_TF_MAX_ORDER];  /* rad/s, every pole (conjugates listed) */
    wr_complex residues[WR_TF_MAX_ORDER]; /* m N^-1 s^-1: H = sum r_j / (s - p_j) */
    double rms_dB, max_dB, rms_deg, max_deg;
    double f_max_dB_Hz;                     /* where |e_dB| is largest */
    double tf_dev_dB;  /* max |20 log10| of (polynomial form / pole-residue form) */
    int iterations;    /* SK + GN (invfreqs) or VF iterations */
    int n_bands;
    wr_fit_band_error bands[WR_MAX_BANDS];
    int n_poles_held;  /* vector fitting: poles held at pole_max_rad_s (conjugates counted) */
} wr_fit_result;

/* Defaults: invfreqs, n = 4, m = 3 (TM 852 Table 2), omega_ref = 2 pi 1000 rad/s,
 * relative weights, sk_iter 5, gn_iter 30, gn_tol 1e-10, vf_iter 30, vf_tol 1e-10. */
WR_API void wr_fit_params_default(wr_fit_params *p);
WR_API int wr_fit_params_check(const wr_fit_params *p, wr_error *err);

/* Fit npts points (f_Hz > 0 strictly increasing, h finite and non-zero, npts large enough
 * for the unknowns). */
WR_API int wr_fit(const wr_fit_params *p, int npts, const double *f_Hz, const wr_complex *h,
           wr_fit_result *out, wr_error *err);

/* Error statistics of any model tf against the points (as in wr_fit_result; poles,
 * residues and iterations are left zero). */
WR_API int wr_fit_assess(const wr_tf *tf, int npts, const double *f_Hz, const wr_complex *h,
                  wr_fit_result *out, wr_error *err);

/* JSON save (atomic) and load of a wr_tf:
 *   {"format": "wrsim-tf", "version": 1, "n": 4, "m": 3, "a": [a1..an], "b": [b1..b(m+1)],
 *    "units": "H in m/N, s in rad/s"} */
WR_API int wr_fit_save_tf_json(const char *path, const wr_tf *tf, wr_error *err);
WR_API int wr_fit_load_tf_json(const char *path, wr_tf *tf, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
