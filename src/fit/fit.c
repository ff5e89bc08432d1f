/*
 * Rational fitting driver (wrsim/fit.h; model.md 4.3-4.5; docs/track.md): input checks,
 * frequency and magnitude scaling, the shared least-squares solver, unscaling, stability
 * and conditioning checks, and the error statistics.
 *
 * Symbols: omega_k = 2 pi f_k (rad/s), h_k measured/computed receptance (m/N), H fitted
 * model (m/N), wt_k weights (default 1/|h_k|^2, i.e. relative error), omega_ref (rad/s),
 * h_ref (m/N). Error at a point: e = H/h; e_dB = 20 log10|e|, e_deg = arg(e) (degrees).
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fit/fit_internal.h"

#define WR_TWO_PI 6.283185307179586476925286766559
/* The polynomial (wr_tf) form must reproduce the pole-residue model to this many dB at
 * every fit point; beyond, the monic-coefficient form is too ill-conditioned to hand out. */
#define WR_FIT_TF_DEV_MAX_DB 0.05

void wr_fit_params_default(wr_fit_params *p)
{
    p->method = WR_FIT_INVFREQS;
    p->n = 4;
    p->m = 3;
    p->omega_ref_rad_s = WR_TWO_PI * 1000.0; /* model.md 4.3 */
    p->weights = NULL;
    p->sk_iter = 5;
    p->gn_iter = 30;
    p->gn_tol = 1e-10;
    p->vf_iter = 30;
    p->vf_tol = 1e-10;
    p->pole_max_rad_s = 0.0;
}

int wr_fit_params_check(const wr_fit_params *p, wr_error *err)
{
    int rc;
    if (!p)
        return wr_error_set(err, WR_EINVAL, "fit params must not be NULL");
    if (p->method != WR_FIT_INVFREQS && p->method != WR_FIT_VECTOR)
        return wr_error_set(err, WR_EINVAL, "fit method = %d: unknown", (int)p->method);
    if (p->n < 1 || p->n > WR_TF_MAX_ORDER)
        return wr_error_set(err, WR_EINVAL, "fit order n = %d poles: must be 1..%d", p->n,
                            WR_TF_MAX_ORDER);
    if (p->m < 0 || p->m >= p->n)
        return wr_error_set(err, WR_EINVAL, "fit numerator order m = %d with n = %d: need "
                            "0 <= m < n", p->m, p->n);
    if (p->method == WR_FIT_VECTOR && p->m != p->n - 1)
        return wr_error_set(err, WR_EINVAL, "vector fitting: m = %d must be n - 1 = %d "
                            "(strictly proper pole-residue model)", p->m, p->n - 1);
    if ((rc = wr_check_finite(err, "omega_ref_rad_s", p->omega_ref_rad_s, "rad/s")) ||
        (rc = wr_check_positive(err, "gn_tol", p->gn_tol, "(relative)")) ||
        (rc = wr_check_positive(err, "vf_tol", p->vf_tol, "(relative)")))
        return rc;
    if (!(p->pole_max_rad_s >= 0.0) || !isfinite(p->pole_max_rad_s))
        return wr_error_set(err, WR_EINVAL, "pole_max_rad_s = %g rad/s: must be finite and >= 0 "
                            "(0: no limit)", p->pole_max_rad_s);
    if (p->sk_iter < 0 || p->sk_iter > 1000 || p->gn_iter < 0 || p->gn_iter > 10000 ||
        p->vf_iter < 1 || p->vf_iter > 10000)
        return wr_error_set(err, WR_EINVAL, "fit iterations sk_iter = %d, gn_iter = %d, "
                            "vf_iter = %d: need 0..1000, 0..10000, 1..10000", p->sk_iter,
                            p->gn_iter, p->vf_iter);
    return WR_OK;
}

/* ---- shared helpers ---- */

int wr_fit_lsq(wr_fit_data *d, int rows, int cols, double *x, const char *what,
               wr_error *err)
{
    /* Column-equilibrated SVD least squares (LAPACK dgelsd): M D (D^-1 x) = rhs with
     * D = diag(1/||col_j||), so that rank decisions do not depend on the units of the
     * unknowns. */
    double *M = d->M;
    for (int j = 0; j < cols; j++) {
        double nrm = 0.0;
        for (int i = 0; i < rows; i++) {
            double v = M[(size_t)j * (size_t)rows + (size_t)i];
            if (!isfinite(v))
                return wr_error_set(err, WR_ENUMERIC, "%s: non-finite entry in the least-squares "
                                    "matrix (row %d, column %d)", what, i, j);
            nrm += v * v;
        }
        nrm = sqrt(nrm);
        if (!(nrm > 0.0))
            return wr_error_set(err, WR_ENUMERIC, "%s: unknown %d has a zero column "
                                "(ill-posed problem)", what, j);
        d->colscale[j] = nrm;
        for (int i = 0; i < rows; i++)
            M[(size_t)j * (size_t)rows + (size_t)i] /= nrm;
    }
    for (int i = 0; i < rows; i++)
        if (!isfinite(d->rhs[i]))
            return wr_error_set(err, WR_ENUMERIC, "%s: non-finite right-hand side (row %d)",
                                what, i);
    lapack_int rank = 0;
    lapack_int info = LAPACKE_dgelsd(LAPACK_COL_MAJOR, rows, cols, 1, M, rows, d->rhs,
                                     rows > cols ? rows : cols, d->sv, WR_FIT_RCOND, &rank);
    if (info != 0)
        return wr_error_set(err, WR_ENUMERIC, "%s: LAPACK dgelsd failed (info = %d)", what,
                            (int)info);
    if (rank < cols)
        return wr_error_set(err, WR_ENUMERIC, "%s: ill-conditioned least squares, rank %d of "
                            "%d unknowns (singular value ratio %.3g < rcond %.1e)", what,
                            (int)rank, cols, d->sv[cols - 1] / d->sv[0], WR_FIT_RCOND);
    for (int j = 0; j < cols; j++)
        x[j] = d->rhs[j] / d->colscale[j];
    return WR_OK;
}

void wr_fit_poly_from_roots(int n, const double complex *roots, double *a)
{
    double complex c[WR_TF_MAX_ORDER + 1];
    c[0] = 1.0;
    for (int k = 0; k < n; k++) {
        c[k + 1] = 0.0;
        for (int j = k + 1; j >= 1; j--)
            c[j] -= roots[k] * c[j - 1];
    }
    for (int j = 0; j < n; j++)
        a[j] = creal(c[j + 1]);
}

double complex wr_fit_poly_eval(int deg, const double *c, int monic, double complex z)
{
    double complex v = monic ? 1.0 : c[0];
    for (int j = monic ? 0 : 1; j < (monic ? deg : deg + 1); j++)
        v = v * z + c[j];
    return v;
}

int wr_fit_poly_roots(int n, const double *a, double complex *roots, wr_error *err)
{
    wr_tf t;
    memset(&t, 0, sizeof t);
    t.n = n;
    t.m = 0;
    t.b[0] = 1.0;
    memcpy(t.a, a, (size_t)n * sizeof *a);
    return wr_tf_poles(&t, roots, err);
}

/* ---- error statistics ---- */

static int fill_errors(int npts, const double *f_Hz, const double complex *h,
                       const double complex *H, wr_fit_result *out, wr_error *err)
{
    int rc;
    wr_band_set bands;
    double f_top = f_Hz[npts - 1] > f_Hz[0] ? f_Hz[npts - 1] : f_Hz[0] * 1.01;
    if ((rc = wr_band_set_thirds(&bands, f_Hz[0], f_top, err)))
        return rc;
    const int nb = bands.n;
    double s_dB = 0.0, s_deg = 0.0;
    out->max_dB = out->max_deg = 0.0;
    out->n_bands = nb;
    double bs_dB[WR_MAX_BANDS] = {0}, bs_deg[WR_MAX_BANDS] = {0};
    for (int b = 0; b < nb; b++) {
        memset(&out->bands[b], 0, sizeof out->bands[b]);
        out->bands[b].band = bands.band[b];
    }
    for (int k = 0; k < npts; k++) {
        double complex e = H[k] / h[k];
        double edB = 20.0 * log10(cabs(e)), edeg = carg(e) * 180.0 / M_PI;
        if (!isfinite(edB) || !isfinite(edeg))
            return wr_error_set(err, WR_ENUMERIC, "fitted model not finite at %g Hz", f_Hz[k]);
        s_dB += edB * edB;
        s_deg += edeg * edeg;
        if (fabs(edB) > out->max_dB) {
            out->max_dB = fabs(edB);
            out->f_max_dB_Hz = f_Hz[k];
        }
        if (fabs(edeg) > out->max_deg)
            out->max_deg = fabs(edeg);
        for (int b = 0; b < nb; b++) {
            if (f_Hz[k] >= bands.band[b].lower_Hz && f_Hz[k] < bands.band[b].upper_Hz) {
                wr_fit_band_error *be = &out->bands[b];
                be->npts++;
                bs_dB[b] += edB * edB;
                bs_deg[b] += edeg * edeg;
                if (fabs(edB) > be->max_dB)
                    be->max_dB = fabs(edB);
                if (fabs(edeg) > be->max_deg)
                    be->max_deg = fabs(edeg);
                break;
            }
        }
    }
    out->rms_dB = sqrt(s_dB / npts);
    out->rms_deg = sqrt(s_deg / npts);
    for (int b = 0; b < nb; b++) {
        if (out->bands[b].npts > 0) {
            out->bands[b].rms_dB = sqrt(bs_dB[b] / out->bands[b].npts);
            out->bands[b].rms_deg = sqrt(bs_deg[b] / out->bands[b].npts);
        }
    }
    return WR_OK;
}

static int check_points(int npts, int min_pts, const double *f_Hz, const double complex *h,
                        const double *wt, wr_error *err)
{
    if (npts < min_pts || !f_Hz || !h)
        return wr_error_set(err, WR_EINVAL, "fit: %d points given, at least %d needed for the "
                            "unknowns (with data arrays)", npts, min_pts);
    for (int k = 0; k < npts; k++) {
        if (!(isfinite(f_Hz[k]) && f_Hz[k] > 0.0) || (k > 0 && !(f_Hz[k] > f_Hz[k - 1])))
            return wr_error_set(err, WR_EINVAL, "fit: f_Hz[%d] = %g Hz: frequencies must be "
                                "positive, finite and strictly increasing", k, f_Hz[k]);
        if (!isfinite(creal(h[k])) || !isfinite(cimag(h[k])) || !(cabs(h[k]) > 0.0))
            return wr_error_set(err, WR_EINVAL, "fit: h[%d] at %g Hz = %g%+gi m/N: must be "
                                "finite and non-zero", k, f_Hz[k], creal(h[k]), cimag(h[k]));
        if (wt && !(isfinite(wt[k]) && wt[k] > 0.0))
            return wr_error_set(err, WR_EINVAL, "fit: weight[%d] = %g: must be positive and "
                                "finite", k, wt[k]);
    }
    return WR_OK;
}

int wr_fit_assess(const wr_tf *tf, int npts, const double *f_Hz, const double complex *h,
                  wr_fit_result *out, wr_error *err)
{
    int rc;
    double complex *H = NULL;
    if (!out)
        return wr_error_set(err, WR_EINVAL, "fit result must not be NULL");
    if ((rc = wr_tf_check(tf, err)) || (rc = check_points(npts, 1, f_Hz, h, NULL, err)))
        return rc;
    H = malloc((size_t)npts * sizeof *H);
    if (!H)
        return wr_error_set(err, WR_ENOMEM, "fit: out of memory for %d points", npts);
    memset(out, 0, sizeof *out);
    out->tf = *tf;
    for (int k = 0; k < npts; k++)
        H[k] = wr_tf_eval(tf, WR_TWO_PI * f_Hz[k]);
    rc = fill_errors(npts, f_Hz, h, H, out, err);
    free(H);
    return rc;
}

int wr_fit(const wr_fit_params *p, int npts, const double *f_Hz, const double complex *h,
           wr_fit_result *out, wr_error *err)
{
    int rc;
    wr_fit_data d;
    wr_fit_scaled sc;
    double complex *H = NULL;
    memset(&d, 0, sizeof d);
    if ((rc = wr_fit_params_check(p, err)))
        return rc;
    if (!out)
        return wr_error_set(err, WR_EINVAL, "fit result must not be NULL");
    int n = p->n, m = p->m;
    int nunk = p->method == WR_FIT_VECTOR ? 2 * n + 1 : n + m + 1;
    if ((rc = check_points(npts, (nunk + 1) / 2 + 1, f_Hz, h, p->weights, err)))
        return rc;

    /* Work space, once: scaled data, model values, and the largest LS problem. */
    d.K = npts;
    d.max_rows = 2 * npts + 1;
    d.max_cols = nunk;
    d.s = malloc((size_t)npts * sizeof *d.s);
    d.h = malloc((size_t)npts * sizeof *d.h);
    d.wt = malloc((size_t)npts * sizeof *d.wt);
    H = malloc((size_t)npts * sizeof *H);
    d.M = malloc((size_t)d.max_rows * (size_t)d.max_cols * sizeof *d.M);
    d.rhs = malloc((size_t)(d.max_rows > d.max_cols ? d.max_rows : d.max_cols) * sizeof *d.rhs);
    d.sv = malloc((size_t)d.max_cols * sizeof *d.sv);
    d.colscale = malloc((size_t)d.max_cols * sizeof *d.colscale);
    if (!d.s || !d.h || !d.wt || !H || !d.M || !d.rhs || !d.sv || !d.colscale) {
        rc = wr_error_set(err, WR_ENOMEM, "fit: out of memory for %d points", npts);
        goto fail;
    }
    double w0 = p->omega_ref_rad_s > 0.0 ? p->omega_ref_rad_s
                                         : WR_TWO_PI * sqrt(f_Hz[0] * f_Hz[npts - 1]);
    double logh = 0.0;
    for (int k = 0; k < npts; k++)
        logh += log(cabs(h[k]));
    double h0 = exp(logh / npts);
    for (int k = 0; k < npts; k++) {
        d.s[k] = WR_I * (WR_TWO_PI * f_Hz[k] / w0);
        d.h[k] = h[k] / h0;
        d.wt[k] = p->weights ? p->weights[k] : 1.0 / (cabs(d.h[k]) * cabs(d.h[k]));
    }
    memset(&sc, 0, sizeof sc);
    sc.n = n;
    sc.m = m;
    sc.pole_max = p->pole_max_rad_s / w0;
    rc = p->method == WR_FIT_VECTOR ? wr_fit_vector(p, &d, &sc, err)
                                    : wr_fit_invfreqs(p, &d, &sc, err);
    if (rc)
        goto fail;

    /* Unscale (fit_internal.h) and check. */
    memset(out, 0, sizeof *out);
    out->tf.n = n;
    out->tf.m = m;
    double pw = 1.0;
    for (int j = 0; j < n; j++) {
        pw *= w0;
        out->tf.a[j] = sc.a[j] * pw;
    }
    for (int j = 0; j <= m; j++)
        out->tf.b[j] = sc.b[j] * h0 * pow(w0, (double)(n - m + j));
    out->n_poles = n;
    for (int j = 0; j < n; j++) {
        out->poles[j] = w0 * sc.p[j];
        out->residues[j] = h0 * w0 * sc.r[j];
        if (!(creal(sc.p[j]) < 0.0)) {
            rc = wr_error_set(err, WR_EUNSTABLE, "fit: pole %d at %g%+gi rad/s is not in the "
                              "left half-plane", j + 1, creal(out->poles[j]),
                              cimag(out->poles[j]));
            goto fail;
        }
        if (!isfinite(creal(out->residues[j])) || !isfinite(cimag(out->residues[j]))) {
            rc = wr_error_set(err, WR_ENUMERIC, "fit: residue %d not finite (repeated pole?)",
                              j + 1);
            goto fail;
        }
    }
    if ((rc = wr_tf_check(&out->tf, err)) || (rc = wr_tf_check_stable(&out->tf, err)))
        goto fail;
    out->iterations = sc.iterations;
    out->n_poles_held = sc.n_held; /* vector fitting only: invfreqs has no limit */
    double dev = 0.0;
    for (int k = 0; k < npts; k++) {
        double complex Hp = 0.0;
        for (int j = 0; j < n; j++)
            Hp += sc.r[j] / (d.s[k] - sc.p[j]);
        H[k] = h0 * Hp;
        double e = fabs(20.0 * log10(cabs(wr_tf_eval(&out->tf, WR_TWO_PI * f_Hz[k]) / H[k])));
        if (!(e <= dev))
            dev = isfinite(e) ? e : HUGE_VAL;
    }
    out->tf_dev_dB = dev;
    if (!(dev <= WR_FIT_TF_DEV_MAX_DB)) {
        rc = wr_error_set(err, WR_ENUMERIC, "fit: the monic polynomial form of the %d-pole "
                          "model deviates by %.3g dB from its pole-residue form (limit %g dB): "
                          "too ill-conditioned; use fewer poles", n, dev, WR_FIT_TF_DEV_MAX_DB);
        goto fail;
    }
    rc = fill_errors(npts, f_Hz, h, H, out, err);
fail:
    free(d.s);
    free(d.h);
    free(d.wt);
    free(H);
    free(d.M);
    free(d.rhs);
    free(d.sv);
    free(d.colscale);
    return rc;
}
