/*
 * random_cli.h: helpers shared by the random-roughness subcommands (cmd_random.c, cmd_study.c),
 * defined in cmd_random.c. Their output directories are cli.h's cli_outdir.
 */
#ifndef WRSIM_RANDOM_CLI_H
#define WRSIM_RANDOM_CLI_H

#include "cli.h"

/* bands.csv: f_Hz,f_centre_Hz,level_nl_dB_re_1N,level_lin_dB_re_1N,level_eq1_dB_re_1N,diff_dB,
 * roughness_level_dB_re_1um (levels of f - W in dB re 1 N; f_Hz nominal, f_centre_Hz exact),
 * plus the spread of diff_dB and level_nl_dB when st != NULL. The header row first (when
 * header), no comment lines; a leading wheel column when wheel > 0 (several wheels, long
 * format), then a load_N column unless load_N is NaN. */
void cli_random_bands_csv(FILE *fp, const wr_random_result *r, const wr_random_stats *st,
                             int header, double load_N, int wheel);

/* The spectrum argument to bands fmin..fmax (nominal), printing the error (naming --speed when a
 * wavelength-domain spectrum has no speed; refusing levels beyond +-200 dB). Returns 0 or a
 * WR_EXIT_* code (2 for a file that cannot be read). */
int cli_random_spectrum(const char *cmd, const char *spec, double speed_m_s, double fmin_Hz,
                           double fmax_Hz, wr_band_spectrum *bs, wr_random_spectrum_info *info);

/* The synthesis options shared by roughness, random and study: --seed, --fs, --df and (if nreal
 * is not NULL) --realisations. Values land in o; cli_synth_check validates them and copies
 * the seed into o->sp (prints the error; returns 0 or WR_EXIT_USAGE). */
typedef struct cli_synth {
    wr_synth_params sp;
    double seed;
    int nreal;
    char nreal_help[64]; /* the --realisations help line, with the command's default */
} cli_synth;
/* --seed, --fs, --df and (default_realisations > 0) --realisations with that default. */
void cli_synth_options(cli_synth *o, cli_optset *s, int default_realisations);
int cli_synth_check(cli_synth *o, const char *cmd);

/* `wrsim random` in three steps, so that `wrsim batch` can run several random cases together in
 * SIMD lanes (cli/batch_group.c) while every case is parsed, checked and printed by the
 * command's own code: cli_random() is parse, compute, write, free in sequence. */
typedef struct cli_rcase cli_rcase;
/* Parse and check argv (argv[0] the command name) exactly as `wrsim random` does, building the
 * track model (and reading a roughness file or resolving the spectrum); prints the error.
 * Returns a WR_EXIT_* code; *out is the case when WR_EXIT_OK and there is more to do (NULL
 * after --help or in validation mode). */
int cli_random_parse(int argc, char **argv, cli_rcase **out);
/* Every load and realisation (and the --out files); prints errors, returns WR_EXIT_*. */
int cli_random_compute(cli_rcase *c);
/* Print the result (--json or text) on stdout; WR_EXIT_OK. */
int cli_random_write(cli_rcase *c);
void cli_random_free(cli_rcase *c);
/* The seed's run from outside, for a case of one wheel, not moving, one load, a --spectrum and
 * no --out (1 if c is one): cli_random_prepare sets the load, synthesises the seed's series
 * and gives the model, parameters, series and result slot (owned by c); the caller runs
 * wr_model_random_run_many (the library puts runs on equal models into lanes) into *res with
 * status st, error err, and cli_random_done completes the case as cli_random_compute would
 * (the other realisations, statistics, checks; prints; WR_EXIT_*). */
int cli_random_single_run(const cli_rcase *c);
int cli_random_prepare(cli_rcase *c, const wr_model **m, const wr_random_params **p,
                       const wr_rough_series **rough, wr_random_result **res);
int cli_random_done(cli_rcase *c, int st, const wr_error *err);

#endif
