/*
 * Fractional-octave bands, base 10 (IEC 61260-1:2014; model.md 8.1).
 *
 *   f_m(k) = 1000 Hz * G^(k/N),  G = 10^(3/10);  edges f_m * G^(+-1/(2N))
 *
 * N = 3 gives f_m = 1000 * 10^(k/10). Nominal labels: for N = 3 the IEC preferred numbers
 * (R10 series: 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8 times a power of ten); for N = 1
 * the octave labels 31.5, 63, 125, 250, 500, 1000, ...; otherwise the exact value rounded
 * to three significant figures.
 */
#include "wrsim/bands.h"

#include <math.h>

static const double G10 = 1.9952623149688795; /* 10^(3/10) */

static double nominal_label(int k, int N, double fm)
{
    if (N == 3) {
        static const double r10[10] = {1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0};
        int q = (int)floor((double)k / 10.0);
        int r = k - 10 * q;
        return 1000.0 * pow(10.0, q) * r10[r];
    }
    if (N == 1) {
        /* octave bands are every third 1/3-octave band */
        return nominal_label(3 * k, 3, fm);
    }
    double e = floor(log10(fm)) - 2.0;
    double s = pow(10.0, e);
    return round(fm / s) * s;
}

static void fill_band(int k, int N, wr_band *b)
{
    b->k = k;
    b->per_octave = N;
    b->centre_Hz = 1000.0 * pow(G10, (double)k / N);
    double h = pow(G10, 1.0 / (2.0 * N));
    b->lower_Hz = b->centre_Hz / h;
    b->upper_Hz = b->centre_Hz * h;
    b->nominal_Hz = nominal_label(k, N, b->centre_Hz);
}

static int nearest_k(double f_Hz, int N)
{
    return (int)lround(N * log(f_Hz / 1000.0) / log(G10));
}

int wr_band_nearest(double f_Hz, int per_octave, wr_band *band, wr_error *err)
{
    int rc = wr_check_positive(err, "frequency", f_Hz, "Hz");
    if (rc) return rc;
    if (per_octave < 1 || per_octave > 48)
        return wr_error_set(err, WR_EINVAL, "bands per octave = %d: must be 1..48", per_octave);
    fill_band(nearest_k(f_Hz, per_octave), per_octave, band);
    return WR_OK;
}

int wr_bands_range(double fmin_Hz, double fmax_Hz, int per_octave, wr_band *bands,
                   int max_bands, int *count, wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "fmin", fmin_Hz, "Hz"))) return rc;
    if ((rc = wr_check_positive(err, "fmax", fmax_Hz, "Hz"))) return rc;
    if (per_octave < 1 || per_octave > 48)
        return wr_error_set(err, WR_EINVAL, "bands per octave = %d: must be 1..48", per_octave);
    if (!(fmin_Hz <= fmax_Hz))
        return wr_error_set(err, WR_EINVAL, "fmin = %g Hz must be below fmax = %g Hz", fmin_Hz,
                            fmax_Hz);
    int k0 = nearest_k(fmin_Hz, per_octave), k1 = nearest_k(fmax_Hz, per_octave);
    int n = k1 - k0 + 1;
    if (count) *count = n;
    if (n > max_bands)
        return wr_error_set(err, WR_EINVAL, "%d bands requested between %g and %g Hz: at most %d",
                            n, fmin_Hz, fmax_Hz, max_bands);
    for (int i = 0; i < n; i++) fill_band(k0 + i, per_octave, &bands[i]);
    return WR_OK;
}

void wr_bands_tm852(wr_band *bands)
{
    for (int i = 0; i < WR_TM852_NBANDS; i++) fill_band(-13 + i, 3, &bands[i]);
}

int wr_band_set_thirds(wr_band_set *set, double fmin_Hz, double fmax_Hz, wr_error *err)
{
    int n = 0;
    set->n = 0;
    int rc = wr_bands_range(fmin_Hz, fmax_Hz, 3, set->band, WR_MAX_BANDS, &n, err);
    if (rc && n > WR_MAX_BANDS)
        return wr_error_set(err, WR_EINVAL,
                            "fmin = %g Hz .. fmax = %g Hz spans %d 1/3-octave bands: at most %d",
                            fmin_Hz, fmax_Hz, n, WR_MAX_BANDS);
    if (rc) return rc;
    set->n = n;
    return WR_OK;
}

void wr_band_set_tm852(wr_band_set *set)
{
    set->n = WR_TM852_NBANDS;
    wr_bands_tm852(set->band);
}
