/*
 * Common-pole vector fitting of an N x N receptance matrix, its real N-port realisation, and
 * passivity check and enforcement (wrsim/fit_mimo.h; docs/multibody.md).
 *
 * Fit (scaled as fit.c: s = i omega/omega_ref, h/h_ref; omega_ref = 2 pi sqrt(f_1 f_K),
 * h_ref the geometric mean of the diagonal |h_pp|). Entries e = (p, q), p <= q, Ne = N(N+1)/2.
 *   pole identification, stacked: for every entry and point,
 *     sum_j c_ej phi_j(s_k) - h_ek [sum_j ct_j phi_j(s_k) + dt] = 0   (weight 1/|h_ek|),
 *   plus one relaxation row  scale Re sum_k [sum_j ct_j phi_j(s_k) + dt] = scale K, with
 *   scale = sqrt(Ne K)/K (Gustavsen 2006); dt = 1 if the relaxed |dt| < WR_VFM_DT_MIN;
 *   relocation: zeros of sigma (wr_vf_relocate, as the SISO kernel), stable by flipping;
 *   residues: per entry, sum_j c_ej phi_j(s_k) = h_ek with the final poles.
 * Unknowns n Ne + n + 1; every least-squares problem by wr_fit_lsq (equilibrated SVD).
 *
 * Passivity: G(omega) = (Y + Y^H)/2, Y = i omega H(i omega); eigenvalues by LAPACKE zheev.
 * A frequency violates when lambda_min < -WR_VFM_EIG_TOL max|lambda| (rounding allowance).
 * Enforcement: residue perturbation, constraints Re(v^H dY v) = -lambda + margin for every
 * negative eigenvalue at every violating frequency, margin = WR_VFM_MARGIN max|lambda|;
 * unknowns the real residue parameters scaled by the norm of their basis function over the
 * fit points (weight 1/|h|), so the minimum-norm solution (dgelsd) is the smallest relative
 * change of the fitted response to first order.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim/fit_mimo.h"
#include "fit/fit_internal.h"

#define WR_TWO_PI 6.283185307179586476925286766559
#define WR_VFM_DT_MIN 1e-8   /* relaxed dt below this: dt = 1 (as vecfit.c) */
#define WR_VFM_EIG_TOL 1e-12 /* eigenvalues above -tol max|lambda| count as non-negative */
#define WR_VFM_MARGIN 1e-6   /* enforcement target: lambda = +margin max|lambda| */
#define WR_VFM_RCOND 1e-8    /* enforcement: singular values below this (relative) dropped */
#define WR_VFM_HALVINGS 6    /* enforcement: step halvings when a pass makes things worse */

void wr_mimo_fit_params_default(wr_mimo_fit_params *p)
{
    p->n_poles = 20;
    p->vf_iter = 30;
    p->vf_tol = 1e-10;
    p->pole_max_rad_s = 0.0;
}

void wr_mimo_fit_destroy(wr_mimo_fit *m)
{
    if (!m) return;
    free(m->r);
    free(m);
}

/* The distinct poles (pairs with Im p > 0 once) of the full list. */
static int distinct_poles(const wr_mimo_fit *m, wr_vf_pole *P)
{
    int ns = 0;
    for (int j = 0; j < m->n;) {
        P[ns].p = m->poles[j];
        P[ns].pair = cimag(m->poles[j]) > 0.0;
        j += P[ns++].pair ? 2 : 1;
    }
    return ns;
}

void wr_mimo_fit_eval(const wr_mimo_fit *m, double omega, double complex *H)
{
    const int N = m->N, n = m->n;
    double complex s = CMPLX(0.0, omega);
    for (int p = 0; p < N; p++)
        for (int q = 0; q < N; q++) {
            const double complex *r = m->r + (size_t)(p * N + q) * n;
            double complex v = 0.0;
            for (int j = 0; j < n; j++) v += r[j] / (s - m->poles[j]);
            H[p * N + q] = v;
        }
}

int wr_mimo_fit_assess(wr_mimo_fit *m, int K, const double *f_Hz, const double complex *h,
                       wr_error *err)
{
    const int N = m->N;
    double complex *H = malloc(sizeof *H * (size_t)(N * N));
    if (!H) return wr_error_set(err, WR_ENOMEM, "out of memory");
    double s2 = 0, s2d = 0, mx = 0, mxd = 0;
    int cnt = 0;
    for (int k = 0; k < K; k++) {
        wr_mimo_fit_eval(m, WR_TWO_PI * f_Hz[k], H);
        for (int p = 0; p < N; p++)
            for (int q = p; q < N; q++) {
                double complex e = H[p * N + q] / h[(size_t)k * N * N + p * N + q];
                double dB = 20.0 * log10(cabs(e)), deg = carg(e) * 180.0 / M_PI;
                s2 += dB * dB;
                s2d += deg * deg;
                mx = fmax(mx, fabs(dB));
                mxd = fmax(mxd, fabs(deg));
                cnt++;
            }
    }
    m->rms_dB = sqrt(s2 / cnt);
    m->rms_deg = sqrt(s2d / cnt);
    m->max_dB = mx;
    m->max_deg = mxd;
    free(H);
    return WR_OK;
}

int wr_mimo_fit_create(const wr_mimo_fit_params *prm, int N, int K, const double *f_Hz,
                       const double complex *h, wr_mimo_fit **out, wr_error *err)
{
    *out = NULL;
    if (!prm || prm->n_poles < 2 || prm->n_poles > WR_MIMO_MAX_POLES || prm->vf_iter < 1)
        return wr_error_set(err, WR_EINVAL, "MIMO fit: n_poles = %d: need 2..%d",
                            prm ? prm->n_poles : 0, WR_MIMO_MAX_POLES);
    if (!(prm->pole_max_rad_s >= 0.0) || !isfinite(prm->pole_max_rad_s))
        return wr_error_set(err, WR_EINVAL, "MIMO fit: pole_max_rad_s = %g rad/s: must be finite "
                            "and >= 0 (0: no limit)", prm->pole_max_rad_s);
    const int n = prm->n_poles, Ne = N * (N + 1) / 2;
    if (N < 1 || N > 16 || !f_Hz || !h)
        return wr_error_set(err, WR_EINVAL, "MIMO fit: N = %d ports, need 1..16", N);
    if (K < n + 1)
        return wr_error_set(err, WR_EINVAL, "MIMO fit: %d points for %d poles: need > n", K, n);
    for (int k = 0; k < K; k++) {
        if (!(f_Hz[k] > 0.0) || !isfinite(f_Hz[k]) || (k && !(f_Hz[k] > f_Hz[k - 1])))
            return wr_error_set(err, WR_EINVAL,
                                "MIMO fit: f_Hz[%d] = %g Hz: must be positive, increasing", k,
                                f_Hz[k]);
        for (int p = 0; p < N; p++)
            for (int q = p; q < N; q++) {
                double complex v = h[(size_t)k * N * N + p * N + q];
                if (!isfinite(creal(v)) || !isfinite(cimag(v)) || cabs(v) == 0.0)
                    return wr_error_set(err, WR_EINVAL,
                                        "MIMO fit: h[%d][%d][%d] at %g Hz is zero or not finite",
                                        k, p, q, f_Hz[k]);
            }
    }
    const double wref = WR_TWO_PI * sqrt(f_Hz[0] * f_Hz[K - 1]);
    double lg = 0.0;
    for (int k = 0; k < K; k++)
        for (int p = 0; p < N; p++) lg += log(cabs(h[(size_t)k * N * N + p * N + p]));
    const double href = exp(lg / (K * N));

    const int rows = 2 * K * Ne + 1, cols = n * Ne + n + 1;
    wr_fit_data d = {0};
    d.K = K;
    d.M = malloc(sizeof(double) * (size_t)rows * (size_t)cols);
    d.rhs = malloc(sizeof(double) * (size_t)(rows > cols ? rows : cols));
    d.sv = malloc(sizeof(double) * (size_t)cols);
    d.colscale = malloc(sizeof(double) * (size_t)cols);
    double complex *s = malloc(sizeof *s * (size_t)K), *hs = malloc(sizeof *hs * (size_t)K * Ne);
    double complex *phi = malloc(sizeof *phi * (size_t)K * n);
    double *x = malloc(sizeof(double) * (size_t)cols), *Hm = malloc(sizeof(double) * n * n);
    wr_mimo_fit *m = calloc(1, sizeof *m);
    int rc = WR_OK;
    if (!d.M || !d.rhs || !d.sv || !d.colscale || !s || !hs || !phi || !x || !Hm || !m ||
        !(m->r = calloc((size_t)N * N * n, sizeof *m->r))) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory");
        goto done;
    }
    for (int k = 0; k < K; k++) {
        s[k] = CMPLX(0.0, WR_TWO_PI * f_Hz[k] / wref);
        for (int p = 0, e = 0; p < N; p++)
            for (int q = p; q < N; q++, e++) hs[(size_t)e * K + k] = h[(size_t)k * N * N + p * N + q] / href;
    }
    wr_vf_pole P[WR_MIMO_MAX_POLES], Pold[WR_MIMO_MAX_POLES];
    int ns = wr_vf_start_poles(n, cimag(s[0]), cimag(s[K - 1]), P);
    double ct[WR_MIMO_MAX_POLES], dt = 1.0;
    for (int it = 0; it < prm->vf_iter; it++) {
        for (int k = 0; k < K; k++) wr_vf_basis(ns, P, s[k], phi + (size_t)k * n);
        for (int relaxed = 1; relaxed >= 0; relaxed--) {
            const int c1 = relaxed ? cols : cols - 1, r1 = relaxed ? rows : rows - 1;
            memset(d.M, 0, sizeof(double) * (size_t)r1 * (size_t)c1);
            const double scale = sqrt((double)Ne * K) / K;
            for (int e = 0; e < Ne; e++)
                for (int k = 0; k < K; k++) {
                    const double complex hk = hs[(size_t)e * K + k];
                    const double w = 1.0 / cabs(hk);
                    const size_t ro = (size_t)(2 * (e * K + k));
                    const double complex *ph = phi + (size_t)k * n;
                    for (int j = 0; j < n; j++) {
                        size_t cc = (size_t)(e * n + j), cs = (size_t)(Ne * n + j);
                        d.M[cc * r1 + ro] = w * creal(ph[j]);
                        d.M[cc * r1 + ro + 1] = w * cimag(ph[j]);
                        d.M[cs * r1 + ro] = -w * creal(hk * ph[j]);
                        d.M[cs * r1 + ro + 1] = -w * cimag(hk * ph[j]);
                    }
                    if (relaxed) {
                        size_t cd = (size_t)(Ne * n + n);
                        d.M[cd * r1 + ro] = -w * creal(hk);
                        d.M[cd * r1 + ro + 1] = -w * cimag(hk);
                        d.rhs[ro] = d.rhs[ro + 1] = 0.0;
                    } else {
                        d.rhs[ro] = w * creal(hk);
                        d.rhs[ro + 1] = w * cimag(hk);
                    }
                }
            if (relaxed) {
                const size_t rr = (size_t)(rows - 1);
                for (int k = 0; k < K; k++)
                    for (int j = 0; j < n; j++)
                        d.M[(size_t)(Ne * n + j) * r1 + rr] += scale * creal(phi[(size_t)k * n + j]);
                d.M[(size_t)(Ne * n + n) * r1 + rr] = scale * K;
                d.rhs[rr] = scale * K;
            }
            if ((rc = wr_fit_lsq(&d, r1, c1, x, "MIMO vector fitting pole identification", err)))
                goto done;
            memcpy(ct, x + Ne * n, sizeof(double) * (size_t)n);
            dt = relaxed ? x[Ne * n + n] : 1.0;
            if (!relaxed || fabs(dt) >= WR_VFM_DT_MIN) break;
        }
        int ns_old = ns;
        memcpy(Pold, P, sizeof *P * (size_t)ns);
        if ((rc = wr_vf_relocate(n, &ns, P, ct, dt, Hm, err))) goto done;
        m->iterations++;
        double move = ns == ns_old ? 0.0 : HUGE_VAL;
        for (int i = 0; i < ns && ns == ns_old; i++)
            move = fmax(move, cabs(P[i].p - Pold[i].p) / cabs(P[i].p));
        if (move < prm->vf_tol) break;
    }
    /* residues of every entry with the common poles, a fast one held at the limit first */
    m->n_poles_held = wr_vf_hold_poles(ns, P, prm->pole_max_rad_s / wref);
    for (int k = 0; k < K; k++) wr_vf_basis(ns, P, s[k], phi + (size_t)k * n);
    m->N = N;
    m->n = n;
    for (int i = 0, q = 0; i < ns; i++) {
        m->poles[q++] = wref * P[i].p;
        if (P[i].pair) m->poles[q++] = wref * conj(P[i].p);
    }
    for (int p = 0, e = 0; p < N; p++)
        for (int q = p; q < N; q++, e++) {
            for (int k = 0; k < K; k++) {
                const double complex hk = hs[(size_t)e * K + k];
                const double w = 1.0 / cabs(hk);
                for (int j = 0; j < n; j++) {
                    d.M[(size_t)j * (2 * K) + 2 * k] = w * creal(phi[(size_t)k * n + j]);
                    d.M[(size_t)j * (2 * K) + 2 * k + 1] = w * cimag(phi[(size_t)k * n + j]);
                }
                d.rhs[2 * k] = w * creal(hk);
                d.rhs[2 * k + 1] = w * cimag(hk);
            }
            if ((rc = wr_fit_lsq(&d, 2 * K, n, x, "MIMO vector fitting residues", err)))
                goto done;
            double complex *rp = m->r + (size_t)(p * N + q) * n, *rq = m->r + (size_t)(q * N + p) * n;
            for (int i = 0, c = 0, j = 0; i < ns; i++) {
                if (P[i].pair) {
                    double complex r = href * wref * CMPLX(x[c], x[c + 1]);
                    rp[j] = rq[j] = r;
                    rp[j + 1] = rq[j + 1] = conj(r);
                    j += 2;
                    c += 2;
                } else {
                    rp[j] = rq[j] = href * wref * x[c++];
                    j++;
                }
            }
        }
    rc = wr_mimo_fit_assess(m, K, f_Hz, h, err);
done:
    free(d.M);
    free(d.rhs);
    free(d.sv);
    free(d.colscale);
    free(s);
    free(hs);
    free(phi);
    free(x);
    free(Hm);
    if (rc)
        wr_mimo_fit_destroy(m);
    else
        *out = m;
    return rc;
}

int wr_mimo_fit_realise(const wr_mimo_fit *m, wr_lss **out, wr_error *err)
{
    const int N = m->N, n = m->n;
    int rc = wr_lss_create(n * N, N, out, err);
    if (rc) return rc;
    wr_lss *L = *out;
    const int ns = n * N;
    int o = 0;
    for (int q = 0; q < N; q++)
        for (int j = 0; j < n;) {
            const double complex p = m->poles[j];
            const int pair = cimag(p) > 0.0;
            L->A[o * ns + o] = creal(p);
            L->B[o * N + q] = 1.0;
            for (int a = 0; a < N; a++) {
                double complex r = m->r[(size_t)(a * N + q) * n + j];
                L->C[a * ns + o] = pair ? 2.0 * creal(r) : creal(r);
                if (pair) L->C[a * ns + o + 1] = 2.0 * cimag(r);
            }
            if (pair) {
                L->A[o * ns + o + 1] = cimag(p);
                L->A[(o + 1) * ns + o] = -cimag(p);
                L->A[(o + 1) * ns + o + 1] = creal(p);
            }
            o += pair ? 2 : 1;
            j += pair ? 2 : 1;
        }
    return WR_OK;
}

/* G = (Y + Y^H)/2, Y = i omega H, its eigenvalues (ascending) and, if vec, eigenvectors
 * (columns of G, row-major). */
static int herm_part(const wr_mimo_fit *m, double omega, double complex *G, double *lam,
                     int vec, wr_error *err)
{
    const int N = m->N;
    double complex H[16 * 16];
    wr_mimo_fit_eval(m, omega, H);
    for (int p = 0; p < N; p++)
        for (int q = 0; q < N; q++) {
            double complex ypq = CMPLX(0.0, omega) * H[p * N + q];
            double complex yqp = CMPLX(0.0, omega) * H[q * N + p];
            G[p * N + q] = 0.5 * (ypq + conj(yqp));
        }
    if (LAPACKE_zheev(LAPACK_ROW_MAJOR, vec ? 'V' : 'N', 'U', N, G, N, lam) != 0)
        return wr_error_set(err, WR_ENUMERIC, "passivity: zheev failed at %g rad/s", omega);
    return WR_OK;
}

static double grid_f(double f_lo, double f_hi, int npts, int k)
{
    return f_lo * pow(f_hi / f_lo, (double)k / (npts - 1));
}

int wr_mimo_fit_check_passivity(const wr_mimo_fit *m, double f_lo, double f_hi, int npts,
                                wr_passivity_report *rep, wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "passivity fmin", f_lo, "Hz")) ||
        (rc = wr_check_positive(err, "passivity fmax", f_hi, "Hz")))
        return rc;
    if (npts < 2 || !(f_hi > f_lo))
        return wr_error_set(err, WR_EINVAL, "passivity check: %d points over %g..%g Hz", npts,
                            f_lo, f_hi);
    double complex G[16 * 16];
    double lam[16];
    rep->passive = 1;
    rep->n_checked = npts;
    rep->n_violations = 0;
    rep->min_eig = HUGE_VAL;
    rep->f_worst_Hz = f_lo;
    for (int k = 0; k < npts; k++) {
        double f = grid_f(f_lo, f_hi, npts, k);
        if ((rc = herm_part(m, WR_TWO_PI * f, G, lam, 0, err))) return rc;
        double big = fmax(fabs(lam[0]), fabs(lam[m->N - 1]));
        double rel = big > 0.0 ? lam[0] / big : 0.0;
        if (rel < rep->min_eig) {
            rep->min_eig = rel;
            rep->f_worst_Hz = f;
        }
        if (rel < -WR_VFM_EIG_TOL) {
            rep->passive = 0;
            rep->n_violations++;
        }
    }
    return WR_OK;
}

/* r += step * dx, dx the scaled solution z of the enforcement problem (dx = z / D). */
static void apply_step(wr_mimo_fit *m, const wr_vf_pole *P, int ns, const double *z,
                       const double *D, double step)
{
    const int N = m->N, n = m->n;
    for (int p = 0, e = 0; p < N; p++)
        for (int q = p; q < N; q++, e++) {
            double complex *rp = m->r + (size_t)(p * N + q) * n;
            double complex *rq = m->r + (size_t)(q * N + p) * n;
            for (int i = 0, c = 0, j = 0; i < ns; i++) {
                const double *dz = z + e * n + c;
                const double *sc = D + e * n + c;
                if (P[i].pair) {
                    rp[j] += step * CMPLX(dz[0] / sc[0], dz[1] / sc[1]);
                    rp[j + 1] = conj(rp[j]);
                    if (p != q) rq[j] = rp[j], rq[j + 1] = rp[j + 1];
                    c += 2;
                    j += 2;
                } else {
                    rp[j] += step * dz[0] / sc[0];
                    if (p != q) rq[j] = rp[j];
                    c++;
                    j++;
                }
            }
        }
}

int wr_mimo_fit_enforce_passivity(wr_mimo_fit *m, int K, const double *f_Hz,
                                  const double complex *h, double f_lo, double f_hi, int npts,
                                  int max_iter, wr_passivity_report *rep, wr_error *err)
{
    const int N = m->N, n = m->n, Ne = N * (N + 1) / 2, nx = Ne * n;
    int rc = wr_mimo_fit_check_passivity(m, f_lo, f_hi, npts, rep, err);
    if (rc) return rc;
    if ((rc = wr_mimo_fit_assess(m, K, f_Hz, h, err))) return rc;
    rep->enforced = rep->refused = 0;
    rep->iterations = 0;
    rep->rms_dB_before = rep->rms_dB_after = m->rms_dB;
    rep->min_eig_after = rep->min_eig;
    if (rep->passive) return WR_OK;
    wr_vf_pole P[WR_MIMO_MAX_POLES];
    const int ns = distinct_poles(m, P);
    const int maxc = npts * N;
    double *D = calloc((size_t)nx, sizeof(double));
    double *A = malloc(sizeof(double) * (size_t)maxc * (size_t)nx);
    double *b = malloc(sizeof(double) * (size_t)(maxc > nx ? maxc : nx));
    double *sv = malloc(sizeof(double) * (size_t)(maxc < nx ? maxc : nx));
    double complex phi[WR_MIMO_MAX_POLES];
    double *lmin = malloc(sizeof(double) * (size_t)npts);
    double complex *r0 = malloc(sizeof *r0 * (size_t)N * N * n);
    if (!D || !A || !b || !sv || !lmin || !r0) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory");
        goto done;
    }
    /* parameter scales: norm of each basis function over the fit points, weight 1/|h_e| */
    for (int k = 0; k < K; k++) {
        wr_vf_basis(ns, P, CMPLX(0.0, WR_TWO_PI * f_Hz[k]), phi);
        for (int p = 0, e = 0; p < N; p++)
            for (int q = p; q < N; q++, e++) {
                double w = 1.0 / cabs(h[(size_t)k * N * N + p * N + q]);
                for (int j = 0; j < n; j++) D[e * n + j] += w * w * cabs(phi[j]) * cabs(phi[j]);
            }
    }
    for (int i = 0; i < nx; i++) D[i] = sqrt(D[i]);
    double complex G[16 * 16];
    double lam[16];
    double worst = rep->min_eig;
    for (int it = 0; it < max_iter && worst < -WR_VFM_EIG_TOL; it++) {
        /* constraints at the local minima of the smallest relative eigenvalue */
        for (int k = 0; k < npts; k++) {
            if ((rc = herm_part(m, WR_TWO_PI * grid_f(f_lo, f_hi, npts, k), G, lam, 0, err)))
                goto done;
            double big = fmax(fabs(lam[0]), fabs(lam[N - 1]));
            lmin[k] = big > 0.0 ? lam[0] / big : 0.0;
        }
        int nrow = 0;
        for (int k = 0; k < npts; k++) {
            if (!(lmin[k] < -WR_VFM_EIG_TOL) || (k > 0 && lmin[k - 1] < lmin[k]) ||
                (k + 1 < npts && lmin[k + 1] < lmin[k]))
                continue;
            double w = WR_TWO_PI * grid_f(f_lo, f_hi, npts, k);
            if ((rc = herm_part(m, w, G, lam, 1, err))) goto done;
            double big = fmax(fabs(lam[0]), fabs(lam[N - 1]));
            wr_vf_basis(ns, P, CMPLX(0.0, w), phi);
            for (int i = 0; i < N && lam[i] < -WR_VFM_EIG_TOL * big; i++) {
                for (int p = 0, e = 0; p < N; p++)
                    for (int q = p; q < N; q++, e++) {
                        double complex vp = G[p * N + i], vq = G[q * N + i];
                        double complex c = p == q ? conj(vp) * vp : conj(vp) * vq + conj(vq) * vp;
                        for (int j = 0; j < n; j++)
                            A[(size_t)(e * n + j) * maxc + nrow] =
                                creal(CMPLX(0.0, w) * phi[j] * c) / D[e * n + j];
                    }
                b[nrow++] = -lam[i] + WR_VFM_MARGIN * big;
            }
        }
        if (nrow == 0) break;
        /* compact to nrow rows (column-major, leading dimension nrow) */
        for (int c = 1; c < nx; c++)
            memmove(A + (size_t)c * nrow, A + (size_t)c * maxc, sizeof(double) * nrow);
        /* LAPACKE's NaN check reads max(nrow, nx) entries of b: the ones past nrow are only
         * dgelsd's output space, but uninitialised memory there (a NaN) fails the call */
        for (int i = nrow; i < nx; i++) b[i] = 0.0;
        lapack_int rank;
        if (LAPACKE_dgelsd(LAPACK_COL_MAJOR, nrow, nx, 1, A, nrow, b, nrow > nx ? nrow : nx, sv,
                           WR_VFM_RCOND, &rank) != 0) {
            rc = wr_error_set(err, WR_ENUMERIC, "passivity enforcement: dgelsd failed");
            goto done;
        }
        /* apply the step, halved while it makes the worst violation worse */
        memcpy(r0, m->r, sizeof *r0 * (size_t)N * N * n);
        double step = 1.0;
        for (int half = 0; half <= WR_VFM_HALVINGS; half++, step *= 0.5) {
            memcpy(m->r, r0, sizeof *r0 * (size_t)N * N * n);
            apply_step(m, P, ns, b, D, step);
            wr_passivity_report t;
            if ((rc = wr_mimo_fit_check_passivity(m, f_lo, f_hi, npts, &t, err))) goto done;
            if (t.min_eig > worst || half == WR_VFM_HALVINGS) {
                worst = t.min_eig;
                break;
            }
        }
        rep->iterations++;
        rep->enforced = 1;
    }
    wr_passivity_report after;
    if ((rc = wr_mimo_fit_check_passivity(m, f_lo, f_hi, npts, &after, err)) ||
        (rc = wr_mimo_fit_assess(m, K, f_Hz, h, err)))
        goto done;
    rep->min_eig_after = after.min_eig;
    rep->rms_dB_after = m->rms_dB;
    rep->passive = after.passive;
    if (!after.passive) {
        rep->refused = 1;
        rc = wr_error_set(err, WR_ECONVERGE,
                          "passivity enforcement: still not passive after %d passes (smallest "
                          "relative eigenvalue %.3g at %g Hz): order refused",
                          rep->iterations, after.min_eig, after.f_worst_Hz);
    }
done:
    free(lmin);
    free(r0);
    free(D);
    free(A);
    free(b);
    free(sv);
    return rc;
}
