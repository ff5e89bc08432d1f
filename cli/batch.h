/*
 * batch.h: the parts of `wrsim batch` (cli/cmd_batch.c): the case table, the process pool that
 * runs one wrsim child per case, the journal that commits finished cases, the results table
 * and the MPI distribution. Not part of the library API.
 *
 * A case is the wrsim binary itself (/proc/self/exe) run with the row's options plus --json,
 * its stdout and stderr captured (docs/batch.md says why a child process and not a function
 * call); consecutive harmonic and random rows may share one child as a group job, their runs in SIMD
 * lanes (cli/batch_group.c), each row still reported on its own. Rows are numbered from 1 in file order; that number, not the order in which cases
 * finish, orders the journal's replay and the results, so results do not depend on the number
 * of processes, ranks or threads.
 */
#ifndef WRSIM_CLI_BATCH_H
#define WRSIM_CLI_BATCH_H

#include <stddef.h>
#include <stdint.h>

#include "cli.h"

/* ---- the case table (cli/batch_table.c) ----------------------------------------------------- */

typedef struct cli_batch_table {
    int ncols, nrows;
    char **col;     /* header names (trimmed) */
    char ***cell;   /* cell[r][c], "" when empty; trimmed unless quoted */
    int *line;      /* 1-based file line on which row r starts */
    char *bytes;    /* the file's bytes (hashed for --resume, broadcast under MPI) */
    size_t nbytes;
} cli_batch_table;

/* Parse CSV text (RFC 4180 quoting, by libcsv): a header row, then one row per case; blank
 * lines skipped; every row must have the header's number of cells. Takes ownership of bytes
 * (malloc'd). Returns 0, or -1 with "LINE: reason" in msg. */
int cli_batch_table_parse(char *bytes, size_t nbytes, cli_batch_table *t, char *msg, size_t msglen);
int cli_batch_table_read(const char *path, cli_batch_table *t, char *msg, size_t msglen);
void cli_batch_table_free(cli_batch_table *t);
/* Column index of name, or -1. */
int cli_batch_table_col(const cli_batch_table *t, const char *name);

/* The Cartesian case table of --grid NAME=V1,V2,.. NAME=..: a header of the names in the given
 * order, then one row per combination, the first name varying slowest (nested loops in the
 * given order). Names: option names (letters, digits, '-'), each once; values: non-empty, no
 * '"' (commas separate them). At most CLI_GRID_MAX_ROWS rows. Returns 0 with the CSV text in
 * *bytes (malloc'd), or -1 with the reason in msg. */
#define CLI_GRID_MAX_ROWS 1000000
int cli_batch_grid(char *const *words, int n, char **bytes, size_t *nbytes, char *msg,
                   size_t msglen);

/* ---- the process pool (cli/batch_pool.c) ---------------------------------------------------- */

typedef struct cli_batch_pool cli_batch_pool;

/* The most cases one job (one forked child) runs together: a group of harmonic and random cases in SIMD
 * lanes (cli/batch_group.c). */
#define WR_BATCH_GROUP_MAX 16

typedef struct cli_batch_done {
    long tag;        /* as given to cli_batch_pool_start */
    int exit_code;   /* the child's exit status, or 128 + signal number if it was killed */
    int signaled;    /* 1 if killed by a signal (not committed: --resume runs it again) */
    char *out, *err; /* captured stdout/stderr, NUL-terminated, owned by the pool until the
                        next cli_batch_pool_wait */
    size_t nout, nerr;
} cli_batch_done;

/* slots concurrent cases, each in a child of one of slots worker processes (started on
 * demand); workers get OMP_NUM_THREADS=threads and one OpenBLAS thread, cases stdin /dev/null. */
int cli_batch_pool_create(int slots, int threads, cli_batch_pool **out);
void cli_batch_pool_destroy(cli_batch_pool *p);
int cli_batch_pool_free_slots(const cli_batch_pool *p);
int cli_batch_pool_running(const cli_batch_pool *p);
/* Run argv (argv[0] is ignored: the case is this executable's argv[1] command). -1 on
 * failure (errno). */
int cli_batch_pool_start(cli_batch_pool *p, long tag, char *const argv[]);
/* Run n (2..WR_BATCH_GROUP_MAX) cases as one job in one slot: one child parses and checks
 * every case as its command does, computes them together (in SIMD lanes) and
 * reports each case on its own, in this order (one cli_batch_done per case, tagged tags[k]).
 * -1 on failure (errno). */
int cli_batch_pool_start_group(cli_batch_pool *p, const long *tags, char *const *const *argvs, int n);
/* The child of a group job (cli/batch_group.c): cases c = 0..n-1 with argv[c] (argv[c][0] the
 * program, argv[c][1] the command), each one's stdout and stderr captured and written as one
 * frame "@ <exit> 0 <nout> <nerr>\n" + stdout + stderr on frame_fd, in case order. Exits. */
_Noreturn void cli_batch_group_child(int n, const int *argc, char **const *argv, int frame_fd,
                                    int err_fd);
/* Wait up to timeout_ms (-1: until one finishes) for a child to finish: 1 and *done filled,
 * 0 on timeout or when nothing runs, -1 on error. */
int cli_batch_pool_wait(cli_batch_pool *p, int timeout_ms, cli_batch_done *done);
/* The worker loop (wrsim batch --batch-worker): cases from stdin, results to stdout. */
int cli_batch_worker_main(void);
/* Run one child to completion (used for the option probe). */
int cli_batch_run_one(char *const argv[], cli_batch_done *done, char **out_owned);

/* ---- commands and their options ------------------------------------------------------------- */

typedef struct cli_batch_cmdinfo {
    char name[32];
    int nopt;
    char **opt;      /* option names */
    int *has_value;  /* 0 for flags */
    int has_json;    /* the command takes --json; otherwise its stdout is a CSV table */
} cli_batch_cmdinfo;

/* The commands a batch may run. */
int cli_batch_command_allowed(const char *name);
/* Ask the wrsim binary for name's options (--batch-probe=options). Prints the error. */
int cli_batch_cmdinfo_probe(const char *name, cli_batch_cmdinfo *ci);
void cli_batch_cmdinfo_free(cli_batch_cmdinfo *ci);

/* ---- the MPI messages (cli/batch_msg.c) ---------------------------------------------------- */

#define WR_BATCH_RESULT_HEADER (5 * sizeof(long long))
/* A result message's length, and its encoding into m (that many bytes). */
size_t cli_batch_result_size(const cli_batch_done *d);
void cli_batch_result_encode(int row, const cli_batch_done *d, char *m);
/* Decode a result message of n bytes in m (which must hold n + 2: the streams are
 * NUL-terminated in place) from a table of nrows rows; -1 if it is malformed. */
int cli_batch_result_decode(char *m, size_t n, int nrows, int *row, cli_batch_done *d);
/* 0 if the k rows of a work message fit a worker of cap rows and are rows of the table. */
int cli_batch_work_check(const int *rows, int k, int cap, int nrows);

/* ---- the journal (cli/batch_journal.c) ------------------------------------------------------ */

/* What is known about each row: committed (from the journal or this run) or not. */
typedef struct cli_batch_record {
    int done;      /* 1 once committed */
    int exit_code;
    char *out, *err;
    size_t nout, nerr;
} cli_batch_record;

typedef struct cli_batch_journal {
    int fd;
    char path[4200];
} cli_batch_journal;

/* Create DIR/journal with the identity line id (a new batch), or with resume, read the
 * existing journal, check that its identity equals id, load every intact record into rec[]
 * (nrows entries) and truncate a torn last record. Prints errors; returns a WR_EXIT_* code. */
int cli_batch_journal_open(cli_batch_journal *j, const char *dir, const char *id, int resume,
                          cli_batch_record *rec, int nrows, int *ncommitted);
/* Append one record and fdatasync it; 0 or -1 (prints the error). */
int cli_batch_journal_append(cli_batch_journal *j, int row, int exit_code, const char *out,
                            size_t nout, const char *err, size_t nerr);
void cli_batch_journal_close(cli_batch_journal *j);
/* The replay of cli_batch_journal_open (exposed for fuzz/fuzz_batch_journal.c): the records of
 * b[off..n) into rec[0..nrows) (each row's first intact record; *ncommitted counted), damaged
 * ones skipped (resync on the next line starting an intact record); *keep (malloc'd, NULL if
 * nothing was skipped before an intact record) the intact records' bytes, *skipped the damaged
 * bytes. Returns the offset where the last intact record ends. */
size_t cli_batch_journal_replay(const char *b, size_t off, size_t n, cli_batch_record *rec,
                               int nrows, int *ncommitted, char **keep, size_t *nkeep,
                               size_t *skipped);

/* ---- results (cli/batch_results.c) ---------------------------------------------------------- */

/* Write DIR/results.csv atomically: row, the table's columns, exit_code, then the flattened
 * summary of every committed row (JSON, or the command's CSV table flattened row by row),
 * columns in order of first appearance over rows 1..n. Prints errors; 0 or -1. */
int cli_batch_results_write(const char *dir, const cli_batch_table *t, const cli_batch_record *rec,
                           const char *default_command);

/* ---- the run ------------------------------------------------------------------------------- */

/* Everything a rank needs to turn a row into a child's argv. */
typedef struct cli_batch_state {
    const char *outdir;
    const char *default_command;
    int jobs, threads;
    cli_batch_table table;
    int col_command, col_out;   /* column indices or -1 */
    int ncmd;
    cli_batch_cmdinfo cmd[8];
    int progress;               /* print progress on stderr (rank 0; cli/progress.h) */
    int lanes;                  /* group lane-compatible rows into one job (--lanes on) */
    int ncommon;                /* options after "--" on the batch's command line, given to */
    char **common;              /* every case before its row's (so a cell overrides them) */
} cli_batch_state;

/* The argv of row r (0-based): [exe, command, --json, (--batch-probe=validate), common...,
 * --opt=value...,
 * --out=DIR/cases/<r+1>/NAME]. Returns a NULL-terminated vector to free with
 * cli_batch_argv_free, or NULL with msg filled. */
char **cli_batch_argv(const cli_batch_state *b, int r, int validate, char *msg, size_t msglen);
void cli_batch_argv_free(char **argv);
/* The per-case directory DIR/cases/<r+1> when row r writes --out files, else "" (0);
 * -1 on a bad name (msg). */
int cli_batch_case_dir(const cli_batch_state *b, int r, char *path, size_t n, char *msg, size_t msglen);
/* Make a finished case durable before it is committed: fsync its files and directory. */
int cli_batch_case_sync(const char *case_dir);


/* MPI (cli/batch_mpi.c, when built with WRSIM_HAVE_MPI): is this process one of several ranks
 * started by mpirun/srun? Initialises MPI if so. */
int cli_batch_mpi_init(int *argc, char ***argv, int *rank, int *size);
void cli_batch_mpi_finalize(void);
/* Share rank 0's table bytes with every rank (the others parse them). */
int cli_batch_mpi_bcast_bytes(char **bytes, size_t *n);
/* The largest of every rank's v (an exit code), known to all. */
int cli_batch_mpi_agree(int v);
/* Run the rows todo[0..ntodo) over all ranks: rank 0 hands out rows one at a time as slots
 * free up (dynamic scheduling) and receives every result, calling commit(row, done) for each;
 * the other ranks run what they are given. validate selects the probe mode. Every rank calls
 * it; returns 0 or -1. */
typedef int (*cli_batch_commit_fn)(void *ctx, int row, const cli_batch_done *d);
int cli_batch_mpi_run(const cli_batch_state *b, int validate, const int *todo, int ntodo,
                     cli_batch_commit_fn commit, void *ctx);
/* Run the rows todo[0..ntodo) in this process only (the same contract). */
int cli_batch_local_run(const cli_batch_state *b, int validate, const int *todo, int ntodo,
                       cli_batch_commit_fn commit, void *ctx);
/* Start row r in pool (argv built, case directory made in run mode); -1 with the error
 * printed. */
int cli_batch_start_row(const cli_batch_state *b, cli_batch_pool *pool, int r, int validate);
/* Start the next job from rows q[*next..nq): row q[*next] alone, or with b->lanes, when it
 * is a harmonic or random row without an out cell, it and the following such rows, at most gmax (a
 * group: one child computes them together). Advances *next past the rows started (or
 * attempted: -1 with the error printed). */
int cli_batch_start_next(const cli_batch_state *b, cli_batch_pool *pool, const int *q, int nq, int *next,
                        int validate, int gmax);
/* The group size for rows left rows on slots slots: about a quarter of the rows per slot,
 * 4..WR_BATCH_GROUP_MAX (1 without b->lanes). */
int cli_batch_group_size(const cli_batch_state *b, int left, int slots);
/* After a case finished in run mode: sync its case directory (before it is committed). */
int cli_batch_finish_row(const cli_batch_state *b, int r);

/* Write all n bytes of p to fd, retrying short writes and EINTR; -1 on error (errno set). */
int cli_batch_write_all(int fd, const char *p, size_t n);

#endif
