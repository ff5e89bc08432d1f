/*
 * wrsim/harmonic.h: the linear frequency-domain model (TM 852 eq. 1) and the harmonic
 * roughness study (TM 852 section 3, Figs 4-10).
 *
 * Eq. (1):  F = -R / (alpha_W + alpha_C + alpha_R),
 *   alpha_W = -1/(M_w omega^2)  (rigid wheel mass), alpha_C = 1/K_t, alpha_R rail receptance.
 * With e^{+i omega t}, downward-positive displacements and R positive for a dip:
 *   X_w = -alpha_W F,  X_r = alpha_R F,  U = alpha_C F = X_w - X_r - R.
 *
 * Thread safety: wr_eq1_eval and wr_fig4_amplitude_m are pure. wr_harmonic_run is safe from
 * several threads for distinct results. wr_harmonic_sweep runs its rows on wr_get_num_threads()
 * OpenMP threads, so the track ops (deriv/output/equilibrium) and alpha_R it is given are called
 * concurrently and must be reentrant (the built-in ones are: they only read their self/ctx).
 */
#ifndef WRSIM_HARMONIC_H
#define WRSIM_HARMONIC_H

#include <stddef.h>

#include "wrsim/common.h"
#include "wrsim/contact.h"
#include "wrsim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_eq1 {
    wr_complex alpha_W, alpha_C, alpha_R; /* receptances, m/N */
    wr_complex F_over_R;                  /* contact force per roughness, N/m */
    wr_complex U_over_R;                  /* contact deflection per roughness, - */
    wr_complex Xw_over_R, Xr_over_R;      /* wheel and rail displacement per roughness */
} wr_eq1;

/* Evaluate eq. (1) at f_Hz for a wheel mass, tangent stiffness and rail receptance. */
WR_API int wr_eq1_eval(double f_Hz, double wheel_mass_kg, double K_t_N_m, wr_complex alpha_R_m_N,
                wr_eq1 *out, wr_error *err);

/* TM 852 Fig. 4: roughness amplitude 10 um * (1000 Hz / f) * scale. */
WR_API double wr_fig4_amplitude_m(double f_Hz, double scale);

typedef struct wr_harmonic_params {
    wr_sim_params sim;       /* wheel mass, load; sim.dt_s is the largest step allowed */
    double freq_Hz;          /* roughness frequency */
    double amplitude_m;      /* roughness amplitude R (r = R sin(2 pi f t)) */
    int min_steps_per_period;/* the step is T/N with N >= this and dt <= sim.dt_s (default 128) */
    double tol;              /* steady state: successive response periods agree to tol relative
                                to the dynamic force range (default 1e-7) */
    int confirm_periods;     /* consecutive agreeing comparisons needed (default 3) */
    double t_max_s;          /* give up after this simulated time (default 10 s) */
    int max_multiple;        /* detect responses periodic in q*T for q = 1..max_multiple (4) */
    int history_periods;     /* periods of time history passed to the observer (default 2) */
} wr_harmonic_params;

WR_API void wr_harmonic_params_default(wr_harmonic_params *p);

#define WR_HARMONIC_NHARM 5

typedef struct wr_harmonic_result {
    double freq_Hz, amplitude_m, dt_s;
    int steps_per_period;
    int converged;            /* 1 if periodic steady state was reached within t_max_s */
    int period_multiple;      /* q: the response repeats every q roughness periods */
    double t_steady_s;        /* simulated time when steady state was declared */
    double residual;          /* last relative period-to-period difference */
    double max_force_N, min_force_N, mean_force_N;
    double max_dynamic_force_N;     /* peak force - W (peak located between samples) */
    double loss_of_contact_fraction;/* fraction of the analysed time with f <= 0 */
    double separations_per_period;
    double harmonic_N[WR_HARMONIC_NHARM]; /* amplitudes of the 1f..5f force components */
    double deflection_over_roughness;     /* (max u - min u)/(2 R) over the analysed time; while
                                             contact is lost u < 0 is the gap, which counts */
    double wheel_amplitude_m, rail_amplitude_m; /* half peak-to-peak */
} wr_harmonic_result;

/* Low-level (the fast path the model studies run; src/repro and the SIMD tests call it with
 * their own law and track): a model user calls wr_model_harmonic_run (wrsim/model.h). */
/* Run one harmonic case to periodic steady state from static equilibrium. If obs is not
 * NULL it receives the last history_periods * q periods of time history. Thread-safe for
 * distinct results (law and track are read-only). */
WR_API int wr_harmonic_run(const wr_harmonic_params *p, const wr_contact *law,
                    const wr_track_ops *track, wr_harmonic_result *res, wr_sim_observer obs,
                    void *obs_ctx, wr_error *err);

typedef struct wr_sweep_row {
    double f_Hz, amplitude_m;
    wr_harmonic_result nl, lin;  /* time domain, non-linear and linearised contact */
    double max_force_eq1_N;      /* |F| from eq. (1) */
    double deflection_ratio_eq1; /* |U/R| from eq. (1) */
    int status;                  /* WR_OK or the failure of this row */
} wr_sweep_row;

/* Low-level (wr_model_harmonic_sweep in wrsim/model.h takes a model and an amplitude
 * callback). The Fig. 5 sweep: for each f_Hz[i] run the harmonic case with amplitude
 * wr_fig4_amplitude_m(f, amp_scale) for the law nl and its linearisation lin, and eq. (1)
 * with alpha_R. Rows run in parallel (OpenMP), their runs side by side in SIMD lanes
 * (wr_sim_batch; docs/simd.md); every row is bit-identical to running its two cases one by one
 * with wr_harmonic_run, whatever the thread count.
 * Returns the first failing row's status (all rows are still attempted). */
WR_API int wr_harmonic_sweep(const wr_harmonic_params *base, const double *f_Hz, int nf,
                      double amp_scale, const wr_contact *nl, const wr_contact *lin,
                      const wr_track_ops *track, wr_receptance_fn alpha_R, const void *ctx,
                      wr_sweep_row *rows, wr_error *err);

/* n independent harmonic runs, run i with its own parameters p[i] (frequency, amplitude,
 * load, time step, ...), contact law law[i] and track track[i], advanced side by side in SIMD
 * lanes (wr_sim_batch; the sweep's lane driver, on wr_get_num_threads() threads). res[i],
 * status[i] and err[i] (status and err may be NULL; else n entries) are exactly what
 * wr_harmonic_run(p[i], law[i], track[i], &res[i], NULL, NULL, &err[i]) gives, bit for bit,
 * whatever n, the thread count or the order in which runs end. Every run is attempted;
 * returns WR_OK or the status of the first failing run (lowest i). */
WR_API int wr_harmonic_run_many(const wr_harmonic_params *const *p, const wr_contact *const *law,
                                const wr_track_ops *const *track, int n, wr_harmonic_result *res,
                                int *status, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
