/*
 * Private to src/fit: the scaled fitting problem shared by the invfreqs and vector-fitting
 * kernels, and their linear-algebra and polynomial helpers.
 *
 * Scaling: s_k = i omega_k / omega_ref (dimensionless), h_k / h_ref with h_ref the geometric
 * mean of |h_k| (m/N). Kernels work on the scaled problem only; fit.c unscales:
 *   a_j = a'_j omega_ref^j,   b_j = b'_j h_ref omega_ref^(n-m-1+j),
 *   p = omega_ref p',         r = h_ref omega_ref r'.
 */
#ifndef WRSIM_FIT_INTERNAL_H
#define WRSIM_FIT_INTERNAL_H

#include <complex.h>

#include "wrsim/fit.h"

#define WR_I CMPLX(0.0, 1.0)

typedef struct wr_fit_data {
    int K;              /* points */
    double complex *s;  /* i omega_k / omega_ref */
    double complex *h;  /* h_k / h_ref */
    double *wt;         /* weights, > 0 */
    /* least-squares work space, allocated once by fit.c for the largest problem */
    int max_rows, max_cols;
    double *M;          /* max_rows x max_cols, column-major, leading dimension = rows */
    double *rhs;        /* max(max_rows, max_cols) */
    double *sv, *colscale; /* max_cols */
} wr_fit_data;

/* The scaled model a kernel returns. */
typedef struct wr_fit_scaled {
    int n, m;
    double a[WR_TF_MAX_ORDER], b[WR_TF_MAX_ORDER];       /* monic A, descending powers */
    double complex p[WR_TF_MAX_ORDER], r[WR_TF_MAX_ORDER]; /* H' = sum r/(s - p) */
    int iterations;
    double pole_max;    /* in: vector fitting's pole limit, scaled (0: none) */
    int n_held;         /* out: poles held at it (conjugates counted) */
} wr_fit_scaled;

/* min || M x - rhs ||_2 on d->M (rows x cols) and d->rhs, by SVD (dgelsd) after scaling
 * every column to unit norm. Rank below cols (relative singular value < WR_FIT_RCOND) or a
 * non-finite entry: WR_ENUMERIC naming what. x receives cols values. */
int wr_fit_lsq(wr_fit_data *d, int rows, int cols, double *x, const char *what,
               wr_error *err);

/* Monic real polynomial z^n + a[0] z^(n-1) + ... + a[n-1] from n roots (conjugate-closed). */
void wr_fit_poly_from_roots(int n, const double complex *roots, double *a);
/* Horner: lead z^deg + c[0] z^(deg-1) + ... (lead = 1, monic) or c[0] z^deg + ... (lead 0). */
double complex wr_fit_poly_eval(int deg, const double *c, int monic, double complex z);
/* Roots of the monic polynomial of degree n (wr_tf_poles). */
int wr_fit_poly_roots(int n, const double *a, double complex *roots, wr_error *err);

/* Vector-fitting building blocks shared by the SISO (vecfit.c) and the common-pole MIMO
 * (vecfit_mimo.c) kernels. A pole with Im p > 0 and pair = 1 stands for the conjugate pair. */
#define WR_VF_MAX_POLES 96 /* the most poles wr_vf_relocate takes (>= WR_MIMO_MAX_POLES) */
typedef struct wr_vf_pole {
    double complex p;
    int pair;
} wr_vf_pole;
/* The N real basis functions at s: 1/(s-p) for a real pole, 1/(s-p) + 1/(s-p*) and
 * i/(s-p) - i/(s-p*) for a pair. */
void wr_vf_basis(int ns, const wr_vf_pole *P, double complex s, double complex *phi);
/* Starting poles over [wmin, wmax] (scaled rad/s); returns their count (pairs + real). */
int wr_vf_start_poles(int N, double wmin, double wmax, wr_vf_pole *P);
/* New poles = zeros of sigma (eig(A_r - b_r ct'/dt)), flipped stable, sorted; H: N*N work. */
int wr_vf_relocate(int N, int *ns, wr_vf_pole *P, const double *ct, double dt, double *H,
                   wr_error *err);
/* Every pole with |p| > pmax moved to |p| = pmax along its ray (pmax <= 0: none), scaled; the
 * k-th real one (k = 0, 1, ..) to pmax (1 - 0.05 k), so that held poles stay distinct. */
int wr_vf_hold_poles(int ns, wr_vf_pole *P, double pmax); /* returns the poles held */

int wr_fit_invfreqs(const wr_fit_params *p, wr_fit_data *d, wr_fit_scaled *out,
                    wr_error *err);
int wr_fit_vector(const wr_fit_params *p, wr_fit_data *d, wr_fit_scaled *out, wr_error *err);

#endif
