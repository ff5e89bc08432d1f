/*
 * The track decay rate (wrsim/decay.h): the wave decay of the continuous track and the
 * summation over transfer receptances of any track.
 *
 *   wave:      Delta = 20 log10(e) min_j |Im k_j|                                  (dB/m)
 *   summation: Delta = 10 log10(e) / S,  S = int_0^inf |alpha(x_F + x)|^2 / |alpha(x_F)|^2 dx
 * k_j (1/m): the rail's waves on its foundation, s(omega) = the foundation's dynamic stiffness
 * per metre (N/m^2; wr_rail_waves_compute, model.md 2.3-2.5). alpha (m/N): the transfer
 * receptance from the force at x_F; |alpha|^2 averaged over the band's frequencies before the
 * ratio. S by the trapezoid rule on x_n = n h (h the step, m) until the ratio falls below
 * 10^(-down/10) or x reaches max_m, plus the tail r_N / (2 beta), 2 beta = ln(r_{N-b}/r_N)/(b h)
 * (1/m) over the last whole bay (b h = d; b = 1 without sleepers) when it decays. Sources: EN 15461:2008 (the summation formula); Thompson,
 * Railway Noise and Vibration (Elsevier, 2009) section 3.6.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "wrsim/decay.h"
#include "wrsim/track_transfer.h"
#include "track/track_internal.h"

#define WR_DB_PER_NEPER 8.685889638065036 /* 20 log10(e) */

void wr_decay_params_default(wr_decay_params *p)
{
    p->step_m = 0.0;
    p->max_m = 200.0;
    p->down_dB = 40.0;
    p->points_per_band = 5;
}

int wr_track_decay_wave(const wr_track_model *tm, double f_Hz, double *decay_dB_m,
                        wr_complex *k_1_m, wr_error *err)
{
    int rc;
    if (!tm || !decay_dB_m) return wr_error_set(err, WR_EINVAL, "decay: NULL argument");
    if (tm->kind != WR_TRACK_CONTINUOUS)
        return wr_error_set(err, WR_EINVAL, "the wave decay rate needs the continuous track "
                            "(its rail waves); the summation serves every track");
    if ((rc = wr_check_positive(err, "frequency f", f_Hz, "Hz"))) return rc;
    if ((rc = wr_track_model_check(tm, err))) return rc;
    wr_beam_coef bc;
    wr_beam_coef_from_rail(&tm->continuous.rail, &bc);
    wr_rail_waves w;
    const double complex s = wr_foundation_stiffness(&tm->continuous.foundation, f_Hz);
    if ((rc = wr_rail_waves_compute(&bc, 2.0 * M_PI * f_Hz, s, &w, err))) return rc;
    const int j = fabs(cimag(w.k[0])) <= fabs(cimag(w.k[1])) ? 0 : 1;
    *decay_dB_m = WR_DB_PER_NEPER * fabs(cimag(w.k[j]));
    if (k_1_m) *k_1_m = w.k[j];
    return WR_OK;
}

/* |alpha(x_F + x <- x_F)|^2 averaged over the nf frequencies f (m^2/N^2). */
static int band_power(const wr_track_model *tm, double xF, double x, int nf, const double *f,
                      wr_complex *a, double *pw, wr_error *err)
{
    int rc = wr_track_transfer_sample(tm, xF, xF + x, nf, f, a, err);
    if (rc) return rc;
    double s = 0.0;
    for (int i = 0; i < nf; i++) s += creal(a[i] * conj(a[i]));
    *pw = s / nf;
    return isfinite(*pw) && *pw > 0.0
               ? WR_OK
               : wr_error_set(err, WR_ENUMERIC, "decay: the transfer receptance %g m from the "
                              "force is zero or not finite", x);
}

int wr_track_decay_sum(const wr_track_model *tm, double fc_Hz, const wr_decay_params *p,
                       double *decay_dB_m, double *reach_m, wr_error *err)
{
    int rc;
    if (!tm || !p || !decay_dB_m) return wr_error_set(err, WR_EINVAL, "decay: NULL argument");
    if (tm->kind == WR_TRACK_RATIONAL)
        return wr_error_set(err, WR_EINVAL, "the decay rate needs transfer receptances along the "
                            "rail (continuous, discrete or finite track)");
    if ((rc = wr_check_positive(err, "band centre", fc_Hz, "Hz")) ||
        (rc = wr_check_positive(err, "decay grid max_m", p->max_m, "m")) ||
        (rc = wr_check_positive(err, "decay down_dB", p->down_dB, "dB")))
        return rc;
    if (!(p->step_m >= 0.0) || !isfinite(p->step_m))
        return wr_error_set(err, WR_EINVAL, "decay grid step = %g m: must be >= 0 (0: default)",
                            p->step_m);
    if (p->points_per_band < 1 || p->points_per_band > 64)
        return wr_error_set(err, WR_EINVAL, "decay points per band = %d: must be 1..64",
                            p->points_per_band);
    const double d = wr_track_model_sleeper_spacing_m(tm);
    const double h = p->step_m > 0.0 ? p->step_m : d > 0.0 ? d / 8.0 : 0.05;
    if (h > 0.25 * p->max_m)
        return wr_error_set(err, WR_EINVAL, "decay grid step %g m: must be at most a quarter of "
                            "max_m = %g m", h, p->max_m);
    const int nf = p->points_per_band;
    double f[64];
    wr_complex a[64];
    for (int i = 0; i < nf; i++)
        f[i] = nf == 1 ? fc_Hz : fc_Hz * pow(2.0, (-1.0 + 2.0 * i / (nf - 1)) / 6.0);
    const double xF = tm->kind == WR_TRACK_CONTINUOUS ? 0.0 : tm->x_m;
    const int nmax = (int)ceil(p->max_m / h);
    double *rr = malloc(sizeof(double) * (size_t)(nmax + 1)); /* the ratios r_n */
    if (!rr) return wr_error_set(err, WR_ENOMEM, "decay: out of memory for %d positions", nmax);
    double p0, S = 0.0;
    int n = 0;
    if ((rc = band_power(tm, xF, 0.0, nf, f, a, &p0, err))) goto done;
    rr[0] = 1.0;
    const double stop = pow(10.0, -p->down_dB / 10.0);
    while (rr[n] > stop && n < nmax) {
        double pw;
        if ((rc = band_power(tm, xF, (n + 1) * h, nf, f, a, &pw, err))) goto done;
        rr[n + 1] = pw / p0;
        S += 0.5 * h * (rr[n] + rr[n + 1]);
        n++;
    }
    /* the tail beyond x_n: the decay over the last whole bay (the response is modulated within
     * a bay), or the last step off the sleepers */
    const int back = d > 0.0 ? (int)fmax(1.0, round(d / h)) : 1;
    if (n >= back) {
        const double two_beta = log(rr[n - back] / rr[n]) / (back * h);
        if (two_beta > 0.0 && isfinite(two_beta)) S += rr[n] / two_beta;
    }
    *decay_dB_m = 0.5 * WR_DB_PER_NEPER / S; /* 10 log10(e) / S */
    if (reach_m) *reach_m = n * h;
done:
    free(rr);
    return rc;
}

int wr_track_decay_bands(const wr_track_model *tm, int n, const double *fc_Hz,
                         const wr_decay_params *p, double *wave_dB_m, double *sum_dB_m,
                         double *reach_m, wr_error *err)
{
    if (!tm || !fc_Hz || !p || !wave_dB_m || !sum_dB_m || n < 1)
        return wr_error_set(err, WR_EINVAL, "decay bands: NULL argument or n = %d < 1", n);
    int rc = WR_OK;
    wr_error first = {0};
    const int threads = tm->kind == WR_TRACK_FINITE ? 1 : wr_get_num_threads();
    (void)threads; /* without OpenMP */
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int i = 0; i < n; i++) {
        wr_error e = {0};
        double r = 0.0;
        wave_dB_m[i] = NAN;
        int st = tm->kind == WR_TRACK_CONTINUOUS
                     ? wr_track_decay_wave(tm, fc_Hz[i], &wave_dB_m[i], NULL, &e)
                     : WR_OK;
        if (!st) st = wr_track_decay_sum(tm, fc_Hz[i], p, &sum_dB_m[i], &r, &e);
        if (reach_m) reach_m[i] = r;
        if (st) {
#pragma omp critical(wr_decay_first)
            if (!rc) {
                rc = st;
                first = e;
            }
        }
    }
    if (rc && err) *err = first;
    return rc;
}

int wr_track_decay_table(const wr_track_model *tm, double fmin_Hz, double fmax_Hz,
                         const wr_decay_params *p, wr_decay_table *out, wr_error *err)
{
    if (!tm || !p || !out) return wr_error_set(err, WR_EINVAL, "decay table: NULL argument");
    out->n = 0;
    if (tm->kind != WR_TRACK_CONTINUOUS && tm->kind != WR_TRACK_DISCRETE &&
        tm->kind != WR_TRACK_FINITE)
        return wr_error_set(err, WR_EINVAL, "the decay rate needs an exact track with transfer "
                            "receptances (continuous, discrete or finite)");
    if (!(fmin_Hz > 0) || !(fmax_Hz >= fmin_Hz) || !isfinite(fmax_Hz))
        return wr_error_set(err, WR_EINVAL, "fmin %g Hz, fmax %g Hz: need 0 < fmin <= fmax",
                            fmin_Hz, fmax_Hz);
    wr_band bands[WR_MAX_BANDS];
    int nb = 0, rc;
    if ((rc = wr_bands_range(fmin_Hz, fmax_Hz, 3, bands, WR_MAX_BANDS, &nb, err))) return rc;
    if (nb < 1)
        return wr_error_set(err, WR_EINVAL, "fmin %g Hz .. fmax %g Hz: no 1/3-octave band",
                            fmin_Hz, fmax_Hz);
    for (int i = 0; i < nb; i++) {
        out->f_Hz[i] = bands[i].nominal_Hz;
        out->fc_Hz[i] = bands[i].centre_Hz;
    }
    out->force_position_m = tm->kind == WR_TRACK_CONTINUOUS ? 0.0 : tm->x_m;
    if ((rc = wr_track_decay_bands(tm, nb, out->fc_Hz, p, out->wave_dB_m, out->sum_dB_m,
                                   out->reach_m, err)))
        return rc;
    out->n = nb;
    return WR_OK;
}
