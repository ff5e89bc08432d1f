/*
 * Frequency lists for receptance evaluation (`wrsim receptance --freqs FILE.csv`).
 *
 * Format: a header row naming the columns, one of which is exactly f_Hz (others, e.g. the
 * re_m_N,im_m_N of a measured receptance, are ignored), then one row per frequency in Hz:
 * finite, > 0, strictly increasing. Blank lines are skipped; CRLF line ends and a UTF-8
 * byte-order mark are accepted. The reader is bounded: a line longer than
 * WR_FREQ_LIST_LINE_MAX bytes or more than WR_FREQ_LIST_MAX rows is an error naming the
 * limit, so that an endless input (/dev/zero, a FIFO) cannot grow memory or loop for ever
 * (a line of NUL bytes counts towards the line limit). Every rejection names path:line.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim/track.h"

/* Read one line into buf (at most cap - 1 bytes, NUL-terminated, end of line removed).
 * Returns 1 for a line, 0 at end of file, -1 if too long, -2 on a read error. */
static int read_line(FILE *fp, char *buf, size_t cap)
{
    size_t n = 0;
    int c;
    while ((c = fgetc(fp)) != EOF) {
        if (c == '\n')
            break;
        if (n + 1 >= cap)
            return -1;
        buf[n++] = (char)c;
    }
    if (c == EOF && ferror(fp))
        return -2;
    if (c == EOF && n == 0)
        return 0;
    if (n > 0 && buf[n - 1] == '\r')
        n--;
    buf[n] = '\0';
    return 1;
}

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
    int rc = WR_OK, col = 0, count = 0, cap = 0;
    long lineno = 0;
    double *f = NULL;
    char *line = NULL;
    FILE *fp = NULL;
    if (!path || !f_Hz || !n)
        return wr_error_set(err, WR_EINVAL, "frequency list: path, f_Hz and n must not be NULL");
    *f_Hz = NULL;
    *n = 0;
    line = malloc(WR_FREQ_LIST_LINE_MAX + 1);
    if (!line)
        return wr_error_set(err, WR_ENOMEM, "frequency list: out of memory");
    fp = fopen(path, "r");
    if (!fp) {
        rc = wr_error_set(err, WR_EIO, "cannot open '%s': %s", path, strerror(errno));
        goto fail;
    }
    int have_header = 0; /* the header is the first line that is not blank */
    for (;;) {
        int r = read_line(fp, line, WR_FREQ_LIST_LINE_MAX + 1);
        lineno++;
        if (r == 0)
            break;
        if (r == -2) {
            rc = wr_error_set(err, WR_EIO, "cannot read '%s': %s", path, strerror(errno));
            goto fail;
        }
        if (r == -1) {
            rc = wr_error_set(err, WR_EFORMAT, "%s:%ld: line longer than %d bytes", path, lineno,
                              WR_FREQ_LIST_LINE_MAX);
            goto fail;
        }
        char *p = line;
        if (lineno == 1 && !strncmp(p, "\xEF\xBB\xBF", 3))
            p += 3;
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
    fclose(fp);
    free(line);
    return WR_OK;
fail:
    if (fp)
        fclose(fp);
    free(line);
    free(f);
    return rc;
}
