/*
 * wrsim/roughness_input.h: the roughness r(t) a simulation is driven by, as the integrators
 * see it (a function of time or a uniformly sampled series, linearly interpolated). Its own
 * header so that the simulation (wrsim/sim.h), the multibody core (wrsim/system.h) and the
 * roughness module (wrsim/roughness.h) share one definition without depending on each other.
 *
 * Units: r in m, positive = a dip in the running surface; t in s.
 * Thread safety: wr_roughness_eval and wr_roughness_harmonic are pure (they only read).
 */
#ifndef WRSIM_ROUGHNESS_INPUT_H
#define WRSIM_ROUGHNESS_INPUT_H

#include <stddef.h>

#include "wrsim/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Roughness input r(t) in m (positive = dip). */
typedef double (*wr_roughness_fn)(const void *ctx, double t_s);

typedef struct wr_roughness_input {
    wr_roughness_fn fn;    /* if not NULL, r = fn(ctx, t) */
    const void *ctx;
    const double *samples_m; /* else: r(t0 + k dt) = samples_m[k], linear in between */
    size_t n_samples;
    double t0_s;
    double sample_dt_s;
    int periodic;          /* samples repeat with period n_samples * sample_dt_s */
} wr_roughness_input;

/* r(t) for any input kind; outside a non-periodic series the end value is held. */
WR_API double wr_roughness_eval(const wr_roughness_input *in, double t_s);

/* Harmonic roughness r = amplitude sin(2 pi f t + phase): ctx for wr_roughness_harmonic. */
typedef struct wr_harmonic_roughness {
    double amplitude_m;
    double freq_Hz;
    double phase_rad;
} wr_harmonic_roughness;
WR_API double wr_roughness_harmonic(const void *ctx, double t_s);

#ifdef __cplusplus
}
#endif
#endif
