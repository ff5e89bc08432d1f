/*
 * wrsim/sim.h: the coupled wheel/contact/track simulation of TM 852 eq. (7).
 *
 *   track:  x_t' = A x_t + B f,  x_r = C x_t          (7a; any state-space track)
 *   wheel:  x_w'' = (W - f)/M_w                        (7b)
 *   contact: f = law(u),  u = x_w - x_r - r(t)          (7c)
 *
 * Integrated by classical fixed-step RK4 (the paper's method). The roughness r(t) is a
 * function or a uniformly sampled series, linearly interpolated between samples. The track
 * is reached only through wr_track_ops, so the integrator does not know which track it drives.
 * Stepping never allocates: all work space is allocated by wr_sim_create().
 *
 * Thread safety: a wr_sim is not thread-safe: one simulation per thread. Distinct
 * simulations may run in parallel and share one contact law and one track ops whose self is
 * read-only (wr_track_ops_from_ss); the roughness input is borrowed read-only.
 */
#ifndef WRSIM_SIM_H
#define WRSIM_SIM_H

#include <stddef.h>

#include "wrsim/common.h"
#include "wrsim/contact.h"
#include "wrsim/lti.h"
#include "wrsim/roughness_input.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A track as the integrator sees it: an n-state linear system driven by the contact force.
 * deriv:  dxdt = f(x, force) (must not allocate);
 * output: rail displacement at the contact (m, downward positive);
 * equilibrium: the static state under a constant force. */
typedef struct wr_track_ops {
    int nstate;
    void (*deriv)(const void *self, const double *x, double force_N, double *dxdt);
    double (*output)(const void *self, const double *x);
    int (*equilibrium)(const void *self, double force_N, double *x, wr_error *err);
    const void *self;
} wr_track_ops;

/* Track ops over a state-space model; ss must outlive the ops. */
WR_API void wr_track_ops_from_ss(const wr_ss *ss, wr_track_ops *ops);

typedef struct wr_sim_params {
    double wheel_mass_kg; /* M_w, TM 852 Table 1: 600 kg */
    double load_N;        /* W, static wheel load */
    double dt_s;          /* fixed RK4 step */
} wr_sim_params;

WR_API void wr_sim_params_default(wr_sim_params *p); /* 600 kg, 25 kN, 0.2 s / 20480 */
WR_API int wr_sim_params_check(const wr_sim_params *p, wr_error *err);
/* The wheel on the contact spring alone (TM 852 3.1): f = sqrt(K_t / M_w) / (2 pi) in Hz, K_t
 * the tangent contact stiffness in N/m, M_w the wheel mass in kg. */
WR_API double wr_contact_resonance_Hz(double K_t_N_m, double mass_kg);
/* Can RK4 at step dt_s integrate a wheel of mass_kg on a contact of tangent stiffness K_t_N_m?
 * The wheel-on-contact-spring eigenvalue |lambda| = sqrt(K_t/M_w) must satisfy |lambda| dt <=
 * 2.5 (the stability margin of src/sim/sim.c). WR_OK, or WR_EINVAL whose message begins "the
 * contact stiffness K_t = ..." and gives the resonance (Hz) and the largest step allowed (s);
 * a K_t that is not finite is refused as well; dt_s <= 0, mass_kg <= 0 (or not finite) and
 * K_t_N_m < 0 (or NaN) are refused naming the parameter. */
WR_API int wr_sim_check_contact_step(double K_t_N_m, double mass_kg, double dt_s, wr_error *err);

/* One output sample (after each step, and once at t = 0 after wr_sim_reset()). */
typedef struct wr_sim_sample {
    double t_s;
    double roughness_m;
    double wheel_m;
    double rail_m;
    double deflection_m; /* u = x_w - x_r - r */
    double force_N;
} wr_sim_sample;

/* Observer: return 0 to go on, non-zero to stop the run (wr_sim_run returns WR_ESTOP). */
typedef int (*wr_sim_observer)(void *ctx, const wr_sim_sample *s);

typedef struct wr_sim_stats {
    size_t steps;
    double max_force_N;
    double min_force_N;
    double t_max_force_s;
    size_t steps_out_of_contact; /* steps with f <= 0 at the end of the step */
    size_t separations;          /* transitions from contact to loss of contact */
    double loss_of_contact_fraction;
} wr_sim_stats;

typedef struct wr_sim wr_sim;

/* law and track are copied/borrowed: law by value, track ops by value (its self pointer
 * must outlive the simulation); roughness is borrowed. */
WR_API int wr_sim_create(const wr_sim_params *p, const wr_contact *law, const wr_track_ops *track,
                  const wr_roughness_input *roughness, wr_sim **out, wr_error *err);
WR_API void wr_sim_destroy(wr_sim *sim);

/* Set t = 0 and the exact static equilibrium: track state under W (from the track's
 * static solution), x_w = x_r + u0 + r(0), v_w = 0. Also resets the statistics. */
WR_API int wr_sim_reset(wr_sim *sim, wr_error *err);

/* Advance nsteps RK4 steps, calling obs (may be NULL) after each. Never allocates.
 * Returns WR_OK, WR_ESTOP (the observer asked to stop) or WR_ENUMERIC when a step produced a
 * non-finite state, contact deflection or force (a NaN deflection would otherwise read as
 * loss of contact): the run stops at that step, wr_sim_error() names its time, the values and
 * the likely cause, and every later wr_sim_run() returns the same status until
 * wr_sim_reset() or wr_sim_set_state(). */
WR_API int wr_sim_run(wr_sim *sim, size_t nsteps, wr_sim_observer obs, void *ctx);

/* Details of the failure of the last wr_sim_run() (copied into err, which may be NULL);
 * returns its status, WR_OK if the runs since the last reset succeeded. */
WR_API int wr_sim_error(const wr_sim *sim, wr_error *err);

/* Current sample, statistics since the last reset or stats reset. */
WR_API void wr_sim_current(const wr_sim *sim, wr_sim_sample *s);
WR_API void wr_sim_get_stats(const wr_sim *sim, wr_sim_stats *st);
WR_API void wr_sim_reset_stats(wr_sim *sim);
WR_API double wr_sim_time(const wr_sim *sim);
WR_API double wr_sim_static_deflection(const wr_sim *sim); /* u0 (m) */

/* Full state access: the track state (nstate values) then x_w (m) and v_w (m/s). */
WR_API int wr_sim_nstate(const wr_sim *sim);
WR_API void wr_sim_get_state(const wr_sim *sim, double *x);
WR_API void wr_sim_set_state(wr_sim *sim, double t_s, const double *x);

#ifdef __cplusplus
}
#endif
#endif
