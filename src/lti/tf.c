/*
 * Rational transfer functions (TM 852 eq. 3) and their state-space realisations (eq. 5-6).
 *
 *   H(s) = B(s)/A(s),  A(s) = s^n + a1 s^(n-1) + ... + an,  B(s) = b1 s^m + ... + b(m+1)
 *
 * Poles and zeros: eigenvalues of the (balanced) companion matrix, LAPACK dgeev. This is
 * MATLAB's roots() method and is backward stable for the polynomial.
 *
 * Observable canonical form (eq. 5): A_ss[j][0] = -a(j+1), A_ss[j][j+1] = 1, B_ss = b
 * right-aligned (B_ss[n-1-m+i] = b(i+1)), C = e1. C (sI - A_ss)^-1 B_ss = B(s)/A(s) exactly.
 *
 * Modal form: with distinct poles p_k and residues r_k = B(p_k)/A'(p_k),
 *   H(s) = sum_k r_k/(s - p_k).  A real pole gives a 1x1 block (A = p, B = 1, C = r); a
 * complex pair p = s + i w, r = al + i be gives the 2x2 block A = [[s, w], [-w, s]],
 * B = [1, 0]^T, C = [2 al, 2 be], since C (sI - A)^-1 B = 2 Re(r (s - conj p))/|s - p|^2.
 * Blocks are scaled so that |B| = |C| within each block, for conditioning.
 */
#include "wrsim/lti.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void wr_tf_table2(wr_tf *tf)
{
    memset(tf, 0, sizeof *tf);
    tf->n = 4;
    tf->m = 3;
    const double a[4] = {1.77e3, 1.26e7, 7.87e9, 3.93e12};
    const double b[4] = {3.28e-6, 1.87e-2, 23.6, 3.97e4};
    memcpy(tf->a, a, sizeof a);
    memcpy(tf->b, b, sizeof b);
}

int wr_tf_check(const wr_tf *tf, wr_error *err)
{
    if (tf->n < 1 || tf->n > WR_TF_MAX_ORDER)
        return wr_error_set(err, WR_EINVAL, "denominator order n = %d: must be 1..%d", tf->n,
                            WR_TF_MAX_ORDER);
    if (tf->m < 0 || tf->m >= tf->n)
        return wr_error_set(err, WR_EINVAL,
                            "numerator order m = %d with denominator order n = %d: need 0 <= m < n",
                            tf->m, tf->n);
    for (int j = 0; j < tf->n; j++)
        if (!isfinite(tf->a[j]))
            return wr_error_set(err, WR_EINVAL, "a%d = %g: must be finite", j + 1, tf->a[j]);
    for (int j = 0; j <= tf->m; j++)
        if (!isfinite(tf->b[j]))
            return wr_error_set(err, WR_EINVAL, "b%d = %g: must be finite", j + 1, tf->b[j]);
    int nz = 0;
    for (int j = 0; j <= tf->m; j++) nz |= tf->b[j] != 0.0;
    if (!nz) return wr_error_set(err, WR_EINVAL, "numerator B(s) is identically zero");
    return WR_OK;
}

double complex wr_tf_eval_s(const wr_tf *tf, double complex s)
{
    double complex A = 1.0, B = 0.0;
    for (int j = 0; j < tf->n; j++) A = A * s + tf->a[j];
    for (int j = 0; j <= tf->m; j++) B = B * s + tf->b[j];
    return B / A;
}

double complex wr_tf_eval(const wr_tf *tf, double omega_rad_s)
{
    return wr_tf_eval_s(tf, CMPLX(0.0, omega_rad_s));
}

double wr_tf_static_gain(const wr_tf *tf) { return tf->b[tf->m] / tf->a[tf->n - 1]; }

/* Roots of the monic polynomial z^n + c[0] z^(n-1) + ... + c[n-1] via dgeev (with
 * balancing) on the companion matrix. */
static int monic_roots(int n, const double *c, double complex *roots, wr_error *err)
{
    double H[WR_TF_MAX_ORDER * WR_TF_MAX_ORDER];
    double wr[WR_TF_MAX_ORDER], wi[WR_TF_MAX_ORDER];
    memset(H, 0, sizeof(double) * (size_t)(n * n));
    for (int j = 0; j < n; j++) H[j] = -c[j]; /* first row */
    for (int i = 1; i < n; i++) H[i * n + i - 1] = 1.0;
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, H, n, wr, wi, NULL, 1, NULL, 1);
    if (info != 0)
        return wr_error_set(err, WR_ENUMERIC, "LAPACK dgeev failed (info = %d) finding roots",
                            (int)info);
    for (int j = 0; j < n; j++) roots[j] = CMPLX(wr[j], wi[j]);
    return WR_OK;
}

int wr_tf_poles(const wr_tf *tf, double complex *poles, wr_error *err)
{
    int rc = wr_tf_check(tf, err);
    if (rc) return rc;
    return monic_roots(tf->n, tf->a, poles, err);
}

int wr_tf_zeros(const wr_tf *tf, double complex *zeros, wr_error *err)
{
    int rc = wr_tf_check(tf, err);
    if (rc) return rc;
    if (tf->m == 0) return WR_OK;
    if (tf->b[0] == 0.0)
        return wr_error_set(err, WR_EINVAL, "leading numerator coefficient b1 is zero");
    double c[WR_TF_MAX_ORDER];
    for (int j = 0; j < tf->m; j++) c[j] = tf->b[j + 1] / tf->b[0];
    return monic_roots(tf->m, c, zeros, err);
}

/* Mode of a pole p = -zeta omega_n +- i omega_n sqrt(1 - zeta^2): omega_n = |p| (rad/s),
 * f = omega_n / (2 pi) (Hz), zeta = -Re(p) / |p|. */
void wr_pole_mode(wr_complex p, double *f_Hz, double *zeta)
{
    if (f_Hz) *f_Hz = cabs(p) / (2 * M_PI);
    if (zeta) *zeta = -creal(p) / cabs(p);
}

int wr_tf_check_stable(const wr_tf *tf, wr_error *err)
{
    double complex p[WR_TF_MAX_ORDER];
    int rc = wr_tf_poles(tf, p, err);
    if (rc) return rc;
    for (int j = 0; j < tf->n; j++)
        if (!(creal(p[j]) < 0.0))
            return wr_error_set(err, WR_EUNSTABLE,
                                "pole %d at %g%+gi rad/s (%.4g Hz) is not in the left half-plane: "
                                "the model is unstable",
                                j + 1, creal(p[j]), cimag(p[j]), cabs(p[j]) / (2.0 * M_PI));
    return WR_OK;
}

static int ss_alloc(int n, wr_ss **out, wr_error *err)
{
    wr_ss *ss = calloc(1, sizeof *ss);
    if (!ss) return wr_error_set(err, WR_ENOMEM, "out of memory for a %d-state model", n);
    ss->n = n;
    ss->A = calloc((size_t)(n * n + 2 * n), sizeof(double));
    if (!ss->A) {
        free(ss);
        return wr_error_set(err, WR_ENOMEM, "out of memory for a %d-state model", n);
    }
    ss->B = ss->A + n * n;
    ss->C = ss->B + n;
    *out = ss;
    return WR_OK;
}

void wr_ss_destroy(wr_ss *ss)
{
    if (!ss) return;
    free(ss->A);
    free(ss);
}

static void fill_observable(const wr_tf *tf, wr_ss *ss)
{
    int n = tf->n;
    for (int j = 0; j < n; j++) {
        ss->A[j * n] = -tf->a[j];
        if (j + 1 < n) ss->A[j * n + j + 1] = 1.0;
    }
    for (int i = 0; i <= tf->m; i++) ss->B[n - 1 - tf->m + i] = tf->b[i];
    ss->C[0] = 1.0;
    ss->form = WR_SS_OBSERVABLE;
}

/* A'(p) for monic A. */
static double complex dA(const wr_tf *tf, double complex s)
{
    double complex d = tf->n;
    for (int j = 0; j < tf->n - 1; j++) d = d * s + (double)(tf->n - 1 - j) * tf->a[j];
    return d;
}

static double complex B_of(const wr_tf *tf, double complex s)
{
    double complex B = 0.0;
    for (int j = 0; j <= tf->m; j++) B = B * s + tf->b[j];
    return B;
}

static int fill_modal(const wr_tf *tf, const double complex *p, wr_ss *ss, wr_error *err)
{
    int n = tf->n;
    /* distinct-pole check, relative to the pole magnitude */
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            if (cabs(p[i] - p[j]) <= 1e-8 * fmax(cabs(p[i]), 1.0))
                return wr_error_set(err, WR_ENUMERIC,
                                    "repeated pole %g%+gi rad/s: no modal form; use the "
                                    "observable form",
                                    creal(p[i]), cimag(p[i]));
    int k = 0;
    for (int i = 0; i < n; i++) {
        double complex r = B_of(tf, p[i]) / dA(tf, p[i]);
        if (cimag(p[i]) == 0.0) {
            double c = creal(r), g = sqrt(fabs(c));
            if (g == 0.0) g = 1.0;
            ss->A[k * n + k] = creal(p[i]);
            ss->B[k] = g;
            ss->C[k] = c / g;
            k++;
        } else if (cimag(p[i]) > 0.0) {
            double s = creal(p[i]), w = cimag(p[i]);
            double c1 = 2.0 * creal(r), c2 = 2.0 * cimag(r);
            double g = sqrt(hypot(c1, c2));
            if (g == 0.0) g = 1.0;
            ss->A[k * n + k] = s;
            ss->A[k * n + k + 1] = w;
            ss->A[(k + 1) * n + k] = -w;
            ss->A[(k + 1) * n + k + 1] = s;
            ss->B[k] = g;
            ss->B[k + 1] = 0.0;
            ss->C[k] = c1 / g;
            ss->C[k + 1] = c2 / g;
            k += 2;
        }
    }
    if (k != n)
        return wr_error_set(err, WR_ENUMERIC,
                            "complex poles do not come in conjugate pairs (%d of %d placed)", k, n);
    ss->form = WR_SS_MODAL;
    return WR_OK;
}

int wr_ss_from_tf(const wr_tf *tf, wr_ss_form form, wr_ss **out, wr_error *err)
{
    *out = NULL;
    int rc = wr_tf_check_stable(tf, err);
    if (rc) return rc;
    wr_ss *ss = NULL;
    if ((rc = ss_alloc(tf->n, &ss, err))) return rc;
    if (form == WR_SS_AUTO) form = tf->n <= 4 ? WR_SS_OBSERVABLE : WR_SS_MODAL;
    if (form == WR_SS_OBSERVABLE) {
        fill_observable(tf, ss);
    } else {
        double complex p[WR_TF_MAX_ORDER];
        if ((rc = wr_tf_poles(tf, p, err))) goto fail;
        /* Exact conjugate pairing: dgeev returns pairs with wi of opposite sign adjacent. */
        if ((rc = fill_modal(tf, p, ss, err))) goto fail;
    }
    *out = ss;
    return WR_OK;
fail:
    wr_ss_destroy(ss);
    return rc;
}

int wr_ss_eval(const wr_ss *ss, double omega_rad_s, double complex *H, wr_error *err)
{
    int n = ss->n;
    lapack_complex_double *M = malloc(sizeof(lapack_complex_double) * (size_t)(n * n + n));
    lapack_int *piv = malloc(sizeof(lapack_int) * (size_t)n);
    int rc = WR_OK;
    if (!M || !piv) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory");
        goto done;
    }
    lapack_complex_double *x = M + n * n;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) M[i * n + j] = -ss->A[i * n + j];
        M[i * n + i] += CMPLX(0.0, omega_rad_s);
        x[i] = ss->B[i];
    }
    lapack_int info = LAPACKE_zgesv(LAPACK_ROW_MAJOR, n, 1, M, n, piv, x, 1);
    if (info != 0) {
        rc = wr_error_set(err, WR_ENUMERIC, "zgesv failed (info = %d) at omega = %g rad/s",
                          (int)info, omega_rad_s);
        goto done;
    }
    double complex h = ss->D;
    for (int i = 0; i < n; i++) h += ss->C[i] * x[i];
    *H = h;
done:
    free(M);
    free(piv);
    return rc;
}

int wr_ss_static_state(const wr_ss *ss, double f, double *x, wr_error *err)
{
    int n = ss->n;
    double *M = malloc(sizeof(double) * (size_t)(n * n));
    lapack_int *piv = malloc(sizeof(lapack_int) * (size_t)n);
    int rc = WR_OK;
    if (!M || !piv) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory");
        goto done;
    }
    /* A x = -B f */
    memcpy(M, ss->A, sizeof(double) * (size_t)(n * n));
    for (int i = 0; i < n; i++) x[i] = -ss->B[i] * f;
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, M, n, piv, x, 1);
    if (info != 0)
        rc = wr_error_set(err, WR_ENUMERIC,
                          "the track matrix is singular (a pole at s = 0): no static solution");
done:
    free(M);
    free(piv);
    return rc;
}
