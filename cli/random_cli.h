/*
 * random_cli.h: helpers shared by the random-roughness subcommands (cmd_random.c, cmd_study.c),
 * defined in cmd_random.c. Their output directories are cli.h's wr_cli_outdir.
 */
#ifndef WRSIM_RANDOM_CLI_H
#define WRSIM_RANDOM_CLI_H

#include "cli.h"

/* Band CSV of one case: f_Hz,f_centre_Hz,level_nl_dB,level_lin_dB,level_eq1_dB,diff_dB,
 * roughness_level_dB_re_1um (levels of f - W in dB re 1 N; f_Hz nominal, f_centre_Hz exact),
 * plus the spread of diff_dB and level_nl_dB when st != NULL. The header row first (when
 * header), no comment lines; a leading load_N column unless load_N is NaN. */
void wr_cli_random_bands_csv(FILE *fp, const wr_random_result *r, const wr_random_stats *st,
                             int header, double load_N);

/* The spectrum argument to bands fmin..fmax (nominal), printing the error (naming --speed when a
 * wavelength-domain spectrum has no speed; refusing levels beyond +-200 dB). Returns 0 or a
 * WR_EXIT_* code (2 for a file that cannot be read). */
int wr_cli_random_spectrum(const char *cmd, const char *spec, double speed_m_s, double fmin_Hz,
                           double fmax_Hz, wr_band_spectrum *bs, wr_random_spectrum_info *info);

/* The synthesis options shared by roughness, random and study: --seed, --fs, --df and (if nreal
 * is not NULL) --realisations. Values land in o; wr_cli_synth_check validates them and copies
 * the seed into o->sp (prints the error; returns 0 or WR_EXIT_USAGE). */
typedef struct wr_cli_synth {
    wr_synth_params sp;
    double seed;
    int nreal;
} wr_cli_synth;
void wr_cli_synth_options(wr_cli_synth *o, wr_optset *s, int with_realisations);
int wr_cli_synth_check(wr_cli_synth *o, const char *cmd);

/* Several wheels (cmd_random.c): realisation k of one load on mb's model (built when k = 0 for
 * load W at speed V): spec alone is independent wheel roughness, --rail-spectrum /
 * --wheel-spectrum as given; realisation k takes seeds seed + k S + i (S series per
 * realisation); none: every series zero. w and delay: one entry per wheel. Prints; WR_EXIT_*.
 * The series are kept in *rail, wser[] until wr_cli_mb_series_free. */
int wr_cli_mb_random(wr_cli_mb *mb, const wr_cli_model *m, double W, double V,
                     const wr_random_params *rp, const wr_synth_params *sp, const char *spec,
                     const wr_band_spectrum *bs, int k, int none, wr_rough_series **rail,
                     wr_rough_series **wser, wr_random_result *w, double *delay,
                     wr_model_random_obs *obs, const char *cmd);
void wr_cli_mb_series_free(wr_rough_series **rail, wr_rough_series **wser);

#endif
