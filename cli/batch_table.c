/*
 * The case table of `wrsim batch`: a CSV file whose header names the options (without dashes)
 * and whose every later row is one case. Parsed by libcsv in strict mode (RFC 4180: a cell
 * holding a comma, such as a --track-a list, is quoted); unquoted cells are trimmed of spaces
 * and tabs, blank lines are skipped, a UTF-8 byte-order mark is ignored. The text is fed to
 * libcsv one line at a time so that each row knows the file line it starts on, which is what
 * every error message names.
 */
#include <csv.h>
#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "batch.h"

#define WR_BATCH_MAX_ROWS 10000000
#define WR_BATCH_MAX_COLS 256
#define WR_BATCH_MAX_BYTES ((size_t)1 << 30)
#define WR_BATCH_MAX_CELL 4096 /* characters of one cell (a path, a list of 16 positions) */

typedef struct parse_ctx {
    cli_batch_table *t;
    int line;          /* line being fed */
    int row_line;      /* line on which the current record started */
    int nf;            /* fields in the current record */
    char *f[WR_BATCH_MAX_COLS];
    int header_done;
    int failed;
    char *msg;
    size_t msglen;
} parse_ctx;

static void fail(parse_ctx *c, const char *what)
{
    if (!c->failed) snprintf(c->msg, c->msglen, "line %d: %s", c->row_line, what);
    c->failed = 1;
}

static void on_field(void *s, size_t len, void *data)
{
    parse_ctx *c = data;
    if (c->failed) return;
    if (c->nf == 0) c->row_line = c->line;
    if (c->nf >= WR_BATCH_MAX_COLS) {
        fail(c, "more than 256 cells");
        return;
    }
    if (len > WR_BATCH_MAX_CELL) {
        char m[96];
        snprintf(m, sizeof m, "a cell of %zu characters: at most %d", len, WR_BATCH_MAX_CELL);
        fail(c, m);
        return;
    }
    char *v = malloc(len + 1);
    if (!v) {
        fail(c, "out of memory");
        return;
    }
    if (len) memcpy(v, s, len);
    v[len] = 0;
    c->f[c->nf++] = v;
}

static void drop_fields(parse_ctx *c)
{
    for (int i = 0; i < c->nf; i++) free(c->f[i]);
    c->nf = 0;
}

static void on_record(int term, void *data)
{
    (void)term;
    parse_ctx *c = data;
    cli_batch_table *t = c->t;
    if (c->failed || c->nf == 0) {
        drop_fields(c);
        return;
    }
    if (!c->header_done) {
        t->col = calloc((size_t)c->nf, sizeof *t->col);
        if (!t->col) {
            fail(c, "out of memory");
            drop_fields(c);
            return;
        }
        char m[160] = "";
        for (int i = 0; i < c->nf && !*m; i++) {
            t->col[i] = c->f[i];
            t->ncols = i + 1;
            if (!*c->f[i])
                snprintf(m, sizeof m, "header cell %d is empty (every column names an option)", i + 1);
            for (int k = 0; k < i && !*m; k++)
                if (!strcmp(t->col[k], c->f[i]))
                    snprintf(m, sizeof m, "column '%.100s' appears twice in the header", c->f[i]);
        }
        if (*m) {
            for (int q = t->ncols; q < c->nf; q++) free(c->f[q]);
            c->nf = 0;
            fail(c, m);
            return;
        }
        t->ncols = c->nf;
        c->nf = 0;
        c->header_done = 1;
        return;
    }
    if (c->nf != t->ncols) {
        char m[128];
        snprintf(m, sizeof m, "%d cells, the header has %d", c->nf, t->ncols);
        drop_fields(c);
        fail(c, m);
        return;
    }
    if (t->nrows >= WR_BATCH_MAX_ROWS) {
        drop_fields(c);
        fail(c, "more than 10000000 cases");
        return;
    }
    if ((t->nrows & (t->nrows - 1)) == 0) { /* grow at powers of two */
        size_t cap = t->nrows ? 2 * (size_t)t->nrows : 1;
        char ***nc = realloc(t->cell, cap * sizeof *nc);
        if (nc) t->cell = nc;
        int *nl = realloc(t->line, cap * sizeof *nl);
        if (nl) t->line = nl;
        if (!nc || !nl) {
            drop_fields(c);
            fail(c, "out of memory");
            return;
        }
    }
    char **row = malloc((size_t)c->nf * sizeof *row);
    if (!row) {
        drop_fields(c);
        fail(c, "out of memory");
        return;
    }
    memcpy(row, c->f, (size_t)c->nf * sizeof *row);
    c->nf = 0;
    t->cell[t->nrows] = row;
    t->line[t->nrows] = c->row_line;
    t->nrows++;
}

int cli_batch_table_parse(char *bytes, size_t n, cli_batch_table *t, char *msg, size_t msglen)
{
    memset(t, 0, sizeof *t);
    t->bytes = bytes;
    t->nbytes = n;
    parse_ctx c = {.t = t, .line = 0, .row_line = 1, .msg = msg, .msglen = msglen};
    struct csv_parser p;
    if (csv_init(&p, CSV_STRICT | CSV_STRICT_FINI | CSV_APPEND_NULL) != 0) {
        snprintf(msg, msglen, "out of memory");
        return -1;
    }
    size_t i = 0;
    if (n >= 3 && !memcmp(bytes, "\xEF\xBB\xBF", 3)) i = 3; /* UTF-8 byte-order mark */
    while (i < n && !c.failed) {
        /* a line ends at LF, CRLF or a lone CR (old Mac files: libcsv ends a record there too) */
        size_t len = 0;
        while (i + len < n && bytes[i + len] != '\n' && bytes[i + len] != '\r') len++;
        if (i + len < n) len += bytes[i + len] == '\r' && i + len + 1 < n && bytes[i + len + 1] == '\n' ? 2 : 1;
        c.line++;
        if (memchr(bytes + i, '\0', len)) {
            c.row_line = c.line;
            fail(&c, "a NUL byte (not a text file)");
            break;
        }
        if (csv_parse(&p, bytes + i, len, on_field, on_record, &c) != len) {
            c.row_line = c.nf ? c.row_line : c.line;
            fail(&c, csv_error(&p) == CSV_EPARSE ? "malformed quoting" : csv_strerror(csv_error(&p)));
        }
        i += len;
    }
    if (!c.failed && csv_fini(&p, on_field, on_record, &c) != 0)
        fail(&c, "malformed quoting (an open quote at the end of the file)");
    csv_free(&p);
    drop_fields(&c);
    if (!c.failed && !c.header_done) {
        snprintf(msg, msglen, "line 1: no header row (an empty table)");
        c.failed = 1;
    } else if (!c.failed && t->nrows == 0) {
        snprintf(msg, msglen, "line %d: no cases after the header", c.line);
        c.failed = 1;
    }
    if (c.failed) {
        cli_batch_table_free(t);
        return -1;
    }
    return 0;
}

int cli_batch_table_read(const char *path, cli_batch_table *t, char *msg, size_t msglen)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(msg, msglen, "cannot open '%s': %s", path, strerror(errno));
        return -2;
    }
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap);
    for (size_t k; b && (k = fread(b + n, 1, cap - n, f)) > 0;) {
        n += k;
        if (n == cap) {
            if (cap >= WR_BATCH_MAX_BYTES) {
                snprintf(msg, msglen, "'%s': larger than 1 GiB", path);
                free(b);
                fclose(f);
                return -1;
            }
            char *nb = realloc(b, 2 * cap);
            if (!nb) {
                free(b);
                b = NULL;
                break;
            }
            b = nb;
            cap *= 2;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (!b || bad) {
        snprintf(msg, msglen, "cannot read '%s': %s", path, b ? strerror(errno) : "out of memory");
        free(b);
        return -2;
    }
    return cli_batch_table_parse(b, n, t, msg, msglen);
}

void cli_batch_table_free(cli_batch_table *t)
{
    if (!t) return;
    for (int r = 0; r < t->nrows; r++) {
        for (int k = 0; k < t->ncols; k++) free(t->cell[r][k]);
        free(t->cell[r]);
    }
    for (int k = 0; k < t->ncols; k++) free(t->col ? t->col[k] : NULL);
    free(t->col);
    free(t->cell);
    free(t->line);
    free(t->bytes);
    memset(t, 0, sizeof *t);
}

int cli_batch_table_col(const cli_batch_table *t, const char *name)
{
    for (int k = 0; k < t->ncols; k++)
        if (!strcmp(t->col[k], name)) return k;
    return -1;
}

int cli_batch_grid(char *const *words, int n, char **bytes, size_t *nbytes, char *msg,
                   size_t msglen)
{
    enum { MAXD = 16, MAXV = 256 };
    const char *name[MAXD];
    size_t nlen[MAXD];
    const char *val[MAXD][MAXV];
    size_t vlen[MAXD][MAXV];
    int nv[MAXD];
    *bytes = NULL;
    *nbytes = 0;
    if (n < 1 || n > MAXD) {
        snprintf(msg, msglen, "--grid: give 1 to %d NAME=V1,V2,.. words (got %d)", MAXD, n);
        return -1;
    }
    double rows = 1.0;
    for (int d = 0; d < n; d++) {
        const char *w = words[d], *eq = strchr(w, '=');
        if (!eq || eq == w) {
            snprintf(msg, msglen, "--grid '%.80s': expected NAME=V1,V2,.. (an option name, then "
                     "its values)", w);
            return -1;
        }
        name[d] = w;
        nlen[d] = (size_t)(eq - w);
        for (const char *p = w; p < eq; p++)
            if (!(isalnum((unsigned char)*p) || *p == '-')) {
                snprintf(msg, msglen, "--grid '%.80s': '%.*s' is not an option name (letters, "
                         "digits and '-', without the leading --)", w, (int)nlen[d], w);
                return -1;
            }
        for (int e = 0; e < d; e++)
            if (nlen[e] == nlen[d] && !strncmp(name[e], name[d], nlen[d])) {
                snprintf(msg, msglen, "--grid: %.*s given twice", (int)nlen[d], name[d]);
                return -1;
            }
        nv[d] = 0;
        for (const char *p = eq + 1;;) {
            const char *c = strchr(p, ',');
            const size_t len = c ? (size_t)(c - p) : strlen(p);
            if (len == 0 || memchr(p, '"', len) || nv[d] == MAXV) {
                snprintf(msg, msglen, "--grid %.*s: %s", (int)nlen[d], name[d],
                         nv[d] == MAXV ? "more than 256 values"
                         : len == 0    ? "an empty value (values are separated by commas)"
                                       : "a value with '\"'");
                return -1;
            }
            val[d][nv[d]] = p;
            vlen[d][nv[d]++] = len;
            if (!c) break;
            p = c + 1;
        }
        rows *= nv[d];
    }
    if (rows > CLI_GRID_MAX_ROWS) {
        snprintf(msg, msglen, "--grid: %.0f cases, more than %d", rows, CLI_GRID_MAX_ROWS);
        return -1;
    }
    size_t cap = 4096, len = 0;
    char *b = malloc(cap);
    int idx[MAXD] = {0};
    for (long r = -1; b && r < (long)rows; r++) {
        for (int d = 0; d < n && b; d++) {
            const char *t = r < 0 ? name[d] : val[d][idx[d]];
            const size_t tl = r < 0 ? nlen[d] : vlen[d][idx[d]];
            if (len + tl + 2 > cap) {
                char *nb = realloc(b, 2 * (len + tl + 2));
                if (!nb) {
                    free(b);
                    b = NULL;
                    break;
                }
                b = nb;
                cap = 2 * (len + tl + 2);
            }
            memcpy(b + len, t, tl);
            len += tl;
            b[len++] = d + 1 < n ? ',' : '\n';
        }
        for (int d = n - 1; r >= 0 && d >= 0; d--) { /* the last name varies fastest */
            if (++idx[d] < nv[d]) break;
            idx[d] = 0;
        }
    }
    if (!b) {
        snprintf(msg, msglen, "--grid: out of memory");
        return -1;
    }
    *bytes = b;
    *nbytes = len;
    return 0;
}
