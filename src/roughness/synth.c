/*
 * Narrow-band random-phase roughness synthesis (TM 852 4.1; model.md 8.2).
 *
 *   R_b = 1e-6 m * 10^(L_b/20)            band r.m.s. (L_b in dB re 1 um)
 *   f_k = k df, line k in band b when lower_b <= f_k < upper_b   (N_b lines)
 *   A_k = sqrt(2 R_b^2 / N_b)             equal energy per line, sum_k A_k^2/2 = R_b^2
 *   phi_k = -pi + 2 pi u_k, u_k = gsl_rng_uniform (MT19937, one draw per line, ascending f)
 *   r(t) = sum_k A_k cos(2 pi f_k t + phi_k),  t_n = n / fs, n = 0..N-1, N = fs / df
 *
 * Symbols: df line spacing (Hz), T = 1/df period (s), fs sampling rate (Hz), A_k line cosine
 * amplitude (m), phi_k phase (rad).
 *
 * Inverse FFT: FFTW's c2r is unnormalised, r_n = sum_{k=0}^{N-1} X_k e^{+2 pi i k n / N} with
 * Hermitian symmetry, i.e. r_n = X_0 + 2 Re sum_{0<k<N/2} X_k e^{...} (+ X_{N/2} (-1)^n), so
 * X_k = (A_k / 2) e^{i phi_k} (numpy's irfft, which divides by N, needs (N/2) A_k e^{i phi_k}).
 * X_0 = X_{N/2} = 0. The result is exactly periodic with period T.
 *
 * Phases are drawn for every line of every band before amplitudes are zeroed by the low-
 * frequency switch, so the switch never reshuffles the phases of the other lines.
 * The seed goes to gsl_rng_set; MT19937 uses its low 32 bits (hence uint32_t), and GSL maps
 * seed 0 to 4357. Same seed, same spectrum, same fs -> bit-identical series on any platform
 * with IEEE doubles (FFTW_ESTIMATE plans are deterministic; the FFT itself may differ in the
 * last bits between FFTW builds/SIMD paths).
 */
#include "wrsim/roughness.h"

#include <fftw3.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "roughness/csv2.h"

static const double PI = 3.141592653589793;
static const double TWO_PI = 6.283185307179586;

/* fs/df must be an integer to this relative tolerance. */
static const double N_INT_TOL = 1e-9;

void wr_synth_params_default(wr_synth_params *p)
{
    p->df_Hz = 5.0;
    p->fs_Hz = 204800.0;
    p->seed = 1u;
    p->low_mode = WR_SYNTH_LOW_KEEP;
    p->low_cutoff_Hz = 50.0;
}

int wr_synth_params_check(const wr_synth_params *p, wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "df_Hz", p->df_Hz, "Hz"))) return rc;
    if ((rc = wr_check_positive(err, "fs_Hz", p->fs_Hz, "Hz"))) return rc;
    if ((rc = wr_check_nonnegative(err, "low_cutoff_Hz", p->low_cutoff_Hz, "Hz"))) return rc;
    if (p->low_mode < WR_SYNTH_LOW_KEEP || p->low_mode > WR_SYNTH_LOW_REDISTRIBUTE)
        return wr_error_set(err, WR_EINVAL, "low_mode = %d: must be 0 (keep), 1 (zero) or 2 "
                            "(redistribute)", p->low_mode);
    double ratio = p->fs_Hz / p->df_Hz;
    if (ratio < 2.0 || ratio > 1e9 || fabs(ratio - round(ratio)) > N_INT_TOL * ratio)
        return wr_error_set(err, WR_EINVAL,
                            "fs_Hz / df_Hz = %g / %g = %.10g: must be an integer >= 2 "
                            "(samples per period)",
                            p->fs_Hz, p->df_Hz, ratio);
    return WR_OK;
}

int wr_synth_low_parse(const char *name, int *mode, wr_error *err)
{
    static const char *const names[] = {"keep", "zero", "redistribute"}; /* wr_synth_low */
    for (int i = 0; name && i < 3; i++)
        if (!strcmp(name, names[i])) {
            *mode = i;
            return WR_OK;
        }
    return wr_error_set(err, WR_EINVAL, "low-mode %s: unknown (keep, zero or redistribute)",
                        name ? name : "(null)");
}

int wr_rough_duration_samples(double duration_s, double fs_Hz, size_t *n, wr_error *err)
{
    *n = 0;
    if (isnan(duration_s)) return WR_OK; /* one period */
    if (!(duration_s > 0 && isfinite(duration_s)))
        return wr_error_set(err, WR_EINVAL, "duration %g s: must be positive", duration_s);
    if (duration_s * fs_Hz > WR_ROUGH_MAX_WRITE_SAMPLES)
        return wr_error_set(err, WR_EINVAL, "duration %g s: %.3g samples at %g Hz, more than "
                            "the 5e7 (about 1.5 GB of CSV) wrsim writes", duration_s,
                            duration_s * fs_Hz, fs_Hz);
    const long long k = llround(duration_s * fs_Hz);
    *n = k < 1 ? 1 : (size_t)k;
    return WR_OK;
}

void wr_rough_series_destroy(wr_rough_series *s)
{
    if (!s) return;
    free(s->r_m);
    free(s->f_Hz);
    free(s->amp_m);
    free(s->phase_rad);
    free(s->bin);
    free(s);
}

void wr_rough_series_input(const wr_rough_series *s, wr_roughness_input *in)
{
    memset(in, 0, sizeof *in);
    in->fn = NULL;
    in->samples_m = s->r_m;
    in->n_samples = s->n;
    in->t0_s = s->t0_s;
    in->sample_dt_s = s->dt_s;
    in->periodic = s->periodic;
}

/* First and one-past-last line index k (f_k = k df) in [lower, upper). */
static void band_lines(const wr_band *b, double df, long *k0, long *k1)
{
    *k0 = (long)ceil(b->lower_Hz / df);
    *k1 = (long)ceil(b->upper_Hz / df);
}

int wr_rough_synth(const wr_band_spectrum *spec, const wr_synth_params *p,
                   wr_rough_series **out, wr_error *err)
{
    int rc;
    wr_rough_series *s = NULL;
    gsl_rng *rng = NULL;
    fftw_complex *X = NULL;
    fftw_plan plan = NULL;
    *out = NULL;
    if ((rc = wr_synth_params_check(p, err))) return rc;
    if (!spec || spec->bands.n < 1 || spec->bands.n > WR_MAX_BANDS)
        return wr_error_set(err, WR_EINVAL, "band spectrum has %d bands: need 1..%d",
                            spec ? spec->bands.n : 0, WR_MAX_BANDS);
    const double df = p->df_Hz, fs = p->fs_Hz;
    const size_t N = (size_t)llround(fs / df);
    const wr_band *top = &spec->bands.band[spec->bands.n - 1];
    if (!(fs > 2.0 * top->upper_Hz))
        return wr_error_set(err, WR_EINVAL,
                            "fs_Hz = %g Hz too low for the top band %g Hz (upper edge %.2f Hz): "
                            "need fs > %.2f Hz",
                            fs, top->nominal_Hz, top->upper_Hz, 2.0 * top->upper_Hz);
    size_t nlines = 0;
    for (int b = 0; b < spec->bands.n; b++) {
        long k0, k1;
        if ((rc = wr_check_finite(err, "band level", spec->level_dB[b], "dB"))) return rc;
        if (b > 0 &&
            !(spec->bands.band[b].lower_Hz >= spec->bands.band[b - 1].upper_Hz * (1 - 1e-12)))
            return wr_error_set(err, WR_EINVAL, "bands must be ascending and disjoint (band %d, "
                                "%g Hz)", b, spec->bands.band[b].nominal_Hz);
        band_lines(&spec->bands.band[b], df, &k0, &k1);
        if (k1 <= k0)
            return wr_error_set(err, WR_EINVAL,
                                "band %g Hz [%.3f, %.3f) Hz holds no line at df_Hz = %g Hz",
                                spec->bands.band[b].nominal_Hz, spec->bands.band[b].lower_Hz,
                                spec->bands.band[b].upper_Hz, df);
        nlines += (size_t)(k1 - k0);
    }
    s = calloc(1, sizeof *s);
    if (!s) goto nomem;
    s->speed_m_s = NAN;
    s->n = N;
    s->fs_Hz = fs;
    s->dt_s = 1.0 / fs;
    s->t0_s = 0.0;
    s->df_Hz = df;
    s->period_s = 1.0 / df;
    s->periodic = 1;
    s->seed = p->seed;
    s->nlines = nlines;
    s->r_m = malloc(N * sizeof *s->r_m);
    s->f_Hz = malloc(nlines * sizeof *s->f_Hz);
    s->amp_m = malloc(nlines * sizeof *s->amp_m);
    s->phase_rad = malloc(nlines * sizeof *s->phase_rad);
    s->bin = malloc(nlines * sizeof *s->bin);
    X = fftw_alloc_complex(N / 2 + 1);
    rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!s->r_m || !s->f_Hz || !s->amp_m || !s->phase_rad || !s->bin || !X || !rng) goto nomem;
    gsl_rng_set(rng, (unsigned long)p->seed);

    size_t j = 0;
    for (int b = 0; b < spec->bands.n; b++) {
        long k0, k1;
        band_lines(&spec->bands.band[b], df, &k0, &k1);
        double R = 1e-6 * pow(10.0, spec->level_dB[b] / 20.0);
        size_t nb = (size_t)(k1 - k0), nkeep = 0;
        for (long k = k0; k < k1; k++)
            if (p->low_mode == WR_SYNTH_LOW_KEEP || (double)k * df >= p->low_cutoff_Hz) nkeep++;
        size_t nshare = p->low_mode == WR_SYNTH_LOW_REDISTRIBUTE ? nkeep : nb;
        double A = nshare ? sqrt(2.0 * R * R / (double)nshare) : 0.0;
        for (long k = k0; k < k1; k++, j++) {
            double f = (double)k * df;
            int zero = p->low_mode != WR_SYNTH_LOW_KEEP && f < p->low_cutoff_Hz;
            s->bin[j] = (size_t)k;
            s->f_Hz[j] = f;
            s->phase_rad[j] = -PI + TWO_PI * gsl_rng_uniform(rng);
            s->amp_m[j] = zero ? 0.0 : A;
        }
    }
    /* fftw_complex is double[2] or double _Complex depending on <complex.h>: use the
     * interleaved (re, im) layout both share. */
    double *Xd = (double *)X;
    for (size_t k = 0; k < 2 * (N / 2 + 1); k++) Xd[k] = 0.0;
    for (size_t i = 0; i < nlines; i++) {
        Xd[2 * s->bin[i]] = 0.5 * s->amp_m[i] * cos(s->phase_rad[i]);
        Xd[2 * s->bin[i] + 1] = 0.5 * s->amp_m[i] * sin(s->phase_rad[i]);
    }
    /* c2r destroys its input; X is scratch. The plan is made once for this call. */
    /* the FFTW planner is not thread-safe: one planner call at a time across threads */
#pragma omp critical(wr_fftw_planner)
    plan = fftw_plan_dft_c2r_1d((int)N, X, s->r_m, FFTW_ESTIMATE);
    if (!plan) {
        rc = wr_error_set(err, WR_ENUMERIC, "FFTW could not plan a c2r transform of %zu", N);
        goto fail;
    }
    fftw_execute(plan);
#pragma omp critical(wr_fftw_planner)
    fftw_destroy_plan(plan);
    fftw_free(X);
    gsl_rng_free(rng);
    *out = s;
    return WR_OK;
nomem:
    rc = wr_error_set(err, WR_ENOMEM, "out of memory synthesising %zu samples, %zu lines", N,
                      nlines);
fail:
    if (plan) {
#pragma omp critical(wr_fftw_planner)
        fftw_destroy_plan(plan);
    }
    fftw_free(X);
    if (rng) gsl_rng_free(rng);
    wr_rough_series_destroy(s);
    return rc;
}

