/*
 * Wheel flats as a moving-irregularity input (model.md 7).
 *
 * Symbols: R wheel radius (m), l flat chord (m), d depth (m), V speed (m/s), x rolling
 * distance from the flat centre (m), W static load (N), M_w wheel mass (kg).
 *
 *   d = R - sqrt(R^2 - l^2/4)   (evaluated as (l/2)^2 / (R + sqrt(R^2 - l^2/4)))
 *   new flat:     z_c(x) = R - sqrt(R^2 - (l/2 - |x|)^2),  |x| <= l/2   (wheel-centre drop
 *                 while pivoting on the edges; cusp of depth d at x = 0)
 *   rounded flat: z(x) = (d/2)(1 + cos(2 pi x / l_r)),  |x| <= l_r/2    (same as
 *                 (d/2)(1 - cos(2 pi (x + l_r/2)/l_r)))
 *   V_c = sqrt(R W / M_w)
 * The input is periodic in the rolling distance with period 2 pi R; in time,
 * x(t) = V (t - t_centre) reduced to [-pi R, pi R).
 */
#include "wrsim/defect.h"

#include <math.h>
#include <string.h>

void wr_flat_default(wr_flat *f)
{
    f->kind = WR_FLAT_NEW;
    f->length_m = 0.05;
    f->depth_m = 0.0;
    f->wheel_radius_m = 0.46;
    f->speed_m_s = 20.0;
    f->t_centre_s = 0.05;
}

/* The sagitta R - sqrt(R^2 - s^2) of a chord of half-length s, written without cancellation
 * or overflow as s^2 / (R + sqrt(R - s) sqrt(R + s)) (finite for R up to DBL_MAX). */
static double sagitta(double R, double s) { return s * s / (R + sqrt(R - s) * sqrt(R + s)); }

double wr_flat_depth_m(double l, double R) { return sagitta(R, 0.5 * l); }

double wr_flat_effective_depth_m(const wr_flat *f)
{
    if (f->kind == WR_FLAT_NEW) return wr_flat_depth_m(f->length_m, f->wheel_radius_m);
    if (f->depth_m > 0) return f->depth_m;
    /* rounded flat grown from a new flat of the same depth: l_r = sqrt(2) l (model.md 7) */
    return wr_flat_depth_m(f->length_m / sqrt(2.0), f->wheel_radius_m);
}

double wr_flat_critical_speed_m_s(double R, double W, double M) { return sqrt(R * W / M); }

int wr_flat_check(const wr_flat *f, wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "wheel radius R", f->wheel_radius_m, "m"))) return rc;
    if (f->wheel_radius_m < WR_WHEEL_RADIUS_MIN_M || f->wheel_radius_m > WR_WHEEL_RADIUS_MAX_M)
        return wr_error_set(err, WR_EINVAL, "wheel radius R = %g m: a railway wheel's rolling "
                            "radius is %g..%g m", f->wheel_radius_m, WR_WHEEL_RADIUS_MIN_M,
                            WR_WHEEL_RADIUS_MAX_M);
    if ((rc = wr_check_positive(err, "flat length", f->length_m, "m"))) return rc;
    if ((rc = wr_check_positive(err, "speed V", f->speed_m_s, "m/s"))) return rc;
    if ((rc = wr_check_nonnegative(err, "flat centre time", f->t_centre_s, "s"))) return rc;
    if (f->kind != WR_FLAT_NEW && f->kind != WR_FLAT_ROUNDED)
        return wr_error_set(err, WR_EINVAL, "flat kind = %d: must be new (0) or rounded (1)",
                            (int)f->kind);
    if (f->length_m >= f->wheel_radius_m)
        return wr_error_set(err, WR_EINVAL,
                            "flat length = %g m: must be shorter than the wheel radius %g m",
                            f->length_m, f->wheel_radius_m);
    if (f->kind == WR_FLAT_ROUNDED &&
        ((rc = wr_check_nonnegative(err, "flat depth", f->depth_m, "m"))))
        return rc;
    if (f->kind == WR_FLAT_ROUNDED && f->depth_m > 0.1 * f->length_m)
        return wr_error_set(err, WR_EINVAL, "flat depth = %g m: more than a tenth of its length %g m",
                            f->depth_m, f->length_m);
    return WR_OK;
}

double wr_flat_profile_m(const wr_flat *f, double x)
{
    const double R = f->wheel_radius_m, half = 0.5 * f->length_m;
    double ax = fabs(x);
    if (ax >= half) return 0.0;
    if (f->kind == WR_FLAT_NEW) {
        return sagitta(R, half - ax);
    }
    double d = wr_flat_effective_depth_m(f);
    return 0.5 * d * (1.0 + cos(M_PI * x / half));
}

double wr_flat_roughness(const void *ctx, double t_s)
{
    const wr_flat *f = ctx;
    const double C = 2.0 * M_PI * f->wheel_radius_m;
    double x = f->speed_m_s * (t_s - f->t_centre_s);
    x -= C * floor(x / C + 0.5); /* to [-C/2, C/2) */
    return wr_flat_profile_m(f, x);
}

/* max(0.02 s, 2 l/V) (header). */
double wr_flat_lead_in_s(const wr_flat *f) { return fmax(0.02, 2.0 * f->length_m / f->speed_m_s); }

/* min(dt_max, l/(200 V)) (header). */
double wr_flat_step_s(const wr_flat *f, double dt_max_s)
{
    double dt_flat = f->length_m / f->speed_m_s / 200.0;
    return dt_flat < dt_max_s ? dt_flat : dt_max_s;
}

int wr_flat_run(const wr_sim_params *p, const wr_flat *flat, double tail_s,
                const wr_contact *law, const wr_track_ops *track, wr_sim_observer obs,
                void *obs_ctx, wr_flat_result *res, wr_error *err)
{
    int rc = wr_flat_check(flat, err);
    if (rc) return rc;
    if ((rc = wr_sim_params_check(p, err))) return rc;
    if ((rc = wr_check_nonnegative(err, "time after the flat", tail_s, "s"))) return rc;
    double t_end = flat->t_centre_s + tail_s;
    double lead_s = flat->t_centre_s - 0.5 * flat->length_m / flat->speed_m_s;
    if (lead_s < 0.0)
        return wr_error_set(err, WR_EINVAL,
                            "flat centre time = %g s: the flat must not already be under the "
                            "wheel at t = 0 (need >= %g s)",
                            flat->t_centre_s, 0.5 * flat->length_m / flat->speed_m_s);
    wr_sim_params sp = *p;
    sp.dt_s = wr_flat_step_s(flat, sp.dt_s);
    if (t_end / sp.dt_s > WR_FLAT_MAX_STEPS)
        return wr_error_set(err, WR_EINVAL,
                            "time after the flat = %g s: %.3g RK4 steps of %g s, more than 1e8",
                            tail_s, t_end / sp.dt_s, sp.dt_s);
    size_t n = (size_t)ceil(t_end / sp.dt_s);
    wr_roughness_input rin = {0};
    rin.fn = wr_flat_roughness;
    rin.ctx = flat;
    wr_sim *sim = NULL;
    if ((rc = wr_sim_create(&sp, law, track, &rin, &sim, err))) return rc;
    rc = wr_sim_run(sim, n, obs, obs_ctx);
    if (rc == WR_ENUMERIC) wr_sim_error(sim, err);
    wr_sim_stats st;
    wr_sim_get_stats(sim, &st);
    memset(res, 0, sizeof *res);
    res->speed_m_s = flat->speed_m_s;
    res->depth_m = wr_flat_effective_depth_m(flat);
    res->critical_speed_m_s =
        wr_flat_critical_speed_m_s(flat->wheel_radius_m, p->load_N, p->wheel_mass_kg);
    res->max_force_N = st.max_force_N;
    res->t_max_force_s = st.t_max_force_s;
    res->min_force_N = st.min_force_N;
    res->loss_of_contact_s = (double)st.steps_out_of_contact * sp.dt_s;
    res->separations = st.separations;
    res->max_force_over_load = st.max_force_N / p->load_N;
    res->dt_s = sp.dt_s;
    res->steps = st.steps;
    wr_sim_destroy(sim);
    if (rc == WR_ESTOP) return wr_error_set(err, rc, "stopped by the observer");
    return rc;
}
