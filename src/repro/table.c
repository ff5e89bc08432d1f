/*
 * Tables of the TM 852 study (wrsim/repro.h): unit-named columns, rows of doubles (NAN =
 * missing), text columns, and the printf conversion each column is written with.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "repro/repro_internal.h"

int wr_table_column(const wr_table *t, const char *name)
{
    for (int c = 0; t && c < t->ncols; c++)
        if (!strcmp(t->cols[c].name, name)) return c;
    return -1;
}

double wr_table_value(const wr_table *t, int r, int c)
{
    if (!t || r < 0 || r >= t->nrows || c < 0 || c >= t->ncols || t->cols[c].is_text)
        return NAN;
    return t->values[(size_t)r * t->ncols + c];
}

const char *wr_table_text(const wr_table *t, int r, int c)
{
    if (!t || r < 0 || r >= t->nrows || c < 0 || c >= t->ncols || !t->cols[c].is_text)
        return "";
    const char *s = t->text[(size_t)r * t->ncols + c];
    return s ? s : "";
}

/* Number of comma-separated fields of s. */
static int nfields(const char *s)
{
    int n = 1;
    for (; *s; s++) n += *s == ',';
    return n;
}

/* Copy field k of the comma-separated s into buf. */
static void field(const char *s, int k, char *buf, size_t n)
{
    for (; k > 0 && *s; s++)
        if (*s == ',') k--;
    size_t len = strcspn(s, ",");
    if (len >= n) len = n - 1;
    memcpy(buf, s, len);
    buf[len] = '\0';
}

wr_table *wr_rp_table(repro_run *run, wr_repro_figure *fig, const char *name, const char *title,
                      const char *header, const char *formats)
{
    wr_repro_result *r = run->r;
    int nc = nfields(header);
    if (nc != nfields(formats) || r->ntables >= (int)(sizeof r->tables / sizeof *r->tables) ||
        (fig && fig->ntables >= (int)(sizeof fig->tables / sizeof *fig->tables))) {
        run->nomem = 1;
        return NULL;
    }
    wr_table *t = calloc(1, sizeof *t);
    if (t) t->cols = calloc((size_t)nc, sizeof *t->cols);
    if (!t || !t->cols) {
        free(t);
        run->nomem = 1;
        return NULL;
    }
    snprintf(t->name, sizeof t->name, "%s", name ? name : "");
    if (title)
        snprintf(t->title, sizeof t->title, "%s", title);
    else
        snprintf(t->title, sizeof t->title, "%.*s", (int)strcspn(t->name, "."), t->name);
    t->ncols = nc;
    for (int c = 0; c < nc; c++) {
        field(header, c, t->cols[c].name, sizeof t->cols[c].name);
        field(formats, c, t->cols[c].format, sizeof t->cols[c].format);
        t->cols[c].is_text = !strcmp(t->cols[c].format, "%s");
    }
    r->tables[r->ntables++] = t;
    if (fig) fig->tables[fig->ntables++] = t;
    return t;
}

int wr_rp_row(repro_run *run, wr_table *t, const double *v)
{
    if (!t) return -1;
    if (t->nrows == t->cap_rows) {
        int cap = t->cap_rows ? 2 * t->cap_rows : 64;
        double *nv = realloc(t->values, sizeof(double) * (size_t)cap * t->ncols);
        if (nv) t->values = nv;
        char **nt = nv ? realloc(t->text, sizeof(char *) * (size_t)cap * t->ncols) : NULL;
        if (!nv || !nt) {
            run->nomem = 1;
            return -1;
        }
        t->text = nt;
        memset(t->text + (size_t)t->cap_rows * t->ncols, 0,
               sizeof(char *) * (size_t)(cap - t->cap_rows) * t->ncols);
        t->cap_rows = cap;
    }
    double *row = t->values + (size_t)t->nrows * t->ncols;
    for (int c = 0; c < t->ncols; c++) row[c] = t->cols[c].is_text || !v ? (double)NAN : v[c];
    return t->nrows++;
}

void wr_rp_text(repro_run *run, wr_table *t, int row, int col, const char *s)
{
    if (!t || row < 0 || row >= t->nrows || col < 0 || col >= t->ncols || !t->cols[col].is_text)
        return;
    char **slot = &t->text[(size_t)row * t->ncols + col];
    free(*slot);
    size_t n = strlen(s) + 1;
    *slot = malloc(n);
    if (!*slot) {
        run->nomem = 1;
        return;
    }
    memcpy(*slot, s, n);
}

void wr_rp_table_free(wr_table *t)
{
    if (!t) return;
    if (t->text)
        for (size_t i = 0; i < (size_t)t->nrows * t->ncols; i++) free(t->text[i]);
    free(t->text);
    free(t->values);
    free(t->cols);
    free(t);
}
