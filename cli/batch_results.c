/*
 * results.csv of `wrsim batch`: one row per case, in case order, with
 *   row, the case table's columns (verbatim), exit_code, error, then the case's summary:
 * the command's --json object flattened (nested keys joined by '_', array elements numbered
 * from 1: harmonics_2_amplitude_N; the bands of a "...bands" array by their nominal frequency
 * or wavelength: bands_800Hz_diff_dB; true/false as 1/0, null as an empty cell),
 * or, for a command without --json (sweep), its CSV table flattened as <command>_<i>_<column>.
 * The summary columns are the union over all cases, in order of first appearance over rows
 * 1..n, so the file depends only on the cases' outputs, never on which finished first. A
 * summary key equal to a table column is written as summary_<key>. Numbers are printed with
 * the fewest of 15, 16 or 17 significant digits that read back to the same double (exact).
 * Two passes over the rows (collect the column set, then write), so memory stays one row.
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <search.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "batch.h"

typedef struct kv {
    char *k, *v;
} kv;

typedef struct kvlist {
    kv *a;
    int n, cap;
    int oom;
} kvlist;

static void kv_add(kvlist *l, const char *k, const char *v)
{
    if (l->oom) return;
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 64;
        kv *a = realloc(l->a, sizeof *a * (size_t)cap);
        if (!a) {
            l->oom = 1;
            return;
        }
        l->a = a;
        l->cap = cap;
    }
    l->a[l->n].k = strdup(k);
    l->a[l->n].v = strdup(v);
    if (!l->a[l->n].k || !l->a[l->n].v) {
        free(l->a[l->n].k);
        free(l->a[l->n].v);
        l->oom = 1;
        return;
    }
    l->n++;
}

static void kv_clear(kvlist *l)
{
    for (int i = 0; i < l->n; i++) {
        free(l->a[i].k);
        free(l->a[i].v);
    }
    l->n = 0;
}

/* Shortest of %.15g, %.16g, %.17g that reads back exactly. */
static void fmt_num(double v, char *s, size_t n)
{
    for (int p = 15; p <= 17; p++) {
        snprintf(s, n, "%.*g", p, v);
        if (strtod(s, NULL) == v) return;
    }
}

/* The label of element c of an array named prefix: a band of a "...bands" array by its
 * nominal frequency or wavelength (bands_800Hz, wavelength_bands_31.5mm: the same columns in
 * every row), else its number from 1. */
static void element_key(const char *prefix, const cJSON *c, int i, char *key, size_t n)
{
    const size_t pl = strlen(prefix);
    if (pl >= 5 && !strcmp(prefix + pl - 5, "bands") && cJSON_IsObject(c)) {
        const cJSON *f = cJSON_GetObjectItemCaseSensitive(c, "f_Hz");
        const cJSON *w = cJSON_GetObjectItemCaseSensitive(c, "lambda_mm");
        if (cJSON_IsNumber(f)) {
            snprintf(key, n, "%s_%gHz", prefix, f->valuedouble);
            return;
        }
        if (cJSON_IsNumber(w)) {
            snprintf(key, n, "%s_%gmm", prefix, w->valuedouble);
            return;
        }
    }
    snprintf(key, n, "%s%s%d", prefix, *prefix ? "_" : "", i);
}

static void flatten(const cJSON *j, const char *prefix, kvlist *l)
{
    char key[1024], val[64];
    if (cJSON_IsObject(j) || cJSON_IsArray(j)) {
        int i = 0;
        for (const cJSON *c = j->child; c; c = c->next) {
            i++;
            if (cJSON_IsArray(j))
                element_key(prefix, c, i, key, sizeof key);
            else
                snprintf(key, sizeof key, "%s%s%s", prefix, *prefix ? "_" : "", c->string);
            flatten(c, key, l);
        }
        return;
    }
    if (cJSON_IsNumber(j)) {
        fmt_num(j->valuedouble, val, sizeof val);
        kv_add(l, prefix, val);
    } else if (cJSON_IsBool(j)) {
        kv_add(l, prefix, cJSON_IsTrue(j) ? "1" : "0");
    } else if (cJSON_IsString(j)) {
        kv_add(l, prefix, j->valuestring);
    } else {
        kv_add(l, prefix, ""); /* null: a non-finite number */
    }
}

/* The command of row r (its cell, or the batch default). */
static const char *row_command(const cli_batch_table *t, int r, const char *dflt)
{
    int c = cli_batch_table_col(t, "command");
    return c >= 0 && *t->cell[r][c] ? t->cell[r][c] : dflt;
}

/* The summary of one committed case as key/value pairs. */
static int summary(const cli_batch_record *rec, const char *command, kvlist *l)
{
    kv_clear(l);
    if (!rec->done || rec->nout == 0) return 0;
    const char *p = rec->out;
    while (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r') p++;
    if (*p == '{') {
        cJSON *j = cJSON_Parse(rec->out);
        if (!j) return -1;
        flatten(j, "", l);
        cJSON_Delete(j);
    } else { /* a CSV table on stdout */
        cli_batch_table t;
        char msg[256];
        char *copy = malloc(rec->nout + 1);
        if (!copy) return -1;
        memcpy(copy, rec->out, rec->nout + 1);
        if (cli_batch_table_parse(copy, rec->nout, &t, msg, sizeof msg)) return -1;
        char key[1024];
        for (int r = 0; r < t.nrows; r++)
            for (int c = 0; c < t.ncols; c++) {
                snprintf(key, sizeof key, "%s_%d_%s", command, r + 1, t.col[c]);
                kv_add(l, key, t.cell[r][c]);
            }
        cli_batch_table_free(&t);
    }
    return l->oom ? -1 : 0;
}

static void csv_cell(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n\r") && s[0] != ' ' && (!*s || s[strlen(s) - 1] != ' ')) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

/* The first line of stderr naming an error (or the last line if none does). */
static void error_line(const cli_batch_record *rec, char *s, size_t n)
{
    *s = 0;
    if (rec->exit_code == 0 || !rec->err) return; /* not done: why it was not committed */
    const char *best = NULL, *last = NULL;
    for (const char *p = rec->err; *p;) {
        const char *e = strchr(p, '\n');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len) last = p;
        if (!best && len && memmem(p, len, "error:", 6)) best = p;
        p += len + (e ? 1 : 0);
    }
    const char *q = best ? best : last;
    if (!q) {
        snprintf(s, n, "exit %d", rec->exit_code);
        return;
    }
    const char *e = strchr(q, '\n');
    snprintf(s, n, "%.*s", (int)(e ? e - q : (long)strlen(q)), q);
}

int cli_batch_results_write(const char *dir, const cli_batch_table *t, const cli_batch_record *rec,
                           const char *dflt)
{
    const char *cmd = "batch";
    int rc = -1;
    struct hsearch_data h;
    memset(&h, 0, sizeof h);
    int cap = 1024, nkeys = 0;
    char **keys = malloc(sizeof *keys * (size_t)cap);
    char **vals = NULL;
    kvlist l = {0};
    wr_out o;
    int opened = 0;
    char path[4300];
    if (!keys || !hcreate_r(1u << 20, &h)) goto oom;
    /* pass 1: the union of summary keys */
    for (int r = 0; r < t->nrows; r++) {
        if (summary(&rec[r], row_command(t, r, dflt), &l)) {
            cli_error(cmd, "row %d: cannot read the case's output (%s)", r + 1,
                         l.oom ? "out of memory" : "not JSON or CSV");
            goto out;
        }
        for (int i = 0; i < l.n; i++) {
            ENTRY e = {.key = l.a[i].k, .data = NULL}, *hit;
            if (hsearch_r(e, FIND, &hit, &h)) continue;
            if (nkeys == cap) {
                char **nk = realloc(keys, sizeof *keys * (size_t)(cap *= 2));
                if (!nk) goto oom;
                keys = nk;
            }
            if (nkeys >= (1 << 19) || !(keys[nkeys] = strdup(l.a[i].k))) goto oom;
            e.key = keys[nkeys];
            e.data = (void *)(intptr_t)nkeys;
            if (!hsearch_r(e, ENTER, &hit, &h)) goto oom;
            nkeys++;
        }
    }
    vals = calloc((size_t)nkeys + 1, sizeof *vals);
    if (!vals) goto oom;
    snprintf(path, sizeof path, "%s/results.csv", dir);
    struct stat st; /* a symlink planted as DIR/results.csv is replaced, not followed */
    if (lstat(path, &st) == 0 && S_ISLNK(st.st_mode) && unlink(path)) {
        cli_error(cmd, "cannot remove the symlink '%s': %s", path, strerror(errno));
        goto out;
    }
    if (cli_out_open(&o, path, cmd)) goto out;
    opened = 1;
    fputs("row", o.fp);
    for (int c = 0; c < t->ncols; c++) {
        fputc(',', o.fp);
        csv_cell(o.fp, t->col[c]);
    }
    fputs(",exit_code,error", o.fp);
    for (int k = 0; k < nkeys; k++) {
        int clash = cli_batch_table_col(t, keys[k]) >= 0 || !strcmp(keys[k], "row") ||
                    !strcmp(keys[k], "exit_code") || !strcmp(keys[k], "error");
        fputs(clash ? ",summary_" : ",", o.fp);
        csv_cell(o.fp, keys[k]);
    }
    fputc('\n', o.fp);
    /* pass 2: the rows */
    for (int r = 0; r < t->nrows; r++) {
        summary(&rec[r], row_command(t, r, dflt), &l);
        for (int i = 0; i < l.n; i++) {
            ENTRY e = {.key = l.a[i].k, .data = NULL}, *hit;
            if (hsearch_r(e, FIND, &hit, &h)) vals[(intptr_t)hit->data] = l.a[i].v;
        }
        fprintf(o.fp, "%d", r + 1);
        for (int c = 0; c < t->ncols; c++) {
            fputc(',', o.fp);
            csv_cell(o.fp, t->cell[r][c]);
        }
        char err[512];
        error_line(&rec[r], err, sizeof err);
        if (rec[r].done)
            fprintf(o.fp, ",%d,", rec[r].exit_code);
        else
            fputs(",,", o.fp);
        char nr[600];
        if (!rec[r].done && err[0]) /* killed, or its output failed: why, for --resume */
            snprintf(nr, sizeof nr, "not committed: %s", err);
        csv_cell(o.fp, rec[r].done ? err : err[0] ? nr : "not run");
        for (int k = 0; k < nkeys; k++) {
            fputc(',', o.fp);
            if (vals[k]) csv_cell(o.fp, vals[k]);
            vals[k] = NULL;
        }
        fputc('\n', o.fp);
    }
    opened = 0;
    rc = cli_out_commit(&o, cmd) ? -1 : 0;
    goto out;
oom:
    cli_error(cmd, "out of memory writing the results");
out:
    if (opened) cli_out_abort(&o);
    kv_clear(&l);
    free(l.a);
    free(vals);
    for (int k = 0; k < nkeys; k++) free(keys[k]);
    free(keys);
    hdestroy_r(&h);
    return rc;
}
