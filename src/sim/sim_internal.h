/* sim_internal.h: the simulation handle, its per-step helpers and testing hooks (not public
 * API; shared by sim.c and sim_batch.c). */
#ifndef WRSIM_SIM_INTERNAL_H
#define WRSIM_SIM_INTERNAL_H

#include "wrsim/sim.h"
#include "wrsim/sim_batch.h"

#include <math.h>
#include <stddef.h>

/* on != 0: always use the generic step loop, never the fused 4-state Hertz kernel. */
void wr_sim_use_generic_kernel(wr_sim *sim, int on);

/* wr_sim_batch_create() with a given instruction set (any the CPU has: isa >= best). */
int wr_sim_batch_create_isa(wr_sim *const *sims, int n, wr_simd_isa isa, wr_sim_batch **out,
                            wr_error *err);

/* wr_sim_batch_run() on at most `threads` OpenMP threads (0: as wr_sim_batch_run(); 1: on the
 * calling thread only, for drivers that own one batch per thread). */
int wr_sim_batch_run_on_(wr_sim_batch *b, int threads, const size_t *nsteps,
                         const wr_sim_observer *obs, void *const *obs_ctx, int *lane_status);

/* Record lane's samples (as its observer would see them) into samples[k] and, if force_N is
 * not NULL, their forces into force_N[k], k = 0, 1, ... (at most n; then the lane stops, as
 * with wr_sim_batch_record). samples NULL: stop recording. */
int wr_sim_batch_record_samples_(wr_sim_batch *b, int lane, wr_sim_sample *samples,
                                 double *force_N, size_t n, wr_error *err);

/* The simulation handle (shared with the batched kernel, sim_batch.c). */
struct wr_sim {
    wr_sim_params p;
    wr_contact law;
    wr_track_ops track;
    const wr_roughness_input *rough;
    int nt;     /* track states */
    int ns;     /* total states = nt + 2 */
    double u0;  /* static deflection */
    double t_start;
    size_t n;   /* steps since reset */
    double *x, *k1, *k2, *k3, *k4, *xs;
    double f_now, r_now; /* force and roughness at the current state */
    int in_contact;
    wr_sim_stats st;
    /* Devirtualised fast path (same arithmetic as the generic one): an observable-form
     * state-space track and/or a Hertz law are evaluated inline. */
    const wr_ss *obs_ss;
    double C_H; /* > 0 when the law is Hertz */
    double inv_M; /* 1/M_w */
    /* Aligned sampled roughness: samples every dt/2, starting at a sample, so the stage times
     * t_n, t_n + dt/2 and t_n + dt fall on samples 2n + k0, 2n + k0 + 1, 2n + k0 + 2 exactly
     * (the harmonic study and synthesised random roughness are built this way). */
    int aligned;
    size_t k_now; /* sample index of t_n */
    int generic_only; /* testing: never use the fused kernel */
    wr_error err;     /* details of the last failed wr_sim_run (status WR_OK if none) */
};

/* A step produced a non-finite (or overflowing) state, deflection or force at t1: record the
 * time, the values and the likely cause on the handle (sim.c; cold path, at most once per
 * run). Returns WR_ENUMERIC. */
int wr_sim_nonfinite_(wr_sim *s, const double *x, double t1, double r1, double f, const int nt);

/* Roughness at the mid-step and end-of-step stage times of step n (t1 = t_(n+1)): read by
 * index for aligned samples (no interpolation), evaluated otherwise. */
static inline __attribute__((always_inline)) void step_roughness(wr_sim *s, double t1, double *rm,
                                                                  double *r1)
{
    if (s->aligned) {
        const double *rs = s->rough->samples_m;
        const size_t nr = s->rough->n_samples;
        size_t k1s = s->k_now + 1 < nr ? s->k_now + 1 : s->k_now + 1 - nr;
        size_t k2s = k1s + 1 < nr ? k1s + 1 : 0;
        *rm = rs[k1s];
        *r1 = rs[k2s];
        s->k_now = k2s;
    } else {
        double t = s->t_start + (double)s->n * s->p.dt_s;
        *rm = wr_roughness_eval(s->rough, t + 0.5 * s->p.dt_s);
        *r1 = wr_roughness_eval(s->rough, t1);
    }
}

/* Per-step bookkeeping after the state has advanced to t1 with force f: the finiteness check,
 * statistics and the observer. chk is the sum of every state, the deflection and the force of
 * the step: it is finite exactly when all of them are (NaN and inf propagate through a sum; a
 * finite sum can only overflow when a term is within a factor nt + 4 of DBL_MAX, itself a
 * divergence), so one test per step, off the step's critical path, catches any non-finite
 * value. Returns WR_OK, WR_ESTOP (the observer asks to stop) or WR_ENUMERIC (non-finite). */
static inline __attribute__((always_inline)) int end_step(wr_sim *s, const double *x, double t1,
                                                          double r1, double f, double chk,
                                                          wr_sim_observer obs, void *ctx,
                                                          const int nt)
{
    if (__builtin_expect(!isfinite(chk), 0)) return wr_sim_nonfinite_(s, x, t1, r1, f, nt);
    s->n++;
    s->r_now = r1;
    s->f_now = f;
    wr_sim_stats *st = &s->st;
    st->steps++;
    if (f > st->max_force_N) {
        st->max_force_N = f;
        st->t_max_force_s = t1;
    }
    if (f < st->min_force_N) st->min_force_N = f;
    int contact = f > 0.0;
    if (!contact) {
        st->steps_out_of_contact++;
        if (s->in_contact) st->separations++;
    }
    s->in_contact = contact;
    if (!obs) return WR_OK;
    wr_sim_sample smp;
    smp.t_s = t1;
    smp.roughness_m = r1;
    smp.wheel_m = x[nt];
    smp.rail_m = s->obs_ss ? x[0] : s->track.output(s->track.self, x);
    smp.deflection_m = smp.wheel_m - smp.rail_m - r1;
    smp.force_N = f;
    return obs(ctx, &smp) ? WR_ESTOP : WR_OK;
}

#endif
