/*
 * A group job of `wrsim batch`: several harmonic and random cases computed together in SIMD
 * lanes (random: as below, with cli_random_* of random_cli.h and wr_random_run_many), in one
 * forked child of a worker (cli/batch_pool.c), each case still parsed, checked and printed by
 * the harmonic command's own code (harmonic_cli.h) and reported on its own.
 *
 * The child takes the cases in order. Each case's stdout and stderr are redirected (dup2) to a
 * memory file of its own for everything done on its behalf: parsing and checking (its errors),
 * and later its result. A case that is one harmonic run (one wheel at a fixed point, one load,
 * no --out) gives its run's parameters, law and track to the group; any other case (several
 * loads, wheels, --moving, ...) is computed on its own right away, exactly as the command.
 * The group's runs then advance together through wr_harmonic_run_many (the sweep's lane
 * driver; every result bit for bit wr_harmonic_run's), after which each case completes and
 * prints its result as the command does. Finally every case's captured streams go out as one
 * frame (exit code, stdout, stderr), in case order, so the batch commits each case on its own
 * and results.csv is byte for byte that of one child per case (tests/cli_batch_lanes.sh).
 *
 * In validation mode (--batch-probe=validate in the argv) the cases are only parsed and
 * checked, which saves a fork per row.
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "batch.h"
#include "harmonic_cli.h"
#include "random_cli.h"

typedef struct gcase {
    int out, err; /* memory files of its stdout and stderr, -1: none */
    int rc;       /* its exit code so far */
    int outfail;  /* an output of it failed for a reason of the machine (not committed) */
    int lane;     /* its run in the group's harmonic runs, or -1 */
    int rlane;    /* its seed's run in the group's random runs, or -1 */
    cli_hcase *h;
    cli_rcase *r;
} gcase;

static int memfile(void)
{
    int fd = memfd_create("wrsim-case", MFD_CLOEXEC);
    if (fd < 0) {
        FILE *f = tmpfile();
        fd = f ? dup(fileno(f)) : -1;
        if (f) fclose(f);
    }
    return fd;
}

/* Streams to case g's memory files (fflush first: nothing of one case goes to another). */
/* Streams to case g (NULL: none); a failed output so far is the previous case's. */
static void to_case(gcase *g)
{
    static gcase *cur;
    fflush(stdout);
    fflush(stderr);
    if (cur && cli_output_failed) cur->outfail = 1;
    cli_output_failed = 0;
    cur = g;
    if (!g) return;
    dup2(g->out, 1);
    dup2(g->err, 2);
}

/* Append memory file fd's bytes to *p (size *n). */
static int slurp(int fd, char **p, size_t *n)
{
    off_t len = lseek(fd, 0, SEEK_END);
    if (len < 0) return -1;
    char *q = realloc(*p, *n + (size_t)len + 1);
    if (!q) return -1;
    *p = q;
    size_t got = 0;
    while (got < (size_t)len) {
        ssize_t k = pread(fd, q + *n + got, (size_t)len - got, (off_t)got);
        if (k <= 0) return -1;
        got += (size_t)k;
    }
    *n += got;
    return 0;
}

static wr_error rerr[WR_BATCH_GROUP_MAX];

/* The seed's runs of the random cases, those on the same model (law, track, receptance bit for
 * bit) together through one wr_random_run_many (each result wr_random_run's, bit for bit):
 * results into rdst[k], the status into g[case].rc, the error into rerr[k]. */
static void run_random(gcase *g, int n, const wr_random_params **rp,
                       const wr_model_siso *const *siso, const wr_rough_series **rough,
                       wr_random_result **rdst, const int *rcase)
{
    int done[WR_BATCH_GROUP_MAX] = {0};
    for (int k = 0; k < n; k++) {
        if (done[k]) continue;
        const wr_random_params *p[WR_BATCH_GROUP_MAX];
        const wr_rough_series *r[WR_BATCH_GROUP_MAX];
        wr_random_result res[WR_BATCH_GROUP_MAX];
        int idx[WR_BATCH_GROUP_MAX], st[WR_BATCH_GROUP_MAX], m = 0;
        for (int j = k; j < n; j++)
            if (!done[j] && (j == k || cli_random_same_model(g[rcase[k]].r, g[rcase[j]].r))) {
                done[j] = 1;
                idx[m] = j;
                p[m] = rp[j];
                r[m++] = rough[j];
            }
        wr_error e = {0};
        const wr_model_siso *o = siso[k];
        for (int i = 0; i < m; i++) st[i] = WR_EINVAL; /* a status the call did not set fails */
        int rc = wr_random_run_many(p, &o->law_nl, &o->ops, r, m, o->alpha_R, o->alpha_ctx, res,
                                    st, &e);
        for (int i = 0, first = 1; i < m; i++) {
            /* the first failing run's error is e; a later one's is its own single run's */
            if (st[i] && !first)
                st[i] = wr_random_run(p[i], &o->law_nl, &o->ops, r[i], o->alpha_R, o->alpha_ctx,
                                      NULL, NULL, &res[i], &rerr[idx[i]]);
            else if (st[i]) {
                rerr[idx[i]] = e;
                st[i] = rc ? rc : st[i];
                first = 0;
            }
            *rdst[idx[i]] = res[i];
            g[rcase[idx[i]]].rc = st[i];
        }
    }
}

_Noreturn void cli_batch_group_child(int n, const int *argc, char **const *argv, int frame_fd,
                                    int err_fd)
{
    gcase g[WR_BATCH_GROUP_MAX];
    const wr_harmonic_params *p[WR_BATCH_GROUP_MAX];
    const wr_contact *law[WR_BATCH_GROUP_MAX];
    const wr_track_ops *track[WR_BATCH_GROUP_MAX];
    wr_harmonic_result res[WR_BATCH_GROUP_MAX], *dst[WR_BATCH_GROUP_MAX];
    int status[WR_BATCH_GROUP_MAX], nrun = 0;
    wr_error err[WR_BATCH_GROUP_MAX];
    /* random: the seed's runs (rp, rough, into rdst), rsiso their model's law and track */
    const wr_random_params *rp[WR_BATCH_GROUP_MAX];
    const wr_model_siso *rsiso[WR_BATCH_GROUP_MAX];
    const wr_rough_series *rough[WR_BATCH_GROUP_MAX];
    wr_random_result *rdst[WR_BATCH_GROUP_MAX];
    int rcase[WR_BATCH_GROUP_MAX], nrr = 0;
    memset(err, 0, sizeof err);
    memset(res, 0, sizeof res);
    int null = open("/dev/null", O_RDWR);
    if (null >= 0) { /* nothing reaches the worker's own stdout, the batch's frame stream */
        dup2(null, 0);
        dup2(null, 1);
    }
    dup2(err_fd, 2);
    signal(SIGPIPE, SIG_DFL);
    for (int c = 0; c < n; c++) {
        g[c] = (gcase){.out = memfile(), .err = memfile(), .rc = WR_EXIT_FAIL, .lane = -1,
                       .rlane = -1};
        if (g[c].out < 0 || g[c].err < 0) {
            fprintf(stderr, "wrsim batch: error: no memory file for a case's output\n");
            exit(WR_EXIT_FAIL);
        }
        to_case(&g[c]);
        if (argc[c] >= 2 && !strcmp(argv[c][1], "random")) {
            g[c].rc = cli_random_parse(argc[c] - 1, argv[c] + 1, &g[c].r);
            if (g[c].rc || !g[c].r || cli_validate_only()) continue;
            if (!cli_random_single_run(g[c].r)) { /* not one run: the command's own way */
                g[c].rc = cli_random_compute(g[c].r);
                if (!g[c].rc) g[c].rc = cli_random_write(g[c].r);
                continue;
            }
            if ((g[c].rc = cli_random_prepare(g[c].r, &rp[nrr], &rsiso[nrr], &rough[nrr],
                                                 &rdst[nrr])))
                continue;
            rcase[nrr] = c;
            g[c].rlane = nrr++;
            continue;
        }
        if (argc[c] < 2 || strcmp(argv[c][1], "harmonic")) {
            fprintf(stderr, "wrsim batch: error: a group runs harmonic and random cases only\n");
            continue;
        }
        g[c].rc = cli_harmonic_parse(argc[c] - 1, argv[c] + 1, &g[c].h);
        if (g[c].rc || !g[c].h || cli_validate_only()) continue;
        if (!cli_harmonic_single_run(g[c].h)) { /* not one run: the command's own way */
            g[c].rc = cli_harmonic_compute(g[c].h);
            if (!g[c].rc) g[c].rc = cli_harmonic_write(g[c].h);
            continue;
        }
        if ((g[c].rc = cli_harmonic_prepare(g[c].h, &p[nrun], &law[nrun], &track[nrun],
                                               &dst[nrun])))
            continue;
        g[c].lane = nrun++;
    }
    wr_harmonic_run_many(p, law, track, nrun, res, status, err);
    run_random(g, nrr, rp, rsiso, rough, rdst, rcase);
    for (int c = 0; c < n; c++) {
        if (g[c].lane < 0) continue;
        const int k = g[c].lane;
        to_case(&g[c]);
        *dst[k] = res[k];
        g[c].rc = cli_harmonic_done(g[c].h, status[k], &err[k]);
        if (!g[c].rc) g[c].rc = cli_harmonic_write(g[c].h);
    }
    for (int c = 0; c < n; c++) {
        if (g[c].rlane < 0) continue;
        to_case(&g[c]);
        g[c].rc = cli_random_done(g[c].r, g[c].rc, &rerr[g[c].rlane]);
        if (!g[c].rc) g[c].rc = cli_random_write(g[c].r);
    }
    to_case(NULL);
    dup2(err_fd, 2);
    for (int c = 0; c < n; c++) {
        char *b = NULL;
        size_t nb = 0, nout;
        if (slurp(g[c].out, &b, &nb)) exit(WR_EXIT_FAIL); /* the worker reports the rest */
        nout = nb;
        if (slurp(g[c].err, &b, &nb)) exit(WR_EXIT_FAIL);
        char fh[96];
        const int nc = g[c].rc && g[c].outfail; /* not committed: --resume runs it again */
        int hl = snprintf(fh, sizeof fh, "@ %d %d %zu %zu\n", g[c].rc, nc, nout, nb - nout);
        if (cli_batch_write_all(frame_fd, fh, (size_t)hl) ||
            cli_batch_write_all(frame_fd, b ? b : "", nb))
            exit(WR_EXIT_FAIL);
        free(b);
    }
    exit(WR_EXIT_OK);
}
