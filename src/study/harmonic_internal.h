/*
 * harmonic_internal.h: the periodic steady-state criterion and the analysis of the harmonic
 * study (src/study/harmonic.c), shared with the multibody harmonic run (src/model/), and
 * wr_harmonic_run() in steps, for drivers that advance several harmonic runs side by side (the
 * sweep in SIMD lanes, harmonic_lanes.c). Not a public header.
 *
 * A ring of wr_sim_sample records the last `len` steps. Several contacts may share one ring,
 * interleaved: sample of contact `off` at step k is s[(k % len) * stride + off] (one contact:
 * stride 1, off 0). A one-contact ring may also keep its forces twice over in f2 (f2[j] =
 * f2[j + len], j = k % len: any len consecutive forces are contiguous), which the steady-state
 * test then reads instead of the samples (same values, same order: same result, faster).
 */
#ifndef WRSIM_HARMONIC_INTERNAL_H
#define WRSIM_HARMONIC_INTERNAL_H

#include <stddef.h>
#include <string.h>

#include "wrsim/harmonic.h"

typedef struct wr_hring {
    wr_sim_sample *s;
    size_t len;    /* steps held */
    size_t pos;    /* steps written in total */
    size_t stride; /* samples per step (contacts) */
    size_t off;    /* this view's contact */
    double *f2;    /* NULL, or (stride 1) 2 len forces (N), mirrored */
    size_t head;   /* with f2: pos % len, where the next sample goes */
} wr_hring;

/* Sample i counted back from the newest step (i = 0 is the newest). */
static inline const wr_sim_sample *wr_hring_back(const wr_hring *r, size_t i)
{
    return &r->s[((r->pos - 1 - i) % r->len) * r->stride + r->off];
}

/* Parameter checks of wr_harmonic_run (WR_EINVAL naming the parameter). */
int wr_harmonic_check_params(const wr_harmonic_params *p, wr_error *err);

/* The steady-state detector (harmonic.c's header comment states the criterion). */
typedef struct wr_hsteady {
    double last_d[17];
    int agree[17];
    int q_found;  /* 0 until steady: the response repeats every q_found periods */
    double resid; /* last relative period-to-period difference */
} wr_hsteady;

void wr_hsteady_init(wr_hsteady *s);
/* After one more period of N steps in rg: update the criterion with load W = p->sim.load_N;
 * returns s->q_found. */
int wr_hsteady_period(wr_hsteady *s, const wr_hring *rg, size_t N, const wr_harmonic_params *p);
/* The smallest divisor of q_found over which the found block is itself periodic within 10 tol. */
int wr_hsteady_refine(const wr_hring *rg, int q_found, size_t N, const wr_harmonic_params *p);
/* Force statistics, harmonics and amplitudes over the newest nb steps (q periods). */
void wr_harmonic_analyse(const wr_hring *rg, size_t nb, int q, double W, double R,
                         wr_harmonic_result *res);

/* ---- wr_harmonic_run in steps ----------------------------------------------------------
 * A run is begin, then "advance the simulation h->N steps with the observer
 * wr_harmonic_ring_obs_ (context &h->rg)" and wr_harmonic_period_done_() until it returns
 * non-zero, then finish. The N steps may be split over several wr_sim_run() or
 * wr_sim_batch_run() calls (the simulation does not depend on how its steps are split), so a
 * driver gives exactly wr_harmonic_run()'s result. */

/* Ring storage a driver lends to successive runs (no fresh pages, no page faults, per run):
 * grown as needed by wr_harmonic_begin_, freed by wr_harmonic_buf_free_. */
typedef struct wr_harmonic_buf {
    wr_sim_sample *s;
    double *f2;
    size_t cap; /* samples */
} wr_harmonic_buf;

void wr_harmonic_buf_free_(wr_harmonic_buf *b);

/* One harmonic run in progress. Must not move in memory between begin and finish (the
 * simulation borrows rin). */
typedef struct wr_harmonic_state {
    wr_harmonic_params p;
    int N;         /* steps per period */
    double dt;     /* T / N (s) */
    double *rtab;  /* roughness over one period at dt/2 (m) */
    wr_roughness_input rin;
    wr_hring rg;   /* one contact, with f2 */
    int ring_lent; /* rg's storage belongs to a wr_harmonic_buf */
    wr_sim *sim;
    wr_hsteady hs;
    long max_periods, period;
} wr_harmonic_state;

/* The ring's next n <= N free slots from rg->head on: a period starts at a multiple of N and
 * the ring holds a whole number of periods, so the slots of (part of) one period never wrap.
 * A driver that writes n samples there, and their forces at rg->f2 + rg->head, then calls
 * wr_harmonic_ring_advance_(rg, n), fills the ring as the observer does. */
static inline void wr_harmonic_ring_advance_(wr_hring *rg, size_t n)
{
    memcpy(rg->f2 + rg->len + rg->head, rg->f2 + rg->head, n * sizeof(double));
    rg->pos += n;
    rg->head += n;
    if (rg->head == rg->len) rg->head = 0;
}

/* Observer filling a one-contact ring with f2 (context: &h->rg). */
int wr_harmonic_ring_obs_(void *ctx, const wr_sim_sample *s);

/* Check p, zero *res, allocate and create the simulation at static equilibrium; the ring in
 * buf's storage if buf is not NULL (else its own). On failure nothing is left allocated but
 * buf's storage (res is zeroed unless the parameters were rejected). */
int wr_harmonic_begin_(wr_harmonic_state *h, const wr_harmonic_params *p, const wr_contact *law,
                       const wr_track_ops *track, wr_harmonic_result *res, wr_harmonic_buf *buf,
                       wr_error *err);

/* After each N steps: the steady-state test. Non-zero when the run is over (steady state
 * found, or the largest number of periods run). */
int wr_harmonic_period_done_(wr_harmonic_state *h);

/* End a run. rc: WR_OK, or the failure of the simulation's last run (WR_ENUMERIC: its message
 * goes to err). On WR_OK fill res (and pass the history to obs, if given). Frees everything;
 * returns the run's status. */
int wr_harmonic_finish_(wr_harmonic_state *h, int rc, wr_harmonic_result *res,
                        wr_sim_observer obs, void *obs_ctx, wr_error *err);

/* wr_harmonic_sweep with up to lanes_per_thread harmonic runs per thread advanced together
 * in SIMD lanes (harmonic_lanes.c; 1: one run at a time per thread, the scalar kernel).
 * Arguments checked by the caller. */
int wr_harmonic_sweep_lanes_(const wr_harmonic_params *base, const double *f_Hz, int nf,
                             double amp_scale, const wr_contact *nl, const wr_contact *lin,
                             const wr_track_ops *track, wr_receptance_fn alpha_R, const void *ctx,
                             wr_sweep_row *rows, int lanes_per_thread, wr_error *err);

/* The same with the amplitude of row i given (amplitude_m[i], m) instead of Fig. 4's law. */
int wr_harmonic_sweep_rows_(const wr_harmonic_params *base, const double *f_Hz,
                            const double *amplitude_m, int nf, const wr_contact *nl,
                            const wr_contact *lin, const wr_track_ops *track,
                            wr_receptance_fn alpha_R, const void *ctx, wr_sweep_row *rows,
                            int lanes_per_thread, wr_error *err);

/* wr_harmonic_run_many with up to lanes_per_thread runs per thread in SIMD lanes (1: one at
 * a time per thread, the scalar kernel). Arguments checked by the caller. */
int wr_harmonic_run_many_lanes_(const wr_harmonic_params *const *p, const wr_contact *const *law,
                                const wr_track_ops *const *track, int n, wr_harmonic_result *res,
                                int *status, wr_error *err, int lanes_per_thread);

/* Harmonic runs per thread in the sweep's lanes (the default of wr_harmonic_sweep). */
#define WR_HARMONIC_SWEEP_LANES 16

#endif
