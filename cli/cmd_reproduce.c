/*
 * wrsim reproduce: the whole of TM 852, end to end. The library's wr_repro_run recomputes
 * every figure and table from first principles and judges the claims; this command writes
 * the result, with a claims report, to a result directory that appears only when complete
 * (see repro_out.c). `make run` runs this.
 *
 * Steps: the study (wr_repro_run: track, harmonic and random stages), the result set
 * (repro_write.c: CSV and gnuplot scripts), rendering (gnuplot), the report. A library
 * failure fails the run (exit 2, nothing left behind); a tool that is not available makes
 * its figures "not rendered" in the report.
 */
#include <errno.h>
#include <omp.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "repro.h"

const char cli_reproduce_summary[] =
    "recompute every figure and table of TM 852, with a claims report";

static volatile sig_atomic_t interrupted = 0;

static void on_signal(int sig) { interrupted = sig; }


double repro_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void repro_progress(repro_ctx *c, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    cli_progress_note(&c->prog, msg);
}

void repro_param(repro_ctx *c, const char *fmt, ...)
{
    if (c->nparams >= (int)(sizeof c->params / sizeof *c->params)) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->params[c->nparams++], sizeof c->params[0], fmt, ap);
    va_end(ap);
}

static int parse_seed(const cli_opt *o, const char *v, char *msg, size_t n)
{
    char *end;
    errno = 0;
    unsigned long long x = strtoull(v, &end, 10);
    if (!*v || *end || errno || v[0] == '-' || x > 4294967295ULL) {
        snprintf(msg, n, "'%s' is not a seed (an integer 0..4294967295)", v);
        return -1;
    }
    *(uint32_t *)o->dest = (uint32_t)x;
    return 0;
}

/* wr_repro_run's progress: on a terminal, the message after the elapsed time; a received
 * SIGINT/SIGTERM stops the run. */
static int on_progress(void *ctx, const char *msg)
{
    repro_progress(ctx, "%s", msg);
    return interrupted != 0;
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    REPRO_CMD, "[--out DIR] [--quick] [--realisations N] [--seed N] [--figures LIST]",
    "Recomputes every figure and table of Wu & Thompson, ISVR TM 852 (2000) from first\n"
    "principles and writes them to DIR: for each figure its data (figNN*.csv, unit-bearing\n"
    "headers), an editable gnuplot script (figNN.gp) and the rendered figNN.png,\n"
    "figNN.svg and figNN.pdf (with gnuplot's pdfcairo); table2.csv/.md; report.md and a\n"
    "self-contained report.html with a verdict\n"
    "on each of the paper's 17 quantitative claims (model.md section 11); claims.csv and\n"
    "figures.csv. DIR is built as DIR.tmp.XXXXXX and renamed into place only when complete;\n"
    "an existing DIR is replaced only if it is an earlier result set.\n"
    "gnuplot is found on PATH, or given by WRSIM_GNUPLOT=/path (WRSIM_GNUPLOT=none: do not\n"
    "render; the report then says how to). Progress goes to stderr when it is a terminal.\n"
    "Threads: OMP_NUM_THREADS.",
    "  wrsim reproduce --out results\n  wrsim reproduce --quick --out /tmp/r\n"
    "  WRSIM_GNUPLOT=none wrsim reproduce --figures fig04,fig09 --out /tmp/r"};

int cli_reproduce(int argc, char **argv)
{
    static repro_ctx ctx; /* large: keep it off the stack */
    repro_ctx *c = &ctx;
    memset(c, 0, sizeof *c);
    c->out_dir = "results";
    c->nreal = 0;
    c->seed = 1;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &c->out_dir, "DIR",
                            "result directory (default results)", NULL});
    cli_opt_add(&s, (cli_opt){"quick", OPT_FLAG, Q_NUMBER, &c->quick, NULL,
                            "coarser grids and fewer realisations (for tests; well under a minute)",
                            NULL});
    cli_opt_add(&s, (cli_opt){"realisations", OPT_INT, Q_NUMBER, &c->nreal, "N",
                            "random-roughness realisations per case (default 5, --quick 2)", NULL});
    cli_opt_add(&s, (cli_opt){"seed", OPT_FN, Q_NUMBER, &c->seed, "N",
                            "first random seed; realisation k uses seed N+k (default 1)",
                            parse_seed});
    cli_opt_add(&s, (cli_opt){"figures", OPT_STRING, Q_NUMBER, &c->only, "LIST",
                            "only these figures, e.g. fig04,fig09 (default all; claims of the "
                            "others are then not computed)",
                            NULL});
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    wr_repro_options o;
    wr_repro_options_default(&o);
    o.quick = c->quick;
    o.realisations = c->nreal;
    o.seed = c->seed;
    o.figures = c->only;
    wr_error err = {0};
    if (cli_opt_given(&s, "realisations") && c->nreal < 1) { /* 0 is the library's default */
        cli_error(REPRO_CMD, "--realisations %d: must be 1..1000", c->nreal);
        return WR_EXIT_USAGE;
    }
    if (wr_repro_options_check(&o, &err)) {
        cli_error(REPRO_CMD, "--%s", err.msg);
        return WR_EXIT_USAGE;
    }
    c->t_start = repro_now();
    cli_progress_start(&c->prog, REPRO_CMD, "stages");
    c->nthreads = omp_get_max_threads();
    repro_gp_find(c);
    if (repro_dir_begin(c)) return WR_EXIT_FAIL;

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESETHAND; /* a second signal kills at once */
    sigemptyset(&sa.sa_mask);
    struct sigaction old_int, old_term;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);

    int failed = wr_repro_run(&o, on_progress, c, &c->res, &err) != WR_OK;
    if (failed && !interrupted) cli_error(REPRO_CMD, "%s", err.msg);
    if (!failed) {
        c->claims = c->res->claims;
        c->nreal = c->res->options.realisations;
        for (int i = 0; i < c->res->nparams; i++) repro_param(c, "%s", c->res->params[i]);
        failed = interrupted || repro_write_figures(c) != 0;
    }
    if (!failed && !interrupted) {
        double t = repro_now();
        repro_progress(c, "rendering figures with gnuplot");
        repro_gp_render_all(c);
        repro_param(c, "stage rendering: %.2f s", repro_now() - t);
        c->wall_s = repro_now() - c->t_start;
        failed = interrupted || repro_report(c) != 0;
    }
    if (!failed && !interrupted) failed = repro_dir_commit(c) != 0;
    if (c->prog.mode == CLI_PROGRESS_TTY && c->prog.printed) fprintf(stderr, "\r\033[K");
    if (failed || interrupted) {
        if (interrupted) cli_error(REPRO_CMD, "interrupted: %s was not written", c->out_dir);
        repro_dir_abort(c);
        wr_repro_result_destroy(c->res);
        sigaction(SIGINT, &old_int, NULL);
        sigaction(SIGTERM, &old_term, NULL);
        if (interrupted) raise((int)interrupted);
        return WR_EXIT_FAIL;
    }
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    int na = 0, nd = 0, nr = 0, nc = 0;
    for (int i = 0; i < REPRO_NCLAIMS; i++) {
        na += c->claims[i].verdict == WR_REPRO_AGREES;
        nd += c->claims[i].verdict == WR_REPRO_DIFFERS;
    }
    for (int i = 0; i < c->nfigs; i++) {
        nc += c->figs[i].computed;
        nr += c->figs[i].rendered;
    }
    printf("wrsim reproduce: %s/report.md (and report.html): %d of %d claims agree, %d differ, "
           "%d not computed; %d figures computed, %d rendered; %.1f s\n",
           c->out_dir, na, REPRO_NCLAIMS, nd, REPRO_NCLAIMS - na - nd, nc, nr, c->wall_s);
    if (!c->gnuplot[0])
        printf("wrsim reproduce: figures not rendered (%s): run 'gnuplot figNN.gp' in %s\n",
               c->gnuplot_why, c->out_dir);
    wr_repro_result_destroy(c->res);
    return WR_EXIT_OK;
}
