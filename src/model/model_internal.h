/* model_internal.h: the wr_model structure and helpers shared by src/model/ (not public). */
#ifndef WRSIM_MODEL_INTERNAL_H
#define WRSIM_MODEL_INTERNAL_H

#include "wrsim/model.h"
#include "wrsim/moving.h"

struct wr_model {
    wr_model_spec spec;
    wr_subsys track;
    wr_subsys wheel[WR_MODEL_MAX_WHEELS];
    wr_lss *lss;           /* N > 1: the realisation of the fit (block-diagonal if decoupled) */
    wr_moving_track *mt;   /* moving */
    wr_model_fit_report rep;
    double u0[WR_MODEL_MAX_WHEELS], K_t[WR_MODEL_MAX_WHEELS];
    wr_roughness_input zero; /* r = 0 */
    wr_system *sys_eq1;    /* tangent laws, no roughness: eq. (1) */
    wr_model_sleeper_passing sp[WR_MODEL_MAX_WHEELS]; /* of the last moving run */
    wr_track *own_track;   /* built from spec.track_spec (src/model/track_build.c) */
};

/* The spec the model is made of: *in, with ss and exact from the track built from
 * in->track_spec (owned by *own; NULL without one) and track_spec NULL. */
int wr_model_resolve_track(const wr_model_spec *in, wr_model_spec *out, wr_track **own,
                           wr_error *err);

/* tau_j = (x_j - x_1)/V (0 without a speed). */
double wr_model_delay_s(const wr_model *m, int j);
/* One sample per wheel after the driver's last step (time t, contact forces f). */
int wr_model_samples(const wr_driver *drv, const wr_roughness_input *const *rough, int N,
                     double t, const double *f, wr_sim_sample *s);

/* Sleeper passing of wheel j from f_N[i * stride], i < n, step dt (moving discrete track;
 * otherwise it stays invalid). wr_model_sp_reset clears every wheel's before a run. */
void wr_model_sp_reset(wr_model *m);
int wr_model_sp_update(wr_model *m, int j, const double *f_N, size_t n, size_t stride, double dt_s,
                       double t_skip_s, wr_error *err);

#endif
