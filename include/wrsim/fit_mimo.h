/*
 * wrsim/fit_mimo.h: common-pole vector fitting of an N x N receptance matrix (several wheels
 * on one rail, issue #9; docs/multibody.md), its realisation as one real state space with N
 * inputs and N outputs, and its passivity check and enforcement.

Thread safety: every function works on its arguments only (no global state; the BLAS/LAPACK
calls are made single-threaded by wr_blas_serial where the CLI and the Python package call
it): any number of fits may run in parallel on different data.
 *
 * Model: H_pq(s) = sum_j r_pq,j / (s - p_j), the same poles p_j for every entry (a track has
 * one set of natural frequencies wherever it is forced), strictly proper, symmetric
 * (reciprocity: only p <= q is fitted). Relaxed vector fitting (Gustavsen & Semlyen 1999,
 * Gustavsen 2006) with the pole identification stacked over every entry; the residues of
 * each entry then by linear least squares with the common poles. Weights 1/|h_pq|^2 (relative
 * error of every entry). Scaled internally as the SISO fit (wrsim/fit.h).
 *
 * Passivity of a receptance matrix (displacement per force): the port admittance is
 * Y(omega) = i omega H(i omega), and the model absorbs energy at omega iff the Hermitian part
 * G = (Y + Y^H)/2 is positive semi-definite. Checked on npts log-spaced frequencies (the issue
 * asks 20 Hz - 20 kHz) by the eigenvalues of G (LAPACKE zheev). A model that fails is not
 * safe to couple in the time domain (it can generate energy).
 *
 * Enforcement by residue perturbation (after Gustavsen & Semlyen 2001): with the poles fixed,
 * the first-order change of an eigenvalue lambda (eigenvector v) of G under residue changes
 * dx is Re(v^H dY v), linear in dx. At every violating frequency each negative eigenvalue is
 * required to move to +margin; the smallest change in the fitted response (dx weighted by the
 * norm of its basis function over the fit points) meeting these constraints is the
 * minimum-norm solution of the linear system (LAPACKE dgelsd). Repeated until passive or
 * max_iter passes; then the order is refused (WR_ECONVERGE) and the report says so.
 */
#ifndef WRSIM_FIT_MIMO_H
#define WRSIM_FIT_MIMO_H

#include <complex.h>

#include "wrsim/common.h"
#include "wrsim/lti.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WR_MIMO_MAX_POLES 96

typedef struct wr_mimo_fit_params {
    int n_poles;  /* common poles, 2..WR_MIMO_MAX_POLES (default 20) */
    int vf_iter;  /* pole relocation iterations (default 30) */
    double vf_tol;/* stop when no pole moves more than this, relative (1e-10) */
    double pole_max_rad_s; /* every converged pole held at |p| <= this, rad/s (0, default: no
                              limit; as wr_fit_params.pole_max_rad_s) */
} wr_mimo_fit_params;

WR_API void wr_mimo_fit_params_default(wr_mimo_fit_params *p);

/* A fitted N-port model; residues r[(p * N + q) * n + j] (m N^-1 s^-1), symmetric in p, q. */
typedef struct wr_mimo_fit {
    int N, n;
    wr_complex poles[WR_MIMO_MAX_POLES]; /* rad/s, every pole (conjugates listed) */
    wr_complex *r;                     /* N * N * n */
    double rms_dB, max_dB;                 /* over every entry and fit point: 20 log10|H/h| */
    double rms_deg, max_deg;               /* arg(H/h) */
    int iterations;
    int n_poles_held;                      /* poles at the pole_max_rad_s limit (conjugates counted) */
} wr_mimo_fit;

/* Fit K points (f_Hz strictly increasing, > 0) of the N x N matrix h[k * N * N + p * N + q]
 * (entries non-zero and finite; only p <= q is read). The result is owned by the caller. */
WR_API int wr_mimo_fit_create(const wr_mimo_fit_params *prm, int N, int K, const double *f_Hz,
                       const wr_complex *h, wr_mimo_fit **out, wr_error *err);
WR_API void wr_mimo_fit_destroy(wr_mimo_fit *m);
/* H(i omega), N x N row-major. */
WR_API void wr_mimo_fit_eval(const wr_mimo_fit *m, double omega_rad_s, wr_complex *H);
/* Error statistics of the model against the points (fills rms/max fields of m). */
WR_API int wr_mimo_fit_assess(wr_mimo_fit *m, int K, const double *f_Hz, const wr_complex *h,
                       wr_error *err);

/* One real state space, n * N states, N inputs, N outputs: for every input port a copy of the
 * real modal blocks of the poles (a pair: [[s, w], [-w, s]], B = [1, 0]), C from the residues
 * (a pair: [2 Re r, 2 Im r]; a real pole: r). Owned by the caller (wr_lss_destroy). */
WR_API int wr_mimo_fit_realise(const wr_mimo_fit *m, wr_lss **out, wr_error *err);

typedef struct wr_passivity_report {
    int passive;          /* 1: G >= 0 at every checked frequency (after enforcement, if any) */
    int enforced;         /* 1: residues were perturbed to make it passive */
    int refused;          /* 1: enforcement did not succeed within max_iter: order refused */
    int iterations;       /* enforcement passes */
    int n_checked;        /* frequencies checked */
    int n_violations;     /* checked frequencies with a negative eigenvalue (before) */
    double min_eig;       /* smallest eigenvalue of G / max |eigenvalue| over the band (before) */
    double f_worst_Hz;    /* where it occurs */
    double min_eig_after; /* the same after enforcement */
    double rms_dB_before, rms_dB_after; /* fit error before and after enforcement */
} wr_passivity_report;

/* Check G(omega) >= 0 on npts log-spaced frequencies fmin..fmax. Fills passive, n_checked,
 * n_violations, min_eig, f_worst_Hz. */
WR_API int wr_mimo_fit_check_passivity(const wr_mimo_fit *m, double fmin_Hz, double fmax_Hz,
                                int npts, wr_passivity_report *rep, wr_error *err);

/* Check, and if not passive perturb the residues (the fit points K, f_Hz, h weight the change
 * and give the error report). WR_OK if the model is passive on return, WR_ECONVERGE (refused,
 * model left at its last iterate) otherwise. */
WR_API int wr_mimo_fit_enforce_passivity(wr_mimo_fit *m, int K, const double *f_Hz,
                                  const wr_complex *h, double fmin_Hz, double fmax_Hz,
                                  int npts, int max_iter, wr_passivity_report *rep,
                                  wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
