/*
 * wrsim/repro.h: the study of Wu & Thompson, ISVR TM 852 (2000), end to end, as a library
 * call: wr_repro_run recomputes every figure and table (Figs 2-15, Table 2) and judges the
 * paper's 17 quantitative claims (docs/model.md section 11), returning the data as tables
 * with unit-named columns and each claim with the paper's value, wrsim's value, the
 * tolerance and the verdict. It writes no file and prints nothing: `wrsim reproduce` (cli/)
 * writes the tables as CSV, the gnuplot scripts and the report; progress goes through a
 * callback.
 *
 * Also here, because every part of wrsim that speaks of the paper uses them: the paper's
 * seven static loads and four roughness spectra, and the one peak / minimum finder on a
 * sampled curve.
 *
 * Thread safety: wr_repro_run uses wr_get_num_threads() OpenMP threads internally; distinct
 * runs may go on in distinct threads. progress calls are serialised, but during the random
 * grid they come from the study's worker threads.
 * The table and extremum functions are pure (distinct outputs per thread).
 */
#ifndef WRSIM_REPRO_H
#define WRSIM_REPRO_H

#include <stddef.h>
#include <stdint.h>

#include "wrsim/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the paper's loads and spectra ------------------------------------------------------ */

#define WR_TM852_NLOADS 7
#define WR_TM852_NSPECTRA 4

/* The static loads of TM 852 section 4 (Figs 13-15): 10, 15, 25, 35, 50, 70, 100 kN, in N.
 * Returns a pointer to WR_TM852_NLOADS values (static storage). */
WR_API const double *wr_tm852_loads_N(void);
/* Built-in names of the four (reconstructed) Fig. 11 spectra, i = 0..3: "tread-braked",
 * "intermediate", "corrugated", "extreme"; NULL for any other i. */
WR_API const char *wr_tm852_spectrum_name(int i);

/* ---- peaks and minima of a sampled curve ------------------------------------------------ */

/* A local extremum of samples y(x): sample index i (1 <= i <= n-2) with y[i] > y[i-1] and
 * y[i] >= y[i+1] (a peak) or y[i] < y[i-1] and y[i] <= y[i+1] (a minimum). x_fit, y_fit: the
 * vertex of the parabola through the three samples in (ln x, y) (x > 0), or the sample itself
 * when the vertex falls outside [x[i-1], x[i+1]]. */
typedef struct wr_extremum {
    int index;
    int is_peak; /* 1 peak, 0 minimum */
    double x, y;
    double x_fit, y_fit;
} wr_extremum;

/* Every local extremum of y over x[0..n-1] in index order; at most max_out are stored in out
 * (may be NULL when max_out is 0). Returns the number found. */
WR_API int wr_local_extrema(const double *x, const double *y, int n, wr_extremum *out,
                            int max_out);
/* Resonances and anti-resonances of a sampled receptance alpha(f) (m/N; `wrsim receptance
 * --peaks`): wr_local_extrema over f_Hz of L = 20 log10(|alpha| / (1 m/N)), so the parabola is
 * fitted in (ln f, dB); y and y_fit in dB re 1 m/N (|alpha| = 10^(y/20) m/N). *found (may be
 * NULL) gets the number of extrema (at most n - 2; max_out are stored). WR_ENOMEM. */
WR_API int wr_receptance_extrema(const double *f_Hz, const wr_complex *alpha, int n,
                                 wr_extremum *out, int max_out, int *found, wr_error *err);
/* The largest local peak (as wr_local_extrema) with x1 <= x[i] <= x2: its x (NAN if none);
 * *y_peak (may be NULL) receives its y (NAN if none). */
WR_API double wr_peak_in(const double *x, const double *y, int n, double x1, double x2,
                         double *y_peak);
/* The largest (want_max) or smallest sample with x1 <= x[i] <= x2, the first on a tie: its x
 * (NAN if no sample lies there); *y_ext (may be NULL) receives its y (-+INFINITY if none). */
WR_API double wr_extreme_in(const double *x, const double *y, int n, double x1, double x2,
                            int want_max, double *y_ext);

/* ---- tables ----------------------------------------------------------------------------- */

/* A table: named columns (units in the names: f_Hz, force_nl_kN), rows of doubles; a text
 * column holds a string per row instead. NAN is a missing value (an empty CSV cell). Each
 * column also carries the printf conversion the result set writes it with (e.g. "%.6e"), so
 * that a writer reproduces `wrsim reproduce`'s files byte for byte. */
typedef struct wr_table_col {
    char name[64];
    char format[12]; /* printf conversion of one double ("%.6e"); text columns: "%s" */
    int is_text;
} wr_table_col;

typedef struct wr_table {
    char name[48];     /* the file of the result set, e.g. "fig05.csv"; "" for a table that
                          is not a file of its own (e.g. "table2_fit") - see title */
    char title[48];    /* short identifier (the name without ".csv") */
    int ncols, nrows;
    wr_table_col *cols;
    double *values;    /* nrows x ncols, row-major; text columns unused (NAN) */
    char **text;       /* nrows x ncols; non-NULL only in text columns */
    int cap_rows;
} wr_table;

/* Column index of name, or -1. */
WR_API int wr_table_column(const wr_table *t, const char *name);
/* Value of row r, column c (NAN if out of range or a text column). */
WR_API double wr_table_value(const wr_table *t, int r, int c);
/* Text of row r, column c ("" if out of range or not a text column). */
WR_API const char *wr_table_text(const wr_table *t, int r, int c);

/* ---- the study -------------------------------------------------------------------------- */

#define WR_REPRO_NCLAIMS 17
#define WR_REPRO_MAXFIGS 16
#define WR_REPRO_MAXVALUES 12

typedef struct wr_repro_options {
    int quick;            /* coarser grids (tests; seconds) */
    int realisations;     /* random-phase realisations per case, 1..1000; 0 = default (5,
                             quick 2) */
    uint32_t seed;        /* first seed; realisation k uses seed + k (default 1) */
    const char *figures;  /* comma-separated figure ids ("fig04,fig09") or NULL for all; the
                             claims of the others are then not computed */
} wr_repro_options;

/* Defaults: full grids, 0 realisations (= 5, or 2 when quick), seed 1, every figure. */
WR_API void wr_repro_options_default(wr_repro_options *o);
/* WR_EINVAL naming the option: realisations outside 1..1000 (after the default), seed +
 * realisations beyond 4294967295, an empty or unknown figure id (fig02 .. fig15). */
WR_API int wr_repro_options_check(const wr_repro_options *o, wr_error *err);
/* 1 if figure id (e.g. "fig05") is selected by o->figures. */
WR_API int wr_repro_wanted(const wr_repro_options *o, const char *fig_id);

typedef enum wr_repro_verdict {
    WR_REPRO_PENDING = 0,      /* its figure was not selected: not computed */
    WR_REPRO_AGREES = 1,
    WR_REPRO_DIFFERS = 2,
    WR_REPRO_NOT_COMPUTED = 3
} wr_repro_verdict;

/* A named number (unit in the name: peak1_discrete_Hz, max_abs_dL_50kN_dB). */
typedef struct wr_repro_value {
    char name[48];
    double value;
} wr_repro_value;

typedef struct wr_repro_claim {
    int id;                /* 1..17 (docs/model.md section 11) */
    const char *claim;     /* the paper's statement, short */
    const char *where;     /* section / figure of TM 852 */
    const char *paper;     /* the paper's value(s) */
    char wrsim[768];       /* wrsim's value(s), as text */
    char tolerance[256];   /* what "agrees" means here */
    int verdict;           /* wr_repro_verdict */
    char why[768];         /* reason for "differs", caveats, provenance */
    int random;            /* depends on random phases: spread over realisations reported */
    int reconstructed;     /* the evidence rests on the RECONSTRUCTED Fig. 11 spectra */
    int nvalues;           /* wrsim's values as numbers (the regression test's quantities) */
    wr_repro_value values[WR_REPRO_MAXVALUES];
} wr_repro_claim;

typedef struct wr_repro_figure {
    char id[16];           /* "fig05" */
    char title[192];
    char caption[1536];    /* what is shown, how it was computed (with the run's numbers) */
    int computed;          /* 0: see reason */
    char reason[256];
    int ntables;           /* its data, in file order */
    wr_table *tables[6];
    int nvalues;           /* numbers a plot needs (e.g. f_Hz of a time history) */
    wr_repro_value values[4];
} wr_repro_figure;

typedef struct wr_repro_result {
    wr_repro_options options; /* as run (realisations resolved; figures NULL or a copy) */
    int nfigs;                /* the figures computed or attempted, in the paper's order */
    wr_repro_figure figs[WR_REPRO_MAXFIGS];
    wr_repro_claim claims[WR_REPRO_NCLAIMS];
    int ntables;              /* every table, also those of no figure (table2, table2_fit) */
    wr_table *tables[48];
    int nparams;              /* run parameters and stage timings, one line each */
    char params[24][256];
    double compute_s;         /* wall time of the computation */
} wr_repro_result;

/* Progress: a short message per step (serialised; from a worker thread during the random
 * grid); return non-zero to stop the run (wr_repro_run then returns WR_ESTOP; the random grid
 * stops after the spectrum under way). */
typedef int (*wr_repro_progress)(void *ctx, const char *message);

/* Recompute the selected figures and judge the claims. *out (freed with
 * wr_repro_result_destroy) on WR_OK, NULL otherwise. Results do not depend on the thread
 * count. Errors: the options (wr_repro_options_check), a library failure of a study (its
 * message, prefixed with the study), WR_ENOMEM, WR_ESTOP. */
WR_API int wr_repro_run(const wr_repro_options *o, wr_repro_progress progress, void *ctx,
                        wr_repro_result **out, wr_error *err);
WR_API void wr_repro_result_destroy(wr_repro_result *r);

/* The figure with this id in r, or NULL; the table named name ("fig05.csv", or a title such as
 * "table2_fit"), or NULL; claim id 1..17, or NULL. */
WR_API const wr_repro_figure *wr_repro_figure_get(const wr_repro_result *r, const char *id);
WR_API const wr_table *wr_repro_table_get(const wr_repro_result *r, const char *name);
WR_API const wr_repro_claim *wr_repro_claim_get(const wr_repro_result *r, int id);
/* "agrees", "differs" or "not computed". */
WR_API const char *wr_repro_verdict_str(int verdict);
/* A named value of a claim (NAN if absent). */
WR_API double wr_repro_claim_value(const wr_repro_claim *k, const char *name);

#ifdef __cplusplus
}
#endif
#endif
