/*
 * Relaxed vector fitting on the scaled problem (model.md 4.5; Gustavsen & Semlyen, IEEE
 * TPWRD 14 (1999) 1052-1061; Gustavsen, IEEE TPWRD 21 (2006) 1587-1592).
 *
 * Model: H(s) = sum_{n=1}^{N} r_n / (s - p_n), strictly proper (d = e = 0: a receptance
 * falls as b1/s). Real poles have real residues; complex poles come in conjugate pairs with
 * conjugate residues. Real basis: a real pole p gives phi = 1/(s - p); a pair (p, p*) gives
 * phi1 = 1/(s-p) + 1/(s-p*), phi2 = i/(s-p) - i/(s-p*), with real unknowns (Re r, Im r).
 *
 * Iteration (poles p fixed):
 *   pole identification: sum c_n phi_n(s_k) - h_k [sum ct_n phi_n(s_k) + dt] = 0 (weighted
 *   by sqrt(wt_k)), plus the relaxation row  scale * Re sum_k [sum ct_n phi_n(s_k) + dt] =
 *   scale * K  with scale = ||sqrt(wt) h||_2 / K; if |dt| < WR_VF_DT_MIN the problem is
 *   re-solved with dt = 1 (classic VF).
 *   relocation: new poles = zeros of sigma = eig(A_r - b_r ct^T / dt), A_r block-diagonal
 *   ([p] for a real pole, [[Re p, Im p], [-Im p, Re p]] for a pair) and b_r = 1 or [2, 0];
 *   unstable poles are flipped (Re p -> -Re p) at every iteration.
 * With a limit pole_max > 0, a converged pole with |p| > pole_max is then moved to |p| =
 * pole_max along its ray (p pole_max / |p|) before the residues are fitted. (Holding it at
 * every relocation instead kept the iteration from settling: two wheels 100 m apart, whose
 * receptances agree to 5e-9, then fitted 1.3 % apart.)
 * Stops after vf_iter iterations or when no pole moves by more than vf_tol |p|.
 * Final residue identification: sum c_n phi_n(s_k) = h_k (weighted), linear LS.
 * Starting poles: pairs -b/100 + i b with b log-spaced over the band (model.md 4.5), and for
 * odd N one real pole at -sqrt(w_min w_max).
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fit/fit_internal.h"

#define WR_VF_DT_MIN 1e-8        /* relaxed dt below this: fall back to dt = 1 */
#define WR_VF_START_DAMPING 0.01 /* starting poles: Re p = -0.01 Im p */

void wr_vf_basis(int ns, const wr_vf_pole *P, double complex s, double complex *phi)
{
    int c = 0;
    for (int i = 0; i < ns; i++) {
        double complex u = 1.0 / (s - P[i].p);
        if (P[i].pair) {
            double complex v = 1.0 / (s - conj(P[i].p));
            phi[c++] = u + v;
            phi[c++] = WR_I * u - WR_I * v;
        } else {
            phi[c++] = u;
        }
    }
}

static int cmp_pole(const void *x, const void *y)
{
    const wr_vf_pole *a = x, *b = y;
    if (cimag(a->p) != cimag(b->p))
        return cimag(a->p) < cimag(b->p) ? -1 : 1;
    return creal(a->p) < creal(b->p) ? -1 : (creal(a->p) > creal(b->p));
}

int wr_vf_start_poles(int N, double wmin, double wmax, wr_vf_pole *P)
{
    int ns = 0, npair = N / 2;
    for (int i = 0; i < npair; i++) {
        double t = npair > 1 ? (double)i / (npair - 1) : 0.5;
        double b = wmin * pow(wmax / wmin, t);
        P[ns].p = CMPLX(-WR_VF_START_DAMPING * b, b);
        P[ns++].pair = 1;
    }
    if (N % 2) {
        P[ns].p = -sqrt(wmin * wmax);
        P[ns++].pair = 0;
    }
    qsort(P, (size_t)ns, sizeof *P, cmp_pole);
    return ns;
}

/* Solve the pole-identification problem; ct receives N values, *dt the constant. */
static int identify(wr_fit_data *d, int N, int ns, const wr_vf_pole *P, double complex *phi,
                    double *x, double *ct, double *dt, wr_error *err)
{
    int rc, K = d->K;
    for (int relaxed = 1; relaxed >= 0; relaxed--) {
        int cols = relaxed ? 2 * N + 1 : 2 * N, rows = relaxed ? 2 * K + 1 : 2 * K;
        double hn = 0.0;
        if (relaxed) {
            for (int j = 0; j < cols; j++)
                d->M[(size_t)j * (size_t)rows + (size_t)(2 * K)] = 0.0;
            d->rhs[2 * K] = 0.0;
            for (int k = 0; k < K; k++)
                hn += d->wt[k] * cabs(d->h[k]) * cabs(d->h[k]);
        }
        double scale = sqrt(hn) / K;
        for (int k = 0; k < K; k++) {
            double w = sqrt(d->wt[k]);
            wr_vf_basis(ns, P, d->s[k], phi);
            for (int j = 0; j < cols; j++) {
                double complex v = j < N ? phi[j] : j < 2 * N ? -d->h[k] * phi[j - N] : -d->h[k];
                d->M[(size_t)j * (size_t)rows + (size_t)k] = w * creal(v);
                d->M[(size_t)j * (size_t)rows + (size_t)(K + k)] = w * cimag(v);
                if (relaxed && j >= N)
                    d->M[(size_t)j * (size_t)rows + (size_t)(2 * K)] +=
                        scale * creal(j < 2 * N ? phi[j - N] : 1.0);
            }
            d->rhs[k] = relaxed ? 0.0 : w * creal(d->h[k]);
            d->rhs[K + k] = relaxed ? 0.0 : w * cimag(d->h[k]);
        }
        if (relaxed)
            d->rhs[2 * K] = scale * K;
        if ((rc = wr_fit_lsq(d, rows, cols, x, "vector fitting pole identification", err)))
            return rc;
        memcpy(ct, x + N, (size_t)N * sizeof *ct);
        *dt = relaxed ? x[2 * N] : 1.0;
        if (!relaxed || fabs(*dt) >= WR_VF_DT_MIN)
            return WR_OK;
    }
    return WR_OK;
}

int wr_vf_relocate(int N, int *ns, wr_vf_pole *P, const double *ct, double dt, double *H,
                    wr_error *err)
{
    double wr[WR_VF_MAX_POLES], wi[WR_VF_MAX_POLES], b[WR_VF_MAX_POLES];
    memset(H, 0, (size_t)N * (size_t)N * sizeof *H);
    int c = 0;
    for (int i = 0; i < *ns; i++) {
        double pr = creal(P[i].p), pi = cimag(P[i].p);
        if (P[i].pair) {
            H[(size_t)c * (size_t)N + (size_t)c] = pr;
            H[(size_t)c * (size_t)N + (size_t)c + 1] = pi;
            H[(size_t)(c + 1) * (size_t)N + (size_t)c] = -pi;
            H[(size_t)(c + 1) * (size_t)N + (size_t)c + 1] = pr;
            b[c] = 2.0;
            b[c + 1] = 0.0;
            c += 2;
        } else {
            H[(size_t)c * (size_t)N + (size_t)c] = pr;
            b[c] = 1.0;
            c += 1;
        }
    }
    for (int r = 0; r < N; r++)
        for (int q = 0; q < N; q++)
            H[(size_t)r * (size_t)N + (size_t)q] -= b[r] * ct[q] / dt;
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', N, H, N, wr, wi, NULL, 1, NULL, 1);
    if (info != 0)
        return wr_error_set(err, WR_ENUMERIC, "vector fitting: dgeev failed (info = %d) "
                            "relocating poles", (int)info);
    int n = 0;
    for (int j = 0; j < N; j++) {
        if (!isfinite(wr[j]) || !isfinite(wi[j]))
            return wr_error_set(err, WR_ENUMERIC, "vector fitting: relocated pole not finite");
        if (wi[j] < 0.0)
            continue;
        P[n].p = CMPLX(-fabs(wr[j]), wi[j]); /* flip unstable poles */
        P[n].pair = wi[j] > 0.0;
        n++;
    }
    *ns = n;
    qsort(P, (size_t)n, sizeof *P, cmp_pole);
    return WR_OK;
}

int wr_vf_hold_poles(int ns, wr_vf_pole *P, double pmax)
{
    /* the k-th real pole beyond the limit goes to -pmax (1 - 0.05 k): held poles stay distinct
     * (two at one point would make the residue fit rank-deficient) */
    int k = 0, held = 0;
    for (int i = 0; i < ns && pmax > 0.0; i++) {
        const double a = cabs(P[i].p);
        if (a <= pmax) continue;
        P[i].p *= (P[i].pair ? pmax : pmax * (1.0 - 0.05 * k++)) / a;
        held += P[i].pair ? 2 : 1;
    }
    return held;
}

int wr_fit_vector(const wr_fit_params *p, wr_fit_data *d, wr_fit_scaled *out, wr_error *err)
{
    int rc, N = p->n, K = d->K, ns = 0;
    wr_vf_pole P[WR_TF_MAX_ORDER], Pold[WR_TF_MAX_ORDER];
    double x[2 * WR_TF_MAX_ORDER + 1], ct[WR_TF_MAX_ORDER], dt;
    double complex phi[WR_TF_MAX_ORDER];
    double *Hm = malloc((size_t)N * (size_t)N * sizeof *Hm);
    if (!Hm)
        return wr_error_set(err, WR_ENOMEM, "vector fitting: out of memory");

    ns = wr_vf_start_poles(N, cimag(d->s[0]), cimag(d->s[K - 1]), P);

    out->iterations = 0;
    for (int it = 0; it < p->vf_iter; it++) {
        int ns_old = ns;
        memcpy(Pold, P, (size_t)ns * sizeof *P);
        if ((rc = identify(d, N, ns, P, phi, x, ct, &dt, err)) ||
            (rc = wr_vf_relocate(N, &ns, P, ct, dt, Hm, err)))
            goto fail;
        out->iterations++;
        double move = ns == ns_old ? 0.0 : HUGE_VAL;
        for (int i = 0; i < ns && ns == ns_old; i++)
            move = fmax(move, cabs(P[i].p - Pold[i].p) / cabs(P[i].p));
        if (move < p->vf_tol)
            break;
    }

    /* Residues with the final poles, a fast one held at the limit first. */
    out->n_held = wr_vf_hold_poles(ns, P, out->pole_max);
    for (int k = 0; k < K; k++) {
        double w = sqrt(d->wt[k]);
        wr_vf_basis(ns, P, d->s[k], phi);
        for (int j = 0; j < N; j++) {
            d->M[(size_t)j * (size_t)(2 * K) + (size_t)k] = w * creal(phi[j]);
            d->M[(size_t)j * (size_t)(2 * K) + (size_t)(K + k)] = w * cimag(phi[j]);
        }
        d->rhs[k] = w * creal(d->h[k]);
        d->rhs[K + k] = w * cimag(d->h[k]);
    }
    if ((rc = wr_fit_lsq(d, 2 * K, N, x, "vector fitting residue identification", err)))
        goto fail;
    int c = 0, q = 0;
    for (int i = 0; i < ns; i++) {
        if (P[i].pair) {
            double complex r = CMPLX(x[c], x[c + 1]);
            out->p[q] = P[i].p;
            out->r[q++] = r;
            out->p[q] = conj(P[i].p);
            out->r[q++] = conj(r);
            c += 2;
        } else {
            out->p[q] = P[i].p;
            out->r[q++] = x[c++];
        }
    }

    /* Polynomial form: A = prod (s - p_j), B = sum_j r_j prod_{l != j} (s - p_l). */
    wr_fit_poly_from_roots(N, out->p, out->a);
    double complex acc[WR_TF_MAX_ORDER];
    for (int i = 0; i < N; i++)
        acc[i] = 0.0;
    for (int j = 0; j < N; j++) {
        double complex cpoly[WR_TF_MAX_ORDER];
        cpoly[0] = 1.0;
        int deg = 0;
        for (int l = 0; l < N; l++) {
            if (l == j)
                continue;
            cpoly[deg + 1] = 0.0;
            for (int t = deg + 1; t >= 1; t--)
                cpoly[t] -= out->p[l] * cpoly[t - 1];
            deg++;
        }
        for (int i = 0; i < N; i++)
            acc[i] += out->r[j] * cpoly[i];
    }
    for (int i = 0; i < N; i++)
        out->b[i] = creal(acc[i]);
    rc = WR_OK;
fail:
    free(Hm);
    return rc;
}
