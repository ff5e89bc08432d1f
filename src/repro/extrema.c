/*
 * Peaks and minima of a sampled curve (wrsim/repro.h): the one finder the track figures,
 * the harmonic claims and `wrsim receptance --peaks` use.
 *
 * Local extremum at sample i: y_i > y_{i-1} and y_i >= y_{i+1} (peak), or y_i < y_{i-1} and
 * y_i <= y_{i+1} (minimum); the first sample of a flat top counts. Refinement: the parabola
 * y = A X^2 + B X + C through (X_k, y_k), X = ln x, k = i-1, i, i+1 (log-spaced grids make it
 * symmetric), vertex X_v = -B / (2A), y_v = A X_v^2 + B X_v + C; the sample itself when A = 0
 * or X_v lies outside [X_{i-1}, X_{i+1}].
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "wrsim/repro.h"

static int extremum_at(const double *y, int i)
{
    if (y[i] > y[i - 1] && y[i] >= y[i + 1]) return 1;
    if (y[i] < y[i - 1] && y[i] <= y[i + 1]) return 0;
    return -1;
}

static void refine(const double *x, const double *y, int i, wr_extremum *e)
{
    e->x_fit = x[i];
    e->y_fit = y[i];
    if (!(x[i - 1] > 0 && x[i] > 0 && x[i + 1] > 0)) return;
    double y0 = y[i - 1], y1 = y[i], y2 = y[i + 1];
    double x0 = log(x[i - 1]), x1 = log(x[i]), x2 = log(x[i + 1]);
    double den = (x0 - x1) * (x0 - x2) * (x1 - x2);
    if (den == 0) return;
    double A = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den;
    double B = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den;
    double xv = A != 0 ? -B / (2 * A) : x1;
    if (xv < x0 || xv > x2) xv = x1;
    double C = y1 - A * x1 * x1 - B * x1;
    e->x_fit = exp(xv);
    e->y_fit = A * xv * xv + B * xv + C;
}

int wr_local_extrema(const double *x, const double *y, int n, wr_extremum *out, int max_out)
{
    int found = 0;
    for (int i = 1; i + 1 < n; i++) {
        int k = extremum_at(y, i);
        if (k < 0) continue;
        if (out && found < max_out) {
            wr_extremum *e = &out[found];
            e->index = i;
            e->is_peak = k;
            e->x = x[i];
            e->y = y[i];
            refine(x, y, i, e);
        }
        found++;
    }
    return found;
}

/* L_i = 20 log10 |alpha_i| (m/N), then wr_local_extrema (header). */
int wr_receptance_extrema(const double *f_Hz, const wr_complex *alpha, int n, wr_extremum *out,
                          int max_out, int *found, wr_error *err)
{
    double *y = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    if (!y) return wr_error_set(err, WR_ENOMEM, "out of memory for %d receptance levels", n);
    for (int i = 0; i < n; i++) y[i] = 20 * log10(cabs(alpha[i]));
    int k = wr_local_extrema(f_Hz, y, n, out, max_out);
    free(y);
    if (found) *found = k;
    return WR_OK;
}

double wr_peak_in(const double *x, const double *y, int n, double x1, double x2, double *y_peak)
{
    double best = NAN, xb = NAN;
    for (int i = 1; i + 1 < n; i++) {
        if (x[i] < x1 || x[i] > x2 || extremum_at(y, i) != 1) continue;
        if (isnan(best) || y[i] > best) best = y[i], xb = x[i];
    }
    if (y_peak) *y_peak = best;
    return xb;
}

double wr_extreme_in(const double *x, const double *y, int n, double x1, double x2, int want_max,
                     double *y_ext)
{
    double best = want_max ? -INFINITY : INFINITY, xb = NAN;
    for (int i = 0; i < n; i++) {
        if (x[i] < x1 || x[i] > x2) continue;
        if (want_max ? y[i] > best : y[i] < best) {
            best = y[i];
            xb = x[i];
        }
    }
    if (y_ext) *y_ext = best;
    return xb;
}
