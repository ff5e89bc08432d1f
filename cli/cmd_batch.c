/*
 * wrsim batch: run a table of cases (one CSV row each) through the harmonic, random, flat,
 * sweep or threshold command, in parallel, over MPI ranks when started by mpirun, committing
 * each finished case to a journal so that a killed batch resumes where it stopped.
 *
 * Order of work: read the table (rank 0; shared with the other ranks), check its structure,
 * ask the binary for each command's options, check every row by running it in validation
 * mode (the command parses and checks everything, then stops: no row computes before all
 * are known to be good), create DIR and its journal, run the rows not yet committed, write
 * DIR/results.csv from the journal in row order. docs/batch.md has the design.
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include <zlib.h>

#include "batch.h"
#include "progress.h"

const char cli_batch_summary[] = "run a table of cases in parallel (MPI, resumable): results.csv";

#define BATCH_MARKER ".wrsim-batch"

typedef struct run_ctx {
    const cli_batch_state *b;
    int validate;
    cli_batch_record *rec;
    cli_batch_journal *j;
    int done, total, failed, bad_rows;
    char **why; /* validation: the message of each bad row, printed in row order */
    cli_progress prog;
    int io_failed;
} run_ctx;

/* "wrsim harmonic: error: X" -> "harmonic: X" (the first error line of a child's stderr). */
static void child_error(const char *err, char *s, size_t n)
{
    const char *p = err ? strstr(err, "error: ") : NULL;
    const char *line = p;
    while (line && line > err && line[-1] != '\n') line--;
    if (!p) {
        snprintf(s, n, "%s", err && *err ? err : "(no message)");
    } else {
        const char *e = strchr(p, '\n');
        const char *name = line;
        if (!strncmp(name, "wrsim ", 6)) name += 6;
        int nl = (int)(p - name);
        while (nl > 0 && (name[nl - 1] == ' ' || name[nl - 1] == ':')) nl--;
        snprintf(s, n, "%.*s: %.*s", nl, name, (int)(e ? e - p - 7 : (long)strlen(p + 7)), p + 7);
    }
    size_t l = strlen(s);
    while (l && (s[l - 1] == '\n' || s[l - 1] == '\r')) s[--l] = 0;
}

/* The batch's progress line (cli/progress.h), with the failures so far. */
static void progress(run_ctx *c, int final)
{
    char extra[48] = "";
    if (c->failed) snprintf(extra, sizeof extra, " (failed: %d)", c->failed);
    if (final) cli_progress_end(&c->prog, c->done, c->total, extra);
    else cli_progress_update(&c->prog, c->done, c->total, extra);
}

static int on_result(void *vctx, int row, const cli_batch_done *d)
{
    run_ctx *c = vctx;
    if (row < 0) {
        progress(c, 0);
        return 0;
    }
    c->done++;
    if (c->validate) {
        if (d->exit_code != 0) {
            char m[600];
            child_error(d->err, m, sizeof m);
            free(c->why[row]);
            c->why[row] = strdup(m);
            c->bad_rows++;
        }
        return 0;
    }
    if (d->exit_code != 0) c->failed++;
    cli_batch_record *r = &c->rec[row];
    if (!d->signaled && c->j &&
        cli_batch_journal_append(c->j, row + 1, d->exit_code, d->out, d->nout, d->err, d->nerr)) {
        c->io_failed = 1;
        return -1;
    }
    free(r->out);
    free(r->err);
    r->out = strdup(d->out ? d->out : "");
    r->err = strdup(d->err ? d->err : "");
    if (!r->out || !r->err) return -1;
    r->nout = d->nout;
    r->nerr = d->nerr;
    r->exit_code = d->exit_code;
    r->done = !d->signaled;
    if (d->signaled && d->nerr == 0) {
        free(r->err);
        r->err = NULL;
        if (asprintf(&r->err, "wrsim batch: error: killed by signal %d\n", d->exit_code - 128) < 0)
            r->err = NULL;
    }
    return 0;
}

static int run_rows(const cli_batch_state *b, int mpi, int validate, const int *todo, int ntodo,
                    run_ctx *c)
{
    c->validate = validate;
    c->done = c->failed = c->bad_rows = 0;
    c->total = ntodo;
    cli_progress_start(&c->prog, "batch", validate ? "rows checked" : "cases");
    c->prog.always_end = !validate;
    if (!b->progress) c->prog.mode = CLI_PROGRESS_OFF;
#ifdef WRSIM_HAVE_MPI
    int rc = mpi ? cli_batch_mpi_run(b, validate, todo, ntodo, on_result, c)
                 : cli_batch_local_run(b, validate, todo, ntodo, on_result, c);
#else
    (void)mpi;
    int rc = cli_batch_local_run(b, validate, todo, ntodo, on_result, c);
#endif
    progress(c, 1);
    return rc;
}

static int default_jobs(int threads)
{
    cpu_set_t set;
    int n = 0;
    if (sched_getaffinity(0, sizeof set, &set) == 0) n = CPU_COUNT(&set);
    if (n <= 0) n = (int)sysconf(_SC_NPROCESSORS_ONLN);
    n /= threads > 0 ? threads : 1;
    return n > 0 ? n : 1;
}

/* Can a new batch be written into dir? 0: absent or empty; 1: an earlier finished batch (to be
 * replaced); -1: refused (printed). */
static int check_dir(const char *dir, int resume)
{
    struct stat st;
    if (stat(dir, &st) != 0) {
        if (resume) {
            cli_error("batch", "--resume: '%s' does not exist (nothing to resume)", dir);
            return -1;
        }
        return 0;
    }
    if (!S_ISDIR(st.st_mode)) {
        cli_error("batch", "--out %s: exists and is not a directory", dir);
        return -1;
    }
    char m[4300], res[4300];
    snprintf(m, sizeof m, "%s/" BATCH_MARKER, dir);
    snprintf(res, sizeof res, "%s/results.csv", dir);
    int marked = access(m, F_OK) == 0;
    if (resume) {
        if (!marked) {
            cli_error("batch", "--resume: '%s' is not a wrsim batch directory", dir);
            return -1;
        }
        return 2;
    }
    DIR *d = opendir(dir);
    int empty = 1;
    for (struct dirent *e; d && (e = readdir(d));)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) empty = 0;
    if (d) closedir(d);
    if (empty) return 0;
    if (!marked) {
        cli_error("batch", "--out %s: exists and is not a wrsim batch directory; it is left "
                              "alone: remove it or choose another directory", dir);
        return -1;
    }
    if (access(res, F_OK) != 0) {
        cli_error("batch", "--out %s: holds an unfinished batch: continue it with --resume, "
                              "or remove the directory", dir);
        return -1;
    }
    return 1;
}

/* Lock DIR for this batch: an exclusive flock(2) on DIR/.wrsim-lock, held until the process
 * ends (a killed batch releases it), the holder's pid, host and start written into it. A
 * second batch or --resume on a running batch is refused naming the holder. */
static int lock_dir(const char *dir, int *fd_out)
{
    char path[4300], holder[256] = "";
    snprintf(path, sizeof path, "%s/.wrsim-lock", dir);
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) {
        cli_error("batch", "--out %s: cannot open its lock '%s': %s", dir, path, strerror(errno));
        return WR_EXIT_FAIL;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        ssize_t k = pread(fd, holder, sizeof holder - 1, 0);
        holder[k > 0 ? k : 0] = '\0';
        holder[strcspn(holder, "\n")] = '\0';
        close(fd);
        cli_error("batch", "--out %s: in use by another batch (%s): wait for it, or stop it "
                              "and --resume", dir, *holder ? holder : "holder unknown");
        return WR_EXIT_USAGE;
    }
    char host[128] = "?", line[300];
    gethostname(host, sizeof host - 1);
    time_t now = time(NULL);
    struct tm tm;
    char when[32] = "";
    if (gmtime_r(&now, &tm)) strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
    int len = snprintf(line, sizeof line, "wrsim batch pid %ld on %s since %s\n", (long)getpid(),
                       host, when);
    if (ftruncate(fd, 0) == 0 && len > 0) (void)!pwrite(fd, line, (size_t)len, 0);
    *fd_out = fd;
    return WR_EXIT_OK;
}

static int prepare_dir(const char *dir, int replace)
{
    if (replace && cli_rmtree(dir) != 0) {
        cli_error("batch", "--out %s: cannot remove the earlier batch: %s", dir, strerror(errno));
        return -1;
    }
    if (mkdir(dir, 0755) && errno != EEXIST) {
        cli_error("batch", "--out %s: cannot create it: %s", dir, strerror(errno));
        return -1;
    }
    char m[4300];
    snprintf(m, sizeof m, "%s/" BATCH_MARKER, dir);
    FILE *f = fopen(m, "w");
    if (!f || fprintf(f, "a wrsim batch directory (wrsim %s)\n", WRSIM_VERSION) < 0 || fclose(f)) {
        cli_error("batch", "cannot write '%s': %s", m, strerror(errno));
        return -1;
    }
    return 0;
}

/* Structure checks every rank makes identically: commands, special columns. Prints each
 * problem with its line; returns the number of bad rows. */
static int check_structure(cli_batch_state *b)
{
    const cli_batch_table *t = &b->table;
    int bad = 0;
    static const char *reserved[] = {"json", "help", "batch-probe"};
    for (int c = 0; c < t->ncols; c++)
        for (size_t k = 0; k < sizeof reserved / sizeof *reserved; k++)
            if (!strcmp(t->col[c], reserved[k])) {
                cli_error("batch", "line 1: column '%s': the batch sets --%s itself; remove the "
                                      "column", t->col[c], t->col[c]);
                return 1;
            }
    for (int r = 0; r < t->nrows && bad < 1000; r++) {
        const char *c = b->col_command >= 0 ? t->cell[r][b->col_command] : "";
        if (!*c) c = b->default_command;
        if (!c) {
            if (bad++ < 20)
                cli_error("batch", "line %d (row %d): no command (a 'command' cell or "
                                      "--command NAME)", t->line[r], r + 1);
            continue;
        }
        if (!cli_batch_command_allowed(c)) {
            if (bad++ < 20)
                cli_error("batch", "line %d (row %d): command '%s': batch runs harmonic, "
                                      "random, flat, sweep or threshold", t->line[r], r + 1, c);
            continue;
        }
        int known = 0;
        for (int i = 0; i < b->ncmd; i++) known |= !strcmp(b->cmd[i].name, c);
        if (!known && b->ncmd < (int)(sizeof b->cmd / sizeof *b->cmd)) {
            if (cli_batch_cmdinfo_probe(c, &b->cmd[b->ncmd])) return bad + 1;
            b->ncmd++;
        }
        char msg[512];
        char **argv = cli_batch_argv(b, r, 1, msg, sizeof msg);
        if (!argv && bad++ < 20) cli_error("batch", "line %d (row %d): %s", t->line[r], r + 1, msg);
        cli_batch_argv_free(argv);
    }
    if (bad > 20) cli_error("batch", "... and %d more bad rows", bad - 20);
    return bad;
}

/* The --grid table as DIR/grid.csv (the bytes the batch hashes: a rerun with the same --grid
 * resumes it). */
static int write_grid(const char *dir, const cli_batch_table *t)
{
    char path[4300];
    snprintf(path, sizeof path, "%s/grid.csv", dir);
    struct stat st; /* not through a link planted in DIR */
    if (lstat(path, &st) == 0 && S_ISLNK(st.st_mode) && unlink(path)) return -1;
    wr_out o;
    if (cli_out_open(&o, path, "batch")) return -1;
    fwrite(t->bytes, 1, t->nbytes, o.fp);
    return cli_out_commit(&o, "batch") ? -1 : 0;
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "batch", "CASES.csv|--grid NAME=V1,V2,.. .. --out DIR [options] [-- options of every case]",
    "Runs one case per row of CASES.csv (options after -- are given to every case first, so a\n"
    "cell overrides them): a header of option names without dashes (load,\n"
    "freq, spectrum, track, speed, seed, pad-stiffness, ...; values as on the command line,\n"
    "units accepted), a 'command' column (harmonic, random, flat, sweep, threshold) unless\n"
    "--command gives it, an optional 'out' column naming a file (or, for random, a directory)\n"
    "written into DIR/cases/<row>/. Empty cells take the command's default; switches take\n"
    "true/false. Every row is checked before any is computed; a bad row is reported with its\n"
    "line and nothing runs (exit 1). Each case is the wrsim command itself with --json,\n"
    "run as a child process; --jobs of them at once (default: one per core), each with\n"
    "--threads OpenMP threads (--lanes on: consecutive harmonic and random rows without an\n"
    "out cell share a child, up to 16, their runs side by side in SIMD lanes, each row\n"
    "parsed and "
    "printed by the command's code: the same results). Finished cases are committed to\n"
    "DIR/journal (fsync'd); --resume after a kill runs only the others. DIR/results.csv: row, the table's columns,\n"
    "exit_code, error, then the flattened --json summary (harmonics_1_amplitude_N, ...; a\n"
    "sweep's table as sweep_<i>_<column>), in row order, bit-identical whatever the number\n"
    "of jobs, threads or MPI ranks. Under mpirun the rows are shared among the ranks one at\n"
    "a time as slots free up; rank 0 writes the results. A case that fails (e.g. no steady\n"
    "state) is recorded with its exit code and message; the batch then exits 2.\n"
    "Progress (cases done, ETA) on stderr: redrawn on a terminal, else a line per 10 % or 10 s\n"
    "and a summary (WRSIM_PROGRESS=0: none). See docs/batch.md.",
    "  wrsim batch study.csv --out study --command random -- --spectrum corrugated\n"
    "  wrsim batch --grid load=25kN,50kN speed=60km/h,100km/h --command random --out g -- --spectrum iso3095\n"
    "  mpirun -np 4 wrsim batch study.csv --out study --resume"};

int cli_batch(int argc, char **argv)
{
    if (argc == 2 && !strcmp(argv[1], "--batch-worker")) return cli_batch_worker_main();
    const char *table_path = NULL, *outdir = NULL, *command = NULL;
    /* usage: wrsim batch CASES.csv --out DIR [options] [-- options for every case] */
    int jobs = 0, threads = 1, resume = 0, check_only = 0;
    if (argc > 1 && argv[1][0] != '-') {
        table_path = argv[1];
        argv[1] = argv[0];
        argv++;
        argc--;
    }
    /* options after "--" go to every case */
    int ncommon = 0;
    char **common = NULL;
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--")) {
            common = argv + i + 1;
            ncommon = argc - i - 1;
            argc = i;
            break;
        }
    /* --grid NAME=V1,.. NAME=..: the words after --grid up to the next option are its own; the
     * option parser sees only the first */
    char *grid_words[17];
    int ngrid = 0;
    int grids = 0;
    for (int i = 1; i < argc && strcmp(argv[i], "--"); i++) grids += !strcmp(argv[i], "--grid");
    if (grids > 1) {
        cli_error(cmd.name, "--grid given %d times: give one --grid with every NAME=V1,V2,.. "
                     "word", grids);
        return WR_EXIT_USAGE;
    }
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--grid")) continue;
        while (i + 1 + ngrid < argc && argv[i + 1 + ngrid][0] != '-') {
            if (ngrid < 17) grid_words[ngrid] = argv[i + 1 + ngrid];
            ngrid++;
        }
        if (ngrid == 0) {
            cli_error(cmd.name, "--grid needs NAME=V1,V2,.. words (e.g. --grid load=25kN,50kN)");
            return WR_EXIT_USAGE;
        }
        for (int k = i + 2; k + ngrid - 1 < argc; k++) argv[k] = argv[k + ngrid - 1];
        argc -= ngrid - 1;
        break;
    }
    if (ngrid > 17) ngrid = 17; /* more than cli_batch_grid takes: refused there */
    const char *grid_first = NULL, *table_out = NULL;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &outdir, "DIR", "the batch directory: results.csv, journal, cases/ (required)", NULL});
    cli_opt_add(&s, (cli_opt){"grid", OPT_STRING, Q_NUMBER, &grid_first, "NAME=V1,V2,.. ...", "instead of CASES.csv: the Cartesian table of the values given (e.g. --grid load=25kN,50kN speed=60km/h,100km/h), the first name varying slowest; written to DIR/grid.csv", NULL});
    cli_opt_add(&s, (cli_opt){"table-out", OPT_STRING, Q_NUMBER, &table_out, "FILE.csv", "with --grid: write the case table to FILE.csv and run nothing", NULL});
    cli_opt_add(&s, (cli_opt){"command", OPT_STRING, Q_NUMBER, &command, "NAME", "command of rows without a 'command' cell", NULL});
    cli_opt_add(&s, (cli_opt){"jobs", OPT_INT, Q_NUMBER, &jobs, "N", "cases run at once by each process (default: cores / threads)", NULL});
    cli_opt_add(&s, (cli_opt){"threads", OPT_INT, Q_NUMBER, &threads, "N", "OpenMP threads of each case (default 1)", NULL});
    cli_opt_add(&s, (cli_opt){"resume", OPT_FLAG, Q_NUMBER, &resume, NULL, "continue an interrupted batch in DIR: run only the rows not committed", NULL});
    cli_opt_add(&s, (cli_opt){"check", OPT_FLAG, Q_NUMBER, &check_only, NULL, "check every row, run none", NULL});
    const char *lanes = "on";
    cli_opt_add(&s, (cli_opt){"lanes", OPT_STRING, Q_NUMBER, &lanes, "on|off", "on (default): consecutive harmonic and random rows without an out cell run in groups of up to 16, their runs (a random row's seed run: one wheel, one load, a spectrum) side by side in SIMD lanes, one process per group (the same results); off: one process per row", NULL});
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    char grid_buf[4096];
    if (grid_first && ngrid == 0) { /* from a case file: "grid = load=25kN,50kN speed=..." */
        snprintf(grid_buf, sizeof grid_buf, "%s", grid_first);
        for (char *t = strtok(grid_buf, " \t"); t; t = strtok(NULL, " \t")) {
            if (ngrid < 17) grid_words[ngrid] = t;
            ngrid += ngrid < 17;
        }
    }
    char *grid_bytes = NULL;
    size_t grid_nbytes = 0;
    char gm[400];
    if (grid_first && table_path) {
        cli_error(cmd.name, "give the case table (%s) or --grid, not both", table_path);
        return WR_EXIT_USAGE;
    }
    if (table_out && !grid_first) {
        cli_error(cmd.name, "--table-out writes the table of --grid: give --grid");
        return WR_EXIT_USAGE;
    }
    if (grid_first && cli_batch_grid(grid_words, ngrid, &grid_bytes, &grid_nbytes, gm, sizeof gm)) {
        cli_error(cmd.name, "%s", gm);
        return WR_EXIT_USAGE;
    }
    static const char *const run_opts[] = {"out", "command", "jobs", "threads", "resume", "check",
                                           "lanes"};
    for (size_t k = 0; table_out && k < sizeof run_opts / sizeof *run_opts; k++)
        if (cli_opt_given(&s, run_opts[k]) || (ncommon && k == 0)) {
            cli_error(cmd.name, "--table-out writes the table and runs nothing: %s%s does not "
                         "apply", ncommon && k == 0 ? "" : "--",
                         ncommon && k == 0 ? "what follows --" : run_opts[k]);
            free(grid_bytes);
            return WR_EXIT_USAGE;
        }
    if (table_out) { /* the table only */
        wr_out o;
        int bad = cli_out_open(&o, table_out, cmd.name);
        if (!bad) {
            fwrite(grid_bytes, 1, grid_nbytes, o.fp);
            bad = cli_out_commit(&o, cmd.name);
        }
        free(grid_bytes);
        return bad ? WR_EXIT_FAIL : WR_EXIT_OK;
    }
    free(grid_bytes); /* made again where the table is read (rank 0) */
    grid_bytes = NULL;
    if (grid_first) table_path = "--grid";
    if (!table_path) {
        cli_error(cmd.name, "give the case table: wrsim batch CASES.csv --out DIR (or --grid)");
        return WR_EXIT_USAGE;
    }
    if (!outdir || !*outdir) {
        cli_error(cmd.name, "--out DIR is required (the batch directory)");
        return WR_EXIT_USAGE;
    }
    if (threads < 1 || threads > 1024) {
        cli_error(cmd.name, "--threads %d: must be 1..1024", threads);
        return WR_EXIT_USAGE;
    }
    if (jobs < 0 || jobs > 4096) {
        cli_error(cmd.name, "--jobs %d: must be 1..4096 (0 or none: one per core)", jobs);
        return WR_EXIT_USAGE;
    }
    if (strcmp(lanes, "on") && strcmp(lanes, "off")) {
        cli_error(cmd.name, "--lanes %s: give on or off", lanes);
        return WR_EXIT_USAGE;
    }
    if (command && !cli_batch_command_allowed(command)) {
        cli_error(cmd.name, "--command %s: batch runs harmonic, random, flat, sweep or threshold",
                     command);
        return WR_EXIT_USAGE;
    }
    int rank = 0, mpi = 0;
#ifdef WRSIM_HAVE_MPI
    int size = 1;
#endif
#ifdef WRSIM_HAVE_MPI
    mpi = cli_batch_mpi_init(&argc, &argv, &rank, &size);
#endif
    cli_batch_state b;
    memset(&b, 0, sizeof b);
    b.outdir = outdir;
    b.default_command = command;
    b.threads = threads;
    b.jobs = jobs ? jobs : default_jobs(threads);
    b.progress = rank == 0; /* the form (terminal or lines) and WRSIM_PROGRESS: cli/progress.h */
    b.lanes = !strcmp(lanes, "on");
    b.common = common;
    b.ncommon = ncommon;
    cli_batch_record *rec = NULL;
    int *todo = NULL;
    char **why = NULL;
    cli_batch_journal j = {.fd = -1};
    int lock_fd = -1; /* before every goto done (clang: a jump past its initialisation) */
    int replace = 0, n = 0;
    /* rank 0 reads the table and checks the directory; every rank learns the outcome */
    char *bytes = NULL;
    size_t nbytes = 0;
    char msg[600] = "";
    rc = WR_EXIT_OK;
    if (rank == 0) {
        cli_batch_table t;
        int r = grid_first ? (cli_batch_grid(grid_words, ngrid, &grid_bytes, &grid_nbytes, msg,
                                             sizeof msg)
                                  ? -1
                                  : cli_batch_table_parse(grid_bytes, grid_nbytes, &t, msg,
                                                         sizeof msg))
                           : cli_batch_table_read(table_path, &t, msg, sizeof msg);
        grid_bytes = NULL; /* the table owns them */
        if (r == -2) {
            cli_error(cmd.name, "%s", msg);
            rc = WR_EXIT_FAIL;
        } else if (r) {
            cli_error(cmd.name, "%s: %s", table_path, msg);
            rc = WR_EXIT_USAGE;
        } else {
            bytes = t.bytes; /* parsed again below, identically on every rank */
            nbytes = t.nbytes;
            t.bytes = NULL;
            cli_batch_table_free(&t);
        }
        if (!rc) {
            int d = check_dir(outdir, resume);
            if (d < 0) rc = WR_EXIT_USAGE;
            replace = d == 1;
        }
    }
#ifdef WRSIM_HAVE_MPI
    if (mpi) {
        rc = cli_batch_mpi_agree(rc);
        if (!rc && cli_batch_mpi_bcast_bytes(&bytes, &nbytes)) rc = WR_EXIT_FAIL;
    }
#endif
    if (rc) goto done;
    int bad_table = cli_batch_table_parse(bytes, nbytes, &b.table, msg, sizeof msg);
    bytes = NULL; /* the table owns them now */
    if (bad_table) {
        cli_error(cmd.name, "%s: %s", table_path, msg);
        rc = WR_EXIT_USAGE;
        goto done;
    }
    b.col_command = cli_batch_table_col(&b.table, "command");
    b.col_out = cli_batch_table_col(&b.table, "out");
    n = b.table.nrows;
    rc = check_structure(&b) ? WR_EXIT_USAGE : WR_EXIT_OK;
#ifdef WRSIM_HAVE_MPI
    if (mpi) rc = cli_batch_mpi_agree(rc);
#endif
    if (rc) goto done;
    rec = calloc((size_t)n, sizeof *rec);
    todo = malloc(sizeof *todo * (size_t)n);
    why = calloc((size_t)n, sizeof *why);
    if (!rec || !todo || !why) {
        cli_error(cmd.name, "out of memory");
        rc = WR_EXIT_FAIL;
        goto done;
    }
    /* what makes the results: the table, the default command and the options for every case */
    char id[512];
    int il = snprintf(id, sizeof id, "table crc32 %08lx, %zu bytes, %d rows; --command %s; --",
                      crc32(crc32(0L, Z_NULL, 0), (const Bytef *)b.table.bytes, (uInt)b.table.nbytes),
                      b.table.nbytes, n, command ? command : "(none)");
    uLong h = crc32(0L, Z_NULL, 0);
    for (int i = 0; i < ncommon; i++) h = crc32(h, (const Bytef *)common[i], (uInt)strlen(common[i]) + 1);
    if (il > 0 && il < (int)sizeof id)
        snprintf(id + il, sizeof id - (size_t)il, " %d options, crc32 %08lx", ncommon, h);
    int ncommitted = 0;
    if (rank == 0 && resume && !check_only) {
        rc = lock_dir(outdir, &lock_fd);
        if (!rc) rc = cli_batch_journal_open(&j, outdir, id, 1, rec, n, &ncommitted);
        if (!rc)
            fprintf(stderr, "wrsim batch: resuming: %d of %d cases committed, %d to run\n",
                    ncommitted, n, n - ncommitted);
    }
#ifdef WRSIM_HAVE_MPI
    if (mpi) rc = cli_batch_mpi_agree(rc);
#endif
    if (rc) goto done;
    int ntodo = 0;
    for (int r = 0; r < n; r++)
        if (!rec[r].done) todo[ntodo++] = r; /* ranks other than 0 get rows from rank 0 */
    run_ctx c = {.b = &b, .rec = rec, .j = NULL, .why = why};
    /* every row is checked before any computes */
    if (run_rows(&b, mpi, 1, todo, ntodo, &c)) {
        rc = WR_EXIT_FAIL;
    } else if (rank == 0 && c.bad_rows) {
        for (int r = 0, k = 0; r < n; r++)
            if (c.why[r] && k++ < 20)
                cli_error(cmd.name, "line %d (row %d): %s", b.table.line[r], r + 1, c.why[r]);
        if (c.bad_rows > 20) cli_error(cmd.name, "... and %d more bad rows", c.bad_rows - 20);
        cli_error(cmd.name, "%d of %d rows are bad: nothing was run", c.bad_rows, ntodo);
        rc = WR_EXIT_USAGE;
    }
    if (rank == 0 && !rc && check_only)
        fprintf(stderr, "wrsim batch: %d rows checked, all good\n", ntodo);
    if (rank == 0 && !rc && !check_only && !resume) {
        if (prepare_dir(outdir, replace)) rc = WR_EXIT_FAIL;
        else if (!(rc = lock_dir(outdir, &lock_fd)))
            rc = cli_batch_journal_open(&j, outdir, id, 0, rec, n, &ncommitted);
        if (!rc && grid_first && write_grid(outdir, &b.table)) rc = WR_EXIT_FAIL;
    }
#ifdef WRSIM_HAVE_MPI
    if (mpi) rc = cli_batch_mpi_agree(rc);
#endif
    if (rc || check_only) goto done;
    c.j = rank == 0 ? &j : NULL;
    if (run_rows(&b, mpi, 0, todo, ntodo, &c) || c.io_failed) rc = WR_EXIT_FAIL;
    if (rank == 0 && !rc) {
        int failed = 0, notrun = 0;
        for (int r = 0; r < n; r++) {
            notrun += !rec[r].done;
            failed += rec[r].done && rec[r].exit_code != 0;
        }
        if (cli_batch_results_write(outdir, &b.table, rec, command)) rc = WR_EXIT_FAIL;
        else if (failed || notrun) {
            cli_error(cmd.name, "%d of %d cases failed%s (see exit_code and error in "
                                   "%s/results.csv)", failed + notrun, n,
                         notrun ? " or were killed or could not write their output (not "
                                  "committed: --resume runs those again)" : "", outdir);
            rc = WR_EXIT_FAIL;
        }
    }
done:
#ifdef WRSIM_HAVE_MPI
    if (mpi) {
        rc = cli_batch_mpi_agree(rc);
        cli_batch_mpi_finalize();
    }
#endif
    cli_batch_journal_close(&j);
    if (lock_fd >= 0) { /* the holder's line emptied (a finished batch names nobody), then released */
        if (ftruncate(lock_fd, 0) != 0) {}
        close(lock_fd);
    }
    for (int r = 0; rec && r < n; r++) {
        free(rec[r].out);
        free(rec[r].err);
    }
    for (int r = 0; why && r < n; r++) free(why[r]);
    free(why);
    free(rec);
    free(todo);
    for (int i = 0; i < b.ncmd; i++) cli_batch_cmdinfo_free(&b.cmd[i]);
    cli_batch_table_free(&b.table);
    free(bytes);
    return rc;
}
