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
 * A number may also be given as text with its unit, as the CLI's option takes it
 * (wr_api_set_text: load "25kN", speed "100km/h", pad-stiffness "583MN/m^2"; wrsim/units.h).
 *
 * The wheels, as the CLI's wheel options (docs/multibody.md): wheels (N), axle-spacing (m) or
 * the array wheel-positions (m, wheel 1 first), the array loads (N, one per wheel; default
 * load on every wheel), excite (harmonic: 0 every wheel through the rail, delayed by
 * (x_j - x_1)/speed; j: under wheel j only), moving (1: the contact rolls at speed), speed (m/s;
 * random: the speed_m_s argument wins), wheel-modes (a CSV f_Hz,modal_mass_kg,damping_ratio,
 * or wr_api_set_array of n triples f_Hz, modal_mass_kg, damping_ratio),
 * suspension-stiffness, suspension-damping, bogie-mass, time-track (auto|fit|ring), moving-split
 * (B|C|SQRT: the fitted moving track of one wheel), integrator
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
/* 1 if name is a setting of the handle (a number, text or array), else 0. */
WR_API int wr_api_setting_known(const char *name);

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

/* The handle's model (built) as the JSON members the CLI prints beside "track_model" for
 * several wheels or a rolling wheel (wr_model_json: n_wheels, moving, wheel, integrator, the
 * time-domain track, speed, the fit report), same buffer rules as wr_model_json. */
WR_API int wr_api_model_json(wr_api *a, char *buf, size_t cap, size_t *len, wr_error *err);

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

/* The steady sleeper passing of the wheels (moving at speed, discrete track, rigid wheels,
 * contacts linearised, no roughness) by the periodic solver, as `wrsim harmonic --method
 * periodic` (wr_model_spec_sleeper_passing): rows receives *n_wheels rows of
 * 4 + WR_MODEL_SP_MAX_HARM (8) doubles: position_m (relative to wheel 1), load_N,
 * sleeper_passing_Hz (V/d), the number of harmonics H, the amplitudes (N) of harmonics 1..8 of
 * V/d (NAN beyond H); cap the room in doubles; stats: quadrature points, symmetry defect. */
WR_API int wr_api_periodic(wr_api *a, double *rows, int cap, int *n_wheels, double *stats,
                           wr_error *err);

/* The model's parameters and derived quantities, as `wrsim params --json`: values receives
 * wr_api_params_nkeys() numbers named by wr_api_params_key(i) (load_N .. n_wheels;
 * rk4_stable 0/1, NAN where RK4's limit is not computed); wr_api_params_array the arrays by
 * name: track_a, track_b (H(s) = B/A of the one-wheel track), poles (re, im pairs, 1/s),
 * positions_m (relative to wheel 1), loads_N; *n the count, cap the room (WR_EINVAL naming
 * the array if too small). The wheel (modes, suspension, bogie): wr_api_model_json. */
WR_API int wr_api_params(wr_api *a, double *values, wr_error *err);
WR_API int wr_api_params_nkeys(void);
WR_API const char *wr_api_params_key(int i);
WR_API int wr_api_params_array(wr_api *a, const char *name, double *out, int cap, int *n,
                               wr_error *err);

/* ---- roughness, measured roughness, decay (src/api/api_rough.c) ---- */

/* Settings of a random study on a measured series (`wrsim random --roughness-file`, the CLI's
 * names and rules): roughness-file (text: a series t_s or t_ms, or x_m or x_mm at the train
 * speed, then roughness_m, _mm or _um; wr_rough_series_load_params), resample (0/1: a
 * non-uniform record interpolated, else refused), period (s: the record is periodic),
 * transient and welch-segment (s: a non-periodic record's discarded time and Hann segment),
 * duration (periodic: whole periods analysed; else the record length simulated); and
 * contact-filter (text none|hertz: a synthesised spectrum averaged over the Hertz patch at the
 * load and train speed, wr_contact_filter_hertz_load). With roughness-file set, wr_api_random
 * takes spectrum NULL and runs the record (wr_model_random_run; one wheel); refused as the CLI
 * refuses: with a spectrum or wheel settings, with seed, fs, df, realisations or
 * contact-filter given, tol-dB or max-transient-periods without period, transient or
 * welch-segment with period (or, without a file, at all), period without a file.
 * The result's keys are wr_api_random's (seed NAN; speed_m_s the distance record's, NAN for a
 * time record); wr_api_random_file_info adds the record's by the keys wr_api_random_file_key(i)
 * (NULL past the last): distance_sampled, resampled (0/1), max_interval_deviation,
 * welch_segments (NAN when periodic), and the file setting into file (cap bytes); WR_EINVAL
 * when the last random run was not on a file. wr_api_random_from_file: 1 if roughness-file
 * is set. */
WR_API int wr_api_random_from_file(wr_api *a);
WR_API int wr_api_random_file_info(wr_api *a, double *values, char *file, size_t cap,
                                   wr_error *err);
WR_API const char *wr_api_random_file_key(int i);

/* As `wrsim roughness` (the series): *n samples r(i/fs) in m over duration_s (NAN: one period
 * 1/df; wr_rough_duration_samples: positive, at most 5e7 samples), the period repeated,
 * synthesised (wr_rough_synth with the handle's seed, fs and df) from the spectrum (a built-in
 * name, a CSV or A+B; speed_m_s NAN: the file's) in the nominal 1/3-octave bands fmin_Hz ..
 * fmax_Hz, lines below 50 Hz as low_mode says ("keep" or NULL, "zero", "redistribute";
 * wr_synth_low_parse). r_m NULL: *n only (nothing synthesised); else cap doubles of room.
 * wr_api_roughness is n samples of this at 50..5000 Hz, keep. */
WR_API int wr_api_roughness_synth(wr_api *a, const char *spectrum, double speed_m_s,
                                  double fmin_Hz, double fmax_Hz, const char *low_mode,
                                  double duration_s, double *r_m, size_t cap, size_t *n,
                                  wr_error *err);

/* As `wrsim roughness --bands`: the band spectrum of spectrum (as wr_api_roughness_synth's):
 * bands receives *n_bands rows (f_Hz nominal, level_dB_re_1um) of room max_bands; values the
 * numbers named by wr_api_roughness_bands_key(i) (NULL past the last): rms_250Hz_up_m,
 * rms_all_bands_m (r.m.s. over the bands >= 250 Hz and over all, m), bands_extrapolated,
 * speed_m_s (NAN: none), reconstructed_tm852_spectrum (0/1); name (name_cap bytes) the
 * spectrum's name, as the CLI's FILE.meta.json holds them. */
WR_API int wr_api_roughness_bands(wr_api *a, const char *spectrum, double speed_m_s,
                                  double fmin_Hz, double fmax_Hz, double *bands, int max_bands,
                                  int *n_bands, double *values, char *name, size_t name_cap,
                                  wr_error *err);
WR_API const char *wr_api_roughness_bands_key(int i);

/* As `wrsim roughness --analyse FILE`: the 1/3-octave wavelength spectrum of a measured
 * profile (wr_rough_profile_load with resample 0/1, wr_rough_profile_analyse over the nominal
 * bands lambda_min_m..lambda_max_m, NAN: 0.8 mm and 2 m; average "energy" (NULL) or "level").
 * values: the numbers named by wr_api_roughness_analyse_key(i) (NULL past the last): lines,
 * samples, dx_m, length_m, resampled (0/1), max_interval_deviation. bands: *n_bands rows
 * (longest wavelength first; room max_bands) of WR_API_ANALYSE_COLS doubles: the nominal and
 * the centre wavelength (m), the profile's level and each line's (dB re 1 um; NAN past the
 * lines). line_rms_m (room WR_PROFILE_MAX_LINES, may be NULL): each detrended line's r.m.s.;
 * line_names (may be NULL): WR_API_LINE_NAME bytes per line, NUL-terminated. save (not NULL):
 * the averaged spectrum written there atomically in format "spectrum" (NULL) or "cnossos"
 * (wr_profile_spectrum_save; refused when a band has no level). */
#define WR_API_ANALYSE_COLS 35 /* 3 + WR_PROFILE_MAX_LINES (wrsim/roughness.h) */
#define WR_API_LINE_NAME 48
WR_API int wr_api_roughness_analyse(wr_api *a, const char *file, double lambda_min_m,
                                    double lambda_max_m, const char *average, const char *format,
                                    int resample, const char *save, double *values,
                                    double *bands, int max_bands, int *n_bands,
                                    double *line_rms_m, char *line_names, wr_error *err);
WR_API const char *wr_api_roughness_analyse_key(int i);

/* As `wrsim decay`: the track decay rates (wr_track_decay_table) of the handle's track
 * (continuous, discrete or finite, with its parameters) in the 1/3-octave bands fmin_Hz ..
 * fmax_Hz: rows receives *n_bands rows (room max_bands) of f_Hz (nominal), decay_wave_dB_m
 * (NAN off the continuous track), decay_sum_dB_m, reach_m; *force_position_m the force's
 * position. step_m, max_distance_m, points_per_band (an integer): NAN for the defaults (d/8 or
 * 0.05 m, 200 m, 5). */
WR_API int wr_api_decay(wr_api *a, double fmin_Hz, double fmax_Hz, double step_m,
                        double max_distance_m, double points_per_band, double *rows,
                        int max_bands, int *n_bands, double *force_position_m, wr_error *err);

/* ---- impact and threshold (src/api/api_impact.c) ---- */

/* One passage of an impact on the handle's model, as `wrsim impact --json`
 * (wr_impact_from_options, wr_model_impact_run: wrsim/noise.h). The impact's options are
 * params, wr_api_impact_nparams() numbers named by wr_api_impact_param(i), the CLI's option
 * names (NAN: not given, the CLI's default): flat (m; a wheel flat of that length), rounded
 * (0/1), depth (m, rounded flats), joint-density (joints per 100 m), wheel-radius (m, default
 * 0.46), speed (m/s, required), tail (s, default 0.1); joint "step:H[:GAP]" and dip "D:L"
 * (lengths with units; NULL: none) and contact_filter (a CNOSSOS A_3 row, "cnossos:6" or a CSV
 * path; NULL: none), refused as the CLI refuses them. The law is the model's Hertz law, its
 * tangent with contact = linear; one rigid wheel that does not move. values receives
 * wr_api_impact_nkeys() numbers named by wr_api_impact_key(i) (the summary keys of the JSON),
 * bands (NULL: not wanted) wr_api_impact_nbands() rows of wr_api_impact_ncols() values named by
 * wr_api_impact_col(j) (f_Hz, force_level_dB_re_1N, energy_N2s, transfer_dB_re_1N_m,
 * roughness_eq_dB_re_1um; NAN above fmax), lambda_bands (NULL: not wanted)
 * wr_api_impact_nlambda() rows of wr_api_impact_nlcols() values named by wr_api_impact_lcol(j)
 * (lambda_mm, f_image_Hz, roughness_eq_single_dB_re_1um, computed 0/1), description (NULL: not
 * wanted) the JSON's "description" (cap bytes, truncated). */
WR_API int wr_api_impact(wr_api *a, const double *params, const char *joint, const char *dip,
                         const char *contact_filter, double *values, double *bands,
                         double *lambda_bands, char *description, size_t cap, wr_error *err);
WR_API int wr_api_impact_nparams(void);
WR_API const char *wr_api_impact_param(int i);
WR_API int wr_api_impact_nkeys(void);
WR_API const char *wr_api_impact_key(int i);
WR_API int wr_api_impact_nbands(void);
WR_API int wr_api_impact_ncols(void);
WR_API const char *wr_api_impact_col(int j);
WR_API int wr_api_impact_nlambda(void);
WR_API int wr_api_impact_nlcols(void);
WR_API const char *wr_api_impact_lcol(int j);

/* The threshold study on the handle's model, as `wrsim threshold --json`
 * (wr_threshold_study_from_options, wr_threshold_study_run: wrsim/threshold_study.h):
 * quantity ("loss-of-contact" or "nl-difference"), over ("amplitude", "load" or "speed") and
 * spectrum (random roughness; NULL: harmonic) as the CLI's options, and params,
 * wr_api_threshold_nparams() numbers named by wr_api_threshold_param(i), the CLI's other option
 * names (NAN: not given, the CLI's default): level, from, to, scan-points, tol (the bracket's
 * relative width), max-runs, freq, wavelength, amplitude, amp-scale, speed, seed, fs, df, t-max;
 * refused as the CLI refuses them. The contact setting is the CLI's --contact. values receives
 * wr_api_threshold_nkeys() numbers named by wr_api_threshold_key(i) (level, found 0/1,
 * bracket_lo, bracket_hi, value, measure_lo, measure_hi: NAN when not found; scan_from, scan_to,
 * tol_rel, holds_above 0/1, runs, scan_runs, simulations); texts (NULL: not wanted)
 * wr_api_threshold_ntexts() static strings named by wr_api_threshold_text(i) (quantity, over,
 * unit, roughness, level_unit). WR_ECONVERGE as wr_threshold_study_run. */
WR_API int wr_api_threshold(wr_api *a, const char *quantity, const char *over,
                            const char *spectrum, const double *params, double *values,
                            const char **texts, wr_error *err);
WR_API int wr_api_threshold_nparams(void);
WR_API const char *wr_api_threshold_param(int i);
WR_API int wr_api_threshold_nkeys(void);
WR_API const char *wr_api_threshold_key(int i);
WR_API int wr_api_threshold_ntexts(void);
WR_API const char *wr_api_threshold_text(int i);

/* ---- emission and study (src/api/api_noise.c) ---- */

/* The CNOSSOS-EU emission per vehicle, as `wrsim emission --json` (wr_emission_rows_load,
 * wr_cnossos_emission, wrsim/noise.h): speed_m_s (1..150 m/s), axles (N_a), rows: NULL or
 * wr_api_emission_nrows() row specs in the order of wr_api_emission_row(i) (the CLI's
 * options: wheel-roughness, rail-roughness, contact-filter, vehicle-transfer, track-transfer,
 * impact, superstructure-transfer, bridge; a NULL entry is the CLI's default: cnossos:3,
 * cnossos:3, cnossos:6, cnossos:6, cnossos:7, none, none, none), joint_density_per_100m (NAN:
 * the impact row's), flow_veh_h (NAN: no per-metre levels), interp ("energy" or "level"; NULL:
 * energy). nonlinear = 1 adds wrsim's non-linear correction (`--nonlinear`:
 * wr_model_emission_corrected on the handle's one-wheel model, with its seed, fs, df and
 * realisations settings, the verdict at threshold_dB, the bands simulated up to fmax_Hz); the
 * wheel settings are refused (WR_EINVAL). values receives wr_api_emission_nkeys() numbers named
 * by wr_api_emission_key(i) (the JSON's keys; "nonlinear.K" the members of its "nonlinear"
 * object, NAN without the correction; flags has_impact, has_superstructure, has_bridge,
 * has_flow, nonlinear and n_held, the bands beyond the wavelength table whose end values were
 * held); bands receives 24 rows (50 Hz .. 10 kHz) of wr_api_emission_ncols() numbers named by
 * wr_api_emission_col(j) (NAN where the JSON has no such member); text (cap bytes) the JSON
 * object {"interpolation", and per row given {"source", "description"} under the JSON's row
 * names (wheel_roughness, ...)}. Errors: the CLI's (WR_EINVAL, WR_EFORMAT, WR_EIO naming the
 * row option; those of wr_cnossos_emission and of the correction); WR_EINVAL if cap is too
 * small. */
WR_API int wr_api_emission(wr_api *a, double speed_m_s, double axles, const char *const *rows,
                           double joint_density_per_100m, double flow_veh_h, const char *interp,
                           int nonlinear, double threshold_dB, double fmax_Hz, double *values,
                           double *bands, char *text, size_t cap, wr_error *err);
WR_API int wr_api_emission_nrows(void);
WR_API const char *wr_api_emission_row(int i);
WR_API int wr_api_emission_nkeys(void);
WR_API const char *wr_api_emission_key(int i);
WR_API int wr_api_emission_ncols(void);
WR_API const char *wr_api_emission_col(int j);

/* The section 4 study grid, as `wrsim study`: spectra, a list "S1,S2,.." (NULL: TM 852's four
 * Fig. 11 spectra; wr_random_spectrum_list, mapped at speed_m_s, NAN: their own speeds) x
 * nloads static loads loads_N (N, distinct; NULL or 0: TM 852's seven), the seed, fs, df,
 * realisations, duration, tol-dB and max-transient-periods settings. One rigid fixed wheel:
 * wr_random_study_model on the handle's model; with wheel settings wr_model_random_study (a
 * model of the wheels per case, every wheel at the case's load; moving at speed_m_s). Case
 * c = s nloads + l; rows receives *n_cases x *n_wheels rows (row c N + j: wheel j of case c) of
 * wr_api_study_ncols() numbers named by wr_api_study_col(k): the columns of the CLI's
 * table.csv (spectrum as an index into the text's spectra, status as a wr_status; wheel j > 0:
 * its first realisation, spreads NAN) and of its wheels.csv (position_m, rms_dynamic_force_N,
 * the sleeper passing: NAN if none); KEY_spread_mean .. _p95 the spreads over the realisations
 * (NAN for one). bands receives per case *n_bands rows (case c's from row c *n_bands) of the
 * columns of wr_api_random_col (wheel 1's first realisation and the spreads: the CLI's
 * bands_*.csv). text (text_cap bytes): the JSON object {"seed_first", "seed_last",
 * "realisations", "df_Hz", "fs_Hz", "spectra": [{"name", "speed_m_s",
 * "reconstructed_tm852_spectrum"}]} (the CLI's study.json). rows_cap, bands_cap: the doubles of
 * room (WR_EINVAL if too few). Errors: the CLI's refusals (the spectra list, a load given
 * twice or not positive, duration, synthesis) and the study's first failing case. */
WR_API int wr_api_study(wr_api *a, const char *spectra, int nloads, const double *loads_N,
                        double speed_m_s, double *rows, size_t rows_cap, double *bands,
                        size_t bands_cap, int *n_cases, int *n_wheels, int *n_bands, char *text,
                        size_t text_cap, wr_error *err);
WR_API int wr_api_study_ncols(void);
WR_API const char *wr_api_study_col(int j);

#ifdef __cplusplus
}
#endif
#endif
