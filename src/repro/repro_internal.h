/*
 * Internals of the TM 852 study (src/repro/): the run state shared by the study modules
 * track.c (Figs 2, 3, Table 2; claims 1, 2), harm.c (Figs 4-10; claims 3-10) and random.c
 * (Figs 11-15; claims 11-17), and the helpers that build the result (repro.c, table.c).
 * Nothing here is exported.
 */
#ifndef WRSIM_REPRO_INTERNAL_H
#define WRSIM_REPRO_INTERNAL_H

#include "wrsim.h"

typedef struct repro_run {
    wr_repro_options o;   /* resolved (realisations set) */
    wr_repro_result *r;
    wr_repro_progress progress;
    void *pctx;
    int stopped;          /* the progress callback asked to stop */
    int nomem;            /* a table or figure could not be allocated */
} repro_run;

/* Progress message (printf-style); returns non-zero once the callback asked to stop. */
int wr_rp_progress(repro_run *run, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A line of run parameters for the report. */
void wr_rp_param(repro_run *run, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
int wr_rp_wanted(const repro_run *run, const char *fig_id);

/* Register a figure (computed = 1 until wr_rp_fig_skip); NULL if the list is full. */
wr_repro_figure *wr_rp_fig_new(repro_run *run, const char *id, const char *title);
void wr_rp_fig_skip(wr_repro_figure *fig, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void wr_rp_fig_value(wr_repro_figure *fig, const char *name, double v);
/* A table of fig (NULL: of no figure). name: the file ("fig05.csv"; NULL: no file, title is
 * the identifier). header: the comma-separated column names; formats: the comma-separated
 * printf conversions, one per column ("%s" = text column). NULL on allocation failure (and
 * run->nomem). */
wr_table *wr_rp_table(repro_run *run, wr_repro_figure *fig, const char *name, const char *title,
                      const char *header, const char *formats);
/* Append a row of ncols values (text columns: ignored, set with wr_rp_text); returns the row
 * index or -1 (run->nomem). */
int wr_rp_row(repro_run *run, wr_table *t, const double *v);
void wr_rp_text(repro_run *run, wr_table *t, int row, int col, const char *s);
void wr_rp_table_free(wr_table *t);

/* Claims: the computed text, tolerance and verdict of claim id (printf-style wrsim text). */
void wr_rp_claim_set(repro_run *run, int id, int verdict, const char *tolerance, const char *why,
                     const char *fmt, ...) __attribute__((format(printf, 6, 7)));
/* A named number of claim id (the regression test's quantities). */
void wr_rp_claim_value(repro_run *run, int id, const char *name, double v);
/* n of them: names[i] = v[i]. */
void wr_rp_claim_values(repro_run *run, int id, int n, const char *const *names, const double *v);

/* The studies: WR_OK or the library's status (details in err). */
int wr_rp_track(repro_run *run, wr_error *err);
int wr_rp_harm(repro_run *run, wr_error *err);
int wr_rp_random(repro_run *run, wr_error *err);

/* f_Hz -> H(2 pi i f) of the wr_tf ctx (the receptance of eq. 1). */
wr_complex wr_rp_tf_alpha(const void *ctx, double f_Hz);

#endif
