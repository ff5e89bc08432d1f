/*
 * api/api_internal.h: what the binding interface's other files (src/api/api_noise.c,
 * src/api/api_impact.c) take from the handle, whose struct is private to src/api/api.c (defined
 * there). The studies of those files run on the handle's model and settings exactly as the
 * studies of api.c do.
 */
#ifndef WRSIM_API_INTERNAL_H
#define WRSIM_API_INTERNAL_H

#include "wrsim.h"

/* A study starts: no results of an earlier one remain on the handle (wheels, history). */
void wr_api_study_begin(wr_api *a);

/* The model settings a study reads beside the model (src/api/api_impact.c): sim (dt, wheel
 * mass, load as set) and the contact setting as given ("hertz" or "linear": the tangent law
 * about the load; checked when the model is built). */
void wr_api_model_settings_get(const wr_api *a, wr_sim_params *sim, const char **contact);

/* The handle's model at train speed V (NAN: none; only wheels use it), built on first use
 * after a setting changes (wr_model_create over the settings' track spec and wheels), owned by
 * the handle: valid until the next setting or build. */
int wr_api_model_get(wr_api *a, double V, const wr_model **m, wr_error *err);
/* Build the model again on next use (a study that changed it and failed). */
void wr_api_model_invalidate(wr_api *a);

/* The settings of a random study: rp (tol-dB, max-transient-periods; rp.sim the model
 * settings' step, wheel mass and load), synth (fs, df and the seed, checked as wr_api_random
 * checks them), the realisations and duration (s; NAN: not set). */
typedef struct wr_api_random_settings {
    wr_random_params rp;
    wr_synth_params synth;
    int nreal;
    double duration_s;
} wr_api_random_settings;
int wr_api_random_settings_get(const wr_api *a, wr_api_random_settings *s, wr_error *err);

/* The spec of the handle's model at train speed V (its wheels when a wheel setting is given)
 * on a track built from the settings (wr_track_create into *track, the caller's to destroy,
 * also on failure): what a study that builds a model per case (wr_model_random_study) takes. */
int wr_api_model_spec_get(wr_api *a, double V, wr_track **track, wr_model_spec *ms,
                          wr_error *err);

#endif
