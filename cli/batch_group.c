/*
 * A group job of `wrsim batch`: several harmonic and random cases computed together in SIMD
 * lanes (random: as below, with cli_random_* of random_cli.h), in one
 * forked child of a worker (cli/batch_pool.c), each case still parsed, checked and printed by
 * the harmonic command's own code (harmonic_cli.h) and reported on its own.
 *
 * The child takes the cases in order. Each case's stdout and stderr are redirected (dup2) to a
 * memory file of its own for everything done on its behalf: parsing and checking (its errors),
 * and later its result. A case that is one harmonic run (one wheel at a fixed point, one load,
 * no --out) gives its model and run's parameters to the group; any other case (several
 * loads, wheels, --moving, ...) is computed on its own right away, exactly as the command.
 * The group's runs then advance together through the library's wr_model_harmonic_run_many and
 * wr_model_random_run_many (one-wheel runs side by side in SIMD lanes; every result bit for
 * bit the single run's), after which each case completes and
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

_Noreturn void cli_batch_group_child(int n, const int *argc, char **const *argv, int frame_fd,
                                    int err_fd)
{
    gcase g[WR_BATCH_GROUP_MAX];
    /* harmonic: each single run's model, parameters and contact (into dst) */
    const wr_model *hm[WR_BATCH_GROUP_MAX];
    const wr_harmonic_params *p[WR_BATCH_GROUP_MAX];
    int linear[WR_BATCH_GROUP_MAX];
    wr_harmonic_result res[WR_BATCH_GROUP_MAX], *dst[WR_BATCH_GROUP_MAX];
    int status[WR_BATCH_GROUP_MAX], nrun = 0;
    wr_error err[WR_BATCH_GROUP_MAX];
    /* random: the seed's runs (model, rp, rough, into rdst) */
    const wr_model *rm[WR_BATCH_GROUP_MAX];
    const wr_random_params *rp[WR_BATCH_GROUP_MAX];
    const wr_rough_series *rough[WR_BATCH_GROUP_MAX];
    wr_random_result rres[WR_BATCH_GROUP_MAX], *rdst[WR_BATCH_GROUP_MAX];
    int rstatus[WR_BATCH_GROUP_MAX], nrr = 0;
    wr_error rerr[WR_BATCH_GROUP_MAX];
    memset(err, 0, sizeof err);
    memset(rerr, 0, sizeof rerr);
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
            if ((g[c].rc = cli_random_prepare(g[c].r, &rm[nrr], &rp[nrr], &rough[nrr],
                                              &rdst[nrr])))
                continue;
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
        if ((g[c].rc = cli_harmonic_prepare(g[c].h, &hm[nrun], &p[nrun], &linear[nrun],
                                            &dst[nrun])))
            continue;
        g[c].lane = nrun++;
    }
    /* the library's lanes: one-wheel runs side by side, equal random models together */
    wr_model_harmonic_run_many(hm, p, linear, nrun, res, status, err);
    wr_model_random_run_many(rm, rp, rough, nrr, rres, rstatus, rerr);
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
        *rdst[g[c].rlane] = rres[g[c].rlane];
        g[c].rc = cli_random_done(g[c].r, rstatus[g[c].rlane], &rerr[g[c].rlane]);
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
