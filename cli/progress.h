/*
 * progress.h: progress of long runs on stderr (issue 21), for a terminal and for everything
 * else (a log file, nohup, mpirun, Jupyter, a CI log). Not part of the library API.
 *
 * Terminal (stderr is a tty): one line redrawn with '\r' at most every 0.25 s. Otherwise one
 * line per report, the first after 2 s, then whenever another 10 % is done or 10 s have passed,
 * and a final summary line if any line was printed (cli_progress_end; batch: always).
 * WRSIM_PROGRESS=0 (or off) silences it, =lines forces the line form on a terminal, =every
 * prints a line at every report (for tests); the
 * children of wrsim batch run with WRSIM_PROGRESS=0 (their stderr is their error message).
 */
#ifndef WRSIM_CLI_PROGRESS_H
#define WRSIM_CLI_PROGRESS_H

enum { CLI_PROGRESS_OFF = 0, CLI_PROGRESS_TTY = 1, CLI_PROGRESS_LINES = 2 };

typedef struct cli_progress {
    const char *cmd;  /* "batch", "sweep", ... (printed as "wrsim CMD: ") */
    const char *unit; /* what is counted: "rows", "cases", "frequencies", ... */
    int mode;         /* CLI_PROGRESS_* */
    int printed;      /* a line has been printed */
    int always_end;   /* print the summary even if no line was printed */
    int every;        /* WRSIM_PROGRESS=every: no throttling */
    double t0, last;  /* start and last print (s, monotonic) */
    int last_tenth;   /* tenths done at the last line */
} cli_progress;

double cli_now_s(void);
/* Start counting; the mode from stderr and WRSIM_PROGRESS. */
void cli_progress_start(cli_progress *p, const char *cmd, const char *unit);
/* done of total; extra (may be NULL) is appended, e.g. " (failed: 2)". */
void cli_progress_update(cli_progress *p, long done, long total, const char *extra);
/* The final summary: "wrsim CMD: DONE/TOTAL UNIT in T s[extra]". */
void cli_progress_end(cli_progress *p, long done, long total, const char *extra);
/* A free-form stage message (wrsim reproduce): redrawn on a terminal; as a line otherwise, at
 * most one per 10 s after the first 2 s. */
void cli_progress_note(cli_progress *p, const char *msg);

#endif
