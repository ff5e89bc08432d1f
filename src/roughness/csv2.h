/*
 * Private: a reader for two-column numeric CSV files with '#' comment lines, shared by the
 * spectrum loader and the time-series loader (src/roughness/). Not part of the public API.
 */
#ifndef WRSIM_ROUGHNESS_CSV2_H
#define WRSIM_ROUGHNESS_CSV2_H

#include <stddef.h>

#include "common/textio.h"
#include "wrsim/common.h"

/* Called for each '#' comment line (text after '#', newline stripped); may be NULL. */
typedef void (*wr_csv2_comment_fn)(void *ctx, const char *text);

typedef struct wr_csv2 {
    size_t n;      /* data rows */
    double *a;     /* first column, owned (free()) */
    double *b;     /* second column */
    double *a_res; /* the rounding of each first-column value as printed: half a unit of its
                      last digit (0 for an exact zero), plus 4 ulp of its value */
    size_t *line;  /* 1-based file line of each row */
    char header[128];
    size_t header_line;
} wr_csv2;

/* Read path: comments and blank lines skipped; the first other line is the header (copied,
 * byte-order mark and trailing whitespace/CR stripped); every later line must be
 * "number,number" with both finite. lim: the reader's limits (NULL: the defaults of
 * common/textio.h). WR_EIO if the file cannot be opened or is a directory; WR_EFORMAT with
 * line number and text otherwise (including "no data rows" and a limit reached). On failure
 * nothing is left allocated. */
int wr_csv2_read(const char *path, const wr_text_limits *lim, wr_csv2_comment_fn on_comment,
                 void *ctx, wr_csv2 *out, wr_error *err);
void wr_csv2_free(wr_csv2 *c);

/* The same for a table of ncol >= 2 numeric columns (at most WR_CSVN_MAX_COLS): the header's
 * cells split at commas into col[] (at most 63 characters each), every data line exactly as
 * many finite numbers as the header has cells. v[c][i] is column c of row i; a_res the printed
 * rounding of column 0 (as wr_csv2). */
#define WR_CSVN_MAX_COLS 40
typedef struct wr_csvn {
    size_t n;
    int ncol;
    char col[WR_CSVN_MAX_COLS][64];
    double *v[WR_CSVN_MAX_COLS];
    double *a_res;
    size_t *line;
    char header[128];
    size_t header_line;
} wr_csvn;
int wr_csvn_read(const char *path, const wr_text_limits *lim, wr_csvn *out, wr_error *err);
void wr_csvn_free(wr_csvn *c);

#endif
