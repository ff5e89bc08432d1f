/* wrsim random: one broadband random-roughness case, non-linear vs linear (TM 852 §4.2). */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "plot.h"
#include "random_cli.h"

const char cli_random_summary[] =
    "broadband random roughness: non-linear vs linear contact force spectra (TM 852 §4.2)";

void cli_synth_options(cli_synth *o, cli_optset *s, int default_realisations)
{
    wr_synth_params_default(&o->sp);
    o->seed = 1;
    o->nreal = default_realisations > 0 ? default_realisations : 1;
    snprintf(o->nreal_help, sizeof o->nreal_help, "random-phase realisations (default %d)",
             o->nreal);
    cli_opt_add(s, (cli_opt){"seed", OPT_DOUBLE, Q_NUMBER, &o->seed, "N", "MT19937 seed, 0..4294967295 (default 1; realisations use seed, seed+1, ...)", NULL});
    if (default_realisations > 0)
        cli_opt_add(s, (cli_opt){"realisations", OPT_INT, Q_NUMBER, &o->nreal, "N", o->nreal_help, NULL});
    cli_opt_add(s, (cli_opt){"fs", OPT_DOUBLE, Q_FREQ, &o->sp.fs_Hz, "HZ", "roughness sampling rate, a multiple of df (default 204800 Hz; RK4 dt = 2/fs)", NULL});
    cli_opt_add(s, (cli_opt){"df", OPT_DOUBLE, Q_FREQ, &o->sp.df_Hz, "HZ", "line spacing; period 1/df (default 5 Hz)", NULL});
}

/* One synthesised period holds fs/df samples (doubles, several copies): at most this many. */
#define WR_CLI_MAX_PERIOD_SAMPLES 5e7

int cli_synth_check(cli_synth *o, const char *cmd)
{
    if (o->nreal < 1 || o->nreal > 10000) {
        cli_error(cmd, "--realisations %d: must be 1..10000", o->nreal);
        return WR_EXIT_USAGE;
    }
    if (!(o->seed >= 0 && o->seed <= 4294967295.0 && o->seed == floor(o->seed))) {
        cli_error(cmd, "--seed %g: must be an integer 0..4294967295", o->seed);
        return WR_EXIT_USAGE;
    }
    if (o->seed + o->nreal - 1 > 4294967295.0) {
        cli_error(cmd, "--seed %.0f with --realisations %d: the seeds would pass 4294967295 "
                     "(they do not wrap round)", o->seed, o->nreal);
        return WR_EXIT_USAGE;
    }
    if (!(o->sp.fs_Hz > 0 && isfinite(o->sp.fs_Hz)) || !(o->sp.df_Hz > 0 && isfinite(o->sp.df_Hz))) {
        cli_error(cmd, "--fs %g Hz, --df %g Hz: both must be positive", o->sp.fs_Hz,
                     o->sp.df_Hz);
        return WR_EXIT_USAGE;
    }
    if (o->sp.fs_Hz / o->sp.df_Hz > WR_CLI_MAX_PERIOD_SAMPLES) {
        cli_error(cmd, "--fs %g Hz / --df %g Hz: one period of 1/df holds %.3g samples, more "
                     "than the %.0e wrsim synthesises", o->sp.fs_Hz, o->sp.df_Hz,
                     o->sp.fs_Hz / o->sp.df_Hz, WR_CLI_MAX_PERIOD_SAMPLES);
        return WR_EXIT_USAGE;
    }
    o->sp.seed = (uint32_t)o->seed;
    return 0;
}

/* ---- the command ------------------------------------------------------------------------ */


typedef struct hist {
    FILE *fp;
    double load_N; /* NaN: one load, no load_N column */
} hist;


static void json_spread(FILE *f, const char *key, const wr_spread *s)
{
    fprintf(f, "\"%s\": {\"mean\": ", key);
    cli_json_num(f, s->mean);
    fprintf(f, ", \"min\": ");
    cli_json_num(f, s->min);
    fprintf(f, ", \"max\": ");
    cli_json_num(f, s->max);
    fprintf(f, ", \"p05\": ");
    cli_json_num(f, s->p05);
    fprintf(f, ", \"p95\": ");
    cli_json_num(f, s->p95);
    fprintf(f, "}");
}

/* One load's results: the first realisation (seed's) and, for several, their statistics. */
typedef struct load_run {
    double load_N;
    wr_random_result *res; /* nreal */
    wr_random_stats st;
} load_run;

typedef struct run_info {
    const char *roughness; /* the spectrum's or file's name */
    int from_file, nreal, reconstructed;
    uint32_t seed;
    double speed_m_s;
    const cli_model *model; /* the track model used */
    const char *sampled;       /* roughness file: "distance" or "time"; NULL for a spectrum */
    double resampled_dev;      /* a resampled file: its largest interval deviation; else 0 */
} run_info;

/* Several wheels: the model and the per-wheel results (NULL model: one wheel). */
typedef struct mb_case {
    const cli_model *cm;       /* the command's model holder: ->model when printing (a load
                                  loop may rebuild the model after this load ran) */
    const wr_random_result *w; /* n_wheels (the seed's realisation) */
    const double *delay_s;     /* n_wheels */
    const wr_random_stats *st; /* n_wheels, NULL with one realisation */
    const wr_model_sleeper_passing *sp; /* n_wheels (moving) */
    const double *load_N;      /* n_wheels, this load's (a load loop changes the model's) */
} mb_case;

static void json_wheels(FILE *f, const mb_case *mc, const char *ind)
{
    const int N = wr_model_get_spec(mc->cm->model)->n_wheels;
    char in2[16];
    snprintf(in2, sizeof in2, "%s  ", ind);
    cli_mb_json_model(f, mc->cm->model, in2);
    fprintf(f, ",\n%s  \"wheels\": [", ind);
    for (int j = 0; j < N; j++) {
        const wr_random_result *q = &mc->w[j];
        const double W = mc->load_N[j];
        fprintf(f, "%s\n%s    ", j ? "," : "", ind);
        cli_mb_json_wheel_head(f, mc->cm->model, j, W);
        const struct { const char *k; double v; } v[] = {
            {"roughness_delay_s", mc->delay_s[j]},
            {"max_dynamic_force_N", q->nl.max_force_N - W}, {"max_force_N", q->nl.max_force_N},
            {"min_force_N", q->nl.min_force_N}, {"mean_force_N", q->nl.mean_force_N},
            {"loss_of_contact_fraction", q->nl.loss_of_contact_fraction},
            {"loss_of_contact_percent", 100 * q->nl.loss_of_contact_fraction},
            {"max_force_over_load", q->max_force_over_load},
            {"mean_abs_diff_dB", q->mean_abs_diff_dB},
            {"rms_dynamic_force_N", q->nl.rms_dynamic_force_N},
            {"rms_dynamic_force_lin_N", q->lin.rms_dynamic_force_N},
            {"rms_roughness_m", q->rms_roughness_m}, {"u0_m", q->u0_m},
            {"rms_over_u0", q->rms_over_u0}, {"K_t_N_m", q->K_t_N_m}};
        for (size_t i = 0; i < sizeof v / sizeof *v; i++) {
            fprintf(f, ", \"%s\": ", v[i].k);
            cli_json_num(f, v[i].v);
        }
        fprintf(f, ", \"separations\": %zu", q->nl.separations);
        if (mc->st) {
            fprintf(f, ", ");
            json_spread(f, "mean_abs_diff_dB_spread", &mc->st[j].mean_abs_diff_dB);
            fprintf(f, ", ");
            json_spread(f, "loss_of_contact_percent_spread", &mc->st[j].loss_of_contact_percent);
            fprintf(f, ", ");
            json_spread(f, "max_force_over_load_spread", &mc->st[j].max_force_over_load);
        }
        if (wr_model_get_spec(mc->cm->model)->moving) cli_sleeper_json(f, &mc->sp[j], " ");
        fprintf(f, ", \"bands\": [");
        for (int b = 0; b < q->bands.n; b++) {
            const struct { const char *k; double v; } g[] = {
                {"f_Hz", q->bands.band[b].nominal_Hz}, {"level_nl_dB_re_1N", q->nl.level_dB[b]},
                {"level_lin_dB_re_1N", q->lin.level_dB[b]}, {"level_eq1_dB_re_1N", q->level_eq1_dB[b]},
                {"diff_dB", q->diff_dB[b]},
                {"roughness_level_dB_re_1um", q->roughness_level_dB[b]}};
            fprintf(f, "%s{", b ? ", " : "");
            for (size_t i = 0; i < sizeof g / sizeof *g; i++) {
                fprintf(f, "%s\"%s\": ", i ? ", " : "", g[i].k);
                cli_json_num(f, g[i].v);
            }
            fprintf(f, "}");
        }
        fprintf(f, "]}");
    }
    fprintf(f, "\n%s  ]", ind);
}

static void json_case(FILE *f, const run_info *ri, const load_run *lr, const char *ind,
                      const mb_case *mc)
{
    const wr_random_result *q = &lr->res[0];
    const int nreal = ri->nreal;
    fprintf(f, "{\n%s  ", ind);
    cli_track_json(f, ri->model);
    fprintf(f, ",\n%s  \"roughness\": ", ind);
    cli_json_str(f, ri->roughness);
    if (ri->sampled) {
        fprintf(f, ",\n%s  \"roughness_sampled\": ", ind);
        cli_json_str(f, ri->sampled);
    }
    if (ri->resampled_dev > 0.0) {
        fprintf(f, ",\n%s  \"roughness_resampled\": true,\n%s  \"roughness_max_interval_deviation\": ", ind, ind);
        cli_json_num(f, ri->resampled_dev);
    }
    fprintf(f, ",\n%s  \"reconstructed_tm852_spectrum\": %s", ind, ri->reconstructed ? "true" : "false");
    fprintf(f, ",\n%s  \"speed_m_s\": ", ind);
    cli_json_num(f, ri->speed_m_s);
    fprintf(f, ",\n%s  \"load_N\": ", ind);
    cli_json_num(f, lr->load_N);
    if (ri->from_file) fprintf(f, ",\n%s  \"seed\": null", ind); /* a measured record */
    else fprintf(f, ",\n%s  \"seed\": %u", ind, ri->seed);
    fprintf(f, ",\n%s  \"realisations\": %d,\n%s  \"periodic\": %s,\n", ind, nreal, ind,
            q->periodic ? "true" : "false");
    fprintf(f, "%s  \"transient_converged\": %s,\n%s  \"transient_periods\": %d,\n", ind,
            q->nl.transient_converged && q->lin.transient_converged ? "true" : "false", ind,
            q->transient_periods);
    const struct { const char *k; double v; } v[] = {
        {"mean_abs_diff_dB", q->mean_abs_diff_dB},
        {"loss_of_contact_percent", 100 * q->nl.loss_of_contact_fraction},
        {"max_force_over_load", q->max_force_over_load},
        {"max_force_N", q->nl.max_force_N}, {"min_force_N", q->nl.min_force_N},
        {"mean_force_N", q->nl.mean_force_N}, {"mean_force_lin_N", q->lin.mean_force_N},
        {"rms_dynamic_force_N", q->nl.rms_dynamic_force_N},
        {"rms_dynamic_force_lin_N", q->lin.rms_dynamic_force_N},
        {"rms_roughness_m", q->rms_roughness_m}, {"u0_m", q->u0_m},
        {"rms_over_u0", q->rms_over_u0}, {"K_t_N_m", q->K_t_N_m}, {"dt_s", q->dt_s},
        {"analysed_s", q->analysed_s}, {"transient_s", q->nl.transient_s}};
    for (size_t i = 0; i < sizeof v / sizeof *v; i++) {
        fprintf(f, "%s  \"%s\": ", ind, v[i].k);
        cli_json_num(f, v[i].v);
        fprintf(f, ",\n");
    }
    fprintf(f, "%s  \"separations\": %zu,\n", ind, q->nl.separations);
    if (!q->periodic) fprintf(f, "%s  \"welch_segments\": %zu,\n", ind, q->welch_segments);
    if (nreal > 1) {
        fprintf(f, "%s  ", ind);
        json_spread(f, "mean_abs_diff_dB_spread", &lr->st.mean_abs_diff_dB);
        fprintf(f, ",\n%s  ", ind);
        json_spread(f, "loss_of_contact_percent_spread", &lr->st.loss_of_contact_percent);
        fprintf(f, ",\n%s  ", ind);
        json_spread(f, "max_force_over_load_spread", &lr->st.max_force_over_load);
        fprintf(f, ",\n");
    }
    fprintf(f, "%s  \"bands\": [", ind);
    for (int b = 0; b < q->bands.n; b++) {
        const struct { const char *k; double v; } g[] = {
            {"f_Hz", q->bands.band[b].nominal_Hz}, {"f_centre_Hz", q->bands.band[b].centre_Hz},
            {"level_nl_dB_re_1N", q->nl.level_dB[b]}, {"level_lin_dB_re_1N", q->lin.level_dB[b]},
            {"level_eq1_dB_re_1N", q->level_eq1_dB[b]}, {"diff_dB", q->diff_dB[b]},
            {"roughness_level_dB_re_1um", q->roughness_level_dB[b]}};
        fprintf(f, "%s\n%s    {", b ? "," : "", ind);
        for (size_t i = 0; i < sizeof g / sizeof *g; i++) {
            fprintf(f, "%s\"%s\": ", i ? ", " : "", g[i].k);
            cli_json_num(f, g[i].v);
        }
        if (nreal > 1) {
            fprintf(f, ", ");
            json_spread(f, "level_nl_dB_re_1N_spread", &lr->st.level_nl_dB[b]);
            fprintf(f, ", ");
            json_spread(f, "level_lin_dB_re_1N_spread", &lr->st.level_lin_dB[b]);
            fprintf(f, ", ");
            json_spread(f, "diff_dB_spread", &lr->st.diff_dB[b]);
        }
        fprintf(f, "}");
    }
    fprintf(f, "\n%s  ]", ind);
    if (mc && mc->cm && wr_model_get_spec(mc->cm->model)->moving) {
        char sep[24];
        snprintf(sep, sizeof sep, "\n%s  ", ind);
        cli_sleeper_json(f, &mc->sp[0], sep);
    }
    if (mc && mc->cm) json_wheels(f, mc, ind);
    fprintf(f, "\n%s}", ind);
}

/* The JSON summary: one object, or an array of them for several loads. */
static void json_summary(FILE *f, const run_info *ri, const load_run *lr, int nloads,
                         const mb_case *mc)
{
    if (nloads == 1) {
        json_case(f, ri, &lr[0], "", mc);
    } else {
        fprintf(f, "[\n");
        for (int l = 0; l < nloads; l++) {
            fprintf(f, "  ");
            json_case(f, ri, &lr[l], "  ", mc ? &mc[l] : NULL);
            fprintf(f, "%s\n", l + 1 < nloads ? "," : "");
        }
        fprintf(f, "]");
    }
    fprintf(f, "\n");
}

static void text_summary(const run_info *ri, const load_run *lr)
{
    const wr_random_result *q = &lr->res[0];
    const wr_random_stats *st = &lr->st;
    const int nreal = ri->nreal;
    printf("random roughness %s, load %g N", ri->roughness, lr->load_N);
    if (!ri->from_file) printf(", seed %u", ri->seed);
    printf("%s\n", ri->reconstructed ? " (TM 852 spectrum RECONSTRUCTED)" : "");
    printf("  %s analysis of %.4g s after %.4g s transient (%s), dt %.4g s\n",
           q->periodic ? "rectangular (whole periods)" : "Welch/Hann", q->analysed_s,
           q->nl.transient_s,
           q->nl.transient_converged && q->lin.transient_converged ? "criterion met"
                                                                    : "criterion NOT met",
           q->dt_s);
    printf("  rms roughness (>= 250 Hz) %.4g um, u0 %.4g um, rms/u0 %.3f\n",
           q->rms_roughness_m * 1e6, q->u0_m * 1e6, q->rms_over_u0);
    printf("  mean |diff| %.3f dB, loss of contact %.3f %%, peak force / W %.3f\n",
           q->mean_abs_diff_dB, 100 * q->nl.loss_of_contact_fraction, q->max_force_over_load);
    if (nreal > 1)
        printf("  over %d realisations: mean |diff| %.3f [%.3f, %.3f] dB, loss %.3f [%.3f, "
               "%.3f] %%, peak/W %.3f [%.3f, %.3f]\n",
               nreal, st->mean_abs_diff_dB.mean, st->mean_abs_diff_dB.min,
               st->mean_abs_diff_dB.max, st->loss_of_contact_percent.mean,
               st->loss_of_contact_percent.min, st->loss_of_contact_percent.max,
               st->max_force_over_load.mean, st->max_force_over_load.min,
               st->max_force_over_load.max);
    printf("  %8s %10s %10s %10s %8s\n", "f_Hz", "NL_dB", "L_dB", "eq1_dB", "diff_dB");
    for (int b = 0; b < q->bands.n; b++)
        printf("  %8g %10.2f %10.2f %10.2f %8.3f\n", q->bands.band[b].nominal_Hz,
               q->nl.level_dB[b], q->lin.level_dB[b], q->level_eq1_dB[b], q->diff_dB[b]);
}

/* wr_random_result_check on realisation k at load W: prints why not in the CLI's words (the
 * option --welch-segment for the library's welch_segment_s, the load and the realisation
 * before the details); returns 0 or WR_EXIT_FAIL. */
static int check_result(const char *cmd, const wr_random_result *q, double W, int k)
{
    wr_error err = {0};
    if (!wr_random_result_check(q, W, &err)) return 0;
    const char *param = strstr(err.msg, "welch_segment_s"), *open = strchr(err.msg, '(');
    if (!q->periodic && param)
        cli_error(cmd, "%.*s--welch-segment%s", (int)(param - err.msg), err.msg,
                     param + strlen("welch_segment_s"));
    else if (open)
        cli_error(cmd, "--load %g N: %.*s(realisation %d: %s", W, (int)(open - err.msg),
                     err.msg, k + 1, open + 1);
    else
        cli_error(cmd, "--load %g N: %s", W, err.msg);
    return WR_EXIT_FAIL;
}

int cli_random_spectrum(const char *cmd, const char *spec, double speed_m_s, double fmin_Hz,
                           double fmax_Hz, wr_band_spectrum *bs, wr_random_spectrum_info *info)
{
    wr_error err = {0};
    if (wr_random_spectrum_bands(spec, NULL, speed_m_s, fmin_Hz, fmax_Hz, bs, info, &err)) {
        cli_error(cmd, "%s%s", err.msg, info->needs_speed ? " (give --speed M/S)" : "");
        return cli_exit_code(err.status);
    }
    if (wr_band_spectrum_check(bs, &err)) {
        cli_error(cmd, "spectrum '%s': %s", spec, err.msg);
        return WR_EXIT_USAGE;
    }
    return 0;
}

void cli_random_bands_csv(FILE *fp, const wr_random_result *r, const wr_random_stats *st,
                             int header, double load_N, int wheel)
{
    if (header) {
        fprintf(fp, "%s%sf_Hz,f_centre_Hz,level_nl_dB_re_1N,level_lin_dB_re_1N,"
                    "level_eq1_dB_re_1N,diff_dB,roughness_level_dB_re_1um", wheel ? "wheel," : "",
                isnan(load_N) ? "" : "load_N,");
        if (st)
            fprintf(fp, ",diff_mean_dB,diff_min_dB,diff_max_dB,diff_p05_dB,diff_p95_dB,"
                        "level_nl_mean_dB_re_1N,level_lin_mean_dB_re_1N,level_nl_p05_dB_re_1N,"
                        "level_nl_p95_dB_re_1N");
        fprintf(fp, "\n");
    }
    for (int b = 0; b < r->bands.n; b++) {
        if (wheel) fprintf(fp, "%d,", wheel);
        if (!isnan(load_N)) fprintf(fp, "%.6g,", load_N);
        fprintf(fp, "%g,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", r->bands.band[b].nominal_Hz,
                r->bands.band[b].centre_Hz, r->nl.level_dB[b], r->lin.level_dB[b],
                r->level_eq1_dB[b], r->diff_dB[b], r->roughness_level_dB[b]);
        if (st) {
            const wr_spread *d = &st->diff_dB[b];
            fprintf(fp, ",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", d->mean, d->min, d->max,
                    d->p05, d->p95, st->level_nl_dB[b].mean, st->level_lin_dB[b].mean,
                    st->level_nl_dB[b].p05, st->level_nl_dB[b].p95);
        }
        fprintf(fp, "\n");
    }
}

/* History rows: the non-linear samples, then the linear forces (the library's observer; its
 * first three members are wr_model_random_obs's); one wheel's columns, or each wheel's. */
typedef struct mb_hist {
    wr_model_observer fn;
    void *ctx;
    double *lin_force_N;
    FILE *ctx2;
    double load_N;
    int wheels;
} mb_hist;

static int mb_hist_row(void *ctx, int N, const wr_sim_sample *x)
{
    const mb_hist *o = ctx;
    if (!isnan(o->load_N)) fprintf(o->ctx2, "%.6g,", o->load_N);
    if (!o->wheels) {
        fprintf(o->ctx2, "%.10e,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e\n", x->t_s, x->roughness_m,
                x->wheel_m, x->rail_m, x->deflection_m, x->force_N, o->lin_force_N[0]);
        return 0;
    }
    cli_mb_history_row(o->ctx2, N, x);
    for (int j = 0; j < N; j++) fprintf(o->ctx2, ",%.10e", o->lin_force_N[j]);
    fputc('\n', o->ctx2);
    return 0;
}

static void mb_random_free(wr_random_result *w, double *delay, void *mcs)
{
    free(w);
    free(delay);
    free(mcs);
}

static const cli_cmd cmd = {
        "random", "(--spectrum NAME | --roughness-file FILE.csv [--period S]) [options]",
        "Drives the non-linear Hertz contact and its tangent linearisation about W with the SAME\n"
        "roughness, from static equilibrium. Synthesised roughness (--spectrum; see 'wrsim\n"
        "roughness') is periodic (T = 1/df): whole periods are run until the band levels of\n"
        "successive periods agree within --tol-dB and the mean force is W, then --duration\n"
        "(rounded up to whole periods, default one) is analysed with a rectangular window\n"
        "(exact). A roughness file (t_s,roughness_m; or x_m at --speed) is analysed by Welch/Hann\n"
        "segments after a fixed --transient, unless --period declares it periodic. Reports the\n"
        "1/3-octave levels of f - W (dB re 1 N) of both models, eq. (1) line sums (synthesised\n"
        "roughness), their difference, mean |diff| (Fig. 15a), % time out of contact (Fig.\n"
        "15b), peak force / W and rms roughness (bands >= 250 Hz) / u0. With --realisations N,\n"
        "seeds seed..seed+N-1 and their spread (mean/min/max/5-95 %); the main values are those\n"
        "of --seed. Several loads (--load 25kN,50kN) run the same roughness at each: the JSON is\n"
        "an array, the CSVs gain a leading load_N column. A load at which the wheel never\n"
        "returns to the rail (no steady response) is an error (exit 2). The paper's spectra are\n"
        "RECONSTRUCTED (model.md 5.4). --out DIR writes bands.csv, history.csv\n"
        "(t_s,roughness_m,wheel_m,rail_m,deflection_m,force_N,force_lin_N; the analysed part,\n"
        "seed's realisation) and summary.json (the --json summary: provenance and results).\n"
        "Several wheels (--wheels N ...): --spectrum is independent roughness at each wheel,\n"
        "--rail-spectrum one delayed profile; realisation k uses seeds seed + k S + i (S series\n"
        "each). --moving (--speed V, one wheel): the contact rolls over the sleepers; --spectrum\n"
        "none is allowed; the JSON adds sleeper_passing_Hz and sleeper_passing_harmonics.",
        "  wrsim random --load 25kN --spectrum corrugated --json\n"
        "  wrsim random --load 50kN --spectrum extreme --realisations 5 --out ex50"};

/* One `wrsim random` case (random_cli.h): the options, the model, the roughness, the results. */
struct cli_rcase {
    cli_optset s;
    cli_model m;
    wr_random_params rp;
    cli_synth so;
    cli_mb mb;
    const char *spec, *file, *outdir, *cfilter, *plot;
    double speed, duration, period;
    int json, wheels_given, none, nreal, go, resample;
    cli_dlist loads;
    wr_synth_params sp;
    wr_rough_series *r;            /* the file's series, or the seed's synthesised one */
    wr_band_spectrum bs, bl;       /* the spectrum; at the load set up (contact filter) */
    wr_band_spectrum b2;           /* --rail-spectrum beside --wheel-spectrum */
    const wr_band_spectrum *rail_b, *wheel_b; /* the rail's and the wheels' (bl or b2; NULL) */
    wr_random_spectrum_info info;
    run_info ri;
    int nl, NW;
    load_run *lr;
    wr_random_result *wres;
    wr_random_stats *wst;
    wr_model_sleeper_passing *sleep;
    double *wdelay;
    double *wload;             /* nl x NW: each load's wheel loads */
    mb_case *mcs;
    mb_hist mobs;
    hist h;
};

/* The rules of the roughness input and its options (the library's wr_random_input_check):
 * spec_given: --spectrum itself (not derived from --rail-/--wheel-spectrum). */
static int input_check(const cli_rcase *c, int spec_given)
{
    static const struct { const char *opt; unsigned bit; } opts[] = {
        {"seed", WR_RANDOM_GIVEN_SEED}, {"fs", WR_RANDOM_GIVEN_FS}, {"df", WR_RANDOM_GIVEN_DF},
        {"realisations", WR_RANDOM_GIVEN_REALISATIONS},
        {"contact-filter", WR_RANDOM_GIVEN_CONTACT_FILTER}, {"tol-dB", WR_RANDOM_GIVEN_TOL},
        {"max-transient-periods", WR_RANDOM_GIVEN_MAX_TRANSIENT},
        {"transient", WR_RANDOM_GIVEN_TRANSIENT}, {"welch-segment", WR_RANDOM_GIVEN_WELCH}};
    wr_random_input in;
    wr_random_input_default(&in);
    in.spectrum = spec_given;
    in.wheel_spectra = c->mb.rail_spectrum || c->mb.wheel_spectrum;
    in.file = c->file;
    in.contact_filter = c->cfilter;
    for (size_t i = 0; i < sizeof opts / sizeof *opts; i++)
        if (cli_opt_given(&c->s, opts[i].opt)) in.given |= opts[i].bit;
    if (!isnan(c->period)) in.given |= WR_RANDOM_GIVEN_PERIOD;
    in.duration_s = c->duration;
    in.wheels = c->wheels_given;
    wr_error err = {0};
    if (!wr_random_input_check(&in, &err)) return WR_EXIT_OK;
    cli_error(cmd.name, "%s", err.msg);
    return WR_EXIT_USAGE;
}

/* --roughness-file: the record (resampled if asked, periodic with --period), with a warning
 * for a roughness that looks like micrometres in a metre column. Prints; a WR_EXIT_* code. */
static int load_file(cli_rcase *c)
{
    wr_error err = {0};
    wr_rough_load_params lp;
    wr_rough_load_params_default(&lp);
    lp.speed_m_s = c->speed;
    lp.resample = c->resample;
    int rc = wr_rough_series_load_params(c->file, &lp, &c->r, &err);
    if (!rc) { /* a roughness of millimetres or more: micrometres in a metre column? */
        double big = 0;
        for (size_t i = 0; i < c->r->n; i++) big = fmax(big, fabs(c->r->r_m[i]));
        if (big > 1e-3)
            fprintf(stderr, "wrsim random: warning: %s: roughness up to %g m (%g mm): "
                    "micrometres in a metre column? (the header names the unit: "
                    "roughness_um)\n", c->file, big, 1e3 * big);
    }
    if (!rc && c->r->resampled)
        fprintf(stderr, "wrsim random: note: %s is not uniformly sampled (intervals up to "
                "%.3g %% off the mean): resampled onto the mean interval by a natural cubic "
                "spline\n", c->file, 100.0 * c->r->max_dev_rel);
    if (!rc && !isnan(c->period)) rc = wr_random_series_set_period(c->r, c->period, 1e-6, &err);
    snprintf(c->info.name, sizeof c->info.name, "%s", c->file);
    if (rc) {
        cli_error(cmd.name, "--roughness-file %s: %s", c->file, err.msg);
        wr_rough_series_destroy(c->r);
        c->r = NULL;
        cli_model_free(&c->m);
        return cli_exit_code(rc);
    }
    return WR_EXIT_OK;
}

/* --duration: whole periods of a periodic series (1/df when synthesised), else the record
 * length simulated. Prints; nonzero when too long. */
static int analysis_length(cli_rcase *c)
{
    double T_per = c->spec ? 1.0 / c->sp.df_Hz : (c->r->periodic ? c->r->period_s : (double)NAN);
    if (isnan(c->duration)) return 0;
    if (isnan(T_per)) {
        c->rp.record_s = c->duration;
        return 0;
    }
    double np = wr_random_analysis_periods(c->duration, T_per);
    if (np > WR_RANDOM_MAX_ANALYSIS_PERIODS) {
        cli_error(cmd.name, "--duration %g s: %.0f periods of %g s, more than the %.0f "
                     "analysed in one run", c->duration, np, T_per,
                     WR_RANDOM_MAX_ANALYSIS_PERIODS);
        return 1;
    }
    c->rp.analysis_periods = np;
    return 0;
}

/* Parse and check into c (zeroed); c->go = 1 when there is something to compute. */
static int parse_into(cli_rcase *c, int argc, char **argv)
{
    cli_model_defaults(&c->m);
    wr_random_params_default(&c->rp);
    c->file = c->outdir = c->spec = NULL;
    c->speed = c->duration = c->period = NAN;
    c->cfilter = "none";
    c->loads = (cli_dlist){1, {c->m.sim.load_N}};
    cli_opt_add(&c->s, (cli_opt){"spectrum", OPT_STRING, Q_NUMBER, &c->spec, "NAME|FILE.csv", "roughness spectrum to synthesise: a built-in name or a spectrum CSV, or A+B+.. (roughness terms energy-summed, filter terms added in dB)", NULL});
    cli_opt_add(&c->s, (cli_opt){"roughness-file", OPT_STRING, Q_NUMBER, &c->file, "FILE.csv", "roughness series instead of a spectrum: time-sampled t_s (or t_ms), or distance-sampled x_m (or x_mm; converted to time at --speed, then required), then roughness_m, roughness_mm or roughness_um. The abscissa must be uniform within the rounding of its printed digits (and 1e-6); a non-uniform file is refused naming its line (or --resample)", NULL});
    cli_opt_add(&c->s, (cli_opt){"resample", OPT_FLAG, Q_NUMBER, &c->resample, NULL, "--roughness-file not uniformly sampled: interpolate it onto its mean interval (natural cubic spline through every sample; a gap over twice the interval is still refused) instead of refusing it", NULL});
    cli_opt_add(&c->s, (cli_opt){"period", OPT_DOUBLE, Q_TIME, &c->period, "S", "the roughness file is periodic with this period (it must hold whole periods)", NULL});
    cli_opt_add(&c->s, (cli_opt){"speed", OPT_DOUBLE, Q_SPEED, &c->speed, "M/S", "train speed: maps wavelength spectra and the paper's spectra (stated at their own speed; twice the speed moves every band up an octave; default: the file's); converts distance-sampled roughness files (x_m) to time (required for them, refused for t_s files)", NULL});
    cli_opt_add(&c->s, (cli_opt){"contact-filter", OPT_STRING, Q_NUMBER, &c->cfilter, "none|hertz", "average the roughness over the Hertz contact patch at this load (band-averaged 1-D filter |2 J1(ka)/ka|^2; default none, as TM 852)", NULL});
    cli_opt_add(&c->s, (cli_opt){"duration", OPT_DOUBLE, Q_TIME, &c->duration, "S", "analysed time (periodic: rounded up to whole periods, default 1) or record length (file, default all)", NULL});
    cli_synth_options(&c->so, &c->s, 1);
    cli_opt_add(&c->s, (cli_opt){"tol-dB", OPT_DOUBLE, Q_NUMBER, &c->rp.transient_tol_dB, "DB", "transient over when successive periods agree within this (default 0.01 dB)", NULL});
    cli_opt_add(&c->s, (cli_opt){"max-transient-periods", OPT_INT, Q_NUMBER, &c->rp.max_transient_periods, "N", "give up the transient criterion after N periods (default 20)", NULL});
    cli_opt_add(&c->s, (cli_opt){"transient", OPT_DOUBLE, Q_TIME, &c->rp.nonperiodic_transient_s, "S", "non-periodic file: time discarded (default 0.2 s)", NULL});
    cli_opt_add(&c->s, (cli_opt){"welch-segment", OPT_DOUBLE, Q_TIME, &c->rp.welch_segment_s, "S", "non-periodic file: Hann segment length (default 0.2 s)", NULL});
    cli_model_options(&c->m, &c->s);
    cli_load_option(&c->s, &c->loads);
    cli_opt_remove(&c->s, "contact"); /* both models always run */
    cli_opt_add(&c->s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &c->json, NULL, "print a JSON summary on stdout", NULL});
    cli_opt_add(&c->s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &c->outdir, "DIR", "write bands.csv, history.csv and summary.json into DIR (atomically)", NULL});
    cli_plot_option(&c->s, &c->plot, "the force spectra of wheel 1 (first load), non-linear against linear and eq. (1), and their difference");
    cli_mb_options(&c->mb, &c->s, WR_CLI_MB_SPECTRA | WR_CLI_MB_MOVING);
    int ex, rc = cli_parse(&cmd, &c->s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (c->plot && (rc = cli_plot_check(c->plot, NULL, cmd.name))) return rc;
    c->wheels_given = cli_mb_active(&c->mb, &c->s);
    c->none = 0; /* --spectrum none (moving): zero roughness, the force varies at V/d */
    const int spec_given = c->spec != NULL;
    if (c->wheels_given) {
        if ((rc = cli_mb_check(&c->mb, &c->s, c->speed, cmd.name))) return rc;
        if (!c->spec) c->spec = c->mb.wheel_spectrum ? c->mb.wheel_spectrum : c->mb.rail_spectrum;
        if (c->mb.loads.n) c->loads.v[0] = c->mb.loads.v[0];
    }
    for (int i = 0; i < 3; i++) {
        const char *v = i == 0 ? c->spec : i == 1 ? c->mb.rail_spectrum : c->mb.wheel_spectrum;
        if (v && !strcmp(v, "none")) c->none = 1;
    }
    if (c->none && !(c->wheels_given && c->mb.moving)) {
        cli_error(cmd.name, "--spectrum none: no roughness, nothing to simulate (with --moving "
                     "the force still varies at the sleeper-passing frequency V/d)");
        return WR_EXIT_USAGE;
    }
    if (c->none && ((c->mb.rail_spectrum && strcmp(c->mb.rail_spectrum, "none")) ||
                 (c->mb.wheel_spectrum && strcmp(c->mb.wheel_spectrum, "none")))) {
        cli_error(cmd.name, "--rail-spectrum/--wheel-spectrum: none with a spectrum: give none "
                     "alone (no roughness at all)");
        return WR_EXIT_USAGE;
    }
    if ((rc = input_check(c, spec_given))) return rc;
    if ((rc = cli_synth_check(&c->so, cmd.name))) return rc;
    c->sp = c->so.sp;
    c->nreal = c->so.nreal;
    if (c->wheels_given) { /* realisation k, series i: seed + k S + i (mb_random) */
        int S = wr_model_random_series_per_realisation(c->mb.wheels, c->mb.rail_spectrum != NULL,
                                                       c->mb.wheel_spectrum || !c->mb.rail_spectrum);
        if ((double)c->sp.seed + (double)c->nreal * S - 1.0 > 4294967295.0) {
            cli_error(cmd.name, "--seed %u with --realisations %d: %d series per realisation "
                         "need seeds up to %.0f, beyond 4294967295", c->sp.seed, c->nreal, S,
                         (double)c->sp.seed + (double)c->nreal * S - 1.0);
            return WR_EXIT_USAGE;
        }
    }
    if (c->outdir && !strcmp(c->outdir, "-")) {
        cli_error(cmd.name, "--out -: random writes a directory of files; --json prints the "
                               "summary on stdout");
        return WR_EXIT_USAGE;
    }
    if (c->outdir && cli_outdir_check(c->outdir, WR_OUTDIR_MARKER, cmd.name)) return WR_EXIT_USAGE;
    c->r = NULL;
    memset(&c->info, 0, sizeof c->info);
    if (c->spec) {
        /* none: any spectrum gives the series' fs and period; its samples are then zeroed */
        if ((rc = cli_random_spectrum(cmd.name, c->none ? "iso3095" : c->spec, c->speed, 50, 5000, &c->bs,
                                         &c->info))) {
            cli_model_free(&c->m);
            return rc;
        }
    } else if ((rc = load_file(c))) {
        return rc;
    }
    /* one model: the wheels of the options (at the train speed), or one wheel */
    c->m.mb = c->wheels_given ? &c->mb : NULL;
    c->m.speed_m_s = isnan(c->speed) && c->spec ? c->info.speed_m_s : c->speed;
    if ((rc = cli_model_build_loads(&c->m, &c->loads, "load", cmd.name))) {
        wr_rough_series_destroy(c->r);
        return rc;
    }
    if (analysis_length(c)) {
        wr_rough_series_destroy(c->r);
        cli_model_free(&c->m);
        return WR_EXIT_USAGE;
    }
    if (cli_validate_only()) { /* wrsim batch: inputs checked, nothing computed */
        wr_rough_series_destroy(c->r);
        cli_model_free(&c->m);
        return WR_EXIT_OK;
    }
    c->ri = (run_info){c->info.name, c->file != NULL, c->nreal, c->spec && wr_random_spectrum_tm852(c->spec), c->sp.seed,
                   c->spec ? c->info.speed_m_s : (double)NAN, &c->m, NULL, 0.0};
    if (c->spec && !isnan(c->speed)) c->ri.speed_m_s = c->speed;
    if (c->file) { /* a distance-sampled file: the speed its x_m was converted to time at */
        c->ri.sampled = isfinite(c->r->speed_m_s) ? "distance" : "time";
        c->ri.speed_m_s = c->r->speed_m_s;
        if (c->r->resampled) c->ri.resampled_dev = c->r->max_dev_rel;
    }
    if (c->spec) fprintf(stderr, "wrsim random: spectrum %s, seed %u\n", c->info.name, c->sp.seed);
    c->go = 1;
    return WR_EXIT_OK;
}
/* Load l's setup: the model's load and rp.sim, the history's load column, and c->bl, the
 * spectrum at that load (--contact-filter hertz). Prints; returns a WR_* status. */
static int load_setup(cli_rcase *c, int l)
{
    wr_error err = {0};
    const double W = c->loads.v[l];
    if (cli_model_set_load(&c->m, W, "load", cmd.name)) /* checked; an N x N refit may fail */
        return WR_EINVAL;
    c->rp.sim = c->m.sim;
    c->h.load_N = c->nl > 1 ? W : (double)NAN;
    c->bl = c->bs;
    if (c->spec && !strcmp(c->cfilter, "hertz")) {
        double a_m, V = isnan(c->speed) ? c->info.speed_m_s : c->speed;
        if (!(V > 0) || wr_contact_filter_hertz_load(&c->bl, W, V, &a_m, &err)) {
            cli_error(cmd.name, "--contact-filter hertz: %s",
                         V > 0 ? err.msg : "needs a train speed (--speed)");
            return WR_EINVAL;
        }
        fprintf(stderr, "wrsim random: Hertz contact filter, half-length a = %.3g mm at %g N, %.4g m/s\n",
                1e3 * a_m, W, V);
    }
    /* which spectrum is the rail's and which the wheels' (--spectrum alone: the wheels',
     * independent at every wheel; one wheel: the same roughness either way) */
    const char *rs = c->mb.rail_spectrum, *ws = c->mb.wheel_spectrum;
    if (!rs && !ws) ws = c->spec;
    c->wheel_b = ws ? &c->bl : NULL;
    c->rail_b = rs ? &c->bl : NULL;
    if (rs && ws) {
        wr_random_spectrum_info info;
        memset(&info, 0, sizeof info);
        double V = isnan(c->speed) ? c->info.speed_m_s : c->speed;
        if (cli_random_spectrum(cmd.name, rs, V, 50, 5000, &c->b2, &info)) return WR_EINVAL;
        c->rail_b = &c->b2;
    }
    return WR_OK;
}

/* Realisation 0 of load l (the seed's): its history, delays and sleeper passing; a file's
 * series, or the spectra synthesised by the library (wr_model_random_spectrum_run). */
static int load_first(cli_rcase *c, int l, wr_error *err)
{
    const int NW = c->NW;
    c->mobs.ctx = &c->mobs;
    c->mobs.ctx2 = c->h.fp;
    c->mobs.load_N = c->h.load_N;
    c->mobs.wheels = c->wheels_given;
    wr_model_random_obs *obs = c->outdir ? (wr_model_random_obs *)&c->mobs : NULL;
    wr_random_result *w = c->wres + (size_t)l * c->nreal * NW;
    double *delay = c->wdelay + (size_t)l * NW;
    wr_model_sleeper_passing *sp = c->sleep + (size_t)l * NW;
    if (c->file) {
        const wr_rough_series *ws[1] = {c->r};
        return wr_model_random_run(c->m.model, &c->rp, NULL, ws, w, delay, sp, obs, err);
    }
    return wr_model_random_spectrum_run(c->m.model, &c->rp, c->rail_b, c->wheel_b, &c->sp, 0,
                                        c->none, w, delay, sp, obs, err);
}

/* The seed's series of the load set up, for the batch's lanes (cli_random_prepare: the series
 * wr_model_random_spectrum_run synthesises for realisation 0 of one wheel, from c->bl). */
static int load_series(cli_rcase *c)
{
    wr_error err = {0};
    int rc;
    if (!c->spec) return WR_OK;
    wr_rough_series_destroy(c->r);
    c->r = NULL;
    if ((rc = wr_rough_synth(&c->bl, &c->sp, &c->r, &err))) cli_error(cmd.name, "%s", err.msg);
    return rc;
}

/* Load l once its seed's run (wres of realisation 0) returned rc (details in err): the other
 * realisations (wr_model_random_realisations: one wheel in SIMD lanes), every wheel's
 * statistics, wheel 1's at the top level, the checks of every result, the transient warning.
 * WR_* status. */
static int load_finish(cli_rcase *c, int l, int rc, wr_error *err)
{
    const double W = c->loads.v[l];
    const int NW = c->NW, nr = c->nreal;
    wr_random_result *w = c->wres + (size_t)l * nr * NW; /* [k NW + j] */
    load_run *L = &c->lr[l];
    for (int j = 0; !rc && j < NW; j++) c->wload[(size_t)l * NW + j] = wr_model_get_spec(c->m.model)->load_N[j];
    if (!rc && nr > 1)
        rc = wr_model_random_realisations(c->m.model, &c->rp, c->rail_b, c->wheel_b, &c->sp, 1,
                                          nr - 1, c->none, w + NW, err);
    for (int j = 0; !rc && nr > 1 && j < NW; j++) {
        /* wheel j of every realisation, contiguous (L->res has room: nreal) */
        for (int k = 0; k < nr; k++) L->res[k] = w[(size_t)k * NW + j];
        rc = wr_random_stats_of(L->res, nr, &c->wst[(size_t)l * NW + j], err);
    }
    if (rc) {
        cli_error(cmd.name, "%s", err->msg);
        return rc;
    }
    for (int k = 0; k < nr; k++) L->res[k] = w[(size_t)k * NW];
    if (nr > 1) L->st = c->wst[(size_t)l * NW];
    /* no roughness: no band need hold any force, only the mean is checked */
    for (int k = 0; !c->none && k < nr; k++)
        if (check_result(cmd.name, &L->res[k], W, k)) return WR_ENUMERIC;
    const wr_random_result *q = &L->res[0];
    if (!q->nl.transient_converged || !q->lin.transient_converged)
        fprintf(stderr, "wrsim random: warning: %g N: the transient criterion was not met "
                        "after %d periods (analysed anyway)\n", W, q->transient_periods);
    c->mcs[l] = (mb_case){&c->m, w, c->wdelay + (size_t)l * NW, nr > 1 ? c->wst + (size_t)l * NW : NULL,
                          c->sleep + (size_t)l * NW, c->wload + (size_t)l * NW};
    return WR_OK;
}

/* The result arrays of every load and realisation (prints; WR_OK or WR_ENOMEM). */
static int alloc_results(cli_rcase *c)
{
    c->nl = c->loads.n;
    c->lr = calloc((size_t)c->nl, sizeof *c->lr);
    c->NW = c->wheels_given ? c->mb.wheels : 1;
    c->wres = calloc((size_t)c->nl * (size_t)c->nreal * (size_t)c->NW, sizeof *c->wres);
    c->wst = calloc((size_t)c->nl * (size_t)c->NW, sizeof *c->wst);
    c->sleep = calloc((size_t)c->nl * (size_t)c->NW, sizeof *c->sleep);
    c->wdelay = calloc((size_t)c->nl * (size_t)c->NW, sizeof *c->wdelay);
    c->wload = calloc((size_t)c->nl * (size_t)c->NW, sizeof *c->wload);
    c->mcs = calloc((size_t)c->nl, sizeof *c->mcs);
    c->mobs = (mb_hist){mb_hist_row, NULL, NULL, NULL, NAN, 0};
    c->h = (hist){NULL, c->nl > 1 ? 0.0 : (double)NAN};
    if (!c->wres || !c->wdelay || !c->mcs || !c->wst || !c->sleep || !c->wload) {
        free(c->lr);
        c->lr = NULL;
    }
    for (int l = 0; c->lr && l < c->nl; l++) {
        c->lr[l].load_N = c->loads.v[l];
        if (!(c->lr[l].res = calloc((size_t)c->nreal, sizeof *c->lr[l].res))) break;
    }
    if (!c->lr || !c->lr[c->nl - 1].res) {
        cli_error(cmd.name, "out of memory");
        return WR_ENOMEM;
    }
    return WR_OK;
}

int cli_random_compute(cli_rcase *c)
{
    wr_error err = {0};
    cli_outdir od;
    wr_out oh, ob, oj;
    int rc, have_dir = 0, have_hist = 0;
    if ((rc = alloc_results(c))) goto fail;
    if (c->outdir) {
        if (cli_outdir_open(&od, c->outdir, WR_OUTDIR_MARKER, cmd.name)) goto fail_io;
        have_dir = 1;
        if (cli_outdir_file(&od, "history.csv", &oh, cmd.name)) goto fail_io;
        have_hist = 1;
        c->h.fp = oh.fp;
        if (c->wheels_given) {
            fprintf(c->h.fp, "%s", c->nl > 1 ? "load_N," : "");
            cli_mb_history_header(c->h.fp, c->NW);
            for (int j = 1; j <= c->NW; j++) fprintf(c->h.fp, ",force_lin_%d_N", j);
            fputc('\n', c->h.fp);
        } else {
            fprintf(c->h.fp, "%st_s,roughness_m,wheel_m,rail_m,deflection_m,force_N,force_lin_N\n",
                    c->nl > 1 ? "load_N," : "");
        }
    }
    for (int l = 0; l < c->nl; l++) {
        if ((rc = load_setup(c, l))) goto fail;
        rc = load_first(c, l, &err);
        if ((rc = load_finish(c, l, rc, &err))) goto fail;
    }
    if (c->outdir) {
        have_hist = 0;
        if (cli_out_commit(&oh, cmd.name)) goto fail_io;
        if (cli_outdir_file(&od, "bands.csv", &ob, cmd.name)) goto fail_io;
        /* long format: a wheel column for several wheels (every wheel's bands), a load column
         * for several loads */
        const int NWb = c->wheels_given ? c->NW : 1;
        for (int l = 0; l < c->nl; l++)
            for (int j = 0; j < NWb; j++) {
                const int mbw = NWb > 1;
                const wr_random_result *rj = mbw ? &c->mcs[l].w[j] : &c->lr[l].res[0];
                const wr_random_stats *sj = c->nreal < 2 ? NULL : mbw ? &c->mcs[l].st[j] : &c->lr[l].st;
                cli_random_bands_csv(ob.fp, rj, sj, l == 0 && j == 0,
                                        c->nl > 1 ? c->lr[l].load_N : (double)NAN, mbw ? j + 1 : 0);
            }
        if (cli_out_commit(&ob, cmd.name)) goto fail_io;
        if (cli_outdir_file(&od, "summary.json", &oj, cmd.name)) goto fail_io;
        json_summary(oj.fp, &c->ri, c->lr, c->nl, c->wheels_given ? c->mcs : NULL);
        if (cli_out_commit(&oj, cmd.name) || cli_outdir_commit(&od, cmd.name)) {
            have_dir = 0;
            goto fail_io;
        }
        have_dir = 0;
    }
    return WR_EXIT_OK;
fail_io:
    rc = WR_EIO;
fail:
    if (have_hist) cli_out_abort(&oh);
    if (have_dir) cli_outdir_abort(&od);
    return cli_exit_code(rc);
}

/* --plot: wheel 1's band spectra at the first load, non-linear, linear and eq. (1), over
 * their difference (the data: bands.csv's columns). */
static int plot_bands(const cli_rcase *c)
{
    cli_plot p;
    char title[200];
    snprintf(title, sizeof title, "contact force spectra, %s, %.4g kN%s", c->ri.roughness,
             1e-3 * c->lr[0].load_N, c->ri.reconstructed ? " (spectrum RECONSTRUCTED, TM 852 Fig. 11)" : "");
    if (cli_plot_open(&p, c->plot, 800, 700, title, cmd.name)) return WR_EXIT_FAIL;
    cli_random_bands_csv(p.csv.fp, &c->lr[0].res[0], c->nreal > 1 ? &c->lr[0].st : NULL, 1,
                            (double)NAN, 0);
    fprintf(p.script,
            "set multiplot layout 2,1\n"
            "set logscale x\nset xrange [40:6300]\nunset xlabel\n"
            "set ylabel 'force level (dB re 1 N)'\nset key bottom left\n"
            "plot '%s' using 'f_Hz':'level_nl_dB_re_1N' with linespoints lt 1 pt 7 ps 0.6 "
            "title 'non-linear (Hertz)', \\\n"
            "     '' using 'f_Hz':'level_lin_dB_re_1N' with linespoints lt 2 pt 5 ps 0.6 "
            "title 'linearised', \\\n"
            "     '' using 'f_Hz':'level_eq1_dB_re_1N' with lines lt 3 title 'eq. (1)'\n"
            "unset title\nset xlabel '1/3-octave band (Hz)'\n"
            "set ylabel 'non-linear - linear (dB)'\nset key top left\n"
            "plot '%s' using 'f_Hz':'diff_dB' with linespoints lt 4 pt 7 ps 0.6 "
            "title 'difference', 0 with lines lt 7 lw 1 notitle\n"
            "unset multiplot\n", p.csv_name, p.csv_name);
    return cli_plot_finish(&p, cmd.name);
}

int cli_random_write(cli_rcase *c)
{
    if (c->json) {
        json_summary(stdout, &c->ri, c->lr, c->nl, c->wheels_given ? c->mcs : NULL);
    } else {
        for (int l = 0; l < c->nl; l++) {
            text_summary(&c->ri, &c->lr[l]);
            for (int j = 0; c->wheels_given && j < c->NW; j++) {
                const wr_random_result *q = &c->wres[(size_t)l * c->nreal * c->NW + j];
                const double Wj = wr_model_get_spec(c->m.model)->load_N[j];
                if (c->NW > 1)
                    printf("  wheel %d at %g m, %g N: mean |diff| %.3f dB, loss of contact %.3f "
                           "%%, peak force / W %.3f\n", j + 1, c->mb.pos[j] - c->mb.pos[0], Wj,
                           q->mean_abs_diff_dB, 100 * q->nl.loss_of_contact_fraction,
                           q->max_force_over_load);
                if (c->mb.moving)
                    cli_sleeper_print(stdout, &c->sleep[(size_t)l * c->NW + j],
                                         wr_model_sleeper_spacing_m(c->m.model) > 0);
            }
        }
    }
    return c->plot ? plot_bands(c) : WR_EXIT_OK;
}

void cli_random_free(cli_rcase *c)
{
    if (!c) return;
    for (int l = 0; c->lr && l < c->nl; l++) free(c->lr[l].res);
    free(c->lr);
    wr_rough_series_destroy(c->r);
    mb_random_free(c->wres, c->wdelay, c->mcs);
    free(c->wst);
    free(c->sleep);
    free(c->wload);
    cli_model_free(&c->m);
    free(c);
}

int cli_random_parse(int argc, char **argv, cli_rcase **out)
{
    *out = NULL;
    cli_rcase *c = calloc(1, sizeof *c);
    if (!c) {
        cli_error(cmd.name, "out of memory");
        return WR_EXIT_FAIL;
    }
    int rc = parse_into(c, argc, argv);
    if (rc || !c->go) {
        free(c); /* parse_into freed what it built */
        return rc;
    }
    *out = c;
    return WR_EXIT_OK;
}

int cli_random_single_run(const cli_rcase *c)
{
    return !c->wheels_given && c->spec && !c->file && c->loads.n == 1 && !c->outdir;
}

int cli_random_prepare(cli_rcase *c, const wr_model **m, const wr_random_params **p,
                       const wr_rough_series **rough, wr_random_result **res)
{
    int rc;
    if ((rc = alloc_results(c)) || (rc = load_setup(c, 0)) || (rc = load_series(c)))
        return cli_exit_code(rc);
    *m = c->m.model;
    *p = &c->rp;
    *rough = c->r;
    *res = &c->wres[0]; /* realisation 0 of wheel 1, as load_first's */
    return WR_EXIT_OK;
}

int cli_random_done(cli_rcase *c, int st, const wr_error *err)
{
    wr_error e = *err;
    int rc = load_finish(c, 0, st, &e);
    return rc ? cli_exit_code(rc) : WR_EXIT_OK;
}

int cli_random(int argc, char **argv)
{
    cli_rcase *c;
    int rc = cli_random_parse(argc, argv, &c);
    if (rc || !c) return rc;
    rc = cli_random_compute(c);
    if (!rc) rc = cli_random_write(c);
    cli_random_free(c);
    return rc;
}
