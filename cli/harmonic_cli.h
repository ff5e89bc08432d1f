/*
 * harmonic_cli.h: `wrsim harmonic` in three steps (cli/cmd_harmonic.c), so that `wrsim batch`
 * can run the computations of several harmonic cases together in SIMD lanes (cli/batch_group.c)
 * while every case is parsed, checked and printed by the command's own code: cli_harmonic()
 * is parse, compute, write, free in sequence.
 */
#ifndef WRSIM_HARMONIC_CLI_H
#define WRSIM_HARMONIC_CLI_H

#include "cli.h"

typedef struct cli_hcase cli_hcase;

/* Parse and check argv (the command's options, argv[0] the command name) exactly as
 * `wrsim harmonic` does, building the track model; prints the error. Returns a WR_EXIT_* code;
 * *out is the case (to free with cli_harmonic_free) when it returns WR_EXIT_OK and the
 * command has more to do (NULL after --help). */
int cli_harmonic_parse(int argc, char **argv, cli_hcase **out);
/* The whole computation one load after another (and the --out history); prints errors,
 * returns a WR_EXIT_* code. */
int cli_harmonic_compute(cli_hcase *c);
/* Print the result (--json or text) on stdout; WR_EXIT_OK. */
int cli_harmonic_write(cli_hcase *c);
void cli_harmonic_free(cli_hcase *c);

/* The computation from outside, for a case that is one harmonic run (one load, no --out, no
 * wheel options): 1 if c is such a case. Then cli_harmonic_prepare sets its load and gives its
 * model, parameters and contact (owned by c), the caller runs it (wr_model_harmonic_run_many,
 * into *res, with status st and error err) and cli_harmonic_done checks and completes the
 * result as cli_harmonic_compute would (prints the error; a WR_EXIT_* code). */
int cli_harmonic_single_run(const cli_hcase *c);
int cli_harmonic_prepare(cli_hcase *c, const wr_model **m, const wr_harmonic_params **p,
                         int *linear, wr_harmonic_result **res);
int cli_harmonic_done(cli_hcase *c, int st, const wr_error *err);

#endif
