/*
 * wrsim/random.h: broadband random roughness simulation and the TM 852 section 4 study
 * (Figs 12-15): the non-linear and linearised contact models driven by the same roughness,
 * the start-up transient discarded by a criterion, analysis over an integer number of
 * roughness periods, 1/3-octave force levels, their difference, and loss of contact.
 *
 * Levels: force band levels L = 10 log10(F_b^2 / (1 N)^2) dB re 1 N of the dynamic force
 * f - W; bands are the 21 TM 852 1/3-octave bands 50..5000 Hz unless stated otherwise.
 *
 * Thread safety: wr_random_run is safe from several threads for distinct results (FFTW
 * planning serialised inside). wr_random_realisations and wr_random_study run on
 * wr_get_num_threads() OpenMP threads: the track ops and alpha_R are called concurrently and
 * must be reentrant; progress is called serialised. The other functions are pure.
 */
#ifndef WRSIM_RANDOM_H
#define WRSIM_RANDOM_H

#include <stddef.h>
#include <stdint.h>

#include "wrsim/bands.h"
#include "wrsim/common.h"
#include "wrsim/contact.h"
#include "wrsim/harmonic.h"
#include "wrsim/roughness.h"
#include "wrsim/sim.h"
#include "wrsim/spectrum.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_random_params {
    wr_sim_params sim;         /* wheel mass, load; sim.dt_s is the largest step allowed */
    double analysis_periods;   /* periods analysed after the transient (default 1; integer) */
    int max_transient_periods; /* give up the transient criterion after this many (default 20) */
    double transient_tol_dB;   /* transient over when band levels of successive periods agree
                                  within this (default 0.01 dB) and the mean force is W within
                                  1e-3 of the rms dynamic force */
    double welch_segment_s;    /* for non-periodic roughness: Hann segment length (default 0.2 s) */
    double record_s;           /* for non-periodic roughness: simulated length (default 0: the
                                  series length; at most the series length) */
    double nonperiodic_transient_s; /* for non-periodic roughness: simulated time discarded
                                       before the Welch analysis (default 0.2 s, about 18
                                       e-folds of the slowest coupled mode, ~90 1/s) */
    wr_band_set bands;         /* bands reported (default the 21 TM 852 bands) */
} wr_random_params;

/* Defaults: wr_sim_params_default (600 kg, 25 kN, dt_max 0.2 s/20480), 1 analysed period,
 * at most 20 transient periods, 0.01 dB, Welch segments 0.2 s, record = series, 0.2 s
 * non-periodic transient, the 21 TM 852 bands. */
WR_API void wr_random_params_default(wr_random_params *p);
/* WR_EINVAL naming the parameter if any field is out of range. */
WR_API int wr_random_params_check(const wr_random_params *p, wr_error *err);
/* Whole periods analysed in one run at most (wr_random_params_check). */
#define WR_RANDOM_MAX_ANALYSIS_PERIODS 1e4
/* The analysis_periods of a periodic run that analyses at least duration_s (s): the duration
 * rounded up to whole periods of period_s (s; 1/df_Hz for a synthesised series), at least one:
 * max(1, ceil(duration_s / period_s - 1e-9)) (the 1e-9 keeps 0.6 s of 0.2 s periods at 3).
 * May exceed WR_RANDOM_MAX_ANALYSIS_PERIODS (the caller refuses it). */
WR_API double wr_random_analysis_periods(double duration_s, double period_s);

/* Per-model results of one run. */
typedef struct wr_random_model_result {
    double level_dB[WR_MAX_BANDS];       /* dynamic force band levels, dB re 1 N */
    double max_force_N, min_force_N, mean_force_N, rms_dynamic_force_N;
    double loss_of_contact_fraction;     /* fraction of analysed steps with f <= 0 (for the
                                            linear model: the fraction with f <= 0, i.e. where
                                            a real contact would have separated) */
    size_t separations;                  /* contact -> no-contact transitions, analysed part */
    double transient_s;                  /* simulated time discarded */
    int transient_converged;             /* 1: the criterion was met (periodic); 1 for
                                            non-periodic runs (fixed discard) */
} wr_random_model_result;

typedef struct wr_random_result {
    wr_band_set bands;                       /* level_*[b] are in band bands.band[b] */
    wr_random_model_result nl, lin;
    double level_eq1_dB[WR_MAX_BANDS];       /* eq. (1) line sum (synthesised roughness only) */
    double diff_dB[WR_MAX_BANDS];            /* nl - lin */
    double mean_abs_diff_dB;                 /* mean |diff| over the bands (Fig. 15a) */
    double rms_roughness_m;                  /* over nominal bands >= 250 Hz */
    double u0_m, K_t_N_m;
    double rms_over_u0;
    double max_force_over_load;              /* NL peak / W */
    double roughness_level_dB[WR_MAX_BANDS]; /* input band levels, dB re 1 um */
    double dt_s, analysed_s;
    int periodic;                            /* 1: rectangular window over whole periods,
                                                0: Welch/Hann segments */
    int transient_periods;                   /* periodic: whole periods discarded (>= 1) */
    size_t welch_segments;                   /* non-periodic: segments averaged (1 if rect) */
    uint32_t seed;
} wr_random_result;

/* The rail receptance alpha_R(f) of eq. (1) in m/N is a wr_receptance_fn (wrsim/common.h); its
 * ctx is passed through. */

/* Time-history observer of the analysed part: called per step with the non-linear and the
 * linear sample at the same time (either may be NULL if only one model is run). */
typedef int (*wr_random_observer)(void *ctx, const wr_sim_sample *nl, const wr_sim_sample *lin);

/* Low-level entry points (wr_random_run, _run_many, _realisations, _study): the fast paths
 * the model studies of wrsim/model.h run (wr_model_random_run, wr_model_random_realisations,
 * wr_model_random_run_many, wr_random_study_model, which take the law, track, receptance, mass
 * and load from a wr_model); src/repro and the
 * SIMD tests call them with their own law and track.
 * Run both models on one roughness series. law_nl is the separating law; its tangent
 * linearisation about W is built inside. Time step: dt = 2 m sample_dt with the largest
 * integer m >= 1 such that dt <= sim.dt_s (and, periodic, 2m divides the samples per
 * period), so every RK4 stage falls on a sample (dt = 2/fs for fs = 204.8 kHz); if even
 * 2 sample_dt > sim.dt_s, dt = sample_dt/m (stages interpolated linearly).
 * Periodic series (rough->periodic): from static equilibrium (wr_sim_reset), both models
 * are run period by period in lockstep; after each period p >= 2 the band levels of period p
 * are compared with period p-1 (both models) and the mean force with W; when every band
 * agrees within transient_tol_dB and |mean - W| <= 1e-3 rms(f - W), periods 1..p-1 are
 * discarded (at least one) and p, p+1, ... p+analysis_periods-1 are analysed by one
 * rectangular DFT (exact, no leakage). After max_transient_periods discarded periods the
 * analysis starts anyway and transient_converged = 0.
 * Non-periodic series: the record (record_s) is simulated, nonperiodic_transient_s discarded,
 * and the rest analysed by Welch/Hann segments of welch_segment_s, 50 % overlap (leakage:
 * docs/random.md). Time in the sample callbacks starts at 0 at the first sample.
 * alpha_R may be NULL (no eq. 1 levels: NAN). level_eq1_dB needs rough->nlines > 0 (NAN
 * otherwise). obs (may be NULL) receives the analysed part only, after the run; returning
 * non-zero stops it (WR_ESTOP). Allocates once; the stepping never allocates. Thread-safe for
 * distinct results (FFTW planning is serialised internally). */
WR_API int wr_random_run(const wr_random_params *p, const wr_contact *law_nl,
                  const wr_track_ops *track, const wr_rough_series *rough,
                  wr_receptance_fn alpha_R, const void *alpha_ctx, wr_random_observer obs,
                  void *obs_ctx, wr_random_result *res, wr_error *err);

/* m runs side by side (p[i], rough[i]: run i's parameters and roughness; law, track and the
 * receptance shared): wr_random_run() for each, with the 2 m simulations advanced together
 * by the batched SIMD kernel (wrsim/sim_batch.h). res[i] and status[i] are exactly what
 * wr_random_run(p[i], ...) returns (bit for bit: tested). Returns WR_OK or the status of the
 * first failing run (its details in err); every run is attempted. */
WR_API int wr_random_run_many(const wr_random_params *const *p, const wr_contact *law_nl,
                       const wr_track_ops *track, const wr_rough_series *const *rough, int m,
                       wr_receptance_fn alpha_R, const void *alpha_ctx, wr_random_result *res,
                       int *status, wr_error *err);

/* Is a result a physical steady response to report (the rule wrsim random applies to every
 * realisation)? Every non-linear and linear band level, mean_abs_diff_dB and
 * max_force_over_load finite (a wheel that never touches again has f = 0, so f - W has no
 * band content), and, for a periodic run, the non-linear mean force within 1 % of the load:
 * |mean_force_N - load_N| <= 0.01 load_N (a steady state carries W on average; a measured,
 * non-periodic record is judged on finiteness alone). WR_OK, or WR_ENUMERIC with the reason:
 * "no steady response to report (mean force ... N, loss of contact ... %% of the time...): ..."
 * with the rms roughness in um and in u0, or, non-periodic, "a band level is not finite: ...
 * (its resolution is 1/welch_segment_s: lengthen it)". */
WR_API int wr_random_result_check(const wr_random_result *res, double load_N, wr_error *err);

/* The band where the two contact models differ most: max_b |diff_dB[b]| in dB (0 if no band
 * differs; NaN bands are skipped), its nominal band centre in Hz into *f_nominal_Hz (may be
 * NULL; NAN if no band differs; the first band on a tie). `wrsim study`'s max_abs_diff_dB and
 * f_max_abs_diff_Hz. */
WR_API double wr_random_result_max_abs_diff(const wr_random_result *res, double *f_nominal_Hz);

/* Spread over realisations, per band and for scalars. */
typedef struct wr_spread {
    double mean, min, max, p05, p95; /* 90 % interval: empirical 5th and 95th percentiles,
                                        linear between order statistics (h = (n-1) q) */
} wr_spread;

/* Spread of n values (n >= 1; work holds n doubles, may be NULL for n <= 64). Non-finite
 * values make every field NAN. */
WR_API void wr_spread_of(const double *v, int n, double *work, wr_spread *out);

typedef struct wr_random_stats {
    int nreal;
    wr_band_set bands;
    wr_spread level_nl_dB[WR_MAX_BANDS], level_lin_dB[WR_MAX_BANDS];
    wr_spread level_eq1_dB[WR_MAX_BANDS], diff_dB[WR_MAX_BANDS];
    wr_spread mean_abs_diff_dB, loss_of_contact_percent, max_force_over_load;
    uint32_t first_seed;
} wr_random_stats;

/* N realisations with seeds seed0, seed0+1, ...: synthesise from spec with synth params
 * (seed replaced), run, collect. Realisations run in parallel (OpenMP); results do not
 * depend on the thread count. results (optional, nreal entries) receives each run. */
WR_API int wr_random_realisations(const wr_random_params *p, const wr_contact *law_nl,
                           const wr_track_ops *track, const wr_band_spectrum *spec,
                           const wr_synth_params *synth, int nreal, wr_receptance_fn alpha_R,
                           const void *alpha_ctx, wr_random_result *results,
                           wr_random_stats *stats, wr_error *err);

/* The grid of the TM 852 section 4 study (Figs 13-15): every spectrum x every load, each case
 * with nrealisations random-phase draws (seeds synth.seed, synth.seed + 1, ...). The arrays are
 * the caller's (not copied, read during the study only). */
typedef struct wr_random_grid {
    const wr_band_spectrum *spectra; /* nspectra roughness band spectra (dB re 1 um per
                                        band; in wr_model_random_study each wheel's own) */
    const double *speeds_m_s;        /* NULL, or nspectra train speeds (m/s; NAN: none): the
                                        speed of spectrum s's models in wr_model_random_study
                                        (NULL: the spec's own). The one-wheel studies
                                        (wr_random_study, wr_random_study_model) do not read it:
                                        their track does not move */
    int nspectra;                    /* >= 1 */
    const double *loads_N;           /* nloads static wheel loads (N), each positive; they
                                        replace the params' (and the model's) load */
    int nloads;                      /* >= 1 */
    wr_synth_params synth;           /* roughness synthesis; synth.seed is realisation 0's */
    int nrealisations;               /* realisations per case, >= 1 */
} wr_random_grid;

/* No spectra and no loads (NULL, 0: to be set), wr_synth_params_default, speeds NULL,
 * 1 realisation. */
WR_API void wr_random_grid_default(wr_random_grid *g);
/* WR_EINVAL naming the field, its value and unit (e.g. "random grid: loads_N[2] = -5 N: must
 * be a positive finite number") if: nspectra, nloads or nrealisations < 1; spectra or loads_N
 * NULL; a load not positive and finite; a speed (when speeds_m_s is set) neither NAN nor
 * positive and finite; more than INT_MAX runs in all; or synth fails wr_synth_params_check. */
WR_API int wr_random_grid_check(const wr_random_grid *g, wr_error *err);

/* One case of the study. */
typedef struct wr_random_case {
    int spectrum;             /* index into grid->spectra */
    double load_N;
    wr_random_result first;   /* the realisation with seed grid->synth.seed */
    wr_random_stats stats;    /* over the nrealisations realisations */
    int status;               /* WR_OK or the failure of this case */
    wr_random_result *runs;   /* in: NULL, or a caller-owned array of nrealisations results
                                 that receives every realisation of the case (seed order);
                                 kept across the call */
} wr_random_case;

typedef void (*wr_random_progress)(void *ctx, int done, int total);

/* The section 4 study on one law and track: every case of *grid (wr_random_grid_check),
 * both models; cases (grid->nspectra x grid->nloads entries) receives case
 * c = s nloads + l (spectrum-major); the loads replace p->sim.load_N. All cases x realisations
 * run in one parallel loop (OpenMP, dynamic schedule); each writes its own slot and the
 * statistics are formed afterwards, so results do not depend on the thread count. progress
 * (may be NULL) is called after each run, serialised, with the number done and the total (the
 * caller decides whether to print). A case whose runs is set on entry also receives each
 * realisation. Returns the first failing case's status (every case is attempted). */
WR_API int wr_random_study(const wr_random_params *p, const wr_contact *law_nl,
                    const wr_track_ops *track, wr_receptance_fn alpha_R, const void *alpha_ctx,
                    const wr_random_grid *grid, wr_random_progress progress,
                    void *progress_ctx, wr_random_case *cases, wr_error *err);

/* Statistics of nreal results (as wr_random_realisations forms them). */
WR_API int wr_random_stats_of(const wr_random_result *results, int nreal, wr_random_stats *stats,
                       wr_error *err);

/* ---- roughness inputs ------------------------------------------------------------------- */

/* (Band spectra from spectrum expressions, wr_random_spectrum_bands: wrsim/roughness_spectrum.h,
 * included through wrsim/roughness.h.) */

/* The roughness input of a random case and the options given with it (wr_random_input_check:
 * the rules of `wrsim random`, messages naming its options; when two are broken, the first in
 * this list is reported, which may differ from the CLI's order before 0.3): exactly one of a
 * spectrum (spectrum, or wheel_spectra: --rail-spectrum / --wheel-spectrum of several wheels)
 * and a measured record (file); the options of a synthesised spectrum (seed, fs, df,
 * realisations, contact-filter) not with a record; --welch-segment and --transient only with a
 * non-periodic record; --tol-dB and --max-transient-periods only with periodic roughness;
 * --period only with a record; a positive --duration; --contact-filter none or hertz; no
 * record or contact filter with the wheel options (wheels). */
enum {
    WR_RANDOM_GIVEN_SEED = 1u << 0, WR_RANDOM_GIVEN_FS = 1u << 1, WR_RANDOM_GIVEN_DF = 1u << 2,
    WR_RANDOM_GIVEN_REALISATIONS = 1u << 3, WR_RANDOM_GIVEN_CONTACT_FILTER = 1u << 4,
    WR_RANDOM_GIVEN_TOL = 1u << 5, WR_RANDOM_GIVEN_MAX_TRANSIENT = 1u << 6,
    WR_RANDOM_GIVEN_TRANSIENT = 1u << 7, WR_RANDOM_GIVEN_WELCH = 1u << 8,
    WR_RANDOM_GIVEN_PERIOD = 1u << 9
};
typedef struct wr_random_input {
    int spectrum, wheel_spectra; /* given (1) or not */
    const char *file;            /* the record, NULL: none */
    const char *contact_filter;  /* NULL: not given */
    unsigned given;              /* WR_RANDOM_GIVEN_* */
    double duration_s;           /* NAN: not given */
    int wheels;                  /* the wheel options are given */
} wr_random_input;
WR_API void wr_random_input_default(wr_random_input *in);
WR_API int wr_random_input_check(const wr_random_input *in, wr_error *err);
/* Treat a loaded record as periodic with period_s: the period must be an integer number N_p of
 * samples (within 1e-6) and the record must hold k >= 1 whole periods (n = k N_p, or
 * k N_p + 1 with a closing sample); the repeats must agree with the first period within
 * rel_tol of the record's r.m.s. (e.g. 1e-6). On success s->n = N_p, s->periodic = 1,
 * s->period_s = N_p dt. WR_EINVAL with the reason otherwise (s unchanged). */
WR_API int wr_random_series_set_period(wr_rough_series *s, double period_s, double rel_tol,
                                wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
