/*
 * wrsim/track.h: vertical rail receptance models (model.md sections 2 and 3; docs/track.md).
 *
 * Conventions: harmonic time dependence e^{+i omega t}; a receptance alpha = w/F in m/N with
 * w the rail deflection and F the vertical force, both positive downward. Frequencies f_Hz
 * are in Hz (omega = 2 pi f). Damping of every element is k* = k (1 + i eta) + i omega c,
 * i.e. a hysteretic loss factor eta (the TM 852 default) and/or a viscous coefficient c; set
 * the one you do not want to zero. The rail has a loss factor, applied as E(1 + i eta_r) and
 * G(1 + i eta_r), and optionally a viscous damping c_r per metre (a force c_r dw/dt per
 * metre, added to the foundation stiffness as i omega c_r).
 *
 * Models:
 *   - continuous: an infinite Timoshenko (default) or Euler-Bernoulli rail on a continuous
 *     one-layer (pad on rigid base) or two-layer (pad - sleeper mass - ballast) foundation,
 *     exact point and transfer receptance (model.md 2.4, 2.5); per-metre parameters.
 *   - discrete, method B: identical supports at every x = n d, n in Z; exact periodic
 *     (lattice-sum) formula with an adaptive trapezoid rule in the wavenumber q whose
 *     convergence is verified (model.md 3.2); per-sleeper parameters.
 *   - finite, method A: any finite set of supports (irregular spacing, per-sleeper
 *     properties) on an infinite free rail; dense complex solve per frequency (model.md 3.1).
 *   - rational: a fitted wr_tf (TM 852 eq. 3).
 * wr_track_model / wr_track_receptance wrap all four behind one call.
 *
 * Per-sleeper values from per-metre values (sleeper spacing d): K = k d, C = c d, M = m d;
 * loss factors are unchanged (wr_support_from_foundation).
 *
 * Thread safety: the continuous and discrete receptances, the defaults and checks are pure:
 * safe from any thread. A wr_finite_track holds its work space: one handle per thread (and so
 * for a wr_track_model of kind WR_TRACK_FINITE). CSV load/save are safe for distinct paths.
 */
#ifndef WRSIM_TRACK_H
#define WRSIM_TRACK_H

#include "wrsim/common.h"
#include "wrsim/lti.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wr_beam_theory { WR_BEAM_TIMOSHENKO = 0, WR_BEAM_EULER_BERNOULLI = 1 } wr_beam_theory;

/* Rail section and material. */
typedef struct wr_rail {
    wr_beam_theory beam;
    double E_Pa;        /* Young's modulus */
    double G_Pa;        /* shear modulus (Timoshenko only) */
    double rho_kg_m3;   /* density */
    double eta;         /* rail loss factor */
    double A_m2;        /* cross-section area */
    double I_m4;        /* second moment of area, vertical bending */
    double kappa;       /* shear coefficient (Timoshenko only) */
    double m_kg_m;      /* mass per metre; 0: rho_kg_m3 * A_m2 (rotary inertia stays rho I) */
    double c_N_s_m2;    /* viscous damping per metre of rail (force c dw/dt per metre), 0 */
} wr_rail;

/* TM 852 Table 1 rail (UIC60 section, Timoshenko, eta = 0.01, m_kg_m = c_N_s_m2 = 0). */
WR_API void wr_rail_default(wr_rail *rail);

/* A named section: "TM852" (Table 1), "UIC60", "60E1", "UIC54", "54E1" (case-insensitive).
 * Steel E = 2.1e11 Pa, G = 0.81e11 Pa, rho = 7850 kg/m^3, kappa = 0.4, eta = 0.01 except for
 * "TM852" which has Table 1's G = 0.77e11 Pa. Sources in docs/track.md. */
WR_API int wr_rail_section(const char *name, wr_rail *rail, wr_error *err);
WR_API int wr_rail_check(const wr_rail *rail, wr_error *err);
/* The rail's mass per metre rho A in kg/m: m_kg_m when given (> 0), else rho_kg_m3 * A_m2
 * (the rotary inertia stays rho I). */
WR_API double wr_rail_mass_kg_m(const wr_rail *rail);

/* Pinned-pinned frequency of the free rail for bay length d_m: the lowest root of
 * rhoA rhoI w^4 - [k^2 (kGA rhoI + EI rhoA) + rhoA kGA] w^2 + EI kGA k^4 = 0, k = pi/d
 * (model.md 3.4; Euler-Bernoulli: w = k^2 sqrt(EI/rhoA)). Lossless moduli. */
WR_API int wr_rail_pinned_pinned_Hz(const wr_rail *rail, double d_m, double *f_Hz, wr_error *err);

/* Causal support damping (src/track/causal.c, docs/track.md "Causal support damping"). A
 * layer's hysteretic K (1 + i eta) is not causal; with damping = WR_DAMPING_CAUSAL each
 * layer is instead the passive relaxation (generalised Maxwell) model
 *     k(omega) = K [a0 + sum_j a_j i omega tau_j / (1 + i omega tau_j)] + i omega C,
 * a0, a_j >= 0 fitted once per loss factor to K (1 + i eta) over each layer's band below. Every frequency-domain model (continuous, discrete, finite, periodic)
 * and the ring track's time domain use the same k(omega), so the ring is exact to it. */
typedef enum wr_damping {
    WR_DAMPING_HYSTERETIC = 0, /* K (1 + i eta): TM 852, the default */
    WR_DAMPING_CAUSAL = 1      /* the relaxation model of K (1 + i eta) */
} wr_damping;
#define WR_CAUSAL_TERMS 8
/* Each layer's band (its loss factor held there) and reference frequency (Re k = K there):
 * the pad over the whole band of rolling noise, the ballast where it matters (below the
 * sleeper mass's isolation); measured in docs/track.md "Causal support damping". */
#define WR_CAUSAL_PAD_FMIN_HZ 10.0
#define WR_CAUSAL_PAD_FMAX_HZ 5000.0
#define WR_CAUSAL_PAD_FREF_HZ 500.0
#define WR_CAUSAL_BALLAST_FMIN_HZ 10.0
#define WR_CAUSAL_BALLAST_FMAX_HZ 5000.0
#define WR_CAUSAL_BALLAST_FREF_HZ 100.0
typedef struct wr_causal_layer {
    double eta;                      /* the loss factor it stands for */
    double f_ref_Hz;                 /* where Re k = K */
    int n;                           /* branches (0 for eta = 0) */
    double a0;                       /* static stiffness / K */
    double a[WR_CAUSAL_TERMS];       /* branch stiffnesses / K */
    double tau_s[WR_CAUSAL_TERMS];   /* relaxation times (s) */
} wr_causal_layer;
/* The relaxation model of a layer of loss factor eta (0..2) held over fmin_Hz..fmax_Hz, with
 * Re k = K at f_ref_Hz: WR_EINVAL (named) for bad values or no positive static stiffness. */
WR_API int wr_causal_layer_fit(double eta, double fmin_Hz, double fmax_Hz, double f_ref_Hz,
                               wr_causal_layer *cl, wr_error *err);
/* The layer wrsim uses for a pad (ballast = 0) or a ballast (1) with WR_DAMPING_CAUSAL. */
WR_API int wr_causal_layer_default(int ballast, double eta, wr_causal_layer *cl,
                                   wr_error *err);
/* k(omega) / K of the fitted layer (dimensionless). */
WR_API wr_complex wr_causal_layer_eval(const wr_causal_layer *cl, double omega_rad_s);

/* Continuous foundation, per metre of rail. layers = 1: pad on a rigid base (only the pad
 * fields are used); layers = 2: pad, sleeper mass, ballast (model.md 2.1). */
typedef struct wr_foundation {
    int layers;
    double k_pad_N_m2, eta_pad, c_pad_N_s_m2;
    double m_sleeper_kg_m;
    double k_ballast_N_m2, eta_ballast, c_ballast_N_s_m2;
    int damping;                     /* wr_damping of both layers (0: hysteretic) */
} wr_foundation;

/* Discrete support, per (half-)sleeper, same layout in N/m, N s/m and kg. */
typedef struct wr_support {
    int layers;
    double K_pad_N_m, eta_pad, C_pad_N_s_m;
    double M_sleeper_kg;
    double K_ballast_N_m, eta_ballast, C_ballast_N_s_m;
    int damping;                     /* wr_damping of both layers (0: hysteretic) */
} wr_support;

WR_API void wr_foundation_default(wr_foundation *fdn); /* Table 1, per metre, two layers */
WR_API void wr_support_default(wr_support *sup);       /* Table 1 x d = 0.6 m, per sleeper */
WR_API int wr_foundation_check(const wr_foundation *fdn, wr_error *err);
WR_API int wr_support_check(const wr_support *sup, wr_error *err);
/* Per-sleeper values of a per-metre foundation for sleeper spacing d_m (x d). */
WR_API int wr_support_from_foundation(const wr_foundation *fdn, double d_m, wr_support *sup,
                               wr_error *err);

/* Foundation stiffness per metre s(omega) in N/m^2 and support stiffness K_s(omega) in N/m. */
WR_API wr_complex wr_foundation_stiffness(const wr_foundation *fdn, double f_Hz);
WR_API wr_complex wr_support_stiffness(const wr_support *sup, double f_Hz);

/* ---- continuous support (model.md 2) ---- */
typedef struct wr_track_continuous {
    wr_rail rail;
    wr_foundation foundation;
} wr_track_continuous;

WR_API void wr_track_continuous_default(wr_track_continuous *tc);
WR_API int wr_track_continuous_check(const wr_track_continuous *tc, wr_error *err);
/* alpha(x) = w(x)/F for a force at 0, response at x_m (point receptance for x_m = 0). */
WR_API int wr_track_continuous_receptance(const wr_track_continuous *tc, double x_m, double f_Hz,
                                   wr_complex *alpha_m_N, wr_error *err);

/* ---- discrete periodic support, method B (model.md 3.2) ---- */
typedef struct wr_track_discrete {
    wr_rail rail;
    wr_support support;
    double d_m;           /* sleeper spacing */
    double rel_tol;       /* quadrature: stop when two successive doublings agree to this */
    int max_q_points;     /* cap on trapezoid points over [0, pi/d]; WR_ECONVERGE beyond */
} wr_track_discrete;

WR_API void wr_track_discrete_default(wr_track_discrete *td); /* Table 1, d = 0.6 m, tol 1e-9 */
WR_API int wr_track_discrete_check(const wr_track_discrete *td, wr_error *err);
/* Point receptance for a force at x_m (reduced modulo d; 0 = above a sleeper, d/2 =
 * mid-span). q_points (may be NULL) receives the number of trapezoid points used. */
WR_API int wr_track_discrete_receptance(const wr_track_discrete *td, double x_m, double f_Hz,
                                 wr_complex *alpha_m_N, int *q_points, wr_error *err);

/* ---- finite set of supports, method A (model.md 3.1) ---- */
typedef struct wr_finite_track_params {
    wr_rail rail;
    int n_supports;
    const double *x_m;           /* support positions, strictly increasing (copied) */
    const wr_support *supports;  /* n_supports entries (copied), or NULL: all = support */
    wr_support support;
} wr_finite_track_params;

typedef struct wr_finite_track wr_finite_track; /* opaque; holds the work space */

/* Regular layout helper: x_m[i] = (i - n_half) d_m for i = 0..2 n_half (x_m must hold
 * 2 n_half + 1 values). */
WR_API int wr_finite_track_regular(int n_half, double d_m, double *x_m, wr_error *err);
WR_API int wr_finite_track_create(const wr_finite_track_params *p, wr_finite_track **out,
                           wr_error *err);
WR_API void wr_finite_track_destroy(wr_finite_track *ft);
/* Transfer receptance: response at x_resp_m for a force at x_force_m (equal: point). */
WR_API int wr_finite_track_receptance(wr_finite_track *ft, double x_force_m, double x_resp_m,
                               double f_Hz, wr_complex *alpha_m_N, wr_error *err);
/* The infinite discrete track of the same rail and supports (td, its quadrature defaults):
 * WR_OK when the n >= 2 supports are identical (one wr_support), equally spaced (within 1e-9
 * of the spacing) and at whole spacings from x = 0, else WR_EINVAL saying which (err may be
 * NULL). The ring track carries
 * the finite track as this, within its measured truncation (docs/multibody.md). */
WR_API int wr_finite_track_as_discrete(const wr_finite_track *ft, wr_track_discrete *td,
                                       wr_error *err);
WR_API int wr_finite_track_n_supports(const wr_finite_track *ft);

/* ---- generic model ---- */
typedef enum wr_track_kind {
    WR_TRACK_CONTINUOUS = 0,
    WR_TRACK_DISCRETE = 1, /* method B */
    WR_TRACK_FINITE = 2,   /* method A, through a caller-owned handle */
    WR_TRACK_RATIONAL = 3  /* H(i omega) of a wr_tf */
} wr_track_kind;

typedef struct wr_track_model {
    wr_track_kind kind;
    double x_m; /* continuous: transfer distance; discrete/finite: force position */
    wr_track_continuous continuous;
    wr_track_discrete discrete;
    wr_finite_track *finite; /* borrowed, not owned; used for WR_TRACK_FINITE */
    wr_tf tf;
} wr_track_model;

/* Table 1 defaults for every sub-model, Table 2 for tf; x_m = 0 (discrete: d/2 is set
 * for WR_TRACK_DISCRETE, i.e. mid-span). */
WR_API void wr_track_model_default(wr_track_model *tm, wr_track_kind kind);
WR_API int wr_track_model_check(const wr_track_model *tm, wr_error *err);
/* The sleeper spacing d (m) of a track whose contact passes sleepers: the discrete track's, a
 * regular finite track's (wr_finite_track_as_discrete); 0 for any other. */
WR_API double wr_track_model_sleeper_spacing_m(const wr_track_model *tm);
WR_API int wr_track_receptance(const wr_track_model *tm, double f_Hz, wr_complex *alpha_m_N,
                        wr_error *err);

/* Frequency grids over fmin_Hz..fmax_Hz: n points log- or lin-spaced (both ends included,
 * n >= 2, 0 < fmin < fmax), or the exact 1/3-octave centres from the band nearest fmin to the
 * band nearest fmax (at most n). *count (may be NULL for log and lin) receives the number. */
typedef enum wr_freq_spacing { WR_FREQ_LOG = 0, WR_FREQ_LIN = 1, WR_FREQ_THIRDS = 2 } wr_freq_spacing;
WR_API int wr_freq_grid(wr_freq_spacing spacing, double fmin_Hz, double fmax_Hz, int n,
                        double *f_Hz, int *count, wr_error *err);
/* The receptance at n given frequencies f_Hz (n >= 1, any order). */
WR_API int wr_track_sample(const wr_track_model *tm, int n, const double *f_Hz,
                    wr_complex *alpha_m_N, wr_error *err);
/* n log-spaced points fmin..fmax (both included, n >= 2) and the receptance there. */
WR_API int wr_track_sample_log(const wr_track_model *tm, double fmin_Hz, double fmax_Hz, int n,
                        double *f_Hz, wr_complex *alpha_m_N, wr_error *err);
/* Exact 1/3-octave centres from the band nearest fmin to the band nearest fmax; *count
 * receives the number of bands (an error if > max_points). */
WR_API int wr_track_sample_bands(const wr_track_model *tm, double fmin_Hz, double fmax_Hz,
                          int max_points, double *f_Hz, wr_complex *alpha_m_N, int *count,
                          wr_error *err);

/* ---- frequency lists ---- */
#define WR_FREQ_LIST_MAX 1000000    /* rows */
/* CSV with a header row holding a column f_Hz (other columns ignored), then frequencies in
 * Hz, finite, > 0, strictly increasing. *f_Hz is allocated (the caller frees it), *n >= 1.
 * WR_EIO if unreadable; WR_EFORMAT naming path:line otherwise (also for more than
 * WR_FREQ_LIST_MAX rows and the limits of wrsim's text readers: 4095 characters per line,
 * 10 million lines, 1 GiB, no NUL bytes; docs/bad-input.md). */
WR_API int wr_freq_list_load_csv(const char *path, double **f_Hz, int *n, wr_error *err);

/* ---- measured receptance ---- */
typedef struct wr_receptance {
    int n;
    double *f_Hz;              /* strictly increasing, > 0 */
    wr_complex *alpha_m_N;
} wr_receptance;

/* CSV: one header line, then "f_Hz,re_m_N,im_m_N" per line. WR_EIO if unreadable,
 * WR_EFORMAT (with the line number) if empty, non-numeric, non-finite or not strictly
 * increasing in f. The result is owned by the caller: wr_receptance_destroy. */
WR_API int wr_receptance_load_csv(const char *path, wr_receptance **out, wr_error *err);
/* Atomic write (temporary file, then rename) of the same format. */
WR_API int wr_receptance_save_csv(const char *path, int n, const double *f_Hz,
                           const wr_complex *alpha_m_N, wr_error *err);
WR_API void wr_receptance_destroy(wr_receptance *r);

#ifdef __cplusplus
}
#endif
#endif
