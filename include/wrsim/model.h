/*
 * wrsim/model.h: the vehicle-track model the studies run on (issue #9 sections 2-4; the
 * nucleus of issue #10's wr_model): N wheels on one rail, each a wheel assembly (rigid mass,
 * radial modes, primary suspension and bogie; wrsim/system.h), joined to one track through a
 * contact law, optionally moving over the sleepers. docs/multibody.md "The model layer".
 *
 * The track subsystem is chosen from the spec:
 *   - one wheel, not moving: the SISO rational track ss (the paper's path: with a rigid wheel
 *     and the Hertz law the driver runs wr_sim's fused kernel, bit for bit today's results);
 *   - N > 1 wheels: the exact point and transfer receptances alpha(x_i <- x_j) of the track
 *     model at the wheel positions (wrsim/track_transfer.h), fitted as ONE N x N model with
 *     common poles (wrsim/fit_mimo.h, fit band fit_fmin..fit_fmax, log-spaced), realised as one
 *     real state space with N inputs and N outputs. Groups of wheels whose transfer
 *     receptances are negligible (decouple_tol) are fitted each on its own and realised
 *     block-diagonally (a transfer over ~100 m is a long delay no rational fit follows); its passivity (Hermitian part of
 *     i omega A_R >= 0) checked on pass_fmin..pass_fmax and enforced by residue perturbation,
 *     or the order refused (WR_ECONVERGE): wr_model_fit_report says which;
 *   - moving (one wheel): the linear time-varying bay model of wrsim/moving.h (split B),
 *     contact at x(t) = x_1 + V t.
 * Eq. (1) and every frequency response use the fitted (time-domain) model, as the one-wheel
 * studies use the rational H(s).
 *
 * Roughness of a harmonic run: r_j(t) = R sin(2 pi f (t - tau_j)), tau_j = (x_j - x_1)/V (rail
 * roughness reaching wheel j later), or under one wheel only (excite = j). Random runs take a
 * rail series (delayed by tau_j, rounded to whole samples, the delay used reported) and/or one
 * independent wheel series per wheel; the roughness at wheel j is their sum.
 *
 * The track, one of three ways (wrsim/track_spec.h):
 *   - spec->track_spec: the model builds the track (wr_track_create) and owns it;
 *   - spec->track: a track built by wr_track_create, borrowed (it must outlive the model; one
 *     track may serve any number of models, which only read it);
 *   - spec->ss and/or spec->exact directly (borrowed; they must outlive the model).
 * From a track (built or borrowed) the model takes the fitted H(s), its state space (as
 * spec->ss unless one is given), the track ops and eq. (1)'s receptance, and for N > 1 or
 * moving the exact model the track was fitted to (as spec->exact unless one is given; the
 * finite track's N x N fit runs in a solver work space of the model's own, freed once the
 * model is built, after which spec->exact shows the track's exact model); the N x N fit band and poles follow
 * the track's fit settings (wr_model_fit_band). A track without an exact model (mdof,
 * FILE.json, FILE.csv) is refused for N > 1 or moving, and the finite track for moving
 * (WR_EINVAL naming --wheels / --moving and the --track value). wr_model_get_spec then shows
 * ss, exact and track as used and track_spec NULL. Systems made by wr_model_system_create
 * borrow the model's subsystems and the roughness inputs.
 *
 * Thread safety: a model is read-only after creation, except wr_model_set_load; every run
 * below takes a const model and makes its own systems and drivers, so any number of runs
 * may share one model (and one track) in parallel.
 */
#ifndef WRSIM_MODEL_H
#define WRSIM_MODEL_H

#include <stddef.h>

#include "wrsim/common.h"
#include "wrsim/contact.h"
#include "wrsim/defect.h"
#include "wrsim/fit_mimo.h"
#include "wrsim/harmonic.h"
#include "wrsim/moving.h"
#include "wrsim/ring.h"
#include "wrsim/periodic.h"
#include "wrsim/random.h"
#include "wrsim/system.h"
#include "wrsim/track.h"
#include "wrsim/track_spec.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WR_MODEL_MAX_WHEELS 16
#define WR_MODEL_MIN_SPACING_M 0.5     /* two wheels stand at least this far apart */
#define WR_MODEL_MAX_POSITION_M 10000.0 /* |position_m[j]| at most this (a train is < 1 km) */

enum { WR_TIME_TRACK_FIT = 0, WR_TIME_TRACK_RING = 1, WR_TIME_TRACK_AUTO = 2 };
/* wr_model_spec.integrator (docs/multibody.md "The exponential step") */
enum { WR_INTEGRATOR_AUTO = 0, WR_INTEGRATOR_RK4 = 1, WR_INTEGRATOR_EXP = 2 };

/* A track fit (the N x N fit of N > 1 wheels, the moving track's fit over the bay, one
 * wheel's rational fit of an exact or measured track) is refused (WR_EINVAL, the fit's errors,
 * the limits and the ring track or the fit's options named) when its error against the exact
 * receptances exceeds these, unless spec.fit_any: 2 wheels at 2.5 m fit to 1.4-2.0 dB rms,
 * 5.4-8.1 dB max; 3 wheels to 5.6-6.8 dB rms, 28-33 dB max; the default one-wheel fits of
 * the continuous and discrete tracks to 0.02-0.2 dB rms. */
#define WR_MODEL_FIT_RMS_LIMIT_DB 3.0
#define WR_MODEL_FIT_MAX_LIMIT_DB 12.0
/* A finite track of identical, equally spaced supports runs on the ring as the infinite
 * discrete track of the same supports when their point receptances differ by at most this at
 * every wheel (1/3-octave centres 20 Hz - 5 kHz; moving: also where each wheel is half-way
 * through and at the end of max(WR_MODEL_FINITE_RING_CHECK_S, moving_t_skip_s + the analysed
 * time) of travel; a longer run, e.g. a long random record, goes unchecked beyond). 201
 * supports (the default): 3.5e-4 dB for fixed wheels. */
#define WR_MODEL_FINITE_RING_MAX_DB 0.1
#define WR_MODEL_FINITE_RING_CHECK_S 0.5

typedef struct wr_model_spec {
    wr_wheel_params wheel;                  /* mass, modes, suspension, bogie (load_N unused) */
    int n_wheels;                           /* 1..WR_MODEL_MAX_WHEELS */
    double position_m[WR_MODEL_MAX_WHEELS]; /* along the rail, wheel 1 first (relative) */
    double load_N[WR_MODEL_MAX_WHEELS];     /* static load of each wheel */
    wr_contact law;                         /* non-linear law; "linear" runs use its tangent
                                               about each wheel's load */
    const wr_ss *ss;                        /* SISO rational track (one fixed wheel) */
    const wr_track_model *exact;            /* exact track (N > 1, moving); x_m = wheel 1 */
    int fit_poles;                          /* common poles of the N x N fit */
    double fit_fmin_Hz, fit_fmax_Hz;        /* its band; 0 (default): wr_model_fit_band */
    int fit_points;                         /* log-spaced fit frequencies (default 80) */
    double pass_fmin_Hz, pass_fmax_Hz;      /* passivity check band (20 Hz .. 20 kHz) */
    int pass_points;                        /* frequencies checked (default 400) */
    double decouple_tol;                    /* wheels i, j are fitted as separate blocks when
                                               |alpha_ij| < tol sqrt(|D_i D_j|) at every fit
                                               frequency, D_i = alpha_W + 1/K_t + alpha_ii
                                               (default 1e-2; 0: one block always) */
    int moving;                             /* 1: the contact travels at speed_m_s */
    double speed_m_s;                       /* train speed (delays; moving); NAN if none */
    /* moving runs (docs/multibody.md "Moving wheel"): */
    int moving_split;                       /* wr_moving_split of the residues (default B) */
    double moving_t_skip_s;                 /* start-up transient skipped (default 0.1 s) */
    double moving_t_analyse_s;              /* harmonic run: time analysed after the skip
                                               (0, default: max(0.25 s, 4 d/V)) */
    int sleeper_harmonics;                  /* harmonics of V/d reported (1..8, default 3) */
    /* the time-domain track of N > 1 wheels or a moving wheel (docs/multibody.md "The ring
     * track"): WR_TIME_TRACK_FIT the rational fits (the N x N common-pole fit, the one-wheel
     * LTV bay model with moving_split; refused beyond the fit limits); WR_TIME_TRACK_RING the
     * modal ring of wrsim/ring.h over the continuous or discrete track (any number of wheels,
     * fixed or moving, one fixed wheel too; any other track is refused, WR_EINVAL);
     * WR_TIME_TRACK_AUTO (default) the fit where it is accurate enough, else the ring where
     * the track is one it carries: any wheel rolling over the sleepers of the discrete track
     * (the fitted moving track's sleeper-passing force is 20-57 % off even where its
     * receptance passes the limits), several rolling wheels, an N x N or moving fit beyond the
     * limits (or failed), an N x N fit that makes the coupled system unstable, and a fit
     * whose coupled system RK4 cannot integrate at the default step 0.2 s / 20480 go to the
     * ring (wr_model_fit_report.ring_reason says why). One fixed wheel keeps its SISO fit
     * (the paper's path) and its refusal. The choice is made at creation (at the loads
     * then; wr_model_set_load does not revisit it). wr_model_get_spec shows FIT or RING as
     * used. */
    int time_track;
    /* the time integration: WR_INTEGRATOR_RK4 (TM 852's classical RK4), WR_INTEGRATOR_EXP
     * (wr_step_exp: the linear track and wheels stepped exactly, the contacts implicit; no
     * stability limit on the step; refused with the fitted moving track, which varies in
     * time), WR_INTEGRATOR_AUTO (default) the exponential step on the ring track, RK4
     * elsewhere (the paper's path and every fit unchanged). wr_model_get_spec shows RK4 or
     * EXP as used. */
    int integrator;
    wr_ring_track_params ring;              /* the ring's settings (wr_ring_track_params_default) */
    const wr_track_spec *track_spec;        /* NULL, or the track to build and own (read by
                                               wr_model_create only) */
    const wr_track *track;                  /* NULL, or a built track to borrow (not with
                                               track_spec) */
    int fit_any;                            /* 1: keep a fit beyond WR_MODEL_FIT_*_LIMIT_DB
                                               (for reporting it, e.g. wrsim fit, params;
                                               default 0: refused, WR_EINVAL) */
    /* NULL, or told by wr_model_create, on the calling thread, before each step that takes
     * seconds: "fitting the N x N track receptance (P common poles, F0-F1 Hz)", "fitting the
     * moving track over the bay" or "building the ring track (finite elements, Bloch modes)"
     * (auto: a refused fit is followed by the ring's notice); the CLI prints them. */
    void (*notice)(void *ctx, const char *what);
    void *notice_ctx;
} wr_model_spec;

/* One rigid 600 kg wheel at 25 kN at x = 0, no track (set track_spec, track, ss or exact),
 * Hertz C_H of Table 1, fit band from the track (0), passivity defaults as above, not moving,
 * no speed; moving defaults as above. */
WR_API void wr_model_spec_default(wr_model_spec *s);
/* The defaults with one rigid wheel of mass_kg under load_N, the law, and the track the model
 * builds from ts (the CLI's and the binding's one-wheel model). */
WR_API void wr_model_spec_one_wheel(wr_model_spec *s, double mass_kg, double load_N,
                                    const wr_contact *law, const wr_track_spec *ts);

typedef struct wr_model wr_model;

/* The fit that turned the exact receptances into the time-domain track (N > 1, moving). */
typedef struct wr_model_fit_report {
    int fitted;          /* 0: the SISO rational track was used as given */
    int n_poles, n_states;
    double rms_dB, max_dB;         /* against the exact matrix at the fit points */
    wr_passivity_report passivity; /* N > 1: the worst block's (violations summed) */
    int n_blocks;                  /* N > 1: uncoupled groups fitted on their own */
    double decoupled_max_ratio;    /* the largest |alpha_ij| / sqrt(|D_i D_j|) neglected */
    int ring;                      /* 1: the exact ring track (wrsim/ring.h), not a fit */
    char ring_reason[512];         /* time_track AUTO chose the ring: why ("" otherwise) */
    double ring_length_m;          /* its length; n_poles = its modes, n_states its states;
                                      rms_dB / max_dB: its point receptance at wheel 1 (and,
                                      moving, over the bay) against the exact one, 1/3-octave
                                      centres 100 Hz - 3.15 kHz */
    double finite_truncation_dB;   /* ring on a finite track: the largest |dB| between its and
                                      the infinite track's point receptance at the wheels */
    int n_poles_held;              /* fitted: poles held at the fits' limit (conjugates
                                      counted; WR_FIT_POLE_MAX_FACTOR) */
} wr_model_fit_report;

/* The N x N fit settings wr_model_create uses for s: each of fit_poles, fit_fmin_Hz,
 * fit_fmax_Hz as given if > 0; otherwise from the spec's track (track_spec or track): the
 * poles its fit-den if given, else 20; the band from min(20 Hz, its fit fmin) to its fit fmax
 * (the CLI's --fit-* options); without a track 20 poles over 20 Hz .. 5 kHz. */
WR_API void wr_model_fit_band(const wr_model_spec *s, int *n_poles, double *fmin_Hz,
                              double *fmax_Hz);

WR_API int wr_model_create(const wr_model_spec *spec, wr_model **out, wr_error *err);
WR_API void wr_model_destroy(wr_model *m);
WR_API const wr_model_spec *wr_model_get_spec(const wr_model *m);
WR_API void wr_model_fit_report_get(const wr_model *m, wr_model_fit_report *rep);
/* The track the model runs on: built from spec->track_spec (owned) or spec->track (borrowed);
 * NULL if it was given ss / exact only. Another model may borrow it (spec->track). */
WR_API const wr_track *wr_model_track(const wr_model *m);
/* The contact law at wheel j: the spec's, or its tangent about load_N[j] (linear = 1). */
WR_API int wr_model_law(const wr_model *m, int j, int linear, wr_contact *law, wr_error *err);
/* Static deflection u0 and tangent stiffness K_t at wheel j. */
WR_API void wr_model_contact_static(const wr_model *m, int j, double *u0_m, double *K_t_N_m);
/* What `wrsim params` reports of a model (src/model/model_summary.c): wheel 1's u0 and K_t,
 * the wheel-on-contact-spring frequency, the one-wheel rational track H(s) (tf), its poles
 * and H(0), and RK4's limit at step dt_s on the assembled system (max |lambda|, the largest
 * stable step; NAN where not computed). */
typedef struct wr_model_summary {
    double u0_m, K_t_N_m;      /* wheel 1's static deflection (m), tangent stiffness (N/m) */
    double f_contact_Hz;       /* sqrt(K_t / M_w) / (2 pi) */
    wr_tf tf;                  /* H(s) = B(s)/A(s) of the one-wheel track (m/N) */
    int n_poles;
    wr_complex poles[WR_TF_MAX_ORDER]; /* of H (1/s) */
    double H0_m_N;             /* H(0) */
    double rk4_lambda_max_1_s, rk4_dt_max_s;
} wr_model_summary;
/* The model's description as JSON members, the text `wrsim harmonic --json` prints after
 * "track_model" for several wheels or a rolling wheel: "n_wheels", "moving", "wheel" (mass,
 * modes, suspension, bogie), "integrator", "track_time_domain" (the ring), "speed_m_s",
 * "start_position_m", "moving_split", "track_fit" (the N x N or moving fit report), separated
 * by ",\n" + indent (no braces: wrap in {} for an object). buf NULL and cap 0: *len only;
 * else buf of cap bytes (WR_EINVAL when cap <= *len). */
WR_API int wr_model_json(const wr_model *m, const char *indent, char *buf, size_t cap,
                         size_t *len, wr_error *err);
WR_API int wr_model_summary_get(const wr_model *m, double dt_s, wr_model_summary *s,
                                wr_error *err);
/* The sleeper spacing d (m) the model's wheels pass (discrete or regular finite track), 0 if
 * the track has no sleepers. */
WR_API double wr_model_sleeper_spacing_m(const wr_model *m);
/* The deflection ratio of eq. (1) at wheel j: the linear contact carries F_j = K_t,j U_j, so
 * |U_j / R| = |F_j| / (K_t,j R) with f_eq1_N = |F_j| in N (wr_model_harmonic_run's f_eq1_N[j])
 * and R the roughness amplitude in m; NAN when R <= 0 (no roughness: the ratio is undefined)
 * or j is not a wheel of the model (0..n_wheels-1). */
WR_API double wr_model_eq1_deflection_ratio(const wr_model *m, int j, double f_eq1_N,
                                            double amplitude_m);

/* A system over the model's subsystems with roughness rough[j] at wheel j (borrowed). */
WR_API int wr_model_system_create(const wr_model *m, int linear,
                                  const wr_roughness_input *const *rough, wr_system **out,
                                  wr_error *err);
/* Eq. (1) for the N contacts: F = -(A_W + A_C + A_R)^-1 R (tangent contact stiffness). Each
 * call builds its own system (thread-safe). */
WR_API int wr_model_eq1(const wr_model *m, double f_Hz, const wr_complex *R, wr_complex *F,
                        wr_error *err);
/* The wheel receptance alpha_W(omega) of wheel j (m/N). */
WR_API wr_complex wr_model_wheel_receptance(const wr_model *m, int j, double f_Hz);

/* The sleeper-passing force of a run on a moving model (harmonic, random or flat: their sp
 * argument, one entry per wheel, may be NULL), at wheel j: sleeper_passing_Hz = V/d and the
 * amplitudes of h V/d, h = 1..n_harm, by wr_sleeper_passing over the analysed force history
 * (harmonic: the window after moving_t_skip_s; random: the analysed periods; flat: the whole
 * passage, impacts included). valid = 0 on a model that does not move, on a track without
 * supports (continuous: no sleepers) or when the history holds no whole passing period. */
#define WR_MODEL_SP_MAX_HARM 8
typedef struct wr_model_sleeper_passing {
    int valid;
    double sleeper_passing_Hz;
    int n_harm;
    wr_harmonic_amplitude harm[WR_MODEL_SP_MAX_HARM];
    double window_s; /* length of the force history fitted */
} wr_model_sleeper_passing;

/* The steady sleeper passing of the spec's wheels by the periodic solver (wrsim/periodic.h;
 * src/model/model_periodic.c): a moving spec on the discrete track (s->exact, or the exact
 * model of s->track), rigid wheels of s->wheel.mass_kg at x_track + position_m[i] with
 * load_N[i], contacts linearised about each load (the tangent stiffness of s->law), no
 * roughness; the track's damping (hysteretic or causal) exact. Fills sp[0..n_wheels) as the
 * time domain does (sleeper_passing_Hz = V / d, harmonics 1..min(H, WR_MODEL_SP_MAX_HARM),
 * window_s NaN). pp and stats may be NULL. No time-domain model is built. WR_EINVAL (named)
 * for another track, a fixed contact, wheel modes, suspension or bogie. */
WR_API int wr_model_spec_sleeper_passing(const wr_model_spec *s, const wr_periodic_params *pp,
                                         wr_model_sleeper_passing *sp, wr_periodic_stats *stats,
                                         wr_error *err);

/* Observer of a run: time and one sample per wheel (wheel 1 first). Non-zero stops. */
typedef int (*wr_model_observer)(void *ctx, int n_wheels, const wr_sim_sample *s);

/* Harmonic roughness run to periodic steady state (the criterion of wr_harmonic_run, every
 * wheel steady; one rigid fixed wheel on its SISO rational track under RK4 runs the one-wheel
 * fast path, wr_harmonic_run with the model's law and track, bit for bit, f_eq1_N[0] = |F/R| R
 * of wr_model_eq1_eval, and obs gets its samples with n_wheels = 1; the same holds for
 * wr_model_harmonic_sweep, by the sweep's SIMD lanes, and wr_model_flat_run, by wr_flat_run). A moving model has no periodic steady state (the track varies at V/d): it runs
 * ceil(moving_t_skip_s / T) periods, then Q = ceil(t_analyse / T) periods that are analysed
 * (period_multiple = Q, converged = 1, residual NaN; amplitude_m = 0 is allowed), obs receives
 * the analysed window, and the sleeper-passing force is fitted over it; p->sim.dt_s is the largest step, p->sim's mass and load are ignored: the
 * model's). excite = 0: rail roughness at every wheel, delayed by tau_j (needs a speed for
 * N > 1); excite = j (1..N): under wheel j only. res[j] and f_eq1_N[j] (|F_j| of eq. 1; may
 * be NULL) and sp[j] (may be NULL) per wheel. obs receives the last history_periods periods. */
WR_API int wr_model_harmonic_run(const wr_model *m, const wr_harmonic_params *p, int linear,
                                 int excite, wr_harmonic_result *res, double *f_eq1_N,
                                 wr_model_sleeper_passing *sp, wr_model_observer obs, void *ctx,
                                 wr_error *err);

/* Random roughness: both contact models on the same roughness, per wheel. rail (may be NULL)
 * is delayed by tau_j; wheel[j] (the array and entries may be NULL) adds at wheel j; every
 * series periodic (synthesised) with the same fs and period. One rigid fixed wheel on its SISO
 * track with one series (rail or wheel[0]; any series, a measured non-periodic one too) runs
 * wr_random_run with the model's law, track and eq. (1) receptance, bit for bit (delay 0; obs
 * gets its non-linear sample and linear force). res[j] as wr_random_run's
 * result for wheel j (eq. 1 line sums of the coupled system, per wheel). delay_s[j] (may be
 * NULL) receives the delay used, sp[j] (may be NULL) the sleeper passing. obs receives the
 * analysed part, non-linear model, one sample per wheel (the linear forces in lin_force_N). */
typedef struct wr_model_random_obs {
    wr_model_observer fn; /* non-linear samples */
    void *ctx;
    double *lin_force_N;  /* set before each call: the linear model's forces, N wheels */
} wr_model_random_obs;
WR_API int wr_model_random_run(const wr_model *m, const wr_random_params *p,
                               const wr_rough_series *rail, const wr_rough_series *const *wheel,
                               wr_random_result *res, double *delay_s,
                               wr_model_sleeper_passing *sp, wr_model_random_obs *obs,
                               wr_error *err);

/* S of wr_model_random_spectrum_run's seeds: the series synthesised per realisation on
 * n_wheels wheels, (wheel ? n_wheels : 0) + (rail ? 1 : 0) (rail, wheel: is that spectrum
 * given). nreal realisations use the seeds seed .. seed + nreal S - 1. */
WR_API int wr_model_random_series_per_realisation(int n_wheels, int rail, int wheel);

/* Realisation k of a random run from band spectra (the CLI's `random` and `study` with
 * several wheels, a moving contact or a flexible wheel): rail (may be NULL) synthesised once
 * and delayed to every wheel, wheel (may be NULL) synthesised independently at each wheel
 * (at least one of the two), by wr_rough_synth with synth, then wr_model_random_run. Seeds:
 * with S = (wheel ? N : 0) + (rail ? 1 : 0) series per realisation, base = synth->seed + k S;
 * the rail takes base, wheel j (0-based) base + j + (rail ? 1 : 0). zero = 1: every series
 * made zero after synthesis (the same fs and period, no roughness: the CLI's --spectrum none).
 * The series are made and freed by the call. Errors of wr_rough_synth (WR_EINVAL naming the
 * spectrum's parameter) and of wr_model_random_run. */
WR_API int wr_model_random_spectrum_run(const wr_model *m, const wr_random_params *p,
                                        const wr_band_spectrum *rail,
                                        const wr_band_spectrum *wheel,
                                        const wr_synth_params *synth, int k, int zero,
                                        wr_random_result *res, double *delay_s,
                                        wr_model_sleeper_passing *sp, wr_model_random_obs *obs,
                                        wr_error *err);

/* Realisations k0 .. k0 + n - 1 of wr_model_random_spectrum_run (the same seeds, series and
 * numbers), res[(k - k0) N + j] for wheel j, without observer or sleeper passing. One rigid
 * fixed wheel on its SISO track with one of the two spectra (and zero = 0) runs them side by
 * side in SIMD lanes (wr_random_realisations, seeds synth->seed + k; bit for bit the
 * one-by-one runs); any other model one after another. */
WR_API int wr_model_random_realisations(const wr_model *m, const wr_random_params *p,
                                        const wr_band_spectrum *rail,
                                        const wr_band_spectrum *wheel,
                                        const wr_synth_params *synth, int k0, int n, int zero,
                                        wr_random_result *res, wr_error *err);

/* The section 4 study grid on N-wheel models (the CLI's `study` with --wheels, --moving,
 * --wheel-modes or a suspension): for spectrum s and load l of *grid (wr_random_grid_check),
 * case c = s nloads + l, a model of *spec with every wheel at loads_N[l] and the speed
 * speeds_m_s[s] (spec->speed_m_s if grid->speeds_m_s is NULL; built and destroyed per case:
 * the N x N fit's decoupling follows the load), and its realisations k = 0..nrealisations-1 by
 * wr_model_random_spectrum_run with wheel roughness spectra[s] (independent at every wheel).
 * cases[c]: wheel 1's first realisation and its statistics over the realisations (as
 * wr_random_study); wheel_res[c N + j] and wheel_sp[c N + j] (each may be NULL): wheel j's
 * first realisation and sleeper passing. The cases run one after the other; progress (may be
 * NULL) is called with the case's model once it is built (done = 0) and with NULL when the
 * case is done (done = 1). The first failure stops the study (its status returned). */
typedef void (*wr_model_study_progress)(void *ctx, const wr_model *m, int case_index, int done,
                                        int total);
WR_API int wr_model_random_study(const wr_model_spec *spec, const wr_random_params *p,
                                 const wr_random_grid *grid, wr_model_study_progress progress,
                                 void *progress_ctx, wr_random_case *cases,
                                 wr_random_result *wheel_res, wr_model_sleeper_passing *wheel_sp,
                                 wr_error *err);

/* A wheel flat on wheel 1 (the others run on a smooth rail): one passage as wr_flat_run (the
 * same step and length), res[j] and sp[j] (may be NULL) per wheel. */
WR_API int wr_model_flat_run(const wr_model *m, double dt_max_s, const wr_flat *flat,
                             double tail_s, int linear, wr_flat_result *res,
                             wr_model_sleeper_passing *sp, wr_model_observer obs, void *ctx,
                             wr_error *err);

/* Change the static load of wheel j (0-based) to load_N: the wheel subsystem, u0, K_t, the
 * tangent law of "linear" runs and eq. (1) follow (the studies below read the load from the
 * model). The track and its fit are kept (N > 1: the decoupling chosen at creation loads).
 * WR_EINVAL naming the load if it is not positive or the law cannot be linearised there; on
 * failure the model is unchanged. Not thread-safe against runs on the same model. */
WR_API int wr_model_set_load(wr_model *m, int j, double load_N, wr_error *err);

/* n independent runs, run i on model m[i] with p[i] (linear[i]: the tangent law): res[i] (wheel
 * 1's result), status[i] and err[i] (each may be NULL; else n entries) are exactly what
 * wr_model_harmonic_run(m[i], p[i], linear[i], 0, ...) gives, bit for bit. The one-wheel
 * models (wr_model_harmonic_run's fast path) advance side by side in SIMD lanes
 * (wr_harmonic_run_many), the others one after another. Every run is attempted; returns WR_OK
 * or the status of the first failing run (lowest i). The models may be distinct or shared. */
WR_API int wr_model_harmonic_run_many(const wr_model *const *m,
                                      const wr_harmonic_params *const *p, const int *linear,
                                      int n, wr_harmonic_result *res, int *status,
                                      wr_error *err);
/* The same for random runs on given series (wr_model_random_run(m[i], p[i], NULL, {rough[i]},
 * ...), wheel 1's result): one-wheel models that integrate the same track with the same law
 * and eq. (1) receptance, bit for bit (whether or not the same object), share one
 * wr_random_run_many, each result wr_random_run's; err[i] is run i's own error. */
WR_API int wr_model_random_run_many(const wr_model *const *m, const wr_random_params *const *p,
                                    const wr_rough_series *const *rough, int n,
                                    wr_random_result *res, int *status, wr_error *err);

/* ---- studies on a one-wheel model (issue #10 section 1) ----------------------------------
 * The harmonic, sweep, random and flat studies on a model: the contact law, the track ops, the
 * eq. (1) receptance, the wheel mass and the load all come from the model, so the model
 * integrated and the model of eq. (1) cannot differ. They need one rigid wheel (no modes, no
 * suspension) that does not move, and run the one-wheel fast paths (wr_sim's fused kernel, the
 * SIMD lanes; results bit for bit those of the low-level functions of wrsim/harmonic.h,
 * random.h and defect.h with the same law, ops and receptance). Any other model (N > 1
 * wheels, radial modes, suspension, moving) is refused with WR_EINVAL naming the entry that
 * runs it: wr_model_harmonic_run (harmonic, sweep row by row), wr_model_random_run or
 * wr_model_random_spectrum_run (random cases), wr_model_flat_run; they give every wheel's
 * result (wheel 1 first). The studies do not run them silently: their one-wheel arguments (one
 * roughness series: rail or wheel? one observer sample) do not say what several wheels need.
 * In the parameter structs only the time step and the study's own settings are read: sim's
 * wheel_mass_kg and load_N are replaced by the model's. The model is read-only (the calls are
 * thread-safe on one model, as the low-level functions they run). */

/* Eq. (1) of a one-wheel model at f_Hz (wr_eq1_eval with its mass, K_t and receptance). */
WR_API int wr_model_eq1_eval(const wr_model *m, double f_Hz, wr_eq1 *out, wr_error *err);

/* A roughness amplitude R(f) in m (e.g. wr_fig4_amplitude_fn). */
typedef double (*wr_amplitude_fn)(void *ctx, double f_Hz);
/* TM 852 Fig. 4 as a wr_amplitude_fn: ctx points to the scale factor (a double; NULL: 1). */
WR_API double wr_fig4_amplitude_fn(void *ctx, double f_Hz);

/* The Fig. 5 sweep on a model of any number of wheels N (the rows of wrsim sweep --wheels):
 * for each f_Hz[i], R_i = amplitude_m(amp_ctx, f_Hz[i]) (called once per row, on the calling
 * thread; finite and >= 0), wr_model_harmonic_run with base at freq_Hz = f_Hz[i],
 * amplitude_m = R_i, history_periods = 0, excite as there (0: the rail roughness at every
 * wheel, delayed by tau_j = (x_j - x_1)/V; j: under wheel j only), once with the non-linear
 * law and once with its tangent (linear = 1). rows[i N + j] (nf N entries) is wheel j's row:
 * f_Hz, amplitude_m, nl and lin results, max_force_eq1_N = |F_j| of eq. (1) in N,
 * deflection_ratio_eq1 = wr_model_eq1_deflection_ratio(m, j, ...), status WR_OK; each equals
 * the single wr_model_harmonic_run calls' bit for bit (tested). sp (nf N entries, may be NULL)
 * gets the sleeper passing of the non-linear run, sp[i N + j] at wheel j (valid = 0 on a model
 * that does not move). Rows run one after another on the calling thread; stops at the first
 * failing row (its status and err). */
WR_API int wr_model_harmonic_sweep(const wr_model *m, const wr_harmonic_params *base, int excite,
                                   const double *f_Hz, int nf, wr_amplitude_fn amplitude_m,
                                   void *amp_ctx, wr_sweep_row *rows,
                                   wr_model_sleeper_passing *sp, wr_error *err);

/* The section 4 study grid on a one-wheel model (wr_random_study on a wr_random_grid: its loads
 * replace the model's load, case by case; its speeds are not read, the model's track does not
 * move; the cases side by side in SIMD lanes and on OpenMP threads). */
WR_API int wr_random_study_model(const wr_model *m, const wr_random_params *p,
                                 const wr_random_grid *grid, wr_random_progress progress,
                                 void *progress_ctx, wr_random_case *cases, wr_error *err);

/* The wheel options of the CLI and the binding (docs/multibody.md), their rules in one place
 * (src/model/model_wheels.c): wheels (N), axle_spacing_m (NAN: none) or positions_m
 * (n_positions; given without wheels they set N), loads_N (n_loads; one per wheel, not with
 * load_given), excite (excite_applies: the command has --excite; excite_given), moving at
 * speed_m_s (NAN: no speed), the names time_track (fit|ring|auto; NULL: time_track_default),
 * integrator (auto|rk4|exp), moving_split (B|C|SQRT), periodic (the periodic solver: several
 * rolling wheels need no ring), rail_spectrum (a profile delayed to each wheel needs a speed)
 * and the suspension. wr_wheels_resolve checks them (WR_EINVAL naming the option as the CLI
 * does) and resolves N, the positions and the kernels; wr_model_spec_wheels writes them and
 * the loads (o->loads_N, else load_N on every wheel) into a spec (wheel modes and mass are the
 * caller's: wr_wheel_modes_load_csv / wr_wheel_modes_set). */
typedef struct wr_wheels_options {
    int wheels, wheels_given;
    double axle_spacing_m;
    int n_positions;
    const double *positions_m;
    int n_loads, load_given;
    const double *loads_N;
    int excite, excite_given, excite_applies;
    int moving;
    double speed_m_s;
    const char *time_track, *integrator, *moving_split;
    int time_track_default; /* WR_TIME_TRACK_AUTO (simulating commands) or _FIT */
    int periodic, rail_spectrum;
    double k_susp_N_m, c_susp_N_s_m, bogie_mass_kg;
} wr_wheels_options;
typedef struct wr_wheels_resolved {
    int n_wheels;
    double position_m[WR_MODEL_MAX_WHEELS]; /* as given (wheel 1 first) */
    int time_track, integrator, moving_split;
} wr_wheels_resolved;
WR_API void wr_wheels_options_default(wr_wheels_options *o);
WR_API int wr_wheels_resolve(const wr_wheels_options *o, wr_wheels_resolved *r, wr_error *err);
WR_API void wr_model_spec_wheels(wr_model_spec *ms, const wr_wheels_options *o,
                                 const wr_wheels_resolved *r, double load_N);
/* Radial modes of the wheel from a CSV file with the header f_Hz,modal_mass_kg,damping_ratio
 * (at most WR_WHEEL_MAX_MODES lines; bounded reading): fills p->modes, p->n_modes. WR_EIO if
 * unreadable, WR_EFORMAT naming the line otherwise. */
WR_API int wr_wheel_modes_load_csv(const char *path, wr_wheel_params *p, wr_error *err);
/* The same modes from n triples v[3k..3k+2] = f_Hz, modal_mass_kg, damping_ratio (the ranges
 * of the CSV; WR_EINVAL naming the mode otherwise). */
WR_API int wr_wheel_modes_set(wr_wheel_params *p, int n, const double *v, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
