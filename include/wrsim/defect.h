/*
 * wrsim/defect.h: discrete wheel defects, wheel flats (beyond TM 852; model.md 7; the
 * paper's follow-on is Wu & Thompson, JSV 251 (2002)).
 *
 * A flat is a relative-displacement input r(t) = z(V t) (positive = dip) repeating every
 * wheel revolution 2 pi R / V, run through the same coupled model (eq. 7) as roughness, with
 * the Hertz contact that can lose contact. Geometry (wheel radius R, flat chord l):
 *   depth          d = R - sqrt(R^2 - l^2/4)                  (~ l^2/(8R))
 *   new flat       z_c(x) = R - sqrt(R^2 - (l/2 - |x|)^2),  |x| <= l/2
 *                  the wheel-centre drop as the wheel pivots on the flat's edges: zero
 *                  slope at the edges, a cusp of depth d at x = 0 (the impact)
 *   rounded flat   z(x) = (d/2) (1 - cos(2 pi (x + l_r/2)/l_r)),  |x| <= l_r/2
 * Loss of contact: the wheel can follow z_c only while V^2/R < W/M_w, i.e. below the critical
 * speed V_c = sqrt(R W / M_w) (W the whole downward load on the wheel, as in eq. 7b).
 *
 * Thread safety: all pure except wr_flat_run, which is safe from several threads at once for
 * distinct results (law, track ops and flat are read-only; obs runs on the calling thread).
 */
#ifndef WRSIM_DEFECT_H
#define WRSIM_DEFECT_H

#include "wrsim/common.h"
#include "wrsim/contact.h"
#include "wrsim/sim.h"

/* A railway wheel's rolling radius (m): the range wr_flat_check and wr_impact take (a tram
 * wheel 0.25-0.35 m, a locomotive's up to 0.63 m). */
#define WR_WHEEL_RADIUS_MIN_M 0.15
#define WR_WHEEL_RADIUS_MAX_M 1.0

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wr_flat_kind { WR_FLAT_NEW = 0, WR_FLAT_ROUNDED = 1 } wr_flat_kind;

typedef struct wr_flat {
    wr_flat_kind kind;
    double length_m;       /* new: chord l; rounded: length l_r */
    double depth_m;        /* rounded only: depth d (<= 0: that of a new flat of length l_r/sqrt(2)) */
    double wheel_radius_m; /* R (default 0.46 m) */
    double speed_m_s;      /* V */
    double t_centre_s;     /* time at which the flat centre passes the contact (first revolution) */
} wr_flat;

WR_API void wr_flat_default(wr_flat *f); /* new 50 mm flat, R = 0.46 m, 20 m/s, t_centre 0.05 s */
WR_API int wr_flat_check(const wr_flat *f, wr_error *err);

/* Exact depth of a new flat of chord l on a wheel of radius R. */
WR_API double wr_flat_depth_m(double length_m, double wheel_radius_m);
/* The flat's depth as used: exact chord depth (new) or depth_m / the l_r/sqrt(2) rule. */
WR_API double wr_flat_effective_depth_m(const wr_flat *f);
/* Critical speed V_c = sqrt(R W/M_w) (m/s). */
WR_API double wr_flat_critical_speed_m_s(double wheel_radius_m, double load_N, double wheel_mass_kg);

/* The input z at rolling distance x from the flat centre (one revolution; 0 outside). */
WR_API double wr_flat_profile_m(const wr_flat *f, double x_m);
/* As a roughness function of time (ctx: const wr_flat *); repeats every revolution. */
WR_API double wr_flat_roughness(const void *ctx, double t_s);

/* The lead-in of a passage from static equilibrium (what wrsim flat runs): the flat centre
 * passes at t_centre = max(0.02 s, 2 l / V), two flat lengths l (m) at speed V (m/s) and at
 * least 20 ms for the start to settle. */
WR_API double wr_flat_lead_in_s(const wr_flat *f);
/* The RK4 step of a passage (wr_flat_run, wr_model_flat_run): dt = min(dt_max_s, l / (200 V)),
 * the time the contact takes to roll 1/200 of the flat length; a run of t_centre + tail_s
 * takes (t_centre + tail_s) / dt steps, at most WR_FLAT_MAX_STEPS. */
#define WR_FLAT_MAX_STEPS 1e8
WR_API double wr_flat_step_s(const wr_flat *f, double dt_max_s);

typedef struct wr_flat_result {
    double speed_m_s, depth_m, critical_speed_m_s;
    double max_force_N, t_max_force_s;
    double min_force_N;
    double loss_of_contact_s;  /* total time with f <= 0 */
    size_t separations;
    double max_force_over_load;
    double dt_s;
    size_t steps;
} wr_flat_result;

/* Low-level (a model user calls wr_model_flat_run, wrsim/model.h).
 * Simulate one passage of the flat from static equilibrium: from t = 0 to t_centre + tail_s
 * (the impact and the decay after it). The step is the smaller of p->dt_s and the time the
 * contact takes to roll 1/200 of the flat length. obs (may be NULL) gets every step. */
WR_API int wr_flat_run(const wr_sim_params *p, const wr_flat *flat, double tail_s,
                const wr_contact *law, const wr_track_ops *track, wr_sim_observer obs,
                void *obs_ctx, wr_flat_result *res, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
