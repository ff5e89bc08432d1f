/*
 * One case of `wrsim batch`: which command a row runs, the options that command takes (asked of
 * the wrsim binary itself, so the batch never keeps a second copy of any option table), the
 * child's argv, its per-case directory, making a finished case durable, and the local run
 * loop (one process, a pool of children).
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "batch.h"

static const char *ALLOWED[] = {"harmonic", "random", "flat", "sweep", "threshold"};

int cli_batch_command_allowed(const char *name)
{
    for (size_t i = 0; i < sizeof ALLOWED / sizeof *ALLOWED; i++)
        if (!strcmp(name, ALLOWED[i])) return 1;
    return 0;
}

int cli_batch_cmdinfo_probe(const char *name, cli_batch_cmdinfo *ci)
{
    memset(ci, 0, sizeof *ci);
    snprintf(ci->name, sizeof ci->name, "%s", name);
    char *argv[] = {"wrsim", (char *)name, "--batch-probe=options", NULL};
    cli_batch_done d;
    char *out = NULL;
    if (cli_batch_run_one(argv, &d, &out) || d.exit_code != 0 || !out) {
        cli_error("batch", "cannot list the options of 'wrsim %s'", name);
        free(out);
        return -1;
    }
    int n = 0;
    for (char *p = out; *p; p++) n += *p == '\n';
    ci->opt = calloc((size_t)n + 1, sizeof *ci->opt);
    ci->has_value = calloc((size_t)n + 1, sizeof *ci->has_value);
    if (!ci->opt || !ci->has_value) {
        free(out);
        return -1;
    }
    for (char *save = NULL, *tok = strtok_r(out, "\n", &save); tok; tok = strtok_r(NULL, "\n", &save)) {
        size_t len = strlen(tok);
        int hv = len && tok[len - 1] == '=';
        if (hv) tok[len - 1] = 0;
        if (!strcmp(tok, "json")) ci->has_json = 1;
        if (!(ci->opt[ci->nopt] = strdup(tok))) break;
        ci->has_value[ci->nopt++] = hv;
    }
    free(out);
    return 0;
}

void cli_batch_cmdinfo_free(cli_batch_cmdinfo *ci)
{
    for (int i = 0; i < ci->nopt; i++) free(ci->opt[i]);
    free(ci->opt);
    free(ci->has_value);
    memset(ci, 0, sizeof *ci);
}

static const cli_batch_cmdinfo *info_of(const cli_batch_state *b, const char *name)
{
    for (int i = 0; i < b->ncmd; i++)
        if (!strcmp(b->cmd[i].name, name)) return &b->cmd[i];
    return NULL;
}

static const char *command_of(const cli_batch_state *b, int r)
{
    const char *c = b->col_command >= 0 ? b->table.cell[r][b->col_command] : "";
    return *c ? c : b->default_command;
}

static int is_true(const char *v) { return !strcmp(v, "1") || !strcmp(v, "true") || !strcmp(v, "yes"); }
static int is_false(const char *v) { return !*v || !strcmp(v, "0") || !strcmp(v, "false") || !strcmp(v, "no"); }

int cli_batch_case_dir(const cli_batch_state *b, int r, char *path, size_t n, char *msg, size_t msglen)
{
    *path = 0;
    if (b->col_out < 0) return 0;
    const char *v = b->table.cell[r][b->col_out];
    if (is_false(v)) return 0;
    if (strchr(v, '/') || !strcmp(v, ".") || !strcmp(v, "..") || strlen(v) > 200) {
        snprintf(msg, msglen, "out = '%s': give a plain file name (it is written into "
                              "DIR/cases/<row>/), or leave the cell empty", v);
        return -1;
    }
    snprintf(path, n, "%s/cases/%d", b->outdir, r + 1);
    return 1;
}

char **cli_batch_argv(const cli_batch_state *b, int r, int validate, char *msg, size_t msglen)
{
    const cli_batch_table *t = &b->table;
    const char *cmd = command_of(b, r);
    const cli_batch_cmdinfo *ci = info_of(b, cmd ? cmd : "");
    if (!ci) {
        snprintf(msg, msglen, "command '%s': not one batch runs (harmonic, random, flat, sweep, "
                              "threshold)", cmd ? cmd : "");
        return NULL;
    }
    char **v = calloc((size_t)t->ncols + (size_t)b->ncommon + 6, sizeof *v);
    if (!v) {
        snprintf(msg, msglen, "out of memory");
        return NULL;
    }
    int n = 0, bad = 0;
    v[n++] = strdup("wrsim");
    v[n++] = strdup(cmd);
    if (ci->has_json) v[n++] = strdup("--json");
    v[n++] = strdup("--batch-probe=case");
    if (validate) v[n++] = strdup("--batch-probe=validate");
    /* the options after --: by their full names, and not where a case writes (--out: the
     * table's out column, under DIR/cases/<row>/) nor the batch's own protocol */
    for (int i = 0; i < b->ncommon && !bad; i++) {
        const char *a = b->common[i];
        if (strncmp(a, "--", 2)) continue; /* a value */
        char name[128];
        snprintf(name, sizeof name, "%s", a + 2);
        name[strcspn(name, "=")] = 0;
        int k = -1;
        for (int j = 0; j < ci->nopt; j++)
            if (!strcmp(ci->opt[j], name)) k = j;
        if (k < 0 || !strcmp(name, "out") || !strcmp(name, "plot")) {
            snprintf(msg, msglen, "'%s' after --: %s", a,
                     !strcmp(name, "out")    ? "a case writes only into DIR/cases/<row>/ (give "
                                               "the table's out column)"
                     : !strcmp(name, "plot") ? "a case writes only into DIR/cases/<row>/ (a "
                                               "batch does not plot its cases)"
                                             : "not an option of this command by its full name");
            bad = 1;
        }
    }
    for (int i = 0; i < b->ncommon && !bad; i++) v[n++] = strdup(b->common[i]);
    for (int c = 0; c < t->ncols && !bad; c++) {
        const char *name = t->col[c], *val = t->cell[r][c];
        if (c == b->col_command || c == b->col_out || !*val) continue;
        int k = -1;
        for (int i = 0; i < ci->nopt; i++)
            if (!strcmp(ci->opt[i], name)) k = i;
        if (k >= 0 && !strcmp(name, "plot")) {
            snprintf(msg, msglen, "column 'plot': a case writes only into DIR/cases/<row>/ (a "
                     "batch does not plot its cases; plot from results.csv)");
            bad = 1;
            break;
        }
        if (k < 0) { /* a column names an option exactly (no prefix, no '=') */
            snprintf(msg, msglen, "column '%.60s': not an option of wrsim %s by its full name%s",
                     name, cmd, strchr(name, '=') ? " (a header cell holds a name, no '=')" : "");
            bad = 1;
            break;
        }
        char *a = NULL;
        if (k >= 0 && !ci->has_value[k]) {
            if (is_true(val)) {
                if (asprintf(&a, "--%s", name) < 0) a = NULL;
            } else if (!is_false(val)) {
                snprintf(msg, msglen, "%s = '%s': a switch takes true/false, yes/no or 1/0",
                         name, val);
                bad = 1;
                break;
            } else {
                continue;
            }
        } else if (asprintf(&a, "--%s=%s", name, val) < 0) {
            a = NULL;
        }
        if (!a) {
            snprintf(msg, msglen, "out of memory");
            bad = 1;
            break;
        }
        v[n++] = a;
    }
    char dir[4300];
    if (!bad) {
        int has = cli_batch_case_dir(b, r, dir, sizeof dir, msg, msglen);
        if (has < 0) bad = 1;
        else if (has && asprintf(&v[n++], "--out=%s/%s", dir, t->cell[r][b->col_out]) < 0) {
            v[--n] = NULL;
            snprintf(msg, msglen, "out of memory");
            bad = 1;
        }
    }
    for (int i = 0; i < n && !bad; i++)
        if (!v[i]) {
            snprintf(msg, msglen, "out of memory");
            bad = 1;
        }
    if (bad) {
        cli_batch_argv_free(v);
        return NULL;
    }
    return v;
}

void cli_batch_argv_free(char **argv)
{
    if (!argv) return;
    for (char **p = argv; *p; p++) free(*p);
    free(argv);
}

/* mkdir -p of DIR/cases/<row>: the components under DIR made if missing, and none may be a
 * symlink (a batch directory's entries are not followed out of it: a link planted in DIR,
 * e.g. cases/3 -> /etc, would make a case write there); ELOOP then. */
static int mkdir_p(const char *outdir, const char *path)
{
    char tmp[4300];
    snprintf(tmp, sizeof tmp, "%s", path);
    const size_t skip = strlen(outdir); /* DIR itself may be reached through links */
    for (char *p = tmp + 1; *p; p++)
        if (*p == '/') {
            *p = 0;
            struct stat st;
            if ((size_t)(p - tmp) > skip && lstat(tmp, &st) == 0 && S_ISLNK(st.st_mode)) {
                errno = ELOOP;
                return -1;
            }
            if (mkdir(tmp, 0755) && errno != EEXIST) return -1;
            *p = '/';
        }
    struct stat st;
    if (lstat(tmp, &st) == 0 && S_ISLNK(st.st_mode)) {
        errno = ELOOP;
        return -1;
    }
    return mkdir(tmp, 0755) && errno != EEXIST ? -1 : 0;
}

int cli_batch_start_row(const cli_batch_state *b, cli_batch_pool *pool, int r, int validate)
{
    char msg[512], dir[4300];
    char **argv = cli_batch_argv(b, r, validate, msg, sizeof msg);
    if (!argv) {
        cli_error("batch", "line %d: %s", b->table.line[r], msg);
        return -1;
    }
    if (!validate && cli_batch_case_dir(b, r, dir, sizeof dir, msg, sizeof msg) > 0 &&
        mkdir_p(b->outdir, dir)) {
        cli_error("batch", "cannot create '%s': %s%s", dir, strerror(errno),
                     errno == ELOOP ? " (a symlink inside the batch directory is not followed)"
                                    : "");
        cli_batch_argv_free(argv);
        return -1;
    }
    int rc = cli_batch_pool_start(pool, r, argv);
    if (rc) cli_error("batch", "cannot start the case of line %d: %s", b->table.line[r],
                         strerror(errno));
    cli_batch_argv_free(argv);
    return rc;
}

/* May row r share a group job: a harmonic or random row that writes no --out files. */
static int groupable(const cli_batch_state *b, int r)
{
    char msg[512], dir[4300];
    const char *cmd = command_of(b, r) ? command_of(b, r) : "";
    return (!strcmp(cmd, "harmonic") || !strcmp(cmd, "random")) &&
           cli_batch_case_dir(b, r, dir, sizeof dir, msg, sizeof msg) == 0;
}

int cli_batch_group_size(const cli_batch_state *b, int left, int slots)
{
    if (!b->lanes) return 1;
    int g = (left + 4 * slots - 1) / (4 * (slots > 0 ? slots : 1));
    return g < 4 ? 4 : g > WR_BATCH_GROUP_MAX ? WR_BATCH_GROUP_MAX : g;
}

int cli_batch_start_next(const cli_batch_state *b, cli_batch_pool *pool, const int *q, int nq, int *next,
                        int validate, int gmax)
{
    int k = *next, n = 1;
    if (gmax > WR_BATCH_GROUP_MAX) gmax = WR_BATCH_GROUP_MAX;
    if (b->lanes && gmax > 1 && groupable(b, q[k]))
        while (n < gmax && k + n < nq && groupable(b, q[k + n])) n++;
    *next = k + n;
    if (n == 1) return cli_batch_start_row(b, pool, q[k], validate);
    char **argv[WR_BATCH_GROUP_MAX];
    long tags[WR_BATCH_GROUP_MAX];
    char msg[512];
    int rc = 0, made = 0;
    for (; made < n; made++) {
        tags[made] = q[k + made];
        if (!(argv[made] = cli_batch_argv(b, q[k + made], validate, msg, sizeof msg))) {
            cli_error("batch", "line %d: %s", b->table.line[q[k + made]], msg);
            rc = -1;
            break;
        }
    }
    if (!rc && (rc = cli_batch_pool_start_group(pool, tags, (char *const *const *)argv, n)))
        cli_error("batch", "cannot start the cases of lines %d to %d: %s", b->table.line[q[k]],
                     b->table.line[q[k + n - 1]], strerror(errno));
    for (int i = 0; i < made; i++) cli_batch_argv_free(argv[i]);
    return rc;
}

static int sync_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)ftw;
    if (flag != FTW_F && flag != FTW_D && flag != FTW_DP) return 0;
    if (!S_ISREG(st->st_mode) && !S_ISDIR(st->st_mode)) return 0;
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return -1;
    int rc = fsync(fd);
    close(fd);
    return rc;
}

int cli_batch_case_sync(const char *case_dir)
{
    return nftw(case_dir, sync_entry, 16, FTW_PHYS | FTW_DEPTH);
}

int cli_batch_finish_row(const cli_batch_state *b, int r)
{
    char msg[512], dir[4300];
    if (cli_batch_case_dir(b, r, dir, sizeof dir, msg, sizeof msg) <= 0) return 0;
    if (cli_batch_case_sync(dir)) {
        cli_error("batch", "cannot sync '%s': %s", dir, strerror(errno));
        return -1;
    }
    return 0;
}

int cli_batch_local_run(const cli_batch_state *b, int validate, const int *todo, int ntodo,
                       cli_batch_commit_fn commit, void *ctx)
{
    cli_batch_pool *pool;
    if (cli_batch_pool_create(b->jobs, b->threads, &pool)) {
        cli_error("batch", "cannot start the process pool: %s", strerror(errno));
        return -1;
    }
    int next = 0, done = 0, rc = 0;
    while (done < ntodo) {
        while (!rc && next < ntodo && cli_batch_pool_free_slots(pool) > 0)
            if (cli_batch_start_next(b, pool, todo, ntodo, &next, validate,
                                    cli_batch_group_size(b, ntodo - next, b->jobs)))
                rc = -1;
        if (rc && cli_batch_pool_running(pool) == 0) break;
        cli_batch_done d;
        int w = cli_batch_pool_wait(pool, b->progress ? 250 : -1, &d);
        if (w < 0) {
            cli_error("batch", "waiting for the cases: %s", strerror(errno));
            rc = -1;
            break;
        }
        if (w == 1) {
            done++;
            int r = (int)d.tag;
            if (!validate && !d.signaled && cli_batch_finish_row(b, r)) rc = -1;
            if (!rc && commit(ctx, r, &d)) rc = -1;
        }
        if (commit(ctx, -1, NULL)) rc = -1; /* progress tick */
    }
    cli_batch_pool_destroy(pool);
    return rc;
}
