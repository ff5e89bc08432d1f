/*
 * wrsim/api.h: a flat interface for language bindings (the Python package in python/ calls it
 * through ctypes). One opaque handle holds a model and study settings given as name = value
 * pairs, with the names of the CLI's options (`load`, `track`, `pad-stiffness`, `seed`, ...)
 * and the same defaults (TM 852 Tables 1 and 2); studies return their results as numbers in
 * the order of a key list and as plain double arrays. A binding therefore mirrors no struct
 * layout but wr_error, and a field added to a result struct changes nothing here.
 *
 * The model is built on first use after a setting changes, by the library routine the CLI
 * uses (wr_model_create over a wr_track_spec, wrsim/track_spec.h): the rational track H(s)
 * (Table 2 or track-a/-b for `mdof`; a saved fit FILE.json; the exact continuous, discrete or
 * finite track, or a measured receptance FILE.csv, fitted over fit-fmin..fit-fmax), its state
 * space, the Hertz law and its linearisation about W. Eq. (1) uses H(i omega) of that same
 * rational model. A track parameter set that the track model does not use is refused when the
 * model is built (WR_EINVAL naming it), as the CLI refuses the option.
 *
 * Settings (numbers, SI): load, wheel-mass, hertz-constant, dt, periods (harmonic history);
 * flat: length, rounded (0/1), depth, wheel-radius, tail; every numeric track parameter
 * of wrsim/track_spec.h (rail-E .. rail-damping, supports, pad-stiffness .. ballast-damping,
 * the *-per-support values, sleeper-spacing, n-supports, fit-num, fit-den, fit-fmin,
 * fit-fmax, fit-points); harmonic: steps-per-period, tol, t-max; random and roughness: seed,
 * fs, df, realisations, tol-dB, max-transient-periods, duration.
 * Text: contact (hertz|linear), track (mdof|continuous|discrete|finite|FILE.json|FILE.csv),
 * rail, beam (timoshenko|euler), position (midspan|sleeper|metres from a sleeper), fit-method
 * (invfreqs|vf). Arrays: track-a, track-b. An unknown name or a bad value is WR_EINVAL naming it.
 *
 * The wheels, as the CLI's wheel options (docs/multibody.md): wheels (N), axle-spacing (m) or
 * the array wheel-positions (m, wheel 1 first), the array loads (N, one per wheel; default
 * load on every wheel), excite (harmonic: 0 every wheel through the rail, delayed by
 * (x_j - x_1)/speed; j: under wheel j only), moving (1: the contact rolls at speed), speed (m/s;
 * random: the speed_m_s argument wins), wheel-modes (a CSV f_Hz,modal_mass_kg,damping_ratio),
 * suspension-stiffness, suspension-damping, bogie-mass, time-track (auto|fit|ring), integrator
 * (auto|rk4|exp); random: rail-spectrum (one profile delayed to each wheel) and wheel-spectrum
 * (independent at each wheel; the spectrum argument alone means that). Any of them makes the
 * model that of the wheels (wr_model_spec) and the study runs wr_model_harmonic_run or
 * wr_model_random_spectrum_run / wr_model_random_realisations: without them one rigid fixed
 * wheel, the paper's path (bit for bit the CLI's). The studies' values are wheel 1's; every
 * wheel's, with the same keys, by wr_api_harmonic_wheel / wr_api_random_wheel after the run.
 *
 * Thread safety: a handle is not thread-safe (it caches the built model); use one per thread.
 */
#ifndef WRSIM_API_H
#define WRSIM_API_H

#include <stddef.h>

#include "wrsim/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_api wr_api;

WR_API int wr_api_create(wr_api **out, wr_error *err);
WR_API void wr_api_destroy(wr_api *a);
WR_API int wr_api_set(wr_api *a, const char *name, double value, wr_error *err);
WR_API int wr_api_set_text(wr_api *a, const char *name, const char *value, wr_error *err);
WR_API int wr_api_set_array(wr_api *a, const char *name, int n, const double *v, wr_error *err);

/* Receptance (m/N) of the handle's track at n frequencies: the exact continuous or discrete
 * model (at `position`), or H(i omega) of the rational model for mdof/FILE.json.
 * alpha_re_im receives 2n doubles, re and im interleaved (the layout of wr_complex). */
WR_API int wr_api_receptance(wr_api *a, int n, const double *f_Hz, double *alpha_re_im,
                             wr_error *err);
/* As `wrsim receptance --transfer X`: alpha(x0 + X <- x0) of the exact track (x0 = 0
 * continuous, the position setting on the discrete and finite tracks). */
WR_API int wr_api_receptance_transfer(wr_api *a, double X_m, int n, const double *f_Hz,
                                      double *alpha_re_im, wr_error *err);
/* As `--effective`: the rail receptance at wheel 1 with the other wheels of the wheel settings
 * standing on Hertz contacts at their loads (wr_track_effective_receptance; the exact track). */
WR_API int wr_api_receptance_effective(wr_api *a, int n, const double *f_Hz, double *alpha_re_im,
                                       wr_error *err);
/* As `--wheel`: the wheel's receptance x_W/F at the contact (wheel-mass, wheel-modes,
 * suspension, bogie: wr_model_wheel_receptance). */
WR_API int wr_api_receptance_wheel(wr_api *a, int n, const double *f_Hz, double *alpha_re_im,
                                   wr_error *err);

/* The handle's track (the model built) as the JSON object `wrsim harmonic --json` prints under
 * "track_model" (wr_track_json: into buf of cap bytes, *len the length needed; WR_EINVAL when
 * cap is too small). */
WR_API int wr_api_track_json(wr_api *a, char *buf, size_t cap, size_t *len, wr_error *err);

/* One harmonic case (wr_model_harmonic_run) with roughness amplitude amplitude_m (NAN: the Fig. 4
 * amplitude at freq_Hz times amp_scale; else it must be positive and finite, WR_EINVAL). values receives wr_api_harmonic_nkeys()
 * numbers named by wr_api_harmonic_key(i): the keys of `wrsim harmonic --json` (booleans as
 * 0/1; the harmonics as harmonic_1_N .. harmonic_5_N). A run that reaches no steady state
 * within t-max is WR_ECONVERGE. */
WR_API int wr_api_harmonic(wr_api *a, double freq_Hz, double amplitude_m, double amp_scale,
                           double *values, wr_error *err);
WR_API int wr_api_harmonic_nkeys(void);
WR_API const char *wr_api_harmonic_key(int i);
/* Wheel j's (0-based) values of the last harmonic run, the keys of wr_api_harmonic (n_wheels,
 * position_m relative to wheel 1, the sleeper passing of a rolling wheel: NAN if none).
 * WR_EINVAL if no harmonic run since the last setting, or j out of range. */
WR_API int wr_api_harmonic_wheel(wr_api *a, int j, double *values, wr_error *err);
/* The number of wheels of the handle's model (built; 0 on error), and whether any wheel
 * setting was given (the results then show each wheel, as the CLI's wheels: [...]). */
WR_API int wr_api_n_wheels(wr_api *a, int *n, wr_error *err);
WR_API int wr_api_wheels_given(const wr_api *a);

/* A random roughness case (wr_model_random_spectrum_run; with realisations N > 1 also the spread over seeds
 * seed..seed+N-1, as `wrsim random`): spectrum is a built-in name, a CSV path or A+B; speed_m_s
 * NAN = the file's. values receives wr_api_random_nkeys() numbers named by
 * wr_api_random_key(i) (the summary keys of `wrsim random --json`, booleans as 0/1, the
 * spectrum's speed_m_s (speed_m_s, or the file's); spreads as KEY_mean,
 * KEY_min, KEY_max, KEY_p05, KEY_p95, NAN for one realisation). bands receives up to max_bands
 * rows of wr_api_random_ncols() numbers named by wr_api_random_col(j) (f_Hz, f_centre_Hz,
 * level_nl_dB, ...); *nbands the row count. */
WR_API int wr_api_random(wr_api *a, const char *spectrum, double speed_m_s, double *values,
                         double *bands, int max_bands, int *nbands, wr_error *err);
WR_API int wr_api_random_nkeys(void);
WR_API const char *wr_api_random_key(int i);
WR_API int wr_api_random_ncols(void);
WR_API const char *wr_api_random_col(int j);
/* Wheel j's values and bands of the last random run (as wr_api_random's; delay_s: the rail
 * roughness's delay at wheel j). WR_EINVAL if no random run since the last setting, j out of
 * range or more bands than max_bands. */
WR_API int wr_api_random_wheel(wr_api *a, int j, double *values, double *bands, int max_bands,
                               int *nbands, wr_error *err);

/* The time history of the handle's last harmonic run (its last `periods` periods; setting
 * periods, default 2) or flat run (the whole passage): *n_rows rows of 1 + 5 N doubles, t_s
 * then each wheel's roughness_m, wheel_m, rail_m, deflection_m, force_N (the columns of the
 * CLI's --out history), *n_wheels = N. out NULL: the sizes only; else cap doubles of room
 * (WR_EINVAL if too few). */
WR_API int wr_api_history(wr_api *a, double *out, size_t cap, size_t *n_rows, int *n_wheels,
                          wr_error *err);

/* One passage of a wheel flat at speed_m_s (wr_model_flat_run, as `wrsim flat --speed`): the
 * flat from the settings length, rounded (0/1), depth (rounded only), wheel-radius and tail
 * (the CLI's options and defaults); wheel 1's values by the keys wr_api_flat_key(i) (the keys
 * of `wrsim flat --json`, load_N, n_wheels, position_m, the sleeper passing), wheel j's by
 * wr_api_flat_wheel; the history by wr_api_history. */
WR_API int wr_api_flat(wr_api *a, double speed_m_s, double *values, wr_error *err);
WR_API int wr_api_flat_nkeys(void);
WR_API const char *wr_api_flat_key(int i);
WR_API int wr_api_flat_wheel(wr_api *a, int j, double *values, wr_error *err);

/* The Fig. 5 sweep (wr_model_harmonic_sweep, as `wrsim sweep`): the harmonic case at every
 * exact base-10 band centre from fmin_Hz to fmax_Hz (per_octave bands per octave) with the
 * Fig. 4 amplitude times amp_scale, non-linear and linearised, and eq. (1). rows receives
 * *n_rows bands x N wheels rows (row (i N + j): band i, wheel j) of wr_api_sweep_ncols()
 * values named by wr_api_sweep_col(c) (the CLI's table columns, converged 0/1, the sleeper
 * passing of a rolling wheel or NAN); cap: the doubles of room (WR_EINVAL if too few, *n_rows
 * set). A row that reaches no steady state has converged = 0 (not an error, as the CLI). */
WR_API int wr_api_sweep(wr_api *a, double fmin_Hz, double fmax_Hz, int per_octave,
                        double amp_scale, double *rows, size_t cap, int *n_rows, wr_error *err);
WR_API int wr_api_sweep_ncols(void);
WR_API const char *wr_api_sweep_col(int j);

/* Save the rational H(s) the handle's track integrates (Table 2 or track-a/-b, a saved fit, or
 * the fit of an exact or measured track: its fit report is under "fit" in wr_api_track_json)
 * as a wrsim-tf JSON file (wr_fit_save_tf_json: written to a temporary file and renamed),
 * usable as track = FILE.json by every study and the CLI's --track. */
WR_API int wr_api_save_track_tf(wr_api *a, const char *path, wr_error *err);

/* The contact law at n deflections u_m (m; > 0 compresses), as `wrsim contact`: the Hertz
 * force C_H u^1.5 of the hertz-constant setting into f_hertz_N, and (f_lin_N not NULL) its
 * tangent about load_N, W + K_t (u - u0), into f_lin_N (N; either may be NULL). */
WR_API int wr_api_contact(wr_api *a, double load_N, int n, const double *u_m, double *f_hertz_N,
                          double *f_lin_N, wr_error *err);

/* A synthesised roughness series (wr_rough_synth with the handle's seed, fs, df): n samples
 * r(i/fs) in m, the periodic series repeated, as `wrsim roughness --duration n/fs`. */
WR_API int wr_api_roughness(wr_api *a, const char *spectrum, double speed_m_s, size_t n,
                            double *r_m, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
