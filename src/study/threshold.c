/*
 * Threshold search by bracketing and bisection (wrsim/threshold.h).
 *
 * Method: x_i = from * (to/from)^(i/(N-1)) (geometric, from and to > 0) or from + i (to -
 * from)/(N-1) (otherwise), i = 0..N-1, evaluated in order until sign(g(x_i)) differs from
 * sign(g(x_0)), with sign(g) = +1 for g > 0 and -1 for g <= 0. The interval [x_{i-1}, x_i]
 * then holds a sign change and is bisected: the midpoint (geometric mean for a geometric grid,
 * which halves the bracket in log x) replaces the end of the same sign, until
 * |hi - lo| <= rel_tol max(|lo|, |hi|).
 * Special cases: the first crossing of the grid is found; a crossing and re-crossing between
 * two grid points is missed (a finer --scan-points finds it). g(x_0) <= 0 is allowed (the
 * condition already holds at from: the search finds where it stops holding, e.g. loss of
 * contact at low load). Symbols: x the parameter (its unit is the caller's), g the signed
 * measure, N = scan_points.
 */
#include <math.h>
#include <string.h>

#include "wrsim/threshold.h"

void wr_threshold_params_default(wr_threshold_params *p)
{
    p->from = NAN;
    p->to = NAN;
    p->scan_points = 9;
    p->rel_tol = 1e-3;
    p->max_runs = 100;
}

int wr_threshold_params_check(const wr_threshold_params *p, wr_error *err)
{
    if (wr_check_finite(err, "threshold scan start (from)", p->from, "") ||
        wr_check_finite(err, "threshold scan end (to)", p->to, ""))
        return WR_EINVAL;
    if (p->from == p->to)
        return wr_error_set(err, WR_EINVAL, "threshold scan range from = to = %g: give two values",
                            p->from);
    if (p->scan_points < 2 || p->scan_points > WR_THRESHOLD_MAX_RUNS)
        return wr_error_set(err, WR_EINVAL, "threshold scan points = %d: must be 2..%d",
                            p->scan_points, WR_THRESHOLD_MAX_RUNS);
    if (!(p->rel_tol > 0 && p->rel_tol < 1))
        return wr_error_set(err, WR_EINVAL, "threshold relative tolerance = %g: must be in (0, 1)",
                            p->rel_tol);
    if (p->max_runs < p->scan_points || p->max_runs > WR_THRESHOLD_MAX_RUNS)
        return wr_error_set(err, WR_EINVAL,
                            "threshold max runs = %d: must be scan points (%d)..%d", p->max_runs,
                            p->scan_points, WR_THRESHOLD_MAX_RUNS);
    return WR_OK;
}

static int eval(wr_threshold_fn g, void *ctx, double x, wr_threshold_result *r, double *gx,
                wr_error *err)
{
    int rc = g(ctx, x, gx, err);
    if (rc) return rc;
    if (isnan(*gx))
        return wr_error_set(err, WR_ENUMERIC, "threshold: the measure is NaN at %g", x);
    r->x[r->runs] = x;
    r->g[r->runs] = *gx;
    r->runs++;
    return WR_OK;
}

int wr_threshold_find(const wr_threshold_params *p, wr_threshold_fn g, void *ctx,
                      wr_threshold_result *r, wr_error *err)
{
    memset(r, 0, sizeof *r);
    r->value = NAN;
    int rc = wr_threshold_params_check(p, err);
    if (rc) return rc;
    const int geometric = p->from > 0 && p->to > 0;
    const int N = p->scan_points;
    double xa = p->from, ga;
    if ((rc = eval(g, ctx, xa, r, &ga, err))) return rc;
    r->g_from = ga;
    const int sa = ga > 0;
    double xb = xa, gb = ga;
    int crossed = 0;
    for (int i = 1; i < N && !crossed; i++) {
        double t = (double)i / (N - 1);
        double x = geometric ? p->from * pow(p->to / p->from, t) : p->from + t * (p->to - p->from);
        if (i == N - 1) x = p->to;
        double gx;
        if ((rc = eval(g, ctx, x, r, &gx, err))) return rc;
        if ((gx > 0) != sa) {
            xb = x;
            gb = gx;
            crossed = 1;
        } else {
            xa = x;
            ga = gx;
        }
    }
    r->scan_runs = r->runs;
    if (!crossed) {
        r->lo = fmin(p->from, p->to);
        r->hi = fmax(p->from, p->to);
        return WR_OK;
    }
    /* invariant: sign(g(xa)) = sign(g(from)) != sign(g(xb)) */
    while (fabs(xb - xa) > p->rel_tol * fmax(fabs(xa), fabs(xb))) {
        if (r->runs >= p->max_runs) {
            rc = wr_error_set(err, WR_ECONVERGE,
                              "threshold: %d runs reached with the bracket [%g, %g] still wider "
                              "than the relative tolerance %g", r->runs, fmin(xa, xb),
                              fmax(xa, xb), p->rel_tol);
            break;
        }
        double xm = geometric ? sqrt(xa) * sqrt(xb) : 0.5 * (xa + xb), gm;
        if ((rc = eval(g, ctx, xm, r, &gm, err))) return rc;
        if ((gm > 0) == sa) {
            xa = xm;
            ga = gm;
        } else {
            xb = xm;
            gb = gm;
        }
    }
    r->found = rc == WR_OK;
    r->lo = fmin(xa, xb);
    r->hi = fmax(xa, xb);
    r->g_lo = xa < xb ? ga : gb;
    r->g_hi = xa < xb ? gb : ga;
    r->holds_above = !(r->g_hi > 0);
    r->value = 0.5 * (r->lo + r->hi);
    return rc;
}
