/*
 * Roughness inputs for the random study: a loaded record declared periodic. (Spectrum
 * expressions, wr_random_spectrum_bands, are in src/spectra/expr.c.)
 */
#include <math.h>

#include "wrsim/random.h"

int wr_random_series_set_period(wr_rough_series *s, double period_s, double rel_tol,
                                wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "period", period_s, "s"))) return rc;
    if ((rc = wr_check_positive(err, "tolerance", rel_tol, "-"))) return rc;
    if (!s || !s->r_m || s->n < 2 || !(s->dt_s > 0.0))
        return wr_error_set(err, WR_EINVAL, "period: no roughness record");
    double q = period_s / s->dt_s;
    double Np = floor(q + 0.5);
    if (Np < 2.0 || fabs(q - Np) > 1e-6 * Np)
        return wr_error_set(err, WR_EINVAL,
                            "period %g s is %.9g sample intervals of %g s: must be a whole "
                            "number >= 2", period_s, q, s->dt_s);
    size_t N = (size_t)Np, k = s->n / N, extra = s->n % N;
    if (k < 1 || extra > 1)
        return wr_error_set(err, WR_EINVAL,
                            "the record holds %zu samples = %.6g periods of %zu samples: not a "
                            "whole number of periods", s->n, (double)s->n / (double)N, N);
    double ss = 0.0;
    for (size_t i = 0; i < s->n; i++) ss += s->r_m[i] * s->r_m[i];
    double rms = sqrt(ss / (double)s->n), worst = 0.0;
    for (size_t i = N; i < s->n; i++) {
        double d = fabs(s->r_m[i] - s->r_m[i % N]);
        if (d > worst) worst = d;
    }
    if (worst > rel_tol * rms)
        return wr_error_set(err, WR_EINVAL,
                            "the record is not periodic with %g s: repeats differ by %g m "
                            "(r.m.s. %g m, tolerance %g)", period_s, worst, rms, rel_tol);
    s->n = N;
    s->periodic = 1;
    s->period_s = (double)N * s->dt_s;
    return WR_OK;
}
