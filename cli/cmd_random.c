/* wrsim random: one broadband random-roughness case, non-linear vs linear (TM 852 §4.2). */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "random_cli.h"

const char wr_cli_random_summary[] =
    "broadband random roughness: non-linear vs linear contact force spectra (TM 852 §4.2)";

/* Does a spectrum expression use one of the paper's (reconstructed) Fig. 11 spectra? */
static int uses_tm852(const char *spec)
{
    static const char *names[] = {"tread-braked", "intermediate", "corrugated", "extreme"};
    for (int i = 0; i < 4; i++)
        if (strstr(spec, names[i])) return 1;
    return 0;
}

void wr_cli_synth_options(wr_cli_synth *o, wr_optset *s, int with_realisations)
{
    wr_synth_params_default(&o->sp);
    o->seed = 1;
    o->nreal = 1;
    wr_opt_add(s, (wr_opt){"seed", OPT_DOUBLE, Q_NUMBER, &o->seed, "N", "MT19937 seed, 0..4294967295 (default 1; realisations use seed, seed+1, ...)", NULL});
    if (with_realisations)
        wr_opt_add(s, (wr_opt){"realisations", OPT_INT, Q_NUMBER, &o->nreal, "N", "random-phase realisations (default 1)", NULL});
    wr_opt_add(s, (wr_opt){"fs", OPT_DOUBLE, Q_FREQ, &o->sp.fs_Hz, "HZ", "roughness sampling rate, a multiple of df (default 204800 Hz; RK4 dt = 2/fs)", NULL});
    wr_opt_add(s, (wr_opt){"df", OPT_DOUBLE, Q_FREQ, &o->sp.df_Hz, "HZ", "line spacing; period 1/df (default 5 Hz)", NULL});
}

int wr_cli_synth_check(wr_cli_synth *o, const char *cmd)
{
    if (o->nreal < 1 || o->nreal > 10000) {
        wr_cli_error(cmd, "--realisations %d: must be 1..10000", o->nreal);
        return WR_EXIT_USAGE;
    }
    if (!(o->seed >= 0 && o->seed <= 4294967295.0 && o->seed == floor(o->seed))) {
        wr_cli_error(cmd, "--seed %g: must be an integer 0..4294967295", o->seed);
        return WR_EXIT_USAGE;
    }
    o->sp.seed = (uint32_t)o->seed;
    return 0;
}

/* ---- the command ------------------------------------------------------------------------ */

static double complex alpha_R(const void *ctx, double f_Hz) { return wr_cli_model_alpha_R(ctx, f_Hz); }

typedef struct hist {
    FILE *fp;
} hist;

static int write_pair(void *ctx, const wr_sim_sample *n, const wr_sim_sample *l)
{
    hist *h = ctx;
    fprintf(h->fp, "%.10e,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e\n", n->t_s, n->roughness_m,
            n->wheel_m, n->rail_m, n->deflection_m, n->force_N, l->force_N);
    return 0;
}

static void json_spread(const char *key, const wr_spread *s)
{
    printf("\"%s\": {\"mean\": ", key);
    wr_json_num(stdout, s->mean);
    printf(", \"min\": ");
    wr_json_num(stdout, s->min);
    printf(", \"max\": ");
    wr_json_num(stdout, s->max);
    printf(", \"p05\": ");
    wr_json_num(stdout, s->p05);
    printf(", \"p95\": ");
    wr_json_num(stdout, s->p95);
    printf("}");
}

int wr_cli_random_spectrum(const char *cmd, const char *spec, double speed_m_s, double fmin_Hz,
                           double fmax_Hz, wr_band_spectrum *bs, wr_random_spectrum_info *info)
{
    wr_error err = {0};
    if (wr_random_spectrum_bands(spec, NULL, speed_m_s, fmin_Hz, fmax_Hz, bs, info, &err)) {
        wr_cli_error(cmd, "%s%s", err.msg, info->needs_speed ? " (give --speed M/S)" : "");
        return WR_EXIT_USAGE;
    }
    return 0;
}

void wr_cli_random_bands_csv(FILE *fp, const wr_random_result *r, const wr_random_stats *st)
{
    fprintf(fp, "# force band levels of f - W in dB re 1 N (level_*_dB, diff_dB = NL - L); "
                "f_Hz nominal, f_centre_Hz exact\n");
    fprintf(fp, "f_Hz,f_centre_Hz,level_nl_dB,level_lin_dB,level_eq1_dB,diff_dB,"
                "roughness_level_dB_re_1um");
    if (st)
        fprintf(fp, ",diff_mean_dB,diff_min_dB,diff_max_dB,diff_p05_dB,diff_p95_dB,"
                    "level_nl_mean_dB,level_lin_mean_dB,level_nl_p05_dB,level_nl_p95_dB");
    fprintf(fp, "\n");
    for (int b = 0; b < r->nbands; b++) {
        fprintf(fp, "%g,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", r->bands[b].nominal_Hz,
                r->bands[b].centre_Hz, r->nl.level_dB[b], r->lin.level_dB[b],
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

int wr_cli_random(int argc, char **argv)
{
    static const wr_cmd cmd = {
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
        "of --seed. The paper's spectra are RECONSTRUCTED (model.md 5.4). --out DIR writes\n"
        "bands.csv and history.csv (t_s,roughness_m,wheel_m,rail_m,deflection_m,force_N,\n"
        "force_lin_N; the analysed part, seed's realisation).",
        "  wrsim random --load 25kN --spectrum corrugated --json\n"
        "  wrsim random --load 50kN --spectrum extreme --realisations 5 --out ex50"};
    wr_cli_model m;
    wr_cli_model_defaults(&m);
    wr_random_params rp;
    wr_random_params_default(&rp);
    wr_cli_synth so;
    const char *spec = NULL, *file = NULL, *outdir = NULL;
    double speed = NAN, duration = NAN, period = NAN;
    int json = 0;
    const char *cfilter = "none";
    wr_optset s = {0};
    wr_opt_add(&s, (wr_opt){"spectrum", OPT_STRING, Q_NUMBER, &spec, "NAME|FILE.csv", "roughness spectrum to synthesise: a built-in name or a spectrum CSV, or A+B+.. (roughness terms energy-summed, filter terms added in dB)", NULL});
    wr_opt_add(&s, (wr_opt){"roughness-file", OPT_STRING, Q_NUMBER, &file, "FILE.csv", "roughness series instead of a spectrum: time-sampled t_s,roughness_m, or distance-sampled x_m,roughness_m (converted to time at --speed, then required; x uniform within 1e-6, a non-uniform file is refused naming its line); roughness_um for micrometres", NULL});
    wr_opt_add(&s, (wr_opt){"period", OPT_DOUBLE, Q_TIME, &period, "S", "the roughness file is periodic with this period (it must hold whole periods)", NULL});
    wr_opt_add(&s, (wr_opt){"speed", OPT_DOUBLE, Q_SPEED, &speed, "M/S", "train speed for wavelength-domain spectra (default: the file's) and distance-sampled roughness files (x_m; required for them, refused for t_s files)", NULL});
    wr_opt_add(&s, (wr_opt){"contact-filter", OPT_STRING, Q_NUMBER, &cfilter, "none|hertz", "average the roughness over the Hertz contact patch at this load (band-averaged 1-D filter |2 J1(ka)/ka|^2; default none, as TM 852)", NULL});
    wr_opt_add(&s, (wr_opt){"duration", OPT_DOUBLE, Q_TIME, &duration, "S", "analysed time (periodic: rounded up to whole periods, default 1) or record length (file, default all)", NULL});
    wr_cli_synth_options(&so, &s, 1);
    wr_opt_add(&s, (wr_opt){"tol-dB", OPT_DOUBLE, Q_NUMBER, &rp.transient_tol_dB, "DB", "transient over when successive periods agree within this (default 0.01 dB)", NULL});
    wr_opt_add(&s, (wr_opt){"max-transient-periods", OPT_INT, Q_NUMBER, &rp.max_transient_periods, "N", "give up the transient criterion after N periods (default 20)", NULL});
    wr_opt_add(&s, (wr_opt){"transient", OPT_DOUBLE, Q_TIME, &rp.nonperiodic_transient_s, "S", "non-periodic file: time discarded (default 0.2 s)", NULL});
    wr_opt_add(&s, (wr_opt){"welch-segment", OPT_DOUBLE, Q_TIME, &rp.welch_segment_s, "S", "non-periodic file: Hann segment length (default 0.2 s)", NULL});
    wr_cli_model_options(&m, &s);
    wr_opt_remove(&s, "contact"); /* both models always run */
    wr_opt_add(&s, (wr_opt){"json", OPT_FLAG, Q_NUMBER, &json, NULL, "print a JSON summary on stdout", NULL});
    wr_opt_add(&s, (wr_opt){"out", OPT_STRING, Q_NUMBER, &outdir, "DIR", "write bands.csv and history.csv into DIR (atomically)", NULL});
    int ex, rc = wr_cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (!!spec == !!file) {
        wr_cli_error(cmd.name, "give exactly one of --spectrum NAME and --roughness-file FILE");
        return WR_EXIT_USAGE;
    }
    {
        wr_random_params d;
        wr_random_params_default(&d);
        if (spec && (rp.welch_segment_s != d.welch_segment_s ||
                     rp.nonperiodic_transient_s != d.nonperiodic_transient_s)) {
            wr_cli_error(cmd.name, "--welch-segment and --transient apply to a non-periodic "
                                   "--roughness-file only (a synthesised series is periodic)");
            return WR_EXIT_USAGE;
        }
    }
    if ((rc = wr_cli_synth_check(&so, cmd.name))) return rc;
    wr_synth_params sp = so.sp;
    const int nreal = so.nreal;
    if (file && nreal > 1) {
        wr_cli_error(cmd.name, "--realisations needs --spectrum (a file is one realisation)");
        return WR_EXIT_USAGE;
    }
    if (!isnan(duration) && !(duration > 0 && isfinite(duration))) {
        wr_cli_error(cmd.name, "--duration %g s: must be positive", duration);
        return WR_EXIT_USAGE;
    }
    if (!isnan(period) && !file) {
        wr_cli_error(cmd.name, "--period applies to --roughness-file only");
        return WR_EXIT_USAGE;
    }
    if (outdir && wr_cli_outdir_check(outdir, WR_OUTDIR_MARKER, cmd.name)) return WR_EXIT_USAGE;
    if ((rc = wr_cli_model_build(&m, cmd.name))) return rc;
    rp.sim = m.sim;
    wr_error err = {0};
    wr_rough_series *r = NULL;
    wr_band_spectrum bs;
    wr_random_spectrum_info info;
    memset(&info, 0, sizeof info);
    if (spec) {
        if (wr_cli_random_spectrum(cmd.name, spec, speed, 50, 5000, &bs, &info)) {
            wr_cli_model_free(&m);
            return WR_EXIT_USAGE;
        }
        if (strcmp(cfilter, "none") != 0) {
            if (strcmp(cfilter, "hertz") != 0) {
                wr_cli_error(cmd.name, "--contact-filter %s: unknown (none or hertz)", cfilter);
                wr_cli_model_free(&m);
                return WR_EXIT_USAGE;
            }
            /* the patch half-length a follows from the load (Hertz; model.md 6) */
            wr_hertz_patch_params hpp;
            wr_hertz_patch_params_default(&hpp);
            hpp.load_N = m.sim.load_N;
            double a_m;
            double V = isnan(speed) ? info.speed_m_s : speed;
            if (!(V > 0) || wr_hertz_patch(&hpp, &a_m, NULL, NULL, &err) ||
                wr_contact_filter_apply(&bs, V, a_m, &err)) {
                wr_cli_error(cmd.name, "--contact-filter hertz: %s",
                             V > 0 ? err.msg : "needs a train speed (--speed)");
                wr_cli_model_free(&m);
                return WR_EXIT_USAGE;
            }
            fprintf(stderr, "wrsim random: Hertz contact filter, half-length a = %.3g mm at %g N, %.4g m/s\n",
                    1e3 * a_m, m.sim.load_N, V);
        }
        rc = wr_rough_synth(&bs, &sp, &r, &err);
    } else {
        rc = wr_rough_series_load_speed(file, speed, 1e-6, &r, &err);
        if (!rc && !isnan(period)) rc = wr_random_series_set_period(r, period, 1e-6, &err);
        snprintf(info.name, sizeof info.name, "%s", file);
    }
    if (rc) {
        wr_cli_error(cmd.name, "%s", err.msg);
        wr_rough_series_destroy(r);
        wr_cli_model_free(&m);
        /* a malformed file is the user's input (1), as for --spectrum; unreadable is I/O (2) */
        return rc == WR_EINVAL || rc == WR_EFORMAT ? WR_EXIT_USAGE : WR_EXIT_FAIL;
    }
    if (!isnan(duration)) {
        if (r->periodic)
            rp.analysis_periods = fmax(1.0, ceil(duration / r->period_s - 1e-9));
        else
            rp.record_s = duration;
    }
    if (wr_cli_validate_only()) { /* wrsim batch: inputs checked, nothing computed */
        wr_rough_series_destroy(r);
        wr_cli_model_free(&m);
        return WR_EXIT_OK;
    }
    if (spec) fprintf(stderr, "wrsim random: spectrum %s, seed %u\n", info.name, sp.seed);
    wr_random_result *res = calloc((size_t)nreal, sizeof *res);
    wr_random_stats st;
    wr_cli_outdir od;
    wr_out oh, ob;
    hist h = {NULL};
    int have_dir = 0, have_hist = 0;
    if (!res) {
        wr_cli_error(cmd.name, "out of memory");
        rc = WR_ENOMEM;
        goto fail;
    }
    if (outdir) {
        if (wr_cli_outdir_open(&od, outdir, WR_OUTDIR_MARKER, cmd.name)) goto fail_io;
        have_dir = 1;
        if (wr_cli_outdir_file(&od, "history.csv", &oh, cmd.name)) goto fail_io;
        have_hist = 1;
        h.fp = oh.fp;
        fprintf(h.fp, "t_s,roughness_m,wheel_m,rail_m,deflection_m,force_N,force_lin_N\n");
    }
    rc = wr_random_run(&rp, &m.law_nl, &m.ops, r, alpha_R, &m, outdir ? write_pair : NULL, &h,
                       &res[0], &err);
    if (!rc && nreal > 1) {
        wr_synth_params s2 = sp;
        s2.seed = sp.seed + 1;
        rc = wr_random_realisations(&rp, &m.law_nl, &m.ops, &bs, &s2, nreal - 1, alpha_R, &m,
                                    res + 1, NULL, &err);
    }
    if (!rc && nreal > 1) rc = wr_random_stats_of(res, nreal, &st, &err);
    if (rc) {
        wr_cli_error(cmd.name, "%s", err.msg);
        goto fail;
    }
    if (outdir) {
        have_hist = 0;
        if (wr_out_commit(&oh, cmd.name)) goto fail_io;
        if (wr_cli_outdir_file(&od, "bands.csv", &ob, cmd.name)) goto fail_io;
        fprintf(ob.fp, "# wrsim random: roughness %s%s, load %g N, seed %u, realisations %d\n",
                info.name, spec && uses_tm852(spec) ? " (TM 852 spectra are RECONSTRUCTED, model.md 5.4)" : "",
                m.sim.load_N, sp.seed, nreal);
        wr_cli_random_bands_csv(ob.fp, &res[0], nreal > 1 ? &st : NULL);
        if (wr_out_commit(&ob, cmd.name) || wr_cli_outdir_commit(&od, cmd.name)) {
            have_dir = 0;
            goto fail_io;
        }
        have_dir = 0;
    }
    const wr_random_result *q = &res[0];
    if (!q->nl.transient_converged || !q->lin.transient_converged)
        fprintf(stderr, "wrsim random: warning: the transient criterion was not met after %d "
                        "periods (analysed anyway)\n", q->transient_periods);
    if (json) {
        printf("{\n  ");
        wr_cli_track_json(stdout, &m);
        printf(",\n  \"roughness\": \"%s\",\n  \"load_N\": ", info.name);
        wr_json_num(stdout, m.sim.load_N);
        printf(",\n  \"seed\": %u,\n  \"realisations\": %d,\n  \"periodic\": %s,\n", sp.seed, nreal,
               q->periodic ? "true" : "false");
        if (file) { /* a distance-sampled file: the speed its x_m was converted to time at */
            printf("  \"roughness_sampled\": \"%s\",\n  \"speed_m_s\": ",
                   isfinite(r->speed_m_s) ? "distance" : "time");
            wr_json_num(stdout, r->speed_m_s);
            printf(",\n");
        }
        printf("  \"transient_converged\": %s,\n  \"transient_periods\": %d,\n",
               q->nl.transient_converged && q->lin.transient_converged ? "true" : "false",
               q->transient_periods);
        const struct { const char *k; double v; } f[] = {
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
        for (size_t i = 0; i < sizeof f / sizeof *f; i++) {
            printf("  \"%s\": ", f[i].k);
            wr_json_num(stdout, f[i].v);
            printf(",\n");
        }
        printf("  \"separations\": %zu,\n", q->nl.separations);
        if (!q->periodic) printf("  \"welch_segments\": %zu,\n", q->welch_segments);
        if (nreal > 1) {
            printf("  ");
            json_spread("mean_abs_diff_dB_spread", &st.mean_abs_diff_dB);
            printf(",\n  ");
            json_spread("loss_of_contact_percent_spread", &st.loss_of_contact_percent);
            printf(",\n  ");
            json_spread("max_force_over_load_spread", &st.max_force_over_load);
            printf(",\n");
        }
        printf("  \"bands\": [");
        for (int b = 0; b < q->nbands; b++) {
            const struct { const char *k; double v; } g[] = {
                {"f_Hz", q->bands[b].nominal_Hz}, {"f_centre_Hz", q->bands[b].centre_Hz},
                {"level_nl_dB", q->nl.level_dB[b]}, {"level_lin_dB", q->lin.level_dB[b]},
                {"level_eq1_dB", q->level_eq1_dB[b]}, {"diff_dB", q->diff_dB[b]},
                {"roughness_level_dB_re_1um", q->roughness_level_dB[b]}};
            printf("%s\n    {", b ? "," : "");
            for (size_t i = 0; i < sizeof g / sizeof *g; i++) {
                printf("%s\"%s\": ", i ? ", " : "", g[i].k);
                wr_json_num(stdout, g[i].v);
            }
            if (nreal > 1) {
                printf(", ");
                json_spread("level_nl_dB_spread", &st.level_nl_dB[b]);
                printf(", ");
                json_spread("level_lin_dB_spread", &st.level_lin_dB[b]);
                printf(", ");
                json_spread("diff_dB_spread", &st.diff_dB[b]);
            }
            printf("}");
        }
        printf("\n  ]\n}\n");
    } else {
        printf("random roughness %s, load %g N, seed %u%s\n", info.name, m.sim.load_N, file ? 0u : sp.seed,
               spec && uses_tm852(spec) ? " (TM 852 spectrum RECONSTRUCTED)" : "");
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
                   nreal, st.mean_abs_diff_dB.mean, st.mean_abs_diff_dB.min,
                   st.mean_abs_diff_dB.max, st.loss_of_contact_percent.mean,
                   st.loss_of_contact_percent.min, st.loss_of_contact_percent.max,
                   st.max_force_over_load.mean, st.max_force_over_load.min,
                   st.max_force_over_load.max);
        printf("  %8s %10s %10s %10s %8s\n", "f_Hz", "NL_dB", "L_dB", "eq1_dB", "diff_dB");
        for (int b = 0; b < q->nbands; b++)
            printf("  %8g %10.2f %10.2f %10.2f %8.3f\n", q->bands[b].nominal_Hz,
                   q->nl.level_dB[b], q->lin.level_dB[b], q->level_eq1_dB[b], q->diff_dB[b]);
    }
    free(res);
    wr_rough_series_destroy(r);
    wr_cli_model_free(&m);
    return WR_EXIT_OK;
fail_io:
    rc = WR_EIO;
fail:
    if (have_hist) wr_out_abort(&oh);
    if (have_dir) wr_cli_outdir_abort(&od);
    free(res);
    wr_rough_series_destroy(r);
    wr_cli_model_free(&m);
    return rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
}
