/*
 * The roughness input r(t) of wrsim/roughness_input.h.
 *
 *   function input:  r = fn(ctx, t)
 *   sampled input:   q = (t - t0)/dt, i = floor(q), r = s_i + (q - i)(s_{i+1} - s_i)
 *                    (periodic: q wrapped into [0, n); else the end value held outside)
 * r in m (positive = dip), t, t0, dt in s. Moved here from src/sim/sim.c unchanged (the
 * integrators call it out of line, as before, so every result is bit for bit the same).
 */
#include <math.h>

#include "wrsim/roughness_input.h"

/* r = A sin(2 pi f t + phase) (A in m, f in Hz, phase in rad). */
double wr_roughness_harmonic(const void *ctx, double t_s)
{
    const wr_harmonic_roughness *h = ctx;
    return h->amplitude_m * sin(2.0 * M_PI * h->freq_Hz * t_s + h->phase_rad);
}

double wr_roughness_eval(const wr_roughness_input *in, double t_s)
{
    if (in->fn) return in->fn(in->ctx, t_s);
    if (!in->samples_m || in->n_samples == 0) return 0.0;
    double q = (t_s - in->t0_s) / in->sample_dt_s;
    size_t n = in->n_samples;
    if (in->periodic) {
        double N = (double)n;
        if (q < 0.0 || q >= N) q -= N * floor(q / N);
        size_t i = (size_t)q;
        if (i >= n) i = n - 1;
        double a = q - (double)i;
        size_t j = i + 1 == n ? 0 : i + 1;
        return in->samples_m[i] + a * (in->samples_m[j] - in->samples_m[i]);
    }
    if (q <= 0.0) return in->samples_m[0];
    if (q >= (double)(n - 1)) return in->samples_m[n - 1];
    size_t i = (size_t)q;
    double a = q - (double)i;
    return in->samples_m[i] + a * (in->samples_m[i + 1] - in->samples_m[i]);
}
