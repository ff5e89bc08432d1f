/*
 * Frequency lists for receptance evaluation (`wrsim receptance --freqs FILE.csv`).
 *
 * Format: a header row naming the columns, one of which is exactly f_Hz (others, e.g. the
 * re_m_N,im_m_N of a measured receptance, are ignored), then one row per frequency in Hz:
 * finite, > 0, strictly increasing. Blank lines are skipped; CRLF line ends and a UTF-8
 * byte-order mark are accepted. The reader is bounded by the shared text reader
 * (src/common/textio.h: line length, lines, bytes, NUL bytes), and more than
 * WR_FREQ_LIST_MAX frequencies is an error, so that an endless input (/dev/zero, a FIFO, an
 * endless stream of blank lines) cannot grow memory or loop for ever. Every rejection names
 * path:line.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/textio.h"
#include "wrsim/track.h"

static int is_blank(const char *s)
{
    for (; *s; s++)
        if (*s != ' ' && *s != '\t')
            return 0;
    return 1;
}

/* Index of the column named f_Hz in a header row, or -1. */
static int header_column(char *hdr)
{
    int col = 0;
    for (char *save = NULL, *tok = strtok_r(hdr, ",", &save); tok;
         tok = strtok_r(NULL, ",", &save), col++) {
        while (*tok == ' ' || *tok == '\t' || *tok == '"')
            tok++;
        size_t l = strlen(tok);
        while (l > 0 && (tok[l - 1] == ' ' || tok[l - 1] == '\t' || tok[l - 1] == '"'))
            tok[--l] = '\0';
        if (!strcmp(tok, "f_Hz"))
            return col;
    }
    return -1;
}

int wr_freq_list_load_csv(const char *path, double **f_Hz, int *n, wr_error *err)
{
    int rc = WR_OK, col = 0, count = 0, cap = 0, open = 0;
    long lineno = 0;
    double *f = NULL;
    wr_lines *rd = NULL;
    if (!path || !f_Hz || !n)
        return wr_error_set(err, WR_EINVAL, "frequency list: path, f_Hz and n must not be NULL");
    *f_Hz = NULL;
    *n = 0;
    rd = malloc(sizeof *rd);
    if (!rd)
        return wr_error_set(err, WR_ENOMEM, "frequency list: out of memory");
    if ((rc = wr_lines_open(rd, path, NULL, err)))
        goto fail;
    open = 1;
    int have_header = 0; /* the header is the first line that is not blank */
    for (;;) {
        char *p = NULL;
        int r = wr_lines_next(rd, &p, err);
        if (r < 0) {
            rc = r;
            goto fail;
        }
        if (r == 0)
            break;
        lineno = (long)rd->lineno;
        if (is_blank(p))
            continue;
        if (!have_header) {
            if ((col = header_column(p)) < 0) {
                rc = wr_error_set(err, WR_EFORMAT, "%s:%ld: the header has no column f_Hz",
                                  path, lineno);
                goto fail;
            }
            have_header = 1;
            continue;
        }
        if (count >= WR_FREQ_LIST_MAX) {
            rc = wr_error_set(err, WR_EFORMAT, "%s:%ld: more than %d frequencies", path, lineno,
                              WR_FREQ_LIST_MAX);
            goto fail;
        }
        for (int k = 0; k < col && p; k++) {
            p = strchr(p, ',');
            if (p)
                p++;
        }
        char *end = NULL;
        double v = NAN;
        if (p) {
            errno = 0;
            v = strtod(p, &end);
            if (end == p || errno == ERANGE)
                end = NULL;
            else
                while (*end == ' ' || *end == '\t')
                    end++;
        }
        if (!end || (*end != '\0' && *end != ',')) {
            rc = wr_error_set(err, WR_EFORMAT, "%s:%ld: column %d (f_Hz) is not a number", path,
                              lineno, col + 1);
            goto fail;
        }
        if (!(v > 0.0) || !isfinite(v) || (count > 0 && !(v > f[count - 1]))) {
            rc = wr_error_set(err, WR_EFORMAT, "%s:%ld: f_Hz = %g Hz: frequencies must be finite, "
                              "> 0 and strictly increasing", path, lineno, v);
            goto fail;
        }
        if (count == cap) {
            int nc = cap ? 2 * cap : 64;
            double *g = realloc(f, sizeof(double) * (size_t)nc);
            if (!g) {
                rc = wr_error_set(err, WR_ENOMEM, "%s: out of memory for %d frequencies", path, nc);
                goto fail;
            }
            f = g;
            cap = nc;
        }
        f[count++] = v;
    }
    if (count == 0) {
        rc = wr_error_set(err, WR_EFORMAT, have_header ? "%s: no frequencies after the header"
                          : "%s: empty file (expected a header with a column f_Hz, then one "
                            "frequency per row)", path);
        goto fail;
    }
    *f_Hz = f;
    *n = count;
    wr_lines_close(rd);
    free(rd);
    return WR_OK;
fail:
    if (open)
        wr_lines_close(rd);
    free(rd);
    free(f);
    return rc;
}
