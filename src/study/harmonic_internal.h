/*
 * harmonic_internal.h: the periodic steady-state criterion and the analysis of the harmonic
 * study (src/study/harmonic.c), shared with the multibody harmonic run (src/model/). Not a
 * public header.
 *
 * A ring of wr_sim_sample records the last `len` steps. Several contacts may share one ring,
 * interleaved: sample of contact `off` at step k is s[(k % len) * stride + off] (one contact:
 * stride 1, off 0).
 */
#ifndef WRSIM_HARMONIC_INTERNAL_H
#define WRSIM_HARMONIC_INTERNAL_H

#include <stddef.h>

#include "wrsim/harmonic.h"

typedef struct wr_hring {
    wr_sim_sample *s;
    size_t len;    /* steps held */
    size_t pos;    /* steps written in total */
    size_t stride; /* samples per step (contacts) */
    size_t off;    /* this view's contact */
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

#endif
