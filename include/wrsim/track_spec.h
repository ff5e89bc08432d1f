/*
 * wrsim/track_spec.h: the track a model runs on, built from one specification (issue #10
 * section 1): the chain exact or measured receptance -> rational fit H(s) -> state space ->
 * track operations, and the receptance eq. (1) uses, in one object, so that the model
 * integrated and the model of eq. (1) can never differ.
 *
 * A spec names its model (`model`):
 *   mdof        the rational H(s) = B(s)/A(s) of `tf` (TM 852 Table 2 by default, eq. 3);
 *   continuous  the exact continuous track (rail on a per-metre foundation, docs/track.md);
 *   discrete    the exact periodically supported track (method B, force at `position`);
 *   finite      the exact track on n_supports discrete supports (method A);
 *   FILE.json   a saved fit (wr_fit_save_tf_json);
 *   FILE.csv    a measured receptance (f_Hz,re_m_N,im_m_N; wr_receptance_load_csv).
 * Every model but mdof and FILE.json is fitted on creation over fit_fmin..fit_fmax: the exact
 * models at fit_points log-spaced frequencies, a measured CSV at its own points in the band;
 * invfreqs with m = 3, n = 4 (the paper's) for the continuous track and a CSV, vector fitting
 * with 16 poles for the discrete and finite tracks (the pinned-pinned resonance), unless
 * fit_method / fit_den / fit_num say otherwise. The fitted H(s) must be stable with a
 * positive static receptance H(0); it is realised as a state space (wr_ss_from_tf) driven
 * through wr_track_ops. Eq. (1) uses H(i omega) of the same H(s).
 *
 * Parameters are named as the CLI's options and the binding's settings (wr_track_param_name:
 * "rail", "pad-stiffness", ...); `given` records which were set (bit p for parameter p;
 * the setters set it). A parameter given that the model does not use is refused
 * (wr_track_spec_check_unused, called by wr_track_create) with a message naming the
 * parameter, the models that use it and the model chosen: nothing given is silently ignored.
 * Rail: the named section (`rail`), then each rail parameter given (rail_set's fields) over
 * it. Supports of the discrete and finite tracks: the per-metre foundation x d_m, then each
 * per-support value given (sup's fields); a quantity may be given one way only.
 *
 * Errors (every function): WR_EINVAL naming the parameter, its value and unit; WR_EIO or
 * WR_EFORMAT for an unreadable or malformed FILE.json / FILE.csv; WR_ENOMEM; WR_ENUMERIC when
 * a computation on valid input fails (a fit that gives no stable model, a receptance that does
 * not converge; the underlying message is kept).
 *
 * Thread safety: a spec is plain data; a built wr_track is read-only after creation (its ops
 * may drive any number of simulations in parallel, and any number of models may borrow it:
 * wr_model_spec.track in wrsim/model.h; a model of several wheels or a moving contact on it
 * takes its exact model, the finite track's solver work space rebuilt for each model).
 */
#ifndef WRSIM_TRACK_SPEC_H
#define WRSIM_TRACK_SPEC_H

#include "wrsim/common.h"
#include "wrsim/units.h"
#include "wrsim/fit.h"
#include "wrsim/lti.h"
#include "wrsim/sim.h"
#include "wrsim/track.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Parameters of a track spec; the order is the order refusals are checked in. */
#define WR_TRACK_MAX_POSITION_M 1000.0 /* |position| from a sleeper at most this (m) */

typedef enum wr_track_param {
    WR_TRACK_P_RAIL,              /* "rail": section name */
    WR_TRACK_P_BEAM,              /* "beam": timoshenko | euler */
    WR_TRACK_P_RAIL_E,            /* "rail-E" (Pa) ... rail_set's fields ... */
    WR_TRACK_P_RAIL_G,
    WR_TRACK_P_RAIL_DENSITY,
    WR_TRACK_P_RAIL_AREA,
    WR_TRACK_P_RAIL_I,
    WR_TRACK_P_RAIL_KAPPA,        /* "rail-shear-coefficient" */
    WR_TRACK_P_RAIL_MASS,
    WR_TRACK_P_RAIL_ETA,          /* "rail-loss-factor" */
    WR_TRACK_P_RAIL_DAMPING,
    WR_TRACK_P_SUPPORTS,          /* "supports": layers 1 | 2 */
    WR_TRACK_P_PAD_K,             /* "pad-stiffness" (N/m^2) ... fdn's fields ... */
    WR_TRACK_P_PAD_ETA,
    WR_TRACK_P_PAD_C,
    WR_TRACK_P_SLEEPER_M,
    WR_TRACK_P_BALLAST_K,
    WR_TRACK_P_BALLAST_ETA,
    WR_TRACK_P_BALLAST_C,
    WR_TRACK_P_SUPPORT_DAMPING,   /* "support-damping": hysteretic | causal (fdn.damping) */
    WR_TRACK_P_PAD_K_SUPPORT,     /* "pad-stiffness-per-support" (N/m) ... sup's fields ... */
    WR_TRACK_P_PAD_C_SUPPORT,
    WR_TRACK_P_SLEEPER_M_SUPPORT,
    WR_TRACK_P_BALLAST_K_SUPPORT,
    WR_TRACK_P_BALLAST_C_SUPPORT,
    WR_TRACK_P_SPACING,           /* "sleeper-spacing" d_m */
    WR_TRACK_P_POSITION,          /* "position": midspan | sleeper | X m from a sleeper */
    WR_TRACK_P_N_SUPPORTS,        /* "n-supports" */
    WR_TRACK_P_FIT_METHOD,        /* "fit-method": invfreqs | vf */
    WR_TRACK_P_FIT_NUM,
    WR_TRACK_P_FIT_DEN,
    WR_TRACK_P_FIT_FMIN,
    WR_TRACK_P_FIT_FMAX,
    WR_TRACK_P_FIT_POINTS,
    WR_TRACK_P_TRACK_A,           /* "track-a": denominator of H(s) (mdof) */
    WR_TRACK_P_TRACK_B,           /* "track-b": numerator of H(s) (mdof) */
    WR_TRACK_P_COUNT
} wr_track_param;

/* Which models use a parameter (wr_track_param_uses) and the class of a model name. */
enum {
    WR_TRACK_USE_MDOF = 1,
    WR_TRACK_USE_CONTINUOUS = 2,
    WR_TRACK_USE_DISCRETE = 4,
    WR_TRACK_USE_FINITE = 8,
    WR_TRACK_USE_MEASURED = 16, /* FILE.csv */
    WR_TRACK_USE_SAVED = 32     /* FILE.json */
};

typedef enum wr_track_position {
    WR_TRACK_AT_MIDSPAN = 0, /* x = d/2 (default) */
    WR_TRACK_AT_SLEEPER = 1, /* x = 0 */
    WR_TRACK_AT_X = 2        /* x = position_m */
} wr_track_position;

#define WR_TRACK_FINITE_DEFAULT_SUPPORTS 201 /* method A vs B within 2e-4 (docs/track.md) */
/* A dense N x N complex solve per frequency: 2001 supports are 64 MB and ~1e10 flops per
 * frequency; method A has converged to ~1e-5 by 401 even for a lossless rail. */
#define WR_TRACK_FINITE_MAX_SUPPORTS 2001

typedef struct wr_track_spec {
    const char *model;      /* mdof | continuous | discrete | finite | FILE.json | FILE.csv
                               (borrowed; read by the calls below only) */
    wr_tf tf;               /* mdof: H(s) (Table 2 unless track-a / track-b given) */
    char rail[32];          /* rail section (wr_rail_section): TM852 (default), UIC60, ... */
    wr_beam_theory beam;    /* default Timoshenko */
    wr_rail rail_set;       /* values of the rail parameters given (the others unused) */
    int layers;             /* 1: pad on a rigid base, 2: pad-sleeper-ballast (default) */
    wr_foundation fdn;      /* per metre (Table 1) */
    wr_support sup;         /* per support: only the fields whose parameter was given */
    double d_m;             /* sleeper spacing (0.6 m) */
    wr_track_position position; /* force position in the bay (discrete, finite) */
    double position_m;      /* WR_TRACK_AT_X: m from a sleeper */
    int n_supports;         /* finite (201), centred on the force */
    int fit_method;         /* -1: default (invfreqs; vf for discrete, finite), or wr_fit_method */
    int fit_num, fit_den;   /* -1: default (n - 1; n = 4, discrete and finite 16) */
    double fit_fmin_Hz, fit_fmax_Hz; /* 50 .. 5000 Hz */
    int fit_points;         /* 300 */
    unsigned long long given; /* bit p: parameter p was given */
} wr_track_spec;

/* mdof (Table 2), every parameter at its TM 852 Table 1 default, nothing given. */
WR_API void wr_track_spec_default(wr_track_spec *s);

/* Parameter by name ("rail", "pad-stiffness", ...; -1 if none), its name, the models that
 * use it (WR_TRACK_USE_* bits), and whether a spec gave it. */
WR_API int wr_track_param_find(const char *name);
WR_API const char *wr_track_param_name(int p);
WR_API int wr_track_param_uses(int p);
/* The quantity of a numeric parameter (its unit, the suffixes its text value takes). */
WR_API wr_qty wr_track_param_qty(int p);
WR_API int wr_track_spec_given(const wr_track_spec *s, int p);
/* The WR_TRACK_USE_* class of a model name (0: unknown). */
WR_API int wr_track_model_uses(const char *model);
/* The kind a model name stands for, as the JSON "kind" and `wrsim params` print it:
 * "rational" (mdof), "saved fit" (FILE.json), "measured" (FILE.csv), else the name itself
 * (continuous, discrete, finite). */
WR_API const char *wr_track_kind_name(const char *model);

/* Set a parameter and mark it given. Numbers in SI (integers for supports, n-supports,
 * fit-num, fit-den, fit-points; position: m from a sleeper); text for rail, beam
 * (timoshenko|euler|euler-bernoulli), position (midspan|sleeper|a number in m), fit-method
 * (invfreqs|vf|vector); arrays for track-a, track-b (at most WR_TF_MAX_ORDER). Values are
 * range-checked by wr_track_create, types here. wr_track_spec_set_text also takes a number
 * as text with its unit ("583MN/m^2", "0.6m", "300"; wr_track_param_qty, wrsim/units.h). */
WR_API int wr_track_spec_set(wr_track_spec *s, const char *name, double value, wr_error *err);
WR_API int wr_track_spec_set_text(wr_track_spec *s, const char *name, const char *value,
                                  wr_error *err);
WR_API int wr_track_spec_set_array(wr_track_spec *s, const char *name, int n, const double *v,
                                   wr_error *err);

/* WR_EINVAL if a parameter given is not used by the spec's model (naming it, the models that
 * use it and the model), or one quantity is given per metre and per support, or a sleeper or
 * ballast value with one support layer, or a Timoshenko value with the Euler beam. An unknown
 * model name passes (wr_track_create names it). */
WR_API int wr_track_spec_check_unused(const wr_track_spec *s, wr_error *err);

/* The exact model named by the spec (continuous, discrete, finite; mdof: WR_TRACK_RATIONAL of
 * s->tf), refusals included. finite creates tm->finite, owned by the caller
 * (wr_finite_track_destroy). */
WR_API int wr_track_spec_exact(const wr_track_spec *s, wr_track_model *tm, wr_error *err);

/* ---- the built track ---------------------------------------------------------------------- */

typedef struct wr_track wr_track;

/* How the rational model was obtained. */
typedef struct wr_track_fit_report {
    int fitted;             /* 1: fitted on creation (exact model or CSV); 0: given or loaded */
    wr_fit_method method;   /* the fit's method */
    int points;             /* frequencies fitted */
    double fmin_Hz, fmax_Hz;
    wr_fit_result fit;      /* orders, poles, errors (rms_dB, max_dB, bands) */
} wr_track_fit_report;

WR_API int wr_track_create(const wr_track_spec *s, wr_track **out, wr_error *err);
WR_API void wr_track_destroy(wr_track *t);

/* The rational model H(s) integrated (and used by eq. 1). */
WR_API const wr_tf *wr_track_tf(const wr_track *t);
/* Its state space and the track operations over it (valid while t lives). */
WR_API const wr_ss *wr_track_ss(const wr_track *t);
WR_API const wr_track_ops *wr_track_get_ops(const wr_track *t);
/* The exact model that was fitted (continuous, discrete, finite; finite without its handle:
 * rail, support and spacing), or NULL (mdof, FILE.json, FILE.csv): what a model of several
 * wheels or a moving contact on this track runs on. */
WR_API const wr_track_model *wr_track_exact(const wr_track *t);
WR_API const wr_track_fit_report *wr_track_fit_get(const wr_track *t);
/* The rail receptance of eq. (1) at f_Hz: H(i 2 pi f) of wr_track_tf (m/N). */
WR_API wr_complex wr_track_receptance_eq1(const wr_track *t, double f_Hz);
/* The spec t was built from (its model name owned by t; valid while t lives). */
WR_API const wr_track_spec *wr_track_get_spec(const wr_track *t);
/* The track t (as built from its spec, wr_track_get_spec), as the JSON object that `wrsim harmonic --json` and `wrsim random
 * --json` print under "track_model": the model named, its kind, the exact model's rail and
 * foundation or support values (SI, unit-named keys), the fit (method, orders, band, points,
 * errors) and the coefficients a, b of H(s). Into buf (cap bytes, NUL-terminated); *len (may
 * be NULL) receives the length of the whole text without the NUL. WR_EINVAL when cap is too
 * small (buf then holds as much as fits, NUL-terminated), WR_EINVAL for t NULL, WR_ENOMEM. */
WR_API int wr_track_json(const wr_track *t, char *buf, size_t cap, size_t *len, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
