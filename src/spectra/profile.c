/*
 * The 1/3-octave wavelength spectrum of a measured roughness profile (wrsim/roughness.h
 * wr_rough_profile_analyse; docs/roughness.md section 6; EN 15610's processing steps):
 *   y_i = r_i - (a + b i)                      least-squares line removed (r in m)
 *   w_i = 0.5 - 0.5 cos(2 pi i / n)            Hann window over the whole line
 *   ms_k = 2 |X_k|^2 / (n S2)                  wrsim/spectrum.h, fs = 1/dx (1/m), kappa_k = k/(n dx)
 *   ms_b = sum of ms_k, lower_b <= kappa_k < upper_b   (1/3-octave bands in 1/lambda, IEC 61260)
 *   L_b = 10 lg(ms_b / (1e-6 m)^2)             dB re 1 um
 *   L = 10 lg((1/N) sum_l 10^(L_l/10))        lines by energy (or the mean of L_l)
 * Symbols: dx sample interval (m), n samples, kappa wavenumber 1/lambda (1/m), N lines.
 * In the spectra module (it calls the band analysis of module spectral and returns a
 * roughness spectrum); the profile reader is module roughness (measured.c).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim/atomic.h"
#include "wrsim/noise.h"
#include "wrsim/roughness.h"
#include "wrsim/spectrum.h"

void wr_profile_analysis_params_default(wr_profile_analysis_params *p)
{
    p->lambda_min_m = 0.8e-3;
    p->lambda_max_m = 2.0;
    p->average = WR_PROFILE_AVERAGE_ENERGY;
}

int wr_rough_profile_analyse(const wr_rough_profile *prof, const wr_profile_analysis_params *p,
                             wr_profile_spectrum *out, wr_error *err)
{
    int rc;
    memset(out, 0, sizeof *out);
    if (!prof || prof->n_lines < 1 || prof->n < 16)
        return wr_error_set(err, WR_EINVAL, "roughness profile: %zu samples in %d line(s): need "
                            "at least 16 samples and one line", prof ? prof->n : 0,
                            prof ? prof->n_lines : 0);
    if ((rc = wr_check_positive(err, "lambda_min", p->lambda_min_m, "m"))) return rc;
    if ((rc = wr_check_positive(err, "lambda_max", p->lambda_max_m, "m"))) return rc;
    if (!(p->lambda_max_m > p->lambda_min_m))
        return wr_error_set(err, WR_EINVAL, "lambda_max = %g m: must exceed lambda_min = %g m",
                            p->lambda_max_m, p->lambda_min_m);
    if (p->average != WR_PROFILE_AVERAGE_ENERGY && p->average != WR_PROFILE_AVERAGE_LEVEL)
        return wr_error_set(err, WR_EINVAL, "average = %d: expected energy (0) or level (1)",
                            p->average);
    const double len = (double)prof->n * prof->dx_m, kN = 0.5 / prof->dx_m;
    wr_band all[WR_MAX_BANDS];
    int nall = 0;
    if ((rc = wr_bands_range(1.0 / p->lambda_max_m, 1.0 / p->lambda_min_m, 3, all, WR_MAX_BANDS,
                             &nall, err)))
        return rc;
    wr_analysis_params ap;
    wr_analysis_params_default(&ap, prof->n, 1.0 / prof->dx_m);
    ap.window = WR_WINDOW_HANN;
    ap.remove_mean = 0;
    ap.bands.n = 0;
    for (int b = 0; b < nall; b++)
        if (all[b].lower_Hz * len >= 8.0 && all[b].upper_Hz <= kN) ap.bands.band[ap.bands.n++] = all[b];
    if (ap.bands.n == 0)
        return wr_error_set(err, WR_EINVAL, "roughness profile of %g m at %g mm: no 1/3-octave "
                            "band within %g .. %g mm can be analysed (a band needs 8 cycles at "
                            "its longest wavelength, i.e. lambda <= %g mm, and 2 samples at its "
                            "shortest, lambda >= %g mm)", len, 1e3 * prof->dx_m,
                            1e3 * p->lambda_min_m, 1e3 * p->lambda_max_m, 1e3 * len / 8.0 / 1.12,
                            2e3 * prof->dx_m * 1.12);
    wr_analysis *an = NULL;
    double *y = malloc(prof->n * sizeof *y);
    if (!y) return wr_error_set(err, WR_ENOMEM, "out of memory analysing a roughness profile");
    if ((rc = wr_analysis_create(&ap, &an, err))) {
        free(y);
        return rc;
    }
    out->n_bands = ap.bands.n;
    out->n_lines = prof->n_lines;
    for (int b = 0; b < ap.bands.n; b++) {
        const double lam = 1.0 / ap.bands.band[b].centre_Hz;
        wr_band nb;
        out->lambda_centre_m[b] = lam;
        out->lambda_nominal_m[b] = wr_band_nearest(1e3 * lam, 3, &nb, NULL) == WR_OK
                                       ? 1e-3 * nb.nominal_Hz : lam;
    }
    double sum[WR_MAX_BANDS] = {0};
    const double n = (double)prof->n, xm = 0.5 * (n - 1.0), sxx = n * (n * n - 1.0) / 12.0;
    for (int l = 0; l < prof->n_lines && !rc; l++) {
        const double *r = prof->r_m[l];
        double mean = 0.0, sxy = 0.0;
        for (size_t i = 0; i < prof->n; i++) mean += r[i];
        mean /= n;
        for (size_t i = 0; i < prof->n; i++) sxy += ((double)i - xm) * (r[i] - mean);
        const double slope = sxy / sxx;
        double ss = 0.0;
        for (size_t i = 0; i < prof->n; i++) {
            y[i] = r[i] - mean - slope * ((double)i - xm);
            ss += y[i] * y[i];
        }
        out->rms_m[l] = sqrt(ss / n);
        double ms[WR_MAX_BANDS];
        if ((rc = wr_analysis_execute(an, y, prof->n, ms, err))) break;
        for (int b = 0; b < ap.bands.n; b++) {
            out->line_dB_re_1um[l][b] = wr_level_dB(ms[b], 1e-6);
            sum[b] += p->average == WR_PROFILE_AVERAGE_ENERGY ? ms[b] : out->line_dB_re_1um[l][b];
        }
    }
    for (int b = 0; b < ap.bands.n && !rc; b++)
        out->level_dB_re_1um[b] = p->average == WR_PROFILE_AVERAGE_ENERGY
                                      ? wr_level_dB(sum[b] / prof->n_lines, 1e-6)
                                      : sum[b] / prof->n_lines;
    wr_analysis_destroy(an);
    free(y);
    return rc;
}

int wr_profile_spectrum_to_spectrum(const wr_profile_spectrum *ps, const char *name,
                                    wr_rough_spectrum **out, wr_error *err)
{
    *out = NULL;
    if (!ps || ps->n_bands < 1)
        return wr_error_set(err, WR_EINVAL, "profile spectrum: no bands");
    for (int b = 0; b < ps->n_bands; b++)
        if (!isfinite(ps->level_dB_re_1um[b]))
            return wr_error_set(err, WR_EINVAL, "profile spectrum: the %g mm band has no level "
                                "(a line of zeros)", 1e3 * ps->lambda_nominal_m[b]);
    wr_rough_spectrum *s = calloc(1, sizeof *s);
    if (!s) return wr_error_set(err, WR_ENOMEM, "out of memory");
    s->x = malloc((size_t)ps->n_bands * sizeof *s->x);
    s->level_dB_re_1um = malloc((size_t)ps->n_bands * sizeof *s->level_dB_re_1um);
    if (!s->x || !s->level_dB_re_1um) {
        wr_rough_spectrum_destroy(s);
        return wr_error_set(err, WR_ENOMEM, "out of memory");
    }
    s->domain = WR_ROUGH_WAVELENGTH;
    s->n = (size_t)ps->n_bands;
    s->speed_m_s = NAN;
    for (int b = 0; b < ps->n_bands; b++) { /* stored ascending: shortest first */
        s->x[b] = ps->lambda_nominal_m[ps->n_bands - 1 - b];
        s->level_dB_re_1um[b] = ps->level_dB_re_1um[ps->n_bands - 1 - b];
    }
    snprintf(s->name, sizeof s->name, "%s", name ? name : "profile");
    *out = s;
    return WR_OK;
}

/* ---- names and the written spectrum (`wrsim roughness --analyse --average/--format`) ---- */

static int parse_name(const char *option, const char *name, const char *const *names,
                      int *value, wr_error *err)
{
    for (int i = 0; name && i < 2; i++)
        if (!strcmp(name, names[i])) {
            *value = i;
            return WR_OK;
        }
    return wr_error_set(err, WR_EINVAL, "%s %s: unknown (%s or %s)", option,
                        name ? name : "(null)", names[0], names[1]);
}

static const char *const AVERAGES[] = {"energy", "level"};  /* WR_PROFILE_AVERAGE_* */
static const char *const FORMATS[] = {"spectrum", "cnossos"}; /* WR_PROFILE_FORMAT_* */

int wr_profile_average_parse(const char *name, int *average, wr_error *err)
{
    return parse_name("average", name, AVERAGES, average, err);
}

int wr_profile_format_parse(const char *name, int *format, wr_error *err)
{
    return parse_name("format", name, FORMATS, format, err);
}

const char *wr_profile_average_name(int average)
{
    return average == WR_PROFILE_AVERAGE_LEVEL ? AVERAGES[1] : AVERAGES[0];
}

int wr_profile_spectrum_check(const wr_profile_spectrum *ps, wr_error *err)
{
    for (int b = 0; b < ps->n_bands; b++)
        if (!isfinite(ps->level_dB_re_1um[b]))
            return wr_error_set(err, WR_EINVAL, "the %g mm band has no level (a line of zeros, "
                                "or exactly straight): nothing written",
                                1e3 * ps->lambda_nominal_m[b]);
    return WR_OK;
}

/* The CNOSSOS-EU rail roughness row of the spectrum (end levels held outside its bands). */
static int write_cnossos(FILE *fp, const char *file, const wr_rough_profile *pr,
                         const wr_profile_spectrum *ps, const char *average, wr_error *err)
{
    const double lo = 1e3 * ps->lambda_nominal_m[ps->n_bands - 1],
                 hi = 1e3 * ps->lambda_nominal_m[0];
    wr_rough_spectrum *sp = NULL;
    int rc = wr_profile_spectrum_to_spectrum(ps, file, &sp, err);
    if (rc) return rc;
    wr_cnossos_row row;
    int held = 0;
    rc = wr_cnossos_row_from_spectrum(WR_CNOSSOS_RAIL_ROUGHNESS, sp, &row, &held, err);
    wr_rough_spectrum_destroy(sp);
    if (rc) return rc;
    snprintf(row.description, sizeof row.description, "measured %.60s: %d line(s), %g..%g mm "
             "analysed (%s average), end levels held outside", file, pr->n_lines, hi, lo,
             average);
    return wr_cnossos_row_write(fp, &row, "wrsim roughness --analyse", err);
}

int wr_profile_spectrum_write(FILE *fp, const char *file, const wr_rough_profile *pr,
                              const wr_profile_spectrum *ps, int average, int format,
                              wr_error *err)
{
    int rc;
    if (!fp || !file || !pr || !ps || ps->n_bands < 1)
        return wr_error_set(err, WR_EINVAL, "profile spectrum write: NULL argument or no bands");
    if (format != WR_PROFILE_FORMAT_SPECTRUM && format != WR_PROFILE_FORMAT_CNOSSOS)
        return wr_error_set(err, WR_EINVAL, "format = %d: expected spectrum (0) or cnossos (1)",
                            format);
    if ((rc = wr_profile_spectrum_check(ps, err))) return rc;
    const char *avg = wr_profile_average_name(average);
    if (format == WR_PROFILE_FORMAT_CNOSSOS) return write_cnossos(fp, file, pr, ps, avg, err);
    const double lo = 1e3 * ps->lambda_nominal_m[ps->n_bands - 1],
                 hi = 1e3 * ps->lambda_nominal_m[0];
    fprintf(fp, "# wrsim roughness --analyse %s: %d line(s), %zu samples at %.6g mm (%.6g m)%s\n",
            file, pr->n_lines, pr->n, 1e3 * pr->dx_m, (double)pr->n * pr->dx_m,
            pr->resampled ? ", resampled onto its mean interval" : "");
    fprintf(fp, "# 1/3-octave wavelength bands %g .. %g mm; detrended, Hann window, %s average of "
                "the lines; no spike removal (docs/roughness.md section 6)\n", hi, lo, avg);
    fprintf(fp, "# Wavelength domain: wavelength_m is the NOMINAL band label (m); level = band "
                "r.m.s. roughness, 20 log10(r_rms / 1 um).\n");
    fprintf(fp, "wavelength_m,level_dB_re_1um\n");
    for (int b = 0; b < ps->n_bands; b++)
        fprintf(fp, "%g,%.4f\n", ps->lambda_nominal_m[b], ps->level_dB_re_1um[b]);
    return WR_OK;
}

typedef struct save_ctx {
    const char *file;
    const wr_rough_profile *pr;
    const wr_profile_spectrum *ps;
    int average, format;
    wr_error *err;
} save_ctx;

static int save_emit(FILE *fp, const void *ctx)
{
    const save_ctx *c = ctx;
    return wr_profile_spectrum_write(fp, c->file, c->pr, c->ps, c->average, c->format, c->err);
}

int wr_profile_spectrum_save(const char *path, const char *file, const wr_rough_profile *pr,
                             const wr_profile_spectrum *ps, int average, int format,
                             wr_error *err)
{
    wr_error e = {0};
    int rc;
    if (ps && (rc = wr_profile_spectrum_check(ps, err))) return rc; /* before any file */
    const save_ctx c = {file, pr, ps, average, format, &e};
    rc = wr_atomic_write(path, save_emit, &c, err);
    if (rc && e.status) rc = wr_error_set(err, e.status, "%s", e.msg); /* the writer's reason */
    return rc;
}
