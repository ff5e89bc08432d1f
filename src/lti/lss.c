/*
 * Dense real MIMO state spaces (wr_lss, wrsim/lti.h): x' = A x + B u, y = C x, n states,
 * p ports (inputs = outputs), A n x n, B n x p, C p x n, row-major, one allocation.
 *
 * Frequency response: H(i omega) = C (i omega I - A)^-1 B (m/N for a track receptance,
 * omega in rad/s), by one complex LU (LAPACKE zgesv) of the n x n matrix i omega I - A with
 * the p columns of B as right-hand sides, then the product with C. It allocates (a
 * frequency-domain call, not stepping).
 *
 * Block-diagonal assembly of k SISO state spaces (wrsim/lti.h wr_ss): A = diag(A_i),
 * B = diag(B_i), C = diag(C_i), so port i is the input and output of block i.
 */
#include "wrsim/lti.h"

#include <lapacke.h>
#include <stdlib.h>

int wr_lss_create(int n, int p, wr_lss **out, wr_error *err)
{
    *out = NULL;
    if (n < 1 || n > 4096 || p < 1 || p > 256)
        return wr_error_set(err, WR_EINVAL,
                            "state space with n = %d states, p = %d ports: need 1..4096, 1..256",
                            n, p);
    wr_lss *m = calloc(1, sizeof *m);
    double *buf = calloc((size_t)n * (size_t)(n + 2 * p), sizeof(double));
    if (!m || !buf) {
        free(m);
        free(buf);
        return wr_error_set(err, WR_ENOMEM, "out of memory");
    }
    m->n = n;
    m->p = p;
    m->A = buf;
    m->B = buf + (size_t)n * (size_t)n;
    m->C = m->B + (size_t)n * (size_t)p;
    *out = m;
    return WR_OK;
}

void wr_lss_destroy(wr_lss *m)
{
    if (!m) return;
    free(m->A);
    free(m);
}

int wr_lss_freqresp(const wr_lss *m, double omega, double complex *H, wr_error *err)
{
    const int n = m->n, p = m->p;
    lapack_complex_double *M = malloc(sizeof *M * (size_t)n * (size_t)(n + p));
    lapack_int *piv = malloc(sizeof *piv * (size_t)n);
    int rc = WR_OK;
    if (!M || !piv) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory");
        goto done;
    }
    lapack_complex_double *X = M + (size_t)n * (size_t)n; /* n x p */
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) M[i * n + j] = -m->A[i * n + j];
        M[i * n + i] += CMPLX(0.0, omega);
        for (int q = 0; q < p; q++) X[i * p + q] = m->B[i * p + q];
    }
    if (LAPACKE_zgesv(LAPACK_ROW_MAJOR, n, p, M, n, piv, X, p) != 0) {
        rc = wr_error_set(err, WR_ENUMERIC,
                          "state-space frequency response at %g rad/s: i omega I - A singular",
                          omega);
        goto done;
    }
    for (int a = 0; a < p; a++)
        for (int q = 0; q < p; q++) {
            double complex s = 0.0;
            for (int i = 0; i < n; i++) s += m->C[a * n + i] * X[i * p + q];
            H[a * p + q] = s;
        }
done:
    free(M);
    free(piv);
    return rc;
}

int wr_lss_from_ss_blocks(int k, const wr_ss *const *ss, wr_lss **out, wr_error *err)
{
    *out = NULL;
    int n = 0;
    for (int i = 0; i < k; i++) {
        if (!ss || !ss[i]) return wr_error_set(err, WR_EINVAL, "block %d: no model", i);
        n += ss[i]->n;
    }
    int rc = wr_lss_create(n, k, out, err);
    if (rc) return rc;
    wr_lss *m = *out;
    for (int i = 0, o = 0; i < k; o += ss[i]->n, i++) {
        const int ni = ss[i]->n;
        for (int r = 0; r < ni; r++) {
            for (int c = 0; c < ni; c++) m->A[(o + r) * n + o + c] = ss[i]->A[r * ni + c];
            m->B[(o + r) * k + i] = ss[i]->B[r];
            m->C[i * n + o + r] = ss[i]->C[r];
        }
    }
    return WR_OK;
}
