/*
 * Fractional-octave band analysis of a uniformly sampled series (model.md 8.3).
 *
 *   X_k  = sum_{n=0}^{N-1} w_n (x_n - m) e^{-2 pi i k n / N}      (FFTW r2c, unnormalised)
 *   ms_k = c_k |X_k|^2 / (N S2),  c_k = 2 for 0 < k < N/2, 1 for k = 0 and k = N/2,
 *   S2   = sum_n w_n^2,  f_k = k fs / N,
 *   F_b^2 = sum_{k: lower_b <= f_k < upper_b} ms_k.
 * Symbols: x samples (any unit U), N = nfft, w window, m the mean removed (0 if not), fs (Hz),
 * ms_k bin mean-square (U^2).
 *
 * Rectangular window (w = 1, S2 = N): ms_k = c_k |X_k|^2 / N^2. For a record that is an
 * integer number of periods of a line spectrum on the bin grid this is exact (no leakage), and
 * sum_k ms_k = (1/N) sum_n (x_n - m)^2 (Parseval).
 * Hann (Welch): periodic Hann, w_n = 0.5 (1 - cos(2 pi n / N)), S2 = 3N/8; segments start at
 * multiples of hop = N/2 (50 % overlap) while a whole segment fits; the bin mean-squares are
 * averaged over the K segments. Dividing by S2 (energy scaling) makes a broadband mean square
 * come out right; a tone on a bin centre also sums to A^2/2 over its main lobe (3 bins), but
 * its leakage reaches neighbouring bands when the tone is close to a band edge.
 *
 * Plans are made at create time with FFTW_ESTIMATE (no timing measurements, reproducible).
 */
#include "wrsim/spectrum.h"

#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double TWO_PI = 6.283185307179586;

struct wr_analysis {
    wr_analysis_params p;
    size_t nbins;
    double *in;    /* nfft, FFTW-aligned */
    fftw_complex *X;
    double *w;     /* window, nfft */
    double S2;     /* sum w^2 */
    double *bins;  /* nbins mean-squares of the last execute */
    size_t *band_k0, *band_k1; /* bin range [k0, k1) of each band */
    fftw_plan plan;
    size_t segments;
    double time_ms;
};

void wr_analysis_params_default(wr_analysis_params *p, size_t nfft, double fs_Hz)
{
    memset(p, 0, sizeof *p);
    p->nfft = nfft;
    p->fs_Hz = fs_Hz;
    p->window = WR_WINDOW_RECT;
    p->remove_mean = 1;
    wr_band_set_tm852(&p->bands);
}

void wr_analysis_destroy(wr_analysis *a)
{
    if (!a) return;
    if (a->plan) {
        /* the FFTW planner (plan creation and destruction) is not thread-safe */
#pragma omp critical(wr_fftw_planner)
        fftw_destroy_plan(a->plan);
    }
    fftw_free(a->in);
    fftw_free(a->X);
    free(a->w);
    free(a->bins);
    free(a->band_k0);
    free(a->band_k1);
    free(a);
}

int wr_analysis_create(const wr_analysis_params *p, wr_analysis **out, wr_error *err)
{
    int rc;
    *out = NULL;
    if (p->nfft < 2 || p->nfft > (size_t)1 << 30)
        return wr_error_set(err, WR_EINVAL, "nfft = %zu: must be 2..2^30", p->nfft);
    if ((rc = wr_check_positive(err, "fs_Hz", p->fs_Hz, "Hz"))) return rc;
    if (p->window != WR_WINDOW_RECT && p->window != WR_WINDOW_HANN)
        return wr_error_set(err, WR_EINVAL, "window = %d: must be 0 (rect) or 1 (Hann)",
                            p->window);
    if (p->bands.n < 0 || p->bands.n > WR_MAX_BANDS)
        return wr_error_set(err, WR_EINVAL, "bands.n = %d: must be 0..%d", p->bands.n,
                            WR_MAX_BANDS);
    wr_analysis *a = calloc(1, sizeof *a);
    if (!a) goto nomem;
    a->p = *p;
    const size_t N = p->nfft;
    a->nbins = N / 2 + 1;
    a->in = fftw_alloc_real(N);
    a->X = fftw_alloc_complex(a->nbins);
    a->w = malloc(N * sizeof *a->w);
    a->bins = calloc(a->nbins, sizeof *a->bins);
    a->band_k0 = malloc((size_t)(p->bands.n ? p->bands.n : 1) * sizeof *a->band_k0);
    a->band_k1 = malloc((size_t)(p->bands.n ? p->bands.n : 1) * sizeof *a->band_k1);
    if (!a->in || !a->X || !a->w || !a->bins || !a->band_k0 || !a->band_k1) goto nomem;
    a->S2 = 0.0;
    for (size_t n = 0; n < N; n++) {
        a->w[n] = p->window == WR_WINDOW_HANN
                      ? 0.5 * (1.0 - cos(TWO_PI * (double)n / (double)N))
                      : 1.0;
        a->S2 += a->w[n] * a->w[n];
    }
    const double df = p->fs_Hz / (double)N;
    for (int b = 0; b < p->bands.n; b++) {
        const wr_band *bd = &p->bands.band[b];
        if (!(bd->lower_Hz > 0.0 && bd->upper_Hz > bd->lower_Hz)) {
            rc = wr_error_set(err, WR_EINVAL, "band %d: edges [%g, %g) Hz invalid", b,
                              bd->lower_Hz, bd->upper_Hz);
            goto fail;
        }
        /* bins with lower <= k df < upper, clipped to 0..N/2 */
        double k0 = ceil(bd->lower_Hz / df), k1 = ceil(bd->upper_Hz / df);
        double kmax = (double)a->nbins;
        a->band_k0[b] = (size_t)(k0 < kmax ? k0 : kmax);
        a->band_k1[b] = (size_t)(k1 < kmax ? k1 : kmax);
    }
#pragma omp critical(wr_fftw_planner)
    a->plan = fftw_plan_dft_r2c_1d((int)N, a->in, a->X, FFTW_ESTIMATE);
    if (!a->plan) {
        rc = wr_error_set(err, WR_ENUMERIC, "FFTW could not plan an r2c transform of %zu", N);
        goto fail;
    }
    *out = a;
    return WR_OK;
nomem:
    rc = wr_error_set(err, WR_ENOMEM, "out of memory creating a %zu-point analysis", p->nfft);
fail:
    wr_analysis_destroy(a);
    return rc;
}

/* Window and transform one segment seg[0..N-1]; add its bin mean-squares to a->bins and its
 * time-domain mean square (sum (w (x - m))^2 / S2) to a->time_ms. */
static void one_segment(wr_analysis *a, const double *seg)
{
    const size_t N = a->p.nfft;
    double m = 0.0;
    if (a->p.remove_mean) {
        for (size_t n = 0; n < N; n++) m += seg[n];
        m /= (double)N;
    }
    double e = 0.0;
    for (size_t n = 0; n < N; n++) {
        a->in[n] = a->w[n] * (seg[n] - m);
        e += a->in[n] * a->in[n];
    }
    a->time_ms += e / a->S2;
    fftw_execute(a->plan);
    const double scale = 1.0 / ((double)N * a->S2);
    const double *Xd = (const double *)a->X; /* interleaved (re, im) */
    for (size_t k = 0; k < a->nbins; k++) {
        double c = (k == 0 || 2 * k == N) ? 1.0 : 2.0;
        a->bins[k] += c * scale * (Xd[2 * k] * Xd[2 * k] + Xd[2 * k + 1] * Xd[2 * k + 1]);
    }
}

int wr_analysis_execute(wr_analysis *a, const double *x, size_t n, double *band_ms,
                        wr_error *err)
{
    const size_t N = a->p.nfft;
    if (a->p.window == WR_WINDOW_RECT && n != N)
        return wr_error_set(err, WR_EINVAL,
                            "rectangular analysis: record of %zu samples must equal nfft = %zu "
                            "(an integer number of periods)",
                            n, N);
    if (n < N)
        return wr_error_set(err, WR_EINVAL, "Welch analysis: record of %zu samples is shorter "
                            "than the segment nfft = %zu", n, N);
    for (size_t k = 0; k < a->nbins; k++) a->bins[k] = 0.0;
    a->time_ms = 0.0;
    size_t hop = a->p.window == WR_WINDOW_RECT ? N : (N / 2 ? N / 2 : 1), K = 0;
    for (size_t s0 = 0; s0 + N <= n; s0 += hop, K++) one_segment(a, x + s0);
    for (size_t k = 0; k < a->nbins; k++) a->bins[k] /= (double)K;
    a->time_ms /= (double)K;
    a->segments = K;
    for (int b = 0; b < a->p.bands.n; b++) {
        double sum = 0.0;
        for (size_t k = a->band_k0[b]; k < a->band_k1[b]; k++) sum += a->bins[k];
        band_ms[b] = sum;
    }
    return WR_OK;
}

const double *wr_analysis_bins(const wr_analysis *a, size_t *nbins)
{
    if (nbins) *nbins = a->nbins;
    return a->bins;
}

void wr_analysis_parseval(const wr_analysis *a, double *bins_sum, double *time_ms)
{
    double s = 0.0;
    for (size_t k = 0; k < a->nbins; k++) s += a->bins[k];
    if (bins_sum) *bins_sum = s;
    if (time_ms) *time_ms = a->time_ms;
}

size_t wr_analysis_segments(const wr_analysis *a) { return a->segments; }

double wr_level_dB(double ms, double ref) { return 10.0 * log10(ms / (ref * ref)); }

/*
 * Line-spectrum band mean-squares (model.md 8.4, TM 852 eq. (1) summed over lines):
 *   ms_b = sum_{k in b} |H(f_k)|^2 A_k^2 / 2.
 */
int wr_lines_band_ms(const double *f_Hz, const double *amp, size_t nlines, wr_receptance_fn H,
                     const void *ctx, const wr_band *bands, int nbands, double *band_ms,
                     wr_error *err)
{
    if (nbands < 0) return wr_error_set(err, WR_EINVAL, "nbands = %d: must be >= 0", nbands);
    for (int b = 0; b < nbands; b++) band_ms[b] = 0.0;
    for (size_t i = 0; i < nlines; i++) {
        double f = f_Hz[i];
        if (!isfinite(f) || !isfinite(amp[i]))
            return wr_error_set(err, WR_EINVAL, "line %zu: f = %g Hz, A = %g: not finite", i, f,
                                amp[i]);
        for (int b = 0; b < nbands; b++) {
            if (f >= bands[b].lower_Hz && f < bands[b].upper_Hz) {
                double g2 = 1.0;
                if (H) {
                    double complex h = H(ctx, f);
                    g2 = creal(h) * creal(h) + cimag(h) * cimag(h);
                    if (!isfinite(g2))
                        return wr_error_set(err, WR_ENUMERIC, "|H(%g Hz)|^2 = %g: not finite",
                                            f, g2);
                }
                band_ms[b] += 0.5 * g2 * amp[i] * amp[i];
                break;
            }
        }
    }
    return WR_OK;
}
