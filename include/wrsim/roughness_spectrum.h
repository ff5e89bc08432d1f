/*
 * wrsim/roughness_spectrum.h: roughness spectra as data, their 1/3-octave band spectra,
 * spectrum expressions ("wheel+rail+filter") and the contact filter (module spectra;
 * model.md sections 5 and 6; docs/roughness.md). The time-series side (synthesis, loaded
 * series) is in wrsim/roughness.h, which includes this header.
 *
 * Levels are band r.m.s. roughness in dB re 1 um: L = 20 log10(r_rms / 1e-6 m) (EN 15610).
 * Inside the library everything is SI (m, Hz, m/s); names at the boundary carry units.
 *
 * Ownership: a wr_rough_spectrum returned through an `out` pointer is owned by the caller and
 * freed by wr_rough_spectrum_destroy; destroy(NULL) is a no-op. Band spectra
 * (wr_band_spectrum) are plain values with a fixed capacity (WR_MAX_BANDS) and need no freeing.
 *
 * Thread safety: every function keeps no state and is safe from any thread for distinct
 * outputs. wr_rough_builtin_path (and everything that looks up built-in names) reads
 * $WRSIM_DATA: do not setenv() it while other threads call it.
 */
#ifndef WRSIM_ROUGHNESS_SPECTRUM_H
#define WRSIM_ROUGHNESS_SPECTRUM_H

#include <stddef.h>

#include "wrsim/bands.h"
#include "wrsim/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------- */
/* Spectra as data                                                                           */
/* ---------------------------------------------------------------------------------------- */

typedef enum wr_rough_domain {
    WR_ROUGH_WAVELENGTH = 0, /* x = wavelength in m   (CSV header wavelength_m,level_dB_re_1um) */
    WR_ROUGH_FREQUENCY = 1   /* x = frequency in Hz   (CSV header f_Hz,level_dB_re_1um) */
} wr_rough_domain;

/* A tabulated roughness spectrum (points are band labels with band levels). */
typedef struct wr_rough_spectrum {
    int domain;              /* wr_rough_domain */
    size_t n;                /* number of points, >= 1 */
    double *x;               /* n abscissae, strictly ascending (m or Hz), owned */
    double *level_dB_re_1um; /* n band levels, owned */
    double speed_m_s;        /* from a "# speed_m_s: V" comment line, else NAN */
    int is_filter;           /* 1 if the second column is "filter_dB": a level change (dB) to
                                add to a roughness level, e.g. a CNOSSOS contact filter */
    char name[64];           /* file name without directory and ".csv" */
} wr_rough_spectrum;

/* Read a spectrum CSV: lines starting with '#' (and blank lines) are comments; the first
 * other line is the header, exactly "wavelength_m,level_dB_re_1um" or
 * "f_Hz,level_dB_re_1um" (or "...,filter_dB" for a filter, which sets is_filter); then one "x,level" pair per line. The abscissae must be finite,
 * positive and strictly monotonic (ascending or descending; stored ascending). Errors:
 * WR_EIO (cannot open), WR_EFORMAT (bad header, non-numeric/non-finite value, unsorted or
 * duplicate abscissa, no data) with the line number and the offending text in err. */
WR_API int wr_rough_spectrum_load(const char *path, wr_rough_spectrum **out, wr_error *err);
WR_API void wr_rough_spectrum_destroy(wr_rough_spectrum *s);

/* Built-in names: "tread-braked", "intermediate", "corrugated", "extreme" (TM 852 Fig. 11,
 * RECONSTRUCTED per model.md 5.4, frequency domain), "iso3095", "cnossos-cast-iron",
 * "cnossos-composite", "cnossos-disc", "cnossos-rail" (wavelength domain), and the CNOSSOS
 * Table G-3 contact filters "cnossos-filter-25kN-920mm", "cnossos-filter-50kN-920mm"
 * (wavelength domain, is_filter = 1). */
extern WR_API const char *const wr_rough_builtin_names[];
#define WR_ROUGH_NBUILTIN 11

/* The data directory: data_dir if not NULL/empty, else $WRSIM_DATA, else the installed
 * share/wrsim (if it holds roughness/), else the source tree's data/ (compile-time
 * WRSIM_DATA_DIR). Spectrum files live in <dir>/roughness/<name>.csv. Writes the path of the
 * built-in spectrum name into path (WR_EINVAL for an unknown name or a too-small buffer). */
WR_API int wr_rough_builtin_path(const char *name, const char *data_dir, char *path, size_t path_size,
                          wr_error *err);
/* wr_rough_builtin_path + wr_rough_spectrum_load; also "cnossos-rail:<id>" and
 * "cnossos-wheel:<id>", a row of the CNOSSOS-EU rail or wheel roughness table
 * (data/cnossos-eu/, wrsim/noise.h wr_cnossos_row_load) as a wavelength spectrum at its 35
 * nominal wavelengths (the vocabulary `wrsim emission` uses, cnossos:<id>, here by table). */
WR_API int wr_rough_spectrum_builtin(const char *name, const char *data_dir, wr_rough_spectrum **out,
                              wr_error *err);

/* ---------------------------------------------------------------------------------------- */
/* 1/3-octave frequency-band spectra                                                         */
/* ---------------------------------------------------------------------------------------- */

/* Levels in consecutive fractional-octave frequency bands. */
typedef struct wr_band_spectrum {
    wr_band_set bands;
    double level_dB[WR_MAX_BANDS]; /* level_dB[b] in bands.band[b]; dB re 1 um for roughness */
} wr_band_spectrum;

/* The spectrum s in the 1/3-octave bands with nominal centres fmin_Hz..fmax_Hz (e.g. 50..5000).
 * Wavelength domain: band b takes L(lambda_b), lambda_b = speed / f_centre(b) (f = V/lambda),
 *   L interpolated linearly in log lambda between the tabulated points.
 * Frequency domain (speed ignored, may be 0): a tabulated point within 2 % of the band's exact
 *   centre (i.e. a nominal label) gives the level directly; otherwise L is interpolated
 *   linearly in log f.
 * Outside the tabulated range the end level is held (constant extrapolation); the number of
 * bands that needed it goes to *n_extrapolated if not NULL. The bands are those of
 * wr_band_set_thirds (WR_EINVAL for more than WR_MAX_BANDS). */
WR_API int wr_rough_to_bands(const wr_rough_spectrum *s, double speed_m_s, double fmin_Hz,
                      double fmax_Hz, wr_band_spectrum *out, int *n_extrapolated,
                      wr_error *err);

/* Incoherent (energy) sum, band by band: L = 10 log10(10^(La/10) + 10^(Lb/10)) (model.md 5.1).
 * a and b must have the same bands; out may alias a or b. */
WR_API int wr_band_spectrum_energy_sum(const wr_band_spectrum *a, const wr_band_spectrum *b,
                                wr_band_spectrum *out, wr_error *err);

/* s->level_dB[b] += d->level_dB[b] (apply a filter converted with wr_rough_to_bands at the
 * same speed); the bands must match. */
WR_API int wr_band_spectrum_add_dB(wr_band_spectrum *s, const wr_band_spectrum *d, wr_error *err);

/* r.m.s. over the bands whose NOMINAL centre lies in [fmin_Hz, fmax_Hz]:
 * r_rms = 1e-6 m * sqrt(sum_b 10^(L_b/10)). WR_EINVAL if no band is selected. */
WR_API int wr_band_spectrum_rms(const wr_band_spectrum *s, double fmin_Hz, double fmax_Hz,
                         double *rms_m, wr_error *err);

/* Band levels beyond +-WR_ROUGHNESS_MAX_LEVEL_DB (dB re 1 um) are not a roughness: +200 dB is
 * an r.m.s. of 1e4 m, -200 dB one of 1e-16 m. */
#define WR_ROUGHNESS_MAX_LEVEL_DB 200.0

/* Validity of a roughness band spectrum: every level finite and within
 * +-WR_ROUGHNESS_MAX_LEVEL_DB dB re 1 um. WR_EINVAL naming the first bad band (nominal Hz) and
 * its level otherwise. */
WR_API int wr_band_spectrum_check(const wr_band_spectrum *s, wr_error *err);

/* ---------------------------------------------------------------------------------------- */
/* Contact filter (model.md 6; optional, TM 852 applies none)                               */
/* ---------------------------------------------------------------------------------------- */

typedef struct wr_hertz_patch_params {
    double load_N;      /* W. Default 25 kN */
    double E_Pa;        /* Young's modulus of wheel and rail. Default 2.1e11 Pa */
    double poisson;     /* Default 0.3 */
    double R_x_m;       /* longitudinal radius (wheel rolling radius). Default 0.46 m */
    double R_y_m;       /* lateral radius (rail crown). Default 0.30 m */
} wr_hertz_patch_params;

WR_API void wr_hertz_patch_params_default(wr_hertz_patch_params *p);

/* Hertz contact patch: c = (3 W R_e / (4 E*))^(1/3), R_e = sqrt(R_x R_y), E* = E/(2(1-nu^2));
 * a = c (R_x/R_y)^(1/3) (longitudinal half-length), b = c^2/a. Any output may be NULL. */
WR_API int wr_hertz_patch(const wr_hertz_patch_params *p, double *a_m, double *b_m, double *c_m,
                   wr_error *err);

/* Band-averaged 1-D Hertz filter in dB for the band [lower_Hz, upper_Hz) at speed V:
 *   10 log10( (1/ln(k2/k1)) int_{k1}^{k2} |2 J1(k a)/(k a)|^2 d ln k ),  k = 2 pi f / V. */
WR_API int wr_contact_filter_band_dB(double lower_Hz, double upper_Hz, double speed_m_s,
                              double a_m, double *filter_dB, wr_error *err);

/* Apply the band-averaged 1-D filter to every band of s (in place). */
WR_API int wr_contact_filter_apply(wr_band_spectrum *s, double speed_m_s, double a_m, wr_error *err);

/* The roughness a wheel under load W feels at speed V (model.md 6): the Hertz patch
 * half-length a(W) of wr_hertz_patch with the default steel and radii
 * (wr_hertz_patch_params_default: E 210 GPa, nu 0.3, R_x 0.46 m, R_y 0.30 m) and load_N, then
 * wr_contact_filter_apply(s, speed_m_s, a) in place. a_m (may be NULL) gets a in m.
 * WR_EINVAL for a load or speed that is not positive (s unchanged). */
WR_API int wr_contact_filter_hertz_load(wr_band_spectrum *s, double load_N, double speed_m_s,
                                        double *a_m, wr_error *err);

/* ---------------------------------------------------------------------------------------- */
/* Spectrum expressions                                                                      */
/* ---------------------------------------------------------------------------------------- */

/* Resolve a spectrum expression to 1/3-octave frequency bands fmin..fmax (nominal): a built-in
 * name or a CSV file (a term containing '/' or ending in ".csv" is a path), or several (at most
 * 8) joined by '+': roughness terms (e.g. a wheel and a rail spectrum, "cnossos-disc+iso3095")
 * combine by energy sum, filter terms (filter_dB files such as "cnossos-filter-50kN-920mm") are
 * then added in dB; an expression of filters only is refused. Wavelength-domain terms are
 * mapped at speed_m_s, or (NAN) at the speed their files state (they must agree; a
 * wavelength-domain term needs one); a given speed must be positive and is refused when no
 * term uses it. info (may be NULL) gets the name (the file's for one term, else the
 * expression), the speed used (NAN if none), the domain, the extrapolated-band count and, on
 * a missing speed, needs_speed = 1. */
typedef struct wr_random_spectrum_info {
    char name[64];
    double speed_m_s;
    int domain;
    int n_extrapolated;
    int needs_speed;
} wr_random_spectrum_info;

WR_API int wr_random_spectrum_bands(const char *name_or_path, const char *data_dir, double speed_m_s,
                             double fmin_Hz, double fmax_Hz, wr_band_spectrum *out,
                             wr_random_spectrum_info *info, wr_error *err);

/* 1 if a '+' term of the spectrum expression is one of TM 852's Fig. 11 spectra
 * (tread-braked, intermediate, corrugated, extreme), by name or as a file of that name
 * (directory and ".csv" dropped), which wrsim holds as reconstructions of the paper's figure,
 * not as the paper's data; 0 otherwise (other built-ins, files, NULL). */
WR_API int wr_random_spectrum_tm852(const char *name_or_expr);

/* The spectra of a study grid (`wrsim study --spectra`, wr_api_study): list is "S1,S2,.." of
 * at most WR_SPECTRUM_LIST_MAX_CHARS characters, each item an expression resolved by
 * wr_random_spectrum_bands (data_dir, speed_m_s, fmin_Hz..fmax_Hz as there) and checked by
 * wr_band_spectrum_check, into bs[i] and info[i] (room for max), their count into *n.
 * WR_EINVAL for an empty list or item ("--spectra 'a,,b': empty item in the list"), a longer
 * list or more than max items; an item's error with its status and message, followed by
 * " (give --speed M/S)" when a wavelength-domain spectrum has no speed, or "spectrum 'S': "
 * and the check's message. */
#define WR_SPECTRUM_LIST_MAX_CHARS 4095
#define WR_SPECTRUM_LIST_MAX 16 /* the spectra `wrsim study` takes */
WR_API int wr_random_spectrum_list(const char *list, const char *data_dir, double speed_m_s,
                                   double fmin_Hz, double fmax_Hz, int max, wr_band_spectrum *bs,
                                   wr_random_spectrum_info *info, int *n, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
