/* random_internal.h: helpers of src/study/random.c shared with the N-wheel random run
 * (src/model/model_random.c). Not a public header. */
#ifndef WRSIM_RANDOM_INTERNAL_H
#define WRSIM_RANDOM_INTERNAL_H

#include "wrsim/random.h"

/* Mean, rms about W, extremes, loss of contact and separations of f[0..n). */
void wr_random_force_stats(const double *f, size_t n, double W, int initially_in_contact,
                           wr_random_model_result *m);
/* L[b] = 10 log10(ms[b]/ref^2). */
void wr_random_levels(const double *ms, int nb, double ref, double *L);
/* rms roughness of the bands >= 250 Hz from their mean squares (m); NAN if none. */
double wr_random_rms_roughness_250(const wr_random_params *p, const double *ms, int nb);
/* Every band within tol dB (bands below -300 dB in both count as equal). */
int wr_random_levels_agree(const double *a, const double *b, int nb, double tol);
/* The transient's mean-force test: |mean - W| <= 1e-3 rms(f - W) + 1e-12 W. */
int wr_random_mean_ok(const wr_random_model_result *m, double W);
/* The step for a roughness series (wr_random_run's rule) and, periodic, the steps per period. */
int wr_random_choose_step(double dt_max, const wr_rough_series *s, double *dt,
                          size_t *steps_per_T, wr_error *err);

#endif
