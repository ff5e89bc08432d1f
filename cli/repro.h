/*
 * repro.h: the writers of `wrsim reproduce` (cmd_reproduce.c and cli/repro_*.c). The study
 * itself - every figure's data and the verdicts on the paper's claims - is the library's
 * wr_repro_run (wrsim/repro.h, src/repro/); the CLI writes its result to a result directory.
 *
 * A run builds everything in a temporary directory DIR.tmp.XXXXXX next to DIR; only a
 * complete result set is renamed into place (repro_dir_*). Each figure is a CSV per table of
 * the library's figure (unit-bearing headers; repro_write.c), an editable gnuplot script that
 * reads it and, when gnuplot is available, the rendered PNG and SVG (repro_gp_*);
 * repro_report.c writes report.md, report.html (PNGs embedded as base64 data URIs),
 * claims.csv and figures.csv.
 *
 * Nothing here is library API: it is the CLI's, and it prints through cli_error.
 */
#ifndef WRSIM_CLI_REPRO_H
#define WRSIM_CLI_REPRO_H

#include <stdint.h>
#include <stdio.h>

#include "cli.h"
#include "progress.h"

#define REPRO_CMD "reproduce"
#define REPRO_NCLAIMS WR_REPRO_NCLAIMS
#define REPRO_MAXFIGS 32
#define REPRO_MARKER ".wrsim-reproduce"

typedef struct repro_fig {
    char id[16];          /* file stem, e.g. "fig05" */
    char title[192];      /* figure title (also in the plot) */
    char caption[1536];   /* what is shown, how it was computed */
    int width, height;    /* PNG size in pixels */
    int computed;         /* data and script written */
    char reason[256];     /* if !computed: why ("not computed: <reason>") */
    int rendered;         /* PNG and SVG exist and the PNG has the expected size */
    char render_msg[256]; /* if !rendered and computed: why */
    char csv[6][48];      /* data files of this figure */
    int ncsv;
} repro_fig;

typedef struct repro_ctx {
    /* options */
    const char *out_dir;  /* final directory */
    int quick;
    int nreal;            /* realisations of the random study */
    uint32_t seed;        /* first seed */
    const char *only;     /* comma-separated figure ids to compute, or NULL for all */
    /* run state */
    cli_outdir od;     /* the result directory (cli/outdir.c) */
    char dir[4160];       /* the temporary directory being filled (od.tmp), then the result */
    cli_progress prog;    /* stage messages on stderr (cli/progress.h) */
    char gnuplot[4096];   /* gnuplot executable, "" if none */
    char gnuplot_why[512];/* why there is none */
    int io_failed;        /* a write failed: the run fails */
    double t_start;       /* monotonic clock at start */
    double wall_s;        /* total wall time (set before the report is written) */
    int nthreads;
    repro_fig figs[REPRO_MAXFIGS];
    int nfigs;
    wr_repro_result *res;          /* the library's result (wr_repro_run) */
    const wr_repro_claim *claims;  /* res->claims */
    /* run parameters reported in the report (free text lines) */
    char params[24][256];
    int nparams;
} repro_ctx;

/* ---- the run: cmd_reproduce.c ---- */
double repro_now(void); /* monotonic seconds */
void repro_progress(repro_ctx *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void repro_param(repro_ctx *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ---- output directory and files: repro_out.c ---- */
/* Create DIR.tmp.XXXXXX next to c->out_dir (checks that out_dir, if it exists, is an earlier
 * result set or an empty directory). 0 or -1 after printing the error. */
int repro_dir_begin(repro_ctx *c);
/* Move the complete temporary directory into place (an existing result set is moved aside,
 * then removed). 0 or -1. */
int repro_dir_commit(repro_ctx *c);
/* Remove the temporary directory and everything in it. */
void repro_dir_abort(repro_ctx *c);

/* Open c->dir/name for writing; NULL (and c->io_failed) on failure. */
FILE *repro_open(repro_ctx *c, const char *name);
/* Close, recording a write error in c->io_failed; returns 0 or -1. */
int repro_close(repro_ctx *c, FILE *fp);
/* Read a whole file of c->dir into a malloc'ed buffer; NULL on failure. */
unsigned char *repro_slurp(const repro_ctx *c, const char *name, size_t *len);
/* Write s as a CSV field (quoted if needed). */
void repro_csv_field(FILE *fp, const char *s);

/* ---- figures: repro_fig.c ---- */
/* Register a figure (id is the file stem); returns it, with computed = 0. */
repro_fig *repro_fig_new(repro_ctx *c, const char *id, int width, int height, const char *title);
/* Open a data file "<name>" of fig (header line written by the caller). */
FILE *repro_fig_csv(repro_ctx *c, repro_fig *fig, const char *name);
/* Begin the gnuplot script <id>.gp: writes the header (datafile separator, the terminal
 * loop over PNG and SVG, output names); the caller writes the plot commands and then calls
 * repro_gp_end. */
FILE *repro_gp_begin(repro_ctx *c, repro_fig *fig);
int repro_gp_end(repro_ctx *c, repro_fig *fig, FILE *gp);
/* Find gnuplot ($WRSIM_GNUPLOT, else PATH); fills c->gnuplot or c->gnuplot_why. */
void repro_gp_find(repro_ctx *c);
/* Render every computed figure with gnuplot (run in c->dir) and check the PNGs. */
void repro_gp_render_all(repro_ctx *c);
/* PNG signature + IHDR: width and height; 0 or -1. */
int repro_png_size(const unsigned char *buf, size_t len, int *w, int *h);
/* A gnuplot string literal of s (single-quoted, quotes doubled). */
void repro_gp_str(FILE *gp, const char *s);

/* ---- the result set: repro_write.c ---- */
/* Write every figure of c->res (its tables as CSV, its gnuplot script) and table2.csv/.md;
 * 0 or -1 (c->io_failed). */
int repro_write_figures(repro_ctx *c);
/* A table as CSV: the header row of column names, one line per row; a value is written with
 * its column's conversion, NAN as an empty cell, text as a CSV field. */
void repro_table_csv(FILE *fp, const wr_table *t);

/* ---- the report: repro_report.c ---- */
int repro_report(repro_ctx *c);

/* base64 (RFC 4648, no line breaks) of len bytes to fp. */
void repro_base64(FILE *fp, const unsigned char *buf, size_t len);

#endif
