/*
 * wrsim/noise.h: from contact force to noise (beyond TM 852; docs/noise.md).
 *
 * Thread safety: the table readers and the emission and impact functions work on their
 * arguments only (the tables are read from files at each call, no cache); the non-linear
 * correction runs its realisations on wr_get_num_threads() threads and may be called from
 * several threads at once.
 *
 * 1. The CNOSSOS-EU railway rolling and impact noise source (Commission Directive (EU) 2015/996,
 *    Annex II section 2.3.2, as amended by Delegated Directive (EU) 2021/1226), from its tables
 *    (data/cnossos-eu/). Per wavelength band i (35 bands, 2000 .. 0.8 mm) and 1/3-octave
 *    frequency band j (24 bands, 50 Hz .. 10 kHz); dB re 1 um for roughness, dB re 1 pW for
 *    sound power:
 *      L_R,TOT,i    = 10 lg(10^(L_r,TR,i/10) + 10^(L_r,VEH,i/10)) + A_3,i
 *      L_R,IMPACT,i = L_r,IMPACT,i + 10 lg(n_J) + A_3,i      (n_J joints per 100 m)
 *      L_R,i        = 10 lg(10^(L_R,TOT,i/10) + 10^(L_R,IMPACT,i/10))   (impact given)
 *      wavelength -> frequency at the speed v: f = v/lambda (interpolation: wr_cnossos_interp)
 *      L_W,0,TR,j   = L_R,j + L_H,TR,j      + 10 lg N_a          (track)
 *      L_W,0,VEH,j  = L_R,j + L_H,VEH,j     + 10 lg N_a          (vehicle: wheels)
 *      L_W,0,SUP,j  = L_R,j + L_H,VEH,SUP,j + 10 lg N_a          (vehicle superstructure)
 *      L_W,0,BR,j   = L_R,j + L_H,BRIDGE,j  + 10 lg N_a          (bridge, spectrum rows)
 *                   = L_W,0,TR,j + C_bridge                      (bridge, constant rows)
 *      L_W,0,rolling,j = energy sum of the track, vehicle and superstructure parts
 *      per metre of line, flow Q vehicles/h at v km/h: L_W',j = L_W,0,j + 10 lg(Q/(1000 v))
 *    A-weighted totals use the IEC 61672-1 1/3-octave A-weighting (wr_noise_a_weighting_dB).
 *
 * 2. wrsim's non-linear correction: the non-linear (Hertz) and linearised contact models driven
 *    by the same synthesised roughness (wr_random_realisations) with the band levels of L_R at
 *    that speed; the per-band difference of contact force levels dL_F = L_F,NL - L_F,L over
 *    several realisations is added to L_R (the effective roughness: the roughness that, through
 *    the linear model, gives the non-linear force) and the sound power recomputed.
 *    LIMITATION: one wheel on one rail (the multi-wheel model is not used here yet); the parameter
 *    wheels_per_rail exists so that axles can be added without an API change.
 *
 * 3. Impacts simulated instead of tabulated: a wheel flat (wrsim/defect.h), a step joint (height
 *    and gap) or a dipped joint (depth and length) as the wheel-centre trajectory it imposes; the
 *    contact force of one passage at the speed; its energy per band times the passage rate
 *    (V / (2 pi R) for a flat, V n_J / 100 m for joints) gives the force spectrum; the equivalent
 *    roughness is that spectrum divided by the band-averaged linear transfer |F/R|^2 (eq. 1),
 *    per frequency band and per CNOSSOS wavelength band, in the impact_roughness.csv layout.
 *
 * Units: SI inside; names at the boundary carry units. All functions are reentrant.
 */
#ifndef WRSIM_NOISE_H
#define WRSIM_NOISE_H

#include <stdint.h>
#include <stdio.h>

#include "wrsim/bands.h"
#include "wrsim/common.h"
#include "wrsim/roughness_spectrum.h"
#include "wrsim/contact.h"
#include "wrsim/defect.h"
#include "wrsim/harmonic.h"
#include "wrsim/model.h"
#include "wrsim/random.h"
#include "wrsim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- CNOSSOS-EU tables ------------------------------------------------------------------ */

#define WR_CNOSSOS_NLAMBDA 35 /* wavelength bands 2000 mm .. 0.8 mm */
#define WR_CNOSSOS_MAX_JOINT_DENSITY 100.0 /* joints per 100 m: one a metre (a switch or joint
                                              is metres long; more is not a track) */
#define WR_CNOSSOS_NFREQ 24   /* frequency bands 50 Hz .. 10 kHz */
#define WR_CNOSSOS_MAX_AXLES 100 /* axles per vehicle: a whole number 1..100 */
#define WR_CNOSSOS_SPEED_MIN_M_S 1.0   /* the speeds the emission takes: 3.6 .. */
#define WR_CNOSSOS_SPEED_MAX_M_S 150.0 /* .. 540 km/h */
#define WR_IMPACT_TAIL_MIN_S 1e-3 /* the shortest simulated tail after an impact */
#define WR_LOAD_MIN_N 1.0 /* impact: a wheel load below this is refused (a unit slip) */

typedef enum wr_cnossos_table {
    WR_CNOSSOS_WHEEL_ROUGHNESS = 0, /* L_r,VEH   wheel_roughness.csv          (wavelength) */
    WR_CNOSSOS_RAIL_ROUGHNESS,      /* L_r,TR    rail_roughness.csv           (wavelength) */
    WR_CNOSSOS_IMPACT_ROUGHNESS,    /* L_r,IMPACT impact_roughness.csv        (wavelength) */
    WR_CNOSSOS_CONTACT_FILTER,      /* A_3       contact_filter.csv           (wavelength) */
    WR_CNOSSOS_VEHICLE_TRANSFER,    /* L_H,VEH   vehicle_transfer.csv         (frequency) */
    WR_CNOSSOS_TRACK_TRANSFER,      /* L_H,TR    track_transfer.csv           (frequency) */
    WR_CNOSSOS_SUPERSTRUCTURE,      /* L_H,VEH,SUP superstructure_transfer.csv (frequency) */
    WR_CNOSSOS_BRIDGE,              /* C_bridge or L_H,BRIDGE bridge_constant.csv (frequency) */
    WR_CNOSSOS_NTABLES
} wr_cnossos_table;

/* One row of a table. */
typedef struct wr_cnossos_row {
    int table;                  /* wr_cnossos_table */
    int id;                     /* the id column */
    char description[160];
    int nvalues;                /* 35 (wavelength tables), 24 (frequency tables), or 0 for a
                                   bridge given by a constant */
    double value_dB[WR_CNOSSOS_NLAMBDA];
    double join_density_per_100m; /* impact rows: the JoinDensity column (NAN if empty) */
    double constant_dB;           /* bridge rows: the Value column (NAN if empty) */
    char source[288];             /* "cnossos:<id>" or the file (":<id>") it came from */
} wr_cnossos_row;

/* The file name of a table (e.g. "wheel_roughness.csv"); NULL for an invalid table. */
WR_API const char *wr_cnossos_table_file(int table);
/* Is the table indexed by wavelength (1) or frequency (0)? */
WR_API int wr_cnossos_table_is_wavelength(int table);

/* Exact band centres: lambda_i = 10^((33 - i)/10) mm (i = 0 .. 34; label 2000 mm .. 0.8 mm) and
 * f_j = 10^((17 + j)/10) Hz (j = 0 .. 23; label 50 Hz .. 10 kHz). Nominal labels alongside. */
WR_API double wr_cnossos_lambda_m(int i);
WR_API double wr_cnossos_lambda_nominal_mm(int i);
WR_API double wr_cnossos_freq_Hz(int j);
WR_API double wr_cnossos_freq_nominal_Hz(int j);
/* The 24 frequency bands as wr_band (k = -13 .. 10, 3 per octave). */
WR_API void wr_cnossos_bands(wr_band bands[WR_CNOSSOS_NFREQ]);

/* Load one row. spec: "cnossos:<id>" (the shipped table in <data_dir>/cnossos-eu/, data_dir as
 * wr_rough_builtin_path: explicit, else $WRSIM_DATA, else the compile-time directory), or a
 * user CSV with the same header ("FILE.csv": its only data row; "FILE.csv:<id>": the row with
 * that id). The header must name the table's value columns (lambda_2000mm ... or f_50Hz ...)
 * in order. A row with fewer values than the table has (e.g. the shipped "empty" rows 0 of the
 * rail and impact tables) is refused, as is a non-numeric value. Errors: WR_EINVAL (bad spec,
 * unknown id), WR_EIO (cannot open), WR_EFORMAT (header or value), with the file and line. */
WR_API int wr_cnossos_row_load(int table, const char *spec, const char *data_dir, wr_cnossos_row *row,
                        wr_error *err);

/* A roughness row (WR_CNOSSOS_WHEEL_ROUGHNESS or WR_CNOSSOS_RAIL_ROUGHNESS) from a wavelength-
 * domain roughness spectrum (wrsim/roughness_spectrum.h): the level at each nominal wavelength
 * 2000 mm .. 0.8 mm, linear in log lambda between the spectrum's points, the end level held
 * outside them (their count to *n_held, may be NULL). A frequency-domain spectrum or a filter
 * is refused (WR_EINVAL). id 0, description from the spectrum's name. */
WR_API int wr_cnossos_row_from_spectrum(int table, const wr_rough_spectrum *s, wr_cnossos_row *row,
                                        int *n_held, wr_error *err);
/* A roughness row in either vocabulary: "cnossos:<id>" or a CNOSSOS-layout FILE.csv[:<id>] (as
 * wr_cnossos_row_load), or a roughness spectrum: a built-in name (iso3095, cnossos-rail,
 * cnossos-cast-iron, ...; wr_rough_spectrum_builtin), "cnossos-rail:<id>" /
 * "cnossos-wheel:<id>", or a wavelength_m spectrum FILE.csv (wr_cnossos_row_from_spectrum). */
WR_API int wr_cnossos_roughness_row_load(int table, const char *spec, const char *data_dir,
                                         wr_cnossos_row *row, wr_error *err);

/* Write a header and one row in the layout of the row's table (impact rows: id, Description,
 * JoinDensity, JoinDensityDescription, Reference, RoughnessCode, lambda_...). Values with %.2f.
 * WR_EIO if a write fails. */
WR_API int wr_cnossos_row_write(FILE *fp, const wr_cnossos_row *row, const char *reference,
                         wr_error *err);

/* ---- wavelength -> frequency, A-weighting ------------------------------------------------ */

typedef enum wr_cnossos_interp {
    /* 10^(L/10) interpolated linearly in log f between the images f_i = v/lambda_i of the
     * wavelength-band centres (the reference implementation NoiseModelling's reading of the
     * Directive; default) */
    WR_CNOSSOS_INTERP_ENERGY = 0,
    /* L in dB interpolated linearly in log f (as wr_rough_to_bands) */
    WR_CNOSSOS_INTERP_LEVEL = 1
} wr_cnossos_interp;

/* Levels per wavelength band (35, dB) to the 24 frequency bands at speed_m_s. Frequencies beyond
 * the images of the table (f < v/2 m or f > v/0.8 mm) take the end value (held); their count
 * goes to *n_held (may be NULL). */
WR_API int wr_cnossos_lambda_to_freq(const double level_lambda_dB[WR_CNOSSOS_NLAMBDA], double speed_m_s,
                              int interp, double level_f_dB[WR_CNOSSOS_NFREQ], int *n_held,
                              wr_error *err);

/* IEC 61672-1:2013 A-weighting at the nominal 1/3-octave centre, rounded to 0.1 dB as tabulated
 * (the values the Directive uses), for nominal_Hz in 10 Hz .. 20 kHz; NAN otherwise. */
WR_API double wr_noise_a_weighting_dB(double nominal_Hz);
/* The analytic IEC 61672-1 A-weighting A(f) (normalised to 0 dB at 1 kHz), unrounded. */
WR_API double wr_noise_a_weighting_exact_dB(double f_Hz);
/* 10 lg sum_j 10^((L_j + A_j)/10) over the n bands with nominal centres nominal_Hz. */
WR_API double wr_noise_total_dBA(const double *level_dB, const double *nominal_Hz, int n);
/* 10 lg sum 10^(L/10) (energy sum of n levels; -INFINITY for n = 0). */
WR_API double wr_noise_energy_sum_dB(const double *level_dB, int n);

/* ---- CNOSSOS-EU emission ----------------------------------------------------------------- */

typedef struct wr_cnossos_input {
    double speed_m_s;         /* v (> 0) */
    double axles;             /* N_a, axles per vehicle (> 0) */
    const wr_cnossos_row *wheel_roughness;  /* L_r,VEH (required) */
    const wr_cnossos_row *rail_roughness;   /* L_r,TR  (required) */
    const wr_cnossos_row *contact_filter;   /* A_3     (required) */
    const wr_cnossos_row *vehicle_transfer; /* L_H,VEH (required) */
    const wr_cnossos_row *track_transfer;   /* L_H,TR  (required) */
    const wr_cnossos_row *impact;           /* L_r,IMPACT, NULL = none */
    double joint_density_per_100m;          /* n_J for the impact row; NAN = the row's
                                               JoinDensity (1 if empty or 0) */
    const wr_cnossos_row *superstructure;   /* NULL = no superstructure part */
    const wr_cnossos_row *bridge;           /* NULL = no bridge part */
    double flow_veh_h;                      /* Q; NAN = no per-metre levels */
    int interp;                             /* wr_cnossos_interp */
    /* Per frequency band, added to L_R,j before the transfer functions (wrsim's non-linear
     * correction dL_F); NULL = none; NAN entries count as 0. */
    const double *roughness_correction_dB;
} wr_cnossos_input;

/* speed 80 km/h, 4 axles, every table NULL, no flow, energy interpolation. */
WR_API void wr_cnossos_input_default(wr_cnossos_input *in);

typedef struct wr_cnossos_result {
    double speed_m_s;
    double f_nominal_Hz[WR_CNOSSOS_NFREQ], f_centre_Hz[WR_CNOSSOS_NFREQ];
    double roughness_lambda_dB[WR_CNOSSOS_NLAMBDA]; /* L_R,i incl. impact, per wavelength band */
    double roughness_total_dB[WR_CNOSSOS_NFREQ];    /* L_R,j incl. impact and correction */
    double roughness_rolling_dB[WR_CNOSSOS_NFREQ];  /* L_R,TOT,j alone (no impact, no correction) */
    double lw_track_dB[WR_CNOSSOS_NFREQ], lw_vehicle_dB[WR_CNOSSOS_NFREQ];
    double lw_superstructure_dB[WR_CNOSSOS_NFREQ];  /* NAN when has_superstructure = 0 */
    double lw_bridge_dB[WR_CNOSSOS_NFREQ];          /* NAN when has_bridge = 0 */
    double lw_rolling_dB[WR_CNOSSOS_NFREQ];         /* track + vehicle (+ superstructure) */
    double lw_per_metre_dB[WR_CNOSSOS_NFREQ];       /* rolling (+ bridge), per metre; NAN w/o flow */
    double lw_track_dBA, lw_vehicle_dBA, lw_superstructure_dBA, lw_bridge_dBA, lw_rolling_dBA;
    double lw_per_metre_dBA;
    double impact_joint_density_per_100m;           /* n_J used (NAN without impact) */
    int has_impact, has_superstructure, has_bridge, has_flow;
    int n_held;                                     /* frequency bands beyond the table images */
} wr_cnossos_result;

/* The Directive's rolling (and impact, superstructure, bridge) noise source, per vehicle
 * (formulas at the top of this header). WR_EINVAL naming the missing or wrong input. */
WR_API int wr_cnossos_emission(const wr_cnossos_input *in, wr_cnossos_result *res, wr_error *err);

/* ---- wrsim's non-linear correction -------------------------------------------------------- */

typedef struct wr_noise_nl_params {
    wr_random_params random;  /* wheel mass, load (random.sim.load_N), step, transient criterion;
                                 its bands are set to the CNOSSOS bands 50 Hz .. fmax_Hz */
    wr_synth_params synth;    /* line spacing, sampling, first seed */
    int nreal;                /* realisations (default 5) */
    int wheels_per_rail;      /* 1; more needs the multi-wheel core (not landed: WR_EINVAL) */
    double fmax_Hz;           /* top band simulated (nominal, default 5000 Hz, TM 852's range;
                                 dL_F above it is not computed: NAN, no correction) */
    double threshold_dB;      /* verdict: linear adequate if max_b |mean dL_F| < this (1 dB) */
    double rms_u0_threshold;  /* TM 852's criterion: rms roughness (bands >= 250 Hz) / u0 below
                                 this means nearly linear (0.35) */
} wr_noise_nl_params;

WR_API void wr_noise_nl_params_default(wr_noise_nl_params *p);

typedef struct wr_noise_nl_result {
    double f_nominal_Hz[WR_CNOSSOS_NFREQ];
    double roughness_dB[WR_CNOSSOS_NFREQ];     /* the input band levels, dB re 1 um */
    double delta_dB[WR_CNOSSOS_NFREQ];         /* mean dL_F over the realisations (NAN above
                                                  fmax) */
    wr_spread delta_spread_dB[WR_CNOSSOS_NFREQ];
    double roughness_effective_dB[WR_CNOSSOS_NFREQ]; /* roughness_dB + delta (where computed) */
    int nsim;                                  /* bands simulated (50 Hz .. fmax) */
    double max_abs_delta_dB;                   /* over the simulated bands */
    double max_abs_delta_f_Hz;                 /* its band (nominal) */
    double rms_roughness_m, u0_m, rms_over_u0; /* TM 852's criterion (bands 250 Hz .. fmax) */
    double loss_of_contact_percent;            /* mean over the realisations */
    double max_force_over_load;                /* mean of the realisations' NL peak / W */
    int linear_adequate;                       /* max |dL_F| < threshold */
    int rms_criterion_linear;                  /* rms/u0 < rms_u0_threshold */
    double threshold_dB, rms_u0_threshold;
    int nreal;
    uint32_t first_seed;
    double load_N;
} wr_noise_nl_result;

/* roughness_dB: L_R,j in the 24 CNOSSOS bands (e.g. wr_cnossos_result.roughness_total_dB).
 * law_nl: the separating contact law; track: the time-domain track; alpha_R: its receptance for
 * eq. (1) (may be NULL). Runs wr_random_realisations (parallel, deterministic). */
WR_API int wr_noise_nl_correction(const wr_noise_nl_params *p, const wr_contact *law_nl,
                           const wr_track_ops *track, const double roughness_dB[WR_CNOSSOS_NFREQ],
                           wr_receptance_fn alpha_R, const void *alpha_ctx,
                           wr_noise_nl_result *res, wr_error *err);

/* The emission with the correction applied: dL_F from wr_noise_nl_correction over the total
 * roughness of the linear emission lin (wr_cnossos_emission of in) into nl, then
 * wr_cnossos_emission of in with roughness_correction_dB = dL_F into res (L_R,eff = L_R +
 * dL_F). in->roughness_correction_dB is not read. */
WR_API int wr_cnossos_emission_corrected(const wr_cnossos_input *in, const wr_cnossos_result *lin,
                                         const wr_noise_nl_params *p, const wr_contact *law_nl,
                                         const wr_track_ops *track, wr_receptance_fn alpha_R,
                                         const void *alpha_ctx, wr_cnossos_result *res,
                                         wr_noise_nl_result *nl, wr_error *err);

/* ---- an emission by its row specs (`wrsim emission`, wr_api_emission) --------------------- */

/* The rows of an emission by spec, named as the CLI's options: "cnossos:<id>" or a
 * CNOSSOS-layout "FILE.csv[:<id>]" (wr_cnossos_row_load), and for the two roughness rows also
 * a roughness spectrum (wr_cnossos_roughness_row_load). The strings are borrowed. */
typedef struct wr_emission_spec {
    const char *wheel_roughness;         /* L_r,VEH (--wheel-roughness; default "cnossos:3") */
    const char *rail_roughness;          /* L_r,TR (--rail-roughness; "cnossos:3") */
    const char *contact_filter;          /* A_3 (--contact-filter; "cnossos:6") */
    const char *vehicle_transfer;        /* L_H,VEH (--vehicle-transfer; "cnossos:6") */
    const char *track_transfer;          /* L_H,TR (--track-transfer; "cnossos:7") */
    const char *impact;                  /* L_r,IMPACT (--impact; NULL: none, the default) */
    const char *superstructure_transfer; /* L_H,VEH,SUP (--superstructure-transfer; NULL) */
    const char *bridge;                  /* C_bridge or L_H,BRIDGE (--bridge; NULL) */
    const char *interp;                  /* --interp: "energy" (default) or "level" */
    const char *data_dir;                /* as wr_cnossos_row_load's (NULL: the default) */
} wr_emission_spec;

/* The CLI's defaults: the five required rows above, no impact, superstructure or bridge,
 * energy interpolation. */
WR_API void wr_emission_spec_default(wr_emission_spec *s);

/* Load the rows of s into rows[] (indexed by wr_cnossos_table) and point the row members of in
 * at them (NULL where s gives none); in->interp from s->interp. The numbers of in (speed,
 * axles, joint density, flow) are the caller's and checked by wr_cnossos_emission; in stays
 * valid while rows does. Errors (the CLI's messages): "--interp X: must be energy or level"
 * (WR_EINVAL); "--<option>: " and the row loader's message with its status (WR_EINVAL bad spec
 * or unknown id, WR_EFORMAT malformed file, WR_EIO unreadable), the rows read in the CLI's
 * order; "--joint-density applies to an --impact row" (WR_EINVAL: a joint density, not NAN,
 * without an impact row). */
WR_API int wr_emission_rows_load(const wr_emission_spec *s,
                                 wr_cnossos_row rows[WR_CNOSSOS_NTABLES], wr_cnossos_input *in,
                                 wr_error *err);

/* The non-linear correction on a model (src/model/model_emission.c; `wrsim emission
 * --nonlinear`): wr_cnossos_emission_corrected of in and its linear emission lin with the
 * model's Hertz law, track ops and eq. (1) receptance and its wheel mass and load; of p's
 * random.sim only the step dt_s is read. One rigid wheel that does not move (WR_EINVAL
 * otherwise). Errors as wr_cnossos_emission_corrected's. The model is only
 * read. */
WR_API int wr_model_emission_corrected(const wr_model *m, const wr_cnossos_input *in,
                                       const wr_cnossos_result *lin, const wr_noise_nl_params *p,
                                       wr_cnossos_result *res, wr_noise_nl_result *nl,
                                       wr_error *err);

/* ---- impacts ------------------------------------------------------------------------------ */

/* A rail joint as the wheel-centre trajectory it imposes (positive = dip). The running surface
 * ends at x = 0; the next rail starts at x = gap, its surface height_m LOWER (a step down;
 * negative: a step up). The wheel centre (radius R) rests on whichever support holds it highest:
 *   z(x) = R - max( A(x), B(x) ),
 *   A = R (x <= 0), sqrt(R^2 - x^2) (0 < x < R)                     (edge of the first rail)
 *   B = R - h (x >= g), -h + sqrt(R^2 - (g - x)^2) (g - R < x < g)   (edge of the second rail) */
typedef struct wr_joint {
    double height_m;        /* h: step down (> 0) or up (< 0); 0 with a gap: a plain gap */
    double gap_m;           /* g >= 0 */
    double wheel_radius_m;  /* R (default 0.46 m) */
} wr_joint;

/* A dipped joint: z(x) = (d/2)(1 - cos(2 pi x / L)), 0 <= x <= L; the wheel follows it when its
 * largest curvature 2 pi^2 d / L^2 is below 1/R (checked). */
typedef struct wr_dip {
    double depth_m;   /* d > 0 */
    double length_m;  /* L > 0 */
} wr_dip;

typedef enum wr_impact_kind { WR_IMPACT_FLAT = 0, WR_IMPACT_JOINT = 1, WR_IMPACT_DIP = 2 } wr_impact_kind;

typedef struct wr_impact {
    int kind;                       /* wr_impact_kind */
    wr_flat flat;                   /* flats: kind, length, depth, wheel radius (speed and
                                       t_centre are set from this struct's) */
    wr_joint joint;                 /* joints; also a dipped joint's step when dip_with_joint */
    wr_dip dip;
    int dip_with_joint;             /* WR_IMPACT_DIP: add the joint's step at the dip's centre */
    double speed_m_s;               /* V */
    double joint_density_per_100m;  /* joints and dips: passages per 100 m (default 1) */
} wr_impact;

/* new 50 mm flat, R = 0.46 m, 2 mm step down with 5 mm gap, 1 mm x 0.6 m dip, 20 m/s, 1 per
 * 100 m. */
WR_API void wr_impact_default(wr_impact *imp);
WR_API int wr_impact_check(const wr_impact *imp, wr_error *err);

/* The impact as the options of `wrsim impact` give it (the CLI and wr_api_impact fill it; NAN or
 * NULL: not given). Exactly one of flat_m, joint, dip (joint with dip: a dipped joint with a
 * step at its centre). */
typedef struct wr_impact_options {
    double flat_m;                  /* --flat L: a wheel flat of length L in m */
    int rounded;                    /* --rounded: the flat is rounded (1 - cos) */
    double depth_m;                 /* --depth: a rounded flat's depth in m (> 0; NAN: that of
                                       a new flat of length L/sqrt 2) */
    const char *joint;              /* --joint step:H[:GAP] (lengths with units; GAP 5 mm) */
    const char *dip;                /* --dip D:L (depth and length with units) */
    double joint_density_per_100m;  /* --joint-density (joints and dips; NAN: 1 per 100 m) */
    double wheel_radius_m;          /* --wheel-radius R in m (default 0.46) */
    double speed_m_s;               /* --speed V in m/s (required) */
} wr_impact_options;

/* No impact, R = 0.46 m, nothing else given (NAN, NULL, 0). */
WR_API void wr_impact_options_default(wr_impact_options *o);
/* The impact of the options into *imp (from wr_impact_default), checked by wr_impact_check:
 * WR_EINVAL naming the option, its value and unit when none or two kinds are given, when
 * --joint-density comes with a flat, the speed is missing, --rounded / --depth come without a
 * flat or --depth without --rounded or not positive, or a spec does not parse
 * (wr_impact_parse). */
WR_API int wr_impact_from_options(const wr_impact_options *o, wr_impact *imp, wr_error *err);
/* The specs `--joint step:H[:GAP]` and `--dip D:L` (either NULL) into *imp: H (> 0 a step down,
 * < 0 up) and the optional GAP, D and L, each a length with an optional unit suffix
 * (wrsim/units.h: "2mm", "-1mm", "0.6m"). joint alone: kind WR_IMPACT_JOINT (GAP, when
 * given, replaces imp->joint.gap_m); dip: WR_IMPACT_DIP, dip_with_joint when joint is given
 * too. Values are not range-checked here (wr_impact_check does). WR_EINVAL naming the option
 * and its value ("--joint 2mm: expected step:H[:GAP], ..."). */
WR_API int wr_impact_parse(const char *joint, const char *dip, wr_impact *imp, wr_error *err);
/* The impact in words ("new 50 mm wheel flat", "step joint +2 mm, gap 5 mm", "dipped joint
 * 1 mm over 0.6 m with a +1 mm step"), and the description of its result row and JSON,
 * "wrsim impact: <words>, <V> km/h, <W> kN" (W the run's load in N). Truncated to n bytes. */
WR_API void wr_impact_describe(const wr_impact *imp, char *buf, size_t n);
WR_API void wr_impact_description(const wr_impact *imp, double load_N, char *buf, size_t n);

WR_API double wr_joint_profile_m(const wr_joint *j, double x_m);
WR_API double wr_dip_profile_m(const wr_dip *d, double x_m);
/* The input z(x) of the impact at rolling distance x from its start (flats: from the flat's
 * centre), one passage (no repetition). */
WR_API double wr_impact_profile_m(const wr_impact *imp, double x_m);

typedef struct wr_impact_params {
    wr_sim_params sim;   /* wheel mass, load; sim.dt_s is the largest step */
    double lead_s;       /* time from the start (static equilibrium) to the first deviation of
                            the profile (default 0.02 s) */
    double tail_s;       /* simulated time after the profile ends (default 0.1 s: the slowest
                            coupled mode, ~90 1/s, decays by e^-9) */
    double df_Hz;        /* spectral resolution of the zero-padded DFT (default 0.5 Hz) */
    double fmax_Hz;      /* top frequency band computed (nominal, default 10 kHz) */
} wr_impact_params;

WR_API void wr_impact_params_default(wr_impact_params *p); /* 600 kg, 25 kN, dt 0.2 s/20480 */

typedef struct wr_impact_result {
    double speed_m_s, load_N;
    double rate_per_s;              /* passages per second */
    double density_per_100m;        /* impacts per 100 m (flats: 100 m / (2 pi R)) */
    double max_force_N, min_force_N, max_force_over_load;
    double loss_of_contact_s;       /* one passage */
    size_t separations;
    double dt_s;
    /* the 24 CNOSSOS frequency bands (up to fmax; NAN above) */
    double f_nominal_Hz[WR_CNOSSOS_NFREQ];
    double energy_N2s[WR_CNOSSOS_NFREQ];        /* per passage: int_band |F(f)|^2 df, one-sided */
    double force_level_dB[WR_CNOSSOS_NFREQ];    /* 10 lg(rate E / 1 N^2), dB re 1 N */
    double transfer_dB[WR_CNOSSOS_NFREQ];       /* 10 lg <|1/(a_W + a_C + a_R)|^2>_band, dB re 1 N/m */
    double roughness_eq_dB[WR_CNOSSOS_NFREQ];   /* equivalent roughness at the density, dB re 1 um */
    /* the 35 CNOSSOS wavelength bands, from the force in their image bands [V/lambda_hi,
     * V/lambda_lo]; for ONE impact per 100 m (the impact table's convention; add
     * 10 lg(density) for the density, as the Directive does) */
    double roughness_eq_lambda_dB[WR_CNOSSOS_NLAMBDA];
    int lambda_computed[WR_CNOSSOS_NLAMBDA];    /* 1: image band inside 50 Hz .. fmax band
                                                   edges; 0: value held from the nearest */
} wr_impact_result;

/* Simulate one passage from static equilibrium with law (normally the separating Hertz law),
 * and form the spectra and the equivalent roughness; alpha_R is the rail receptance of the same
 * track (required). contact_filter_dB (35 values or NULL): subtracted from the wavelength-band
 * equivalent roughness, so that a CNOSSOS implementation applying that A_3 to the impact row
 * gets the simulated (point-contact) force back. The step is the smaller of p->sim.dt_s and the
 * time to roll 1/200 of the impact's length scale (flat length, sqrt(2 R |h|) + g, dip length).
 * Allocates its buffers; WR_ENOMEM if that fails. */
WR_API int wr_impact_run(const wr_impact_params *p, const wr_impact *imp, const wr_contact *law,
                  const wr_track_ops *track, wr_receptance_fn alpha_R, const void *alpha_ctx,
                  const double *contact_filter_dB, wr_impact_result *res, wr_error *err);

/* The impact study on a model (src/model/model_impact.c; `wrsim impact`): wr_impact_run with
 * the model's law (linear: its tangent about the load; 0: the model's law, Hertz, which may
 * separate), track and eq. (1) receptance, and its wheel mass and load; of p only the step
 * p->sim.dt_s, lead, tail, df and fmax are read. One rigid wheel that does not move (WR_EINVAL
 * naming the model otherwise). Errors as wr_impact_run's. The model is only read. */
WR_API int wr_model_impact_run(const wr_model *m, int linear, const wr_impact_params *p,
                               const wr_impact *imp, const double *contact_filter_dB,
                               wr_impact_result *r, wr_error *err);

/* The result as an impact-roughness row (table WR_CNOSSOS_IMPACT_ROUGHNESS): the wavelength
 * values, JoinDensity = density_per_100m, the description given. */
WR_API void wr_impact_to_cnossos_row(const wr_impact_result *r, int id, const char *description,
                              wr_cnossos_row *row);

#ifdef __cplusplus
}
#endif
#endif
