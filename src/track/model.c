/*
 * Generic rail receptance alpha(f) in m/N over every track model (track.h), and sampling on
 * log-spaced points or on exact 1/3-octave centres (IEC 61260-1, wrsim/bands.h).
 * For WR_TRACK_RATIONAL alpha = H(i omega) of the wr_tf (TM 852 eq. 3), omega = 2 pi f.
 */
#include <math.h>
#include <stdlib.h>

#include "wrsim/bands.h"
#include "track/track_internal.h"

#define WR_TWO_PI 6.283185307179586476925286766559

void wr_track_model_default(wr_track_model *tm, wr_track_kind kind)
{
    tm->kind = kind;
    wr_track_continuous_default(&tm->continuous);
    wr_track_discrete_default(&tm->discrete);
    tm->finite = NULL;
    wr_tf_table2(&tm->tf);
    tm->x_m = kind == WR_TRACK_DISCRETE ? 0.5 * tm->discrete.d_m : 0.0;
}

int wr_track_model_check(const wr_track_model *tm, wr_error *err)
{
    int rc;
    if (!tm)
        return wr_error_set(err, WR_EINVAL, "track model must not be NULL");
    if ((rc = wr_check_finite(err, "track x_m", tm->x_m, "m")))
        return rc;
    switch (tm->kind) {
    case WR_TRACK_CONTINUOUS: return wr_track_continuous_check(&tm->continuous, err);
    case WR_TRACK_DISCRETE: return wr_track_discrete_check(&tm->discrete, err);
    case WR_TRACK_FINITE:
        if (!tm->finite)
            return wr_error_set(err, WR_EINVAL, "track kind finite needs a wr_finite_track "
                                "handle (finite = NULL)");
        return WR_OK;
    case WR_TRACK_RATIONAL: return wr_tf_check(&tm->tf, err);
    }
    return wr_error_set(err, WR_EINVAL, "track kind = %d: unknown", (int)tm->kind);
}

int wr_track_receptance(const wr_track_model *tm, double f_Hz, double complex *alpha_m_N,
                        wr_error *err)
{
    int rc;
    if ((rc = wr_track_model_check(tm, err)))
        return rc;
    if (!alpha_m_N)
        return wr_error_set(err, WR_EINVAL, "alpha_m_N must not be NULL");
    switch (tm->kind) {
    case WR_TRACK_CONTINUOUS:
        return wr_track_continuous_receptance(&tm->continuous, tm->x_m, f_Hz, alpha_m_N, err);
    case WR_TRACK_DISCRETE:
        return wr_track_discrete_receptance(&tm->discrete, tm->x_m, f_Hz, alpha_m_N, NULL, err);
    case WR_TRACK_FINITE:
        return wr_finite_track_receptance(tm->finite, tm->x_m, tm->x_m, f_Hz, alpha_m_N, err);
    case WR_TRACK_RATIONAL:
        if ((rc = wr_check_nonnegative(err, "f_Hz", f_Hz, "Hz")))
            return rc;
        *alpha_m_N = wr_tf_eval(&tm->tf, WR_TWO_PI * f_Hz);
        return WR_OK;
    }
    return WR_EINVAL; /* unreachable: kind checked above */
}

int wr_track_sample(const wr_track_model *tm, int n, const double *f_Hz,
                    double complex *alpha_m_N, wr_error *err)
{
    int rc;
    if (n < 1 || !f_Hz || !alpha_m_N)
        return wr_error_set(err, WR_EINVAL, "n = %d frequencies: must be >= 1, with arrays", n);
    for (int i = 0; i < n; i++)
        if ((rc = wr_track_receptance(tm, f_Hz[i], &alpha_m_N[i], err)))
            return rc;
    return WR_OK;
}

/* Frequency grids: log f_i = fmin (fmax/fmin)^(i/(n-1)), lin f_i = fmin + (fmax - fmin)
 * i/(n-1), i = 0..n-1, the last set to fmax exactly; thirds: the exact 1/3-octave centres
 * (base 10, wr_bands_range) from the band nearest fmin to the band nearest fmax. */
int wr_freq_grid(wr_freq_spacing spacing, double fmin_Hz, double fmax_Hz, int n, double *f_Hz,
                 int *count, wr_error *err)
{
    int rc;
    if (spacing == WR_FREQ_THIRDS) {
        if (n < 1 || !f_Hz || !count)
            return wr_error_set(err, WR_EINVAL, "max_points = %d: must be >= 1, with output arrays",
                                n);
        wr_band *bands = malloc((size_t)n * sizeof *bands);
        if (!bands) return wr_error_set(err, WR_ENOMEM, "out of memory for %d bands", n);
        int nb = 0;
        if (!(rc = wr_bands_range(fmin_Hz, fmax_Hz, 3, bands, n, &nb, err))) {
            for (int i = 0; i < nb; i++) f_Hz[i] = bands[i].centre_Hz;
            *count = nb;
        }
        free(bands);
        return rc;
    }
    if (spacing != WR_FREQ_LOG && spacing != WR_FREQ_LIN)
        return wr_error_set(err, WR_EINVAL, "frequency spacing %d: unknown (log 0, lin 1, "
                            "thirds 2)", (int)spacing);
    if ((rc = wr_check_positive(err, "fmin_Hz", fmin_Hz, "Hz")) ||
        (rc = wr_check_positive(err, "fmax_Hz", fmax_Hz, "Hz")))
        return rc;
    if (!(fmax_Hz > fmin_Hz))
        return wr_error_set(err, WR_EINVAL, "fmin_Hz = %g Hz, fmax_Hz = %g Hz: fmin must be "
                            "below fmax", fmin_Hz, fmax_Hz);
    if (n < 2 || !f_Hz)
        return wr_error_set(err, WR_EINVAL, "n = %d points: must be >= 2, with output arrays",
                            n);
    double r = log(fmax_Hz / fmin_Hz);
    for (int i = 0; i < n; i++)
        f_Hz[i] = i == n - 1              ? fmax_Hz
                  : spacing == WR_FREQ_LIN ? fmin_Hz + (fmax_Hz - fmin_Hz) * (double)i / (double)(n - 1)
                                           : fmin_Hz * exp(r * (double)i / (double)(n - 1));
    if (count) *count = n;
    return WR_OK;
}

int wr_track_sample_log(const wr_track_model *tm, double fmin_Hz, double fmax_Hz, int n,
                        double *f_Hz, double complex *alpha_m_N, wr_error *err)
{
    if (!alpha_m_N)
        return wr_error_set(err, WR_EINVAL, "n = %d points: must be >= 2, with output arrays",
                            n);
    int rc = wr_freq_grid(WR_FREQ_LOG, fmin_Hz, fmax_Hz, n, f_Hz, NULL, err);
    return rc ? rc : wr_track_sample(tm, n, f_Hz, alpha_m_N, err);
}

int wr_track_sample_bands(const wr_track_model *tm, double fmin_Hz, double fmax_Hz,
                          int max_points, double *f_Hz, double complex *alpha_m_N, int *count,
                          wr_error *err)
{
    int rc, nb = 0;
    if (!alpha_m_N)
        return wr_error_set(err, WR_EINVAL, "max_points = %d: must be >= 1, with output arrays",
                            max_points);
    if ((rc = wr_freq_grid(WR_FREQ_THIRDS, fmin_Hz, fmax_Hz, max_points, f_Hz, &nb, err)))
        return rc;
    for (int i = 0; i < nb; i++)
        if ((rc = wr_track_receptance(tm, f_Hz[i], &alpha_m_N[i], err))) return rc;
    *count = nb;
    return WR_OK;
}

double wr_track_model_sleeper_spacing_m(const wr_track_model *tm)
{
    wr_track_discrete td;
    if (!tm) return 0.0;
    if (tm->kind == WR_TRACK_DISCRETE) return tm->discrete.d_m;
    if (tm->kind == WR_TRACK_FINITE && !wr_finite_track_as_discrete(tm->finite, &td, NULL))
        return td.d_m;
    return 0.0;
}
