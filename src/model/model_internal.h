/* model_internal.h: the wr_model structure and helpers shared by src/model/ (not public). */
#ifndef WRSIM_MODEL_INTERNAL_H
#define WRSIM_MODEL_INTERNAL_H

#include "wrsim/model.h"
#include "wrsim/moving.h"

struct wr_model {
    wr_model_spec spec;    /* resolved: ss, exact, track and the N x N fit band filled in */
    wr_subsys track;
    wr_subsys wheel[WR_MODEL_MAX_WHEELS];
    wr_lss *lss;           /* N > 1: the realisation of the fit (block-diagonal if decoupled) */
    wr_moving_track *mt;   /* moving, time_track FIT */
    wr_ring_track *ring;   /* N > 1 or moving, time_track RING */
    wr_track_model ring_tm; /* the track the ring is built on: spec.exact, or for a regular
                               finite track its infinite discrete track */
    double sp_period_m;    /* moving: the period of the track along the rail (d; 1 m continuous) */
    double sleeper_d_m;    /* the sleeper spacing the wheels pass (0: none), set at creation */
    wr_model_fit_report rep;
    double u0[WR_MODEL_MAX_WHEELS], K_t[WR_MODEL_MAX_WHEELS];
    wr_roughness_input zero; /* r = 0 */
    wr_track_model live;   /* N > 1 or moving on spec.track: its exact model (finite: a work
                              space of the model's own, live.finite, freed after creation) */
    wr_track *own_track;   /* built from the caller's track_spec (src/model/track_build.c) */
};

/* m->spec from *in (src/model/track_build.c): the track built from in->track_spec (owned,
 * m->own_track) or in->track (borrowed) as spec.track, ss and exact from it unless given
 * (exact: m->live), the N x N fit band (wr_model_fit_band), track_spec NULL. WR_EINVAL naming
 * the option when the track cannot carry several wheels or a moving contact. */
int wr_model_resolve_track(wr_model *m, const wr_model_spec *in, wr_error *err);

/* The eq. (1) system (tangent laws, no roughness), made by each call that needs it: the
 * system's receptance scratch cannot be shared between threads. */
int wr_model_eq1_system(const wr_model *m, wr_system **out, wr_error *err);

/* tau_j = (x_j - x_1)/V (0 without a speed). */
double wr_model_delay_s(const wr_model *m, int j);
/* One sample per wheel after the driver's last step (time t, contact forces f). */
int wr_model_samples(const wr_driver *drv, const wr_roughness_input *const *rough, int N,
                     double t, const double *f, wr_sim_sample *s);

/* Sleeper passing *sp of wheel j from f_N[i * stride], i < n, step dt (moving discrete track;
 * otherwise it stays invalid). wr_model_sp_reset clears the N entries of sp (NULL: nothing). */
void wr_model_sp_reset(const wr_model *m, wr_model_sleeper_passing *sp);
/* The driver's parameters for the model's runs at step dt_s: its integrator (spec.integrator
 * as resolved by wr_model_create: RK4 or the exponential step). */
void wr_model_driver_params(const wr_model *m, double dt_s, wr_driver_params *dp);
/* 1 if m is one rigid wheel that does not move, integrated by RK4 on its SISO rational track
 * (not the ring): the one-wheel fast path (src/study/: wr_sim's fused kernel, the SIMD lanes)
 * runs it, and the N-wheel entries (wr_model_harmonic_run, wr_model_harmonic_sweep,
 * wr_model_flat_run) hand such a model to it (src/model/model_study.c), so that one entry per
 * study gives the paper's path its own numbers bit for bit. */
int wr_model_is_siso_(const wr_model *m);
/* The fast path of a model wr_model_is_siso_ accepts (src/model/model_study.c): the harmonic
 * run (obs: wheel 1's samples as one-wheel observer samples; f_eq1_N[0] = |F/R| R of eq. (1)),
 * the sweep (the lanes, rows as wr_harmonic_sweep_model) and the flat. */
int wr_model_siso_harmonic_(const wr_model *m, const wr_harmonic_params *p, int linear,
                            wr_harmonic_result *res, double *f_eq1_N, wr_model_observer obs,
                            void *ctx, wr_error *err);
int wr_model_siso_flat_(const wr_model *m, double dt_max_s, const wr_flat *flat, double tail_s,
                        int linear, wr_flat_result *res, wr_model_observer obs, void *ctx,
                        wr_error *err);
/* wr_model_random_run's and wr_model_random_realisations' fast path (model_study.c): the one
 * series by wr_random_run (obs: wheel 1's non-linear sample and its linear force), the
 * realisations of one spectrum by wr_random_realisations (seeds synth->seed + k). */
int wr_model_siso_random_(const wr_model *m, const wr_random_params *p,
                          const wr_rough_series *rough, wr_random_result *res,
                          wr_model_random_obs *obs, wr_error *err);
int wr_model_siso_realisations_(const wr_model *m, const wr_random_params *p,
                                const wr_band_spectrum *spec, const wr_synth_params *synth,
                                int nreal, wr_random_result *res, wr_error *err);
int wr_model_sp_update(const wr_model *m, const double *f_N, size_t n, size_t stride,
                       double dt_s, double t_skip_s, wr_model_sleeper_passing *sp, wr_error *err);

/* ---- the one-wheel entries (not public: wr_model_harmonic_run, wr_model_harmonic_sweep,
 * wr_model_random_run, wr_model_random_realisations, wr_model_random_run_many and
 * wr_model_flat_run run every model and hand one rigid fixed wheel to these, bit for bit;
 * tests and the library's own code call them) ----------------------------------------------- */

/* The rail receptance of eq. (1) at f_Hz for a one-wheel model: H(i 2 pi f) of the rational
 * track integrated (m/N; NAN if the model has no SISO track). */
wr_complex wr_model_receptance_eq1(const wr_model *m, double f_Hz);
/* One harmonic case (wr_harmonic_run): the model's law (linear = 1: its tangent). */
int wr_harmonic_run_model(const wr_model *m, const wr_harmonic_params *p, int linear,
                          wr_harmonic_result *res, wr_sim_observer obs, void *obs_ctx,
                          wr_error *err);

/* The Fig. 5 sweep (wr_harmonic_sweep) with amplitude_m(amp_ctx, f_Hz[i]) at row i (called
 * once per row, on the calling thread; each must be finite and >= 0): the model's law and its
 * tangent, its track and eq. (1). */
int wr_harmonic_sweep_model(const wr_model *m, const wr_harmonic_params *base,
                            const double *f_Hz, int nf, wr_amplitude_fn amplitude_m,
                            void *amp_ctx, wr_sweep_row *rows, wr_error *err);

/* One random case (wr_random_run), n side by side (wr_random_run_many: p[i], rough[i]), the
 * realisations of a spectrum (wr_random_realisations) and the section 4 study grid
 * (wr_random_study on a wr_random_grid: its loads replace the model's load, case by case;
 * its speeds are not read, the model's track does not move). */
int wr_random_run_model(const wr_model *m, const wr_random_params *p,
                        const wr_rough_series *rough, wr_random_observer obs,
                        void *obs_ctx, wr_random_result *res, wr_error *err);
int wr_random_run_many_model(const wr_model *m, const wr_random_params *const *p,
                             const wr_rough_series *const *rough, int n,
                             wr_random_result *res, int *status, wr_error *err);
int wr_random_realisations_model(const wr_model *m, const wr_random_params *p,
                                 const wr_band_spectrum *spec,
                                 const wr_synth_params *synth, int nreal,
                                 wr_random_result *results, wr_random_stats *stats,
                                 wr_error *err);

/* One passage of a wheel flat (wr_flat_run) with the step dt_max_s or finer. */
int wr_flat_run_model(const wr_model *m, double dt_max_s, const wr_flat *flat,
                      double tail_s, int linear, wr_sim_observer obs, void *obs_ctx,
                      wr_flat_result *res, wr_error *err);


/* The one-wheel model as the low-level functions take it: sim (mass, load of the model; dt_s
 * as given), the law and its tangent about the load, the track ops over the rational track
 * and its eq. (1) receptance alpha_R(alpha_ctx, f). Valid while m lives and its load is not
 * changed. WR_EINVAL if the model is not one rigid fixed wheel. Internal (issue 18): the
 * studies on a model (wrsim/model.h, wrsim/noise.h) take the model itself. */
typedef struct wr_model_siso {
    wr_sim_params sim;
    wr_contact law_nl, law_lin;
    double u0_m, K_t_N_m;
    wr_track_ops ops;
    wr_receptance_fn alpha_R;
    const void *alpha_ctx;
} wr_model_siso;
int wr_model_siso_get(const wr_model *m, double dt_s, wr_model_siso *o, wr_error *err);

#endif
