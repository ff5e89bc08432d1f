/*
 * wrsim/threshold_study.h: the threshold study on a one-wheel model (`wrsim threshold`): where
 * loss of contact, or a given difference between the non-linear and the linear result, begins
 * as the roughness amplitude, the static load or the train speed varies. Each evaluation runs
 * the model (its one-wheel harmonic or random run, wrsim/model.h) and turns the result
 * into the signed measure g of wrsim/threshold.h (> 0 where the condition does not hold), which
 * wr_threshold_find brackets and bisects:
 *
 *   loss of contact, level 0 (onset): g = min contact force / W while the wheel stays in
 *     contact (min force in N, W the static load in N), g = -(fraction of time out of
 *     contact) once it leaves;
 *   loss of contact, level L % > 0: g = L/100 - fraction of time out of contact;
 *   non-linear/linear difference of L dB: g = L - d, d = |20 log10(F_NL / F_L)| of the maximum
 *     dynamic force (harmonic: one non-linear and one linear run) or the mean |difference| of
 *     the band levels (random: wr_random_result's mean_abs_diff_dB, Fig. 15a).
 *
 * The varied parameter x:
 *   amplitude: harmonic, R = x in m at freq_Hz; random, a factor x (-) on every roughness line,
 *     i.e. every band level raised by 20 log10(x) dB, the phases those of synth.seed;
 *   load:      W = x in N (wr_model_set_load on the model; harmonic amplitude amplitude_m, or
 *     TM 852 Fig. 4's at freq_Hz times amp_scale when amplitude_m is NAN);
 *   speed:     V = x in m/s; harmonic roughness of wavelength_m (f = V / lambda, amplitude as
 *     for load), or a random spectrum in the wavelength domain resolved at V.
 * Random roughness is one realisation of `spectrum` (a built-in name or a CSV path, as
 * wr_random_spectrum_bands) in the 1/3-octave bands 50 Hz .. 5 kHz, synthesised by
 * wr_rough_synth with `synth`, both contact models run on it (the model's law must be Hertz).
 *
 * Thread safety: the model is modified during the call when over = WR_THRESHOLD_OVER_LOAD (its
 * load is set at every evaluation and restored on return, also after a failure): no other run
 * may use the same model meanwhile. Otherwise the model is only read.
 */
#ifndef WRSIM_THRESHOLD_STUDY_H
#define WRSIM_THRESHOLD_STUDY_H

#include "wrsim/common.h"
#include "wrsim/harmonic.h"
#include "wrsim/model.h"
#include "wrsim/random.h"
#include "wrsim/roughness.h"
#include "wrsim/threshold.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wr_threshold_quantity {
    WR_THRESHOLD_LOSS = 0,  /* loss of contact; level in % of the time (0: onset) */
    WR_THRESHOLD_NLDIFF = 1 /* non-linear/linear difference; level in dB (> 0) */
} wr_threshold_quantity;

typedef enum wr_threshold_over {
    WR_THRESHOLD_OVER_AMPLITUDE = 0, /* harmonic: R in m; random: a factor on the lines (-) */
    WR_THRESHOLD_OVER_LOAD = 1,      /* W in N */
    WR_THRESHOLD_OVER_SPEED = 2      /* V in m/s */
} wr_threshold_over;

typedef struct wr_threshold_study {
    wr_threshold_quantity quantity;
    double level;              /* % of the time (LOSS, 0 <= level < 100) or dB (NLDIFF, > 0) */
    wr_threshold_over over;
    int random;                /* 0: harmonic roughness; 1: random (spectrum) */
    int linear;                /* LOSS, harmonic: run the model's tangent law about the load
                                  (where the linear force first reaches zero, eq. (1)'s
                                  |F| = W); 0: the model's law */
    wr_threshold_params search; /* scan range (from/to NAN: wr_threshold_study_range),
                                  scan points, relative tolerance, max runs */
    /* harmonic roughness */
    wr_harmonic_params harmonic; /* time step, t_max_s, ... (freq_Hz, amplitude_m, and sim's
                                    mass and load are replaced per run) */
    double freq_Hz;            /* over amplitude or load; NAN with over speed */
    double wavelength_m;       /* over speed; NAN otherwise */
    double amplitude_m;        /* over load or speed: R in m, or NAN for Fig. 4's at f */
    double amp_scale;          /* factor on the Fig. 4 amplitude (default 1) */
    /* random roughness */
    wr_random_params random_params; /* time step and analysis (sim's mass and load replaced) */
    const char *spectrum;      /* built-in name or CSV path (wr_random_spectrum_bands) */
    const char *data_dir;      /* NULL: the built-in data directory */
    double speed_m_s;          /* for a wavelength-domain spectrum (NAN: none); over speed: x */
    wr_synth_params synth;     /* the realisation (seed, fs, df) */
} wr_threshold_study;

/* Loss-of-contact onset over the amplitude of harmonic roughness at 200 Hz, Hertz law (level
 * 0), search defaults with from/to NAN, harmonic, random and synthesis parameters at their
 * defaults, no amplitude (Fig. 4's, scale 1), no wavelength, no spectrum, no speed. */
WR_API void wr_threshold_study_default(wr_threshold_study *s);

/* The default scan range of a study in the unit of its parameter: harmonic amplitude 1 um ..
 * 1 mm, random amplitude factor 0.1 .. 10, load 1 kN .. 300 kN, speed 5 .. 150 m/s. */
WR_API void wr_threshold_study_range(int random, wr_threshold_over over, double *from,
                                     double *to);

/* The unit of the parameter ("m", "-", "N", "m/s") and of the level ("%", "dB"). */
WR_API const char *wr_threshold_study_unit(int random, wr_threshold_over over);
WR_API const char *wr_threshold_study_level_unit(wr_threshold_quantity q);

/* The names of the quantity ("loss-of-contact", "nl-difference") and of the parameter
 * ("amplitude", "load", "speed"), as `wrsim threshold` takes and prints them; "" if unknown. */
WR_API const char *wr_threshold_study_quantity_name(wr_threshold_quantity q);
WR_API const char *wr_threshold_study_over_name(wr_threshold_over o);

/* The study as the options of `wrsim threshold` give it (the CLI and wr_api_threshold fill it;
 * NAN or NULL: not given). */
typedef struct wr_threshold_options {
    const char *quantity;       /* --quantity loss-of-contact | nl-difference (required) */
    const char *over;           /* --over amplitude | load | speed (required) */
    double level;               /* --level: % of the time or dB (NAN: 0 %, or 1 dB) */
    wr_threshold_params search; /* --from, --to (NAN: wr_threshold_study_range), --scan-points,
                                   --tol (rel_tol), --max-runs */
    double freq_Hz;             /* --freq (harmonic roughness over amplitude or load) */
    double wavelength_m;        /* --wavelength (harmonic roughness over speed) */
    double amplitude_m;         /* --amplitude R in m (NAN: Fig. 4's at f) */
    double amp_scale;           /* --amp-scale on the Fig. 4 amplitude (default 1) */
    const char *spectrum;       /* --spectrum (random roughness) */
    double speed_m_s;           /* --speed for a wavelength-domain spectrum */
    const char *synth_option;   /* the first synthesis option given ("seed", "fs", "df"; NULL:
                                   none): refused with harmonic roughness */
    const char *contact;        /* --contact of the model: "hertz" (default) or "linear" */
} wr_threshold_options;

/* Nothing given; amp_scale 1, search defaults (from/to NAN), contact "hertz". */
WR_API void wr_threshold_options_default(wr_threshold_options *o);
/* The options into s (from wr_threshold_study_default; its harmonic, random_params, synth and
 * data_dir are left as they are): the names, one roughness (--freq or --wavelength, or
 * --spectrum) with only the options it uses, the Hertz law for nl-difference and random
 * roughness, the level (its default when NAN), the scan range (resolved: from/to of s->search
 * are set) and positive roughness values. WR_EINVAL naming the option, its value and unit, in
 * the order `wrsim threshold` checks them; the model-dependent checks are
 * wr_threshold_study_check's. */
WR_API int wr_threshold_study_from_options(const wr_threshold_options *o,
                                           wr_threshold_study *s, wr_error *err);

/* Check s (from/to NAN count as the default range): the names, the level, a positive scan
 * range, one roughness (freq_Hz xor wavelength_m for harmonic, the latter only over speed, no
 * amplitude over amplitude; a spectrum for random), the Hertz law for NLDIFF and random, and
 * for random the spectrum at the speed(s) (over speed: it must change with the speed).
 * WR_EINVAL naming the field, its value and unit, or the spectrum's own status. */
WR_API int wr_threshold_study_check(const wr_model *m, const wr_threshold_study *s,
                                    wr_error *err);

typedef struct wr_threshold_study_result {
    wr_threshold_params search; /* as run: from/to resolved */
    wr_threshold_result bracket; /* found, final bracket lo..hi, value = midpoint, measures,
                                    holds_above, runs (scan_runs on the grid), every x and g */
    int converged;               /* 1: found and the bracket is within search.rel_tol */
    double value;                /* the threshold (bracket midpoint), NAN if not found */
    const char *unit;            /* of the parameter: wr_threshold_study_unit */
    const char *level_unit;      /* "%" or "dB" */
    int simulations;             /* model runs (a harmonic NLDIFF evaluation runs two) */
} wr_threshold_study_result;

/* Run the study (checked as wr_threshold_study_check) on the one-wheel model m (one rigid,
 * fixed wheel: see wrsim/model.h). res is filled also on failure as far as the search got
 * (simulations counted). Returns WR_OK (found or not), WR_ECONVERGE when max_runs ends the
 * search or a harmonic run reaches no periodic steady state within t_max_s, or the failure of
 * a run. res is large (about 16 kB): allocate it. */
WR_API int wr_threshold_study_run(wr_model *m, const wr_threshold_study *s,
                                  wr_threshold_study_result *res, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
