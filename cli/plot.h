/*
 * plot.h: `--plot FILE.png|FILE.svg|FILE.pdf` of the computing commands (issue 21): the
 * figure's data FILE-stem.csv (unit-bearing headers), an editable gnuplot script FILE-stem.gp
 * that reads it by its relative name, and the image rendered by gnuplot, all three written
 * atomically (temporary files renamed; nothing is left on failure). The script writes FILE
 * when run by hand in its directory (`gnuplot FILE-stem.gp`); wrsim runs it with
 * `outfile` set to a temporary name and renames the result. The style is the reproduction's
 * (cli/repro_fig.c: cli_gp_style). gnuplot: WRSIM_GNUPLOT, else `gnuplot` on PATH;
 * WRSIM_GNUPLOT=none writes the data and the script only (said on stderr). Not part of the
 * library API.
 */
#ifndef WRSIM_CLI_PLOT_H
#define WRSIM_CLI_PLOT_H

#include <stdio.h>
#include <sys/types.h>

#include "cli.h"

typedef struct cli_plot {
    char img[4096];         /* the image as given */
    char fmt[4];            /* png | svg | pdf */
    char csv_name[4096];    /* basenames, as the script refers to them */
    char img_name[4096];
    char gp_path[4096];     /* the script's path */
    int width, height;      /* pixels (pdf: at 72 px per inch) */
    wr_out csv;             /* the data: a temporary file until cli_plot_finish commits it */
    FILE *script;           /* the plot commands (in memory until rendered) */
    char *script_buf;
    size_t script_len;
} cli_plot;

/* The plot file path: png, svg or pdf by its extension, no "'" in it, not a directory; its
 * FILE.csv and FILE.gp neither out (the command's own output file, may be NULL) nor existing
 * files other than an earlier plot's (FILE.gp written by wrsim --plot): an input or an output
 * of the command is never overwritten. gnuplot present (or disabled by WRSIM_GNUPLOT=none).
 * Prints the error; WR_EXIT_USAGE (bad name) or WR_EXIT_FAIL (no gnuplot). */
int cli_plot_check(const char *path, const char *out, const char *cmd);
/* Open the data and the script of a figure titled title: p->csv.fp takes the data (its header
 * first), p->script the plot commands after the standard header (terminal, output, style),
 * referring to the data as '<csv_name>'. */
int cli_plot_open(cli_plot *p, const char *path, int width, int height, const char *title,
                  const char *cmd);
/* Render the image from the data and the script, both still temporary, then commit all three
 * (the data and the script renamed into place, the image renamed from gnuplot's temporary
 * output); on any failure nothing is replaced and every temporary file is removed. */
int cli_plot_finish(cli_plot *p, const char *cmd);
void cli_plot_abort(cli_plot *p);
/* A figure whose data is a table already formatted (data[0..n), header first): the data
 * copied into FILE.csv, script the plot commands with every "@CSV@" replaced by its name. */
int cli_plot_table(const char *path, int width, int height, const char *title, const char *data,
                   size_t n, const char *script, const char *cmd);

/* Add --plot FILE.png|svg|pdf to a command's options, described as what (e.g. "the force
 * spectra, non-linear against linear"). */
void cli_plot_option(cli_optset *s, const char **dest, const char *what);

/* The plot commands of a time history (the --out history's columns: t_s, ..., force_N, or
 * force_1_N with several wheels, mb = 1): wheel 1's contact force in kN against time in ms, the
 * samples out of contact shaded, the static load dashed. */
void cli_plot_history_script(FILE *gp, const char *csv, int mb, double load_N);

/* Start gnuplot [-e expr] script in dir (a child, stdin /dev/null, stdout and stderr to log, a
 * path relative to dir); the child's pid or -1. */
pid_t cli_gnuplot_spawn(const char *gnuplot, const char *dir, const char *log, const char *expr,
                        const char *script);

/* gnuplot: its path, or "" with the reason in why. */
void cli_gnuplot_find(char *path, size_t n, char *why, size_t why_n);
/* The figures' common style (after "reset"): separator, grid, key, linetypes 1..7. */
void cli_gp_style(FILE *gp);
/* A gnuplot single-quoted string literal of s. */
void cli_gp_str(FILE *gp, const char *s);

#endif
