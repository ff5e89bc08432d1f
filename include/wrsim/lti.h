/*
 * wrsim/lti.h: rational transfer functions H(s) = B(s)/A(s) and their state-space forms.
 *
 * TM 852 eq. (3), with the paper's (and MATLAB invfreqs') convention of a monic A:
 *
 *     H(s) = (b1 s^m + b2 s^(m-1) + ... + b_(m+1)) / (s^n + a1 s^(n-1) + ... + a_n),  m < n
 *
 * For a track receptance H is in m/N, a_j in s^-j and b_j in m N^-1 s^(m+1-j-n)...; the
 * struct stores a[0..n-1] = a1..an and b[0..m] = b1..b_(m+1), exactly as Table 2 lists them.
 *
 * State space: x' = A x + B f, y = C x (D = 0 since m < n). Two realisations:
 *   - WR_SS_OBSERVABLE: the paper's eq. (5)-(6), observable canonical form; the first column
 *     of A holds -a_j, the superdiagonal ones, B = [b padded with leading zeros], C = e1.
 *   - WR_SS_MODAL: a real block-diagonal (modal) form built from the poles and residues,
 *     better conditioned for orders above 4. Requires distinct poles.
 *
 * MIMO state space (wr_lss): x' = A x + B u, y = C x with p inputs and p outputs (ports), dense
 * and row-major; a fitted N x N receptance matrix (wrsim/fit_mimo.h) is realised as one, and
 * the multibody core (wrsim/system.h) takes it as a track.
 *
 * Thread safety: every function keeps no state; a wr_ss is read-only after wr_ss_from_tf, so
 * wr_ss_eval and wr_ss_static_state may share one from several threads (destroy it once); the
 * same holds for a wr_lss and wr_lss_freqresp.
 */
#ifndef WRSIM_LTI_H
#define WRSIM_LTI_H

#include "wrsim/common.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WR_TF_MAX_ORDER 40

typedef struct wr_tf {
    int n;                           /* denominator order (number of poles), 1..WR_TF_MAX_ORDER */
    int m;                           /* numerator order, 0..n-1 */
    double a[WR_TF_MAX_ORDER];       /* a1..an (A is monic; the leading 1 is implied) */
    double b[WR_TF_MAX_ORDER];       /* b1..b(m+1), descending powers of s */
} wr_tf;

/* TM 852 Table 2: the fitted 4th-order MDOF track model (m = 3, n = 4), H in m/N. */
WR_API void wr_tf_table2(wr_tf *tf);

/* Orders in range, m < n, coefficients finite. Does not test stability. */
WR_API int wr_tf_check(const wr_tf *tf, wr_error *err);

/* H(i omega) at angular frequency omega_rad_s (Horner in complex arithmetic). */
WR_API wr_complex wr_tf_eval(const wr_tf *tf, double omega_rad_s);

/* H(s) at a complex s. */
WR_API wr_complex wr_tf_eval_s(const wr_tf *tf, wr_complex s);

/* Poles: the n roots of A(s), by LAPACK eigenvalues of the companion matrix (balanced).
 * poles must hold tf->n values. */
WR_API int wr_tf_poles(const wr_tf *tf, wr_complex *poles, wr_error *err);

/* Zeros: the m roots of B(s) (m >= 1), same method. zeros must hold tf->m values. */
WR_API int wr_tf_zeros(const wr_tf *tf, wr_complex *zeros, wr_error *err);

/* A pole p (rad/s) as a mode: natural frequency |p| / (2 pi) in Hz into *f_Hz, damping ratio
 * -Re(p) / |p| into *zeta (either may be NULL). A pole at p = 0 has f = 0 and an undefined
 * damping ratio: zeta = NaN. */
WR_API void wr_pole_mode(wr_complex p, double *f_Hz, double *zeta);

/* WR_OK if every pole has Re(p) < 0; WR_EUNSTABLE (message names the pole) otherwise. */
WR_API int wr_tf_check_stable(const wr_tf *tf, wr_error *err);

/* Static gain H(0) = b_(m+1)/a_n (m/N for a receptance). a_n must be non-zero. */
WR_API double wr_tf_static_gain(const wr_tf *tf);

typedef enum wr_ss_form { WR_SS_OBSERVABLE = 0, WR_SS_MODAL = 1, WR_SS_AUTO = 2 } wr_ss_form;

/* A real state-space model, dense, row-major A (n x n). Owned by the caller after
 * wr_ss_from_tf(); release with wr_ss_destroy() (NULL is a no-op). */
typedef struct wr_ss {
    int n;
    wr_ss_form form;
    double *A; /* n*n, row-major */
    double *B; /* n */
    double *C; /* n */
    double D;  /* always 0 for m < n */
} wr_ss;

/* Realise tf in the requested form. WR_SS_AUTO picks observable for n <= 4, modal above.
 * Refuses unstable models (WR_EUNSTABLE). */
WR_API int wr_ss_from_tf(const wr_tf *tf, wr_ss_form form, wr_ss **out, wr_error *err);
WR_API void wr_ss_destroy(wr_ss *ss);

/* C (i omega I - A)^-1 B + D, by a complex LU solve; for cross-checking realisations. */
WR_API int wr_ss_eval(const wr_ss *ss, double omega_rad_s, wr_complex *H, wr_error *err);

/* Static state under a constant input f: x = -A^-1 B f; x must hold n values. */
WR_API int wr_ss_static_state(const wr_ss *ss, double f, double *x, wr_error *err);

/* Dense real MIMO state space x' = A x + B u, y = C x: n states, p ports. Row-major, owned. */
typedef struct wr_lss {
    int n, p;
    double *A; /* n x n */
    double *B; /* n x p */
    double *C; /* p x n */
} wr_lss;

/* Allocate a zeroed n-state, p-port model (1 <= n <= 4096, 1 <= p <= 256). */
WR_API int wr_lss_create(int n, int p, wr_lss **out, wr_error *err);
WR_API void wr_lss_destroy(wr_lss *m);
/* C (i omega I - A)^-1 B, p x p row-major (one complex LU). */
WR_API int wr_lss_freqresp(const wr_lss *m, double omega_rad_s, wr_complex *H, wr_error *err);
/* Block-diagonal model of k SISO state spaces: port i is ss[i]'s input and output. */
WR_API int wr_lss_from_ss_blocks(int k, const wr_ss *const *ss, wr_lss **out, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
