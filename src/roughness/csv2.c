/*
 * Two-column numeric CSV reader (see csv2.h) over the bounded line reader (common/textio.h):
 * lines may end in LF or CRLF, a UTF-8 byte-order mark is skipped, and a line longer than
 * 4095 characters, more than 10 million lines, 1 GiB or a NUL byte is a format error naming
 * the limit. Numbers are parsed with strtod (C locale assumed by the library) and must be
 * finite.
 */
#include "roughness/csv2.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void rstrip(char *s)
{
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
}

static const char *lstrip(const char *s)
{
    while (*s && isspace((unsigned char)*s)) s++;
    return s;
}

/* Parse one finite number from [s, end-of-field); *next points after the field. */
static int parse_field(const char *s, char delim, double *v, const char **next)
{
    char *e;
    s = lstrip(s);
    if (*s == '\0' || *s == delim) return -1;
    errno = 0;
    *v = strtod(s, &e);
    if (e == s) return -1;
    e = (char *)lstrip(e);
    if (*e != delim && *e != '\0') return -1;
    if (!isfinite(*v)) return -2;
    *next = e;
    return 0;
}

static int grow(wr_csv2 *c, size_t *cap)
{
    size_t nc = *cap ? 2 * *cap : 64;
    double *a = realloc(c->a, nc * sizeof *a);
    if (!a) return -1;
    c->a = a;
    double *b = realloc(c->b, nc * sizeof *b);
    if (!b) return -1;
    c->b = b;
    size_t *l = realloc(c->line, nc * sizeof *l);
    if (!l) return -1;
    c->line = l;
    *cap = nc;
    return 0;
}

void wr_csv2_free(wr_csv2 *c)
{
    if (!c) return;
    free(c->a);
    free(c->b);
    free(c->line);
    c->a = c->b = NULL;
    c->line = NULL;
    c->n = 0;
}

int wr_csv2_read(const char *path, const wr_text_limits *lim, wr_csv2_comment_fn on_comment,
                 void *ctx, wr_csv2 *out, wr_error *err)
{
    memset(out, 0, sizeof *out);
    wr_lines rd;
    int rc = wr_lines_open(&rd, path, lim, err);
    if (rc) return rc;
    size_t cap = 0;
    int have_header = 0;
    char *buf;
    while ((rc = wr_lines_next(&rd, &buf, err)) == 1) {
        size_t lineno = rd.lineno;
        rstrip(buf);
        const char *s = lstrip(buf);
        if (*s == '\0') continue;
        if (*s == '#') {
            if (on_comment) on_comment(ctx, s + 1);
            continue;
        }
        if (!have_header) {
            snprintf(out->header, sizeof out->header, "%s", s);
            out->header_line = lineno;
            have_header = 1;
            continue;
        }
        double x, y;
        const char *next;
        int pr = parse_field(s, ',', &x, &next);
        if (pr == 0) pr = parse_field(next + 1, '\0', &y, &next);
        if (pr != 0) {
            rc = wr_error_set(err, WR_EFORMAT, "%s:%zu: '%.200s': %s", path, lineno, s,
                              pr == -2 ? "value is not finite"
                                       : "expected two comma-separated numbers");
            goto fail;
        }
        if (out->n == cap && grow(out, &cap)) {
            rc = wr_error_set(err, WR_ENOMEM, "%s:%zu: out of memory", path, lineno);
            goto fail;
        }
        out->a[out->n] = x;
        out->b[out->n] = y;
        out->line[out->n] = lineno;
        out->n++;
    }
    if (rc < 0) goto fail;
    rc = WR_OK;
    if (!have_header) {
        rc = wr_error_set(err, WR_EFORMAT, "%s: empty file (no header line)", path);
        goto fail;
    }
    if (out->n == 0) {
        rc = wr_error_set(err, WR_EFORMAT, "%s: no data rows after header '%s' (line %zu)", path,
                          out->header, out->header_line);
        goto fail;
    }
    wr_lines_close(&rd);
    return WR_OK;
fail:
    wr_lines_close(&rd);
    wr_csv2_free(out);
    return rc;
}
