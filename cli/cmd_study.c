/* wrsim study: the TM 852 §4 matrix, spectra x loads, non-linear vs linear (Figs 13-15). */
#include <math.h>
#include <stdlib.h>
#include <unistd.h>

#include "plot.h"
#include "progress.h"
#include "random_cli.h"

const char cli_study_summary[] =
    "random-roughness study: spectra x loads, NL vs linear (TM 852 Figs 13-15)";


/* The library's progress of the grid's runs (cli/progress.h: a terminal or lines). */
static void progress_runs(void *ctx, int done, int total)
{
    cli_progress *p = ctx;
    if (done < total) cli_progress_update(p, done, total, NULL);
    else cli_progress_end(p, done, total, NULL);
}

static void spread_cols(FILE *fp, const wr_spread *s)
{
    fprintf(fp, ",%.6g,%.6g,%.6g,%.6g,%.6g", s->mean, s->min, s->max, s->p05, s->p95);
}

static void spread_head(FILE *fp, const char *k)
{
    fprintf(fp, ",%s_mean,%s_min,%s_max,%s_p05,%s_p95", k, k, k, k, k);
}

static void write_table(FILE *fp, const wr_random_case *cases, int ncase,
                        const wr_random_spectrum_info *info, int nreal, uint32_t seed)
{
    fprintf(fp, "spectrum,speed_m_s,load_N,rms_roughness_m,u0_m,rms_over_u0,mean_abs_diff_dB");
    if (nreal > 1) spread_head(fp, "mean_abs_diff_dB");
    fprintf(fp, ",loss_of_contact_percent");
    if (nreal > 1) spread_head(fp, "loss_of_contact_percent");
    fprintf(fp, ",max_force_over_load");
    if (nreal > 1) spread_head(fp, "max_force_over_load");
    fprintf(fp, ",max_abs_diff_dB,f_max_abs_diff_Hz,separations,transient_periods,"
                "transient_converged,seed,realisations,status\n");
    for (int c = 0; c < ncase; c++) {
        const wr_random_case *k = &cases[c];
        const wr_random_result *r = &k->first;
        double fw, worst = wr_random_result_max_abs_diff(r, &fw);
        fprintf(fp, "%s,%.6g,%.6g,%.6e,%.6e,%.6f,%.6f", info[k->spectrum].name,
                info[k->spectrum].speed_m_s, k->load_N, r->rms_roughness_m, r->u0_m,
                r->rms_over_u0, r->mean_abs_diff_dB);
        if (nreal > 1) spread_cols(fp, &k->stats.mean_abs_diff_dB);
        fprintf(fp, ",%.6f", 100 * r->nl.loss_of_contact_fraction);
        if (nreal > 1) spread_cols(fp, &k->stats.loss_of_contact_percent);
        fprintf(fp, ",%.6f", r->max_force_over_load);
        if (nreal > 1) spread_cols(fp, &k->stats.max_force_over_load);
        fprintf(fp, ",%.6f,%g,%zu,%d,%d,%u,%d,%s\n", worst, fw, r->nl.separations,
                r->transient_periods, r->nl.transient_converged && r->lin.transient_converged,
                seed, nreal, k->status ? wr_strerror(k->status) : "ok");
    }
}

static int any_tm852(const wr_random_spectrum_info *info, int ns)
{
    for (int i = 0; i < ns; i++)
        if (wr_random_spectrum_tm852(info[i].name)) return 1;
    return 0;
}

/* study.json: the provenance of the result set (what the CSVs hold no comment lines for). */
static void write_meta(FILE *fp, const wr_random_case *cases, int ncase,
                       const wr_random_spectrum_info *info, int ns, int nreal, uint32_t seed,
                       const cli_synth *so)
{
    fprintf(fp, "{\n  \"command\": \"study\",\n  \"wrsim_version\": ");
    cli_json_str(fp, WRSIM_VERSION);
    fprintf(fp, ",\n  \"source\": \"Wu & Thompson, ISVR TM 852 (2000), section 4\",\n"
                "  \"seed_first\": %u,\n  \"seed_last\": %u,\n  \"realisations\": %d,\n"
                "  \"df_Hz\": ", seed, seed + (uint32_t)(nreal - 1), nreal);
    cli_json_num(fp, so->sp.df_Hz);
    fprintf(fp, ",\n  \"fs_Hz\": ");
    cli_json_num(fp, so->sp.fs_Hz);
    fprintf(fp, ",\n  \"spectra\": [");
    for (int i = 0; i < ns; i++) {
        fprintf(fp, "%s\n    {\"name\": ", i ? "," : "");
        cli_json_str(fp, info[i].name);
        fprintf(fp, ", \"speed_m_s\": ");
        cli_json_num(fp, info[i].speed_m_s);
        fprintf(fp, ", \"reconstructed_tm852_spectrum\": %s}", wr_random_spectrum_tm852(info[i].name) ? "true" : "false");
    }
    fprintf(fp, "\n  ],\n  \"files\": [\"table.csv\"");
    for (int c = 0; c < ncase; c++) {
        char name[256];
        snprintf(name, sizeof name, "bands_%s_%.0fN.csv", info[cases[c].spectrum].name,
                 cases[c].load_N);
        fprintf(fp, ", ");
        cli_json_str(fp, name);
    }
    fprintf(fp, "],\n  \"note\": \"the paper's Fig. 11 spectra are RECONSTRUCTED (model.md 5.4), "
                "not digitised\"\n}\n");
}

/* One wheel of one case (the seed's realisation) for wheels.csv. */
typedef struct mb_row {
    double position_m;
    wr_random_result r;
    wr_model_sleeper_passing sp;
} mb_row;

/* The library's progress of the multibody grid: the fit of each case's model, then "done". */
static void mb_progress(void *ctx, const wr_model *m, int c, int done, int total)
{
    if (!done) cli_mb_report(m, ctx);
    else fprintf(stderr, "  case %d/%d done\n", c + 1, total);
}

/* The cases on the multibody model (wr_model_random_study: one model per case, realisations
 * with the seeds of wr_model_random_spectrum_run); wheel 1 into cases[c], every wheel's first
 * realisation into rows. */
static int study_mb(cli_mb *mb, const cli_model *m, const wr_random_params *rp0,
                    const wr_random_grid *grid0, const wr_random_spectrum_info *info,
                    double speed, wr_random_case *cases, mb_row *rows, const char *cmd)
{
    const int NW = mb->wheels, ns = grid0->nspectra, ncase = ns * grid0->nloads;
    wr_model_spec spec;
    int rc = cli_mb_spec(mb, m, grid0->loads_N[0], speed, &spec, cmd);
    if (rc) return rc;
    spec.notice = cli_mb_notice; /* each case's model says what takes seconds */
    spec.notice_ctx = (void *)cmd;
    double *V = malloc(sizeof(double) * (size_t)ns);
    wr_random_result *res = calloc((size_t)ncase * (size_t)NW, sizeof *res);
    wr_model_sleeper_passing *spw = calloc((size_t)ncase * (size_t)NW, sizeof *spw);
    if (!V || !res || !spw) {
        cli_error(cmd, "out of memory");
        rc = WR_EXIT_FAIL;
    } else {
        for (int si = 0; si < ns; si++) V[si] = isnan(speed) ? info[si].speed_m_s : speed;
        wr_error err = {0};
        wr_random_grid grid = *grid0;
        grid.speeds_m_s = V;
        int st = wr_model_random_study(&spec, rp0, &grid, mb_progress, (void *)cmd, cases, res,
                                       spw, &err);
        if (st) {
            cli_error(cmd, "%s", err.msg);
            rc = cli_exit_code(st);
        }
        for (int c = 0; !st && c < ncase; c++)
            for (int j = 0; j < NW; j++)
                rows[(size_t)c * NW + j] = (mb_row){mb->pos[j] - mb->pos[0],
                                                    res[(size_t)c * NW + j],
                                                    spw[(size_t)c * NW + j]};
    }
    free(V);
    free(res);
    free(spw);
    return rc;
}

static void write_wheels(FILE *fp, const mb_row *rows, int ncase, int NW,
                         const wr_random_case *cases, const wr_random_spectrum_info *info)
{
    fprintf(fp, "spectrum,load_N,wheel,position_m,mean_abs_diff_dB,loss_of_contact_percent,"
                "max_force_over_load,rms_dynamic_force_N,sleeper_passing_Hz,sleeper_passing_1_N\n");
    for (int c = 0; c < ncase; c++)
        for (int j = 0; j < NW; j++) {
            const mb_row *w = &rows[(size_t)c * NW + j];
            fprintf(fp, "%s,%.6g,%d,%.6g,%.6f,%.6f,%.6f,%.6e,", info[cases[c].spectrum].name,
                    cases[c].load_N, j + 1, w->position_m, w->r.mean_abs_diff_dB,
                    100 * w->r.nl.loss_of_contact_fraction, w->r.max_force_over_load,
                    w->r.nl.rms_dynamic_force_N);
            if (w->sp.valid) fprintf(fp, "%.6g,%.6e\n", w->sp.sleeper_passing_Hz, w->sp.harm[0].amplitude_N);
            else fprintf(fp, ",\n");
        }
}

/* --plot: mean |NL - L| against rms roughness / u0, one curve per spectrum (table.csv's data;
 * the spread over the realisations as error bars when there are several). */
static int plot_study(const char *path, const wr_random_case *cases, int ncase,
                      const wr_random_spectrum_info *info, int ns, int nreal, uint32_t seed)
{
    cli_plot p;
    int recon = 0;
    for (int i = 0; i < ns; i++) recon |= wr_random_spectrum_tm852(info[i].name);
    char title[200];
    snprintf(title, sizeof title, "non-linear against linear contact, %d realisation(s) from seed "
             "%u%s", nreal, seed, recon ? " (TM 852 spectra RECONSTRUCTED)" : "");
    if (cli_plot_open(&p, path, 800, 500, title, "study")) return WR_EXIT_FAIL;
    write_table(p.csv.fp, cases, ncase, info, nreal, seed);
    fprintf(p.script, "set xlabel 'rms roughness / u_0'\nset ylabel 'mean |L_{NL} - L_{L}| (dB)'\n"
                     "set key top left\nset logscale x\n");
    fprintf(p.script, "plot ");
    for (int i = 0; i < ns; i++) {
        fprintf(p.script, "%s'%s' using (strcol('spectrum') eq ", i ? ", \\\n     " : "",
                p.csv_name);
        cli_gp_str(p.script, info[i].name);
        if (nreal > 1)
            fprintf(p.script, " ? column('rms_over_u0') : 1/0):'mean_abs_diff_dB':"
                             "'mean_abs_diff_dB_min':'mean_abs_diff_dB_max' with yerrorlines "
                             "lt %d pt 7 noenhanced title ", 1 + i % 7);
        else
            fprintf(p.script, " ? column('rms_over_u0') : 1/0):'mean_abs_diff_dB' with "
                             "linespoints lt %d pt 7 noenhanced title ", 1 + i % 7);
        cli_gp_str(p.script, info[i].name);
    }
    fprintf(p.script, "\n");
    return cli_plot_finish(&p, "study");
}

/* The grid of spectra x loads on the command's model (one wheel: the lanes) or, mb not NULL, on
 * a model of the wheels per case (study_mb); WR_EXIT_*. */
static int run_grid(cli_mb *mb, const cli_model *m, const wr_random_params *rp,
                    const wr_band_spectrum *bs, int ns, const cli_dlist *loads,
                    const cli_synth *so, const wr_random_spectrum_info *info, double speed,
                    wr_random_case *cases, mb_row *mrows, const char *cmd)
{
    wr_random_grid grid;
    wr_random_grid_default(&grid);
    grid.spectra = bs;
    grid.nspectra = ns;
    grid.loads_N = loads->v;
    grid.nloads = loads->n;
    grid.synth = so->sp;
    grid.nrealisations = so->nreal;
    if (mb) return study_mb(mb, m, rp, &grid, info, speed, cases, mrows, cmd);
    cli_progress prog;
    cli_progress_start(&prog, "study", "runs");
    wr_error err = {0};
    int rc = wr_random_study_model(m->model, rp, &grid, progress_runs, &prog, cases, &err);
    if (rc) cli_error(cmd, "%s", err.msg);
    return rc == WR_EINVAL ? WR_EXIT_USAGE : rc ? WR_EXIT_FAIL : WR_EXIT_OK;
}

static void warn_unconverged(const wr_random_case *cases, int ncase)
{
    int unconverged = 0;
    for (int c = 0; c < ncase; c++)
        unconverged += !(cases[c].first.nl.transient_converged && cases[c].first.lin.transient_converged);
    if (unconverged)
        fprintf(stderr, "wrsim study: warning: %d case(s) did not meet the transient criterion "
                        "(transient_converged = 0)\n", unconverged);
}

/* table.csv on stdout, or into outdir with the bands of every case, wheels.csv (mrows not NULL)
 * and study.json; WR_OK or WR_EIO (the directory is not committed then). */
static int write_results(const char *outdir, const wr_random_case *cases, int ncase,
                         const wr_random_spectrum_info *info, int ns, const cli_synth *so,
                         const mb_row *mrows, int NW, const char *cmd)
{
    const int nreal = so->nreal;
    const uint32_t seed = so->sp.seed;
    int rc = WR_OK;
    wr_out o;
    if (!outdir) {
        if (cli_out_open(&o, NULL, cmd)) return WR_EIO;
        write_table(o.fp, cases, ncase, info, nreal, seed);
        return cli_out_commit(&o, cmd) ? WR_EIO : WR_OK;
    }
    cli_outdir od;
    if (cli_outdir_open(&od, outdir, WR_OUTDIR_MARKER, cmd)) return WR_EIO;
    if (cli_outdir_file(&od, "table.csv", &o, cmd)) rc = WR_EIO;
    else {
        write_table(o.fp, cases, ncase, info, nreal, seed);
        if (cli_out_commit(&o, cmd)) rc = WR_EIO;
    }
    for (int c = 0; !rc && c < ncase; c++) {
        const wr_random_case *k = &cases[c];
        char name[256];
        snprintf(name, sizeof name, "bands_%s_%.0fN.csv", info[k->spectrum].name, k->load_N);
        if (cli_outdir_file(&od, name, &o, cmd)) {
            rc = WR_EIO;
            break;
        }
        cli_random_bands_csv(o.fp, &k->first, nreal > 1 ? &k->stats : NULL, 1, (double)NAN, 0);
        if (cli_out_commit(&o, cmd)) rc = WR_EIO;
    }
    if (!rc && mrows && cli_outdir_file(&od, "wheels.csv", &o, cmd)) rc = WR_EIO;
    else if (!rc && mrows) {
        write_wheels(o.fp, mrows, ncase, NW, cases, info);
        if (cli_out_commit(&o, cmd)) rc = WR_EIO;
    }
    if (!rc && cli_outdir_file(&od, "study.json", &o, cmd)) rc = WR_EIO;
    if (!rc) {
        write_meta(o.fp, cases, ncase, info, ns, nreal, seed, so);
        if (cli_out_commit(&o, cmd)) rc = WR_EIO;
    }
    if (!rc && cli_outdir_commit(&od, cmd)) rc = WR_EIO;
    else if (rc) cli_outdir_abort(&od);
    return rc;
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "study", "[--loads LIST] [--spectra LIST] [--realisations N] [--seed N] [--out DIR]",
    "Runs 'wrsim random' for every spectrum x load, both contact models, all cases and\n"
    "realisations in parallel (results independent of the thread count). Writes table.csv\n"
    "(one row per case: spectrum, load, rms roughness >= 250 Hz, u0, rms/u0, mean |diff|,\n"
    "loss of contact %, peak force / W, with the spread over realisations when N > 1) and\n"
    "bands_<spectrum>_<load>N.csv per case, into --out DIR atomically (DIR.tmp.XXXXXX\n"
    "renamed when complete); without --out the table goes to stdout. Spectra at their own\n"
    "speeds (tread-braked 100 km/h, corrugated 140 km/h). The four TM 852 Fig. 11 spectra\n"
    "are RECONSTRUCTED (model.md 5.4), not digitised. Progress on stderr (cli/progress.h).\n"
    "Several wheels (--wheels N --axle-spacing L | --wheel-positions ..; every wheel carries\n"
    "the case's load), wheel modes, suspension, bogie or --moving (one wheel, --speed): the\n"
    "cases run one after the other on the model (random's multibody path: --spectrum means\n"
    "independent roughness at each wheel, --rail-spectrum is not available here); table.csv\n"
    "holds wheel 1, and --out adds wheels.csv (spectrum,load_N,wheel,position_m,\n"
    "mean_abs_diff_dB,loss_of_contact_percent,max_force_over_load,rms_dynamic_force_N,\n"
    "sleeper_passing_Hz,sleeper_passing_1_N) of the seed's realisation.",
    "  wrsim study --out fig15\n"
    "  wrsim study --loads 25kN,50kN --spectra corrugated --realisations 5 --out c"};

int cli_study(int argc, char **argv)
{
    cli_model m;
    cli_model_defaults(&m);
    wr_random_params rp;
    wr_random_params_default(&rp);
    cli_synth so;
    cli_dlist loads = {0};
    for (int i = 0; i < WR_TM852_NLOADS; i++) loads.v[loads.n++] = wr_tm852_loads_N()[i];
    const char *spectra = "tread-braked,intermediate,corrugated,extreme", *outdir = NULL,
               *plot = NULL;
    double duration = NAN, speed = NAN;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"loads", OPT_DLIST, Q_FORCE, &loads, "W1,W2,..", "static loads (default 10,15,25,35,50,70,100 kN)", NULL});
    cli_opt_add(&s, (cli_opt){"spectra", OPT_STRING, Q_NUMBER, &spectra, "S1,S2,..", "spectra: names, CSV files or A+B expressions (default tread-braked,intermediate,corrugated,extreme)", NULL});
    cli_synth_options(&so, &s, 1);
    cli_opt_add(&s, (cli_opt){"duration", OPT_DOUBLE, Q_TIME, &duration, "S", "analysed time per run, rounded up to whole periods (default one)", NULL});
    cli_opt_add(&s, (cli_opt){"speed", OPT_DOUBLE, Q_SPEED, &speed, "M/S", "train speed for wavelength-domain spectra (default: the files' own)", NULL});
    cli_model_options(&m, &s);
    cli_opt_remove(&s, "load");    /* the loads are --loads */
    cli_opt_remove(&s, "contact"); /* both models always run */
    cli_opt_add(&s, (cli_opt){"out", OPT_STRING, Q_NUMBER, &outdir, "DIR", "output directory (default: table on stdout)", NULL});
    cli_plot_option(&s, &plot, "the mean non-linear - linear difference against rms roughness / u0, one curve per spectrum (TM 852 Fig. 15)");
    cli_mb mb;
    cli_mb_options(&mb, &s, WR_CLI_MB_MOVING | WR_CLI_MB_NO_LOADS);
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (plot && (rc = cli_plot_check(plot, NULL, cmd.name))) return rc;
    const int wheels_given = cli_mb_active(&mb, &s);
    if (wheels_given && (rc = cli_mb_check(&mb, &s, speed, cmd.name))) return rc;
    if ((rc = cli_synth_check(&so, cmd.name))) return rc;
    wr_synth_params sp = so.sp;
    const int nreal = so.nreal;
    for (int l = 0; l < loads.n; l++)
        if (!(loads.v[l] > 0 && isfinite(loads.v[l]))) {
            cli_error(cmd.name, "--loads: %g N must be a positive load", loads.v[l]);
            return WR_EXIT_USAGE;
        }
    if (!isnan(duration)) {
        if (!(duration > 0 && isfinite(duration))) {
            cli_error(cmd.name, "--duration %g s: must be positive", duration);
            return WR_EXIT_USAGE;
        }
        /* the duration counted in periods of 1/df (d df, as wrsim study always rounded it) */
        rp.analysis_periods = wr_random_analysis_periods(duration * sp.df_Hz, 1.0);
    }
    wr_band_spectrum bs[WR_SPECTRUM_LIST_MAX];
    wr_random_spectrum_info info[WR_SPECTRUM_LIST_MAX];
    int ns = 0;
    wr_error err = {0}; /* the spectra of the list (the library's) */
    if ((rc = wr_random_spectrum_list(spectra, NULL, speed, 50, 5000, WR_SPECTRUM_LIST_MAX, bs,
                                      info, &ns, &err))) {
        cli_error(cmd.name, "%s", err.msg);
        return cli_exit_code(rc);
    }
    if (outdir && cli_outdir_check(outdir, WR_OUTDIR_MARKER, cmd.name)) return WR_EXIT_USAGE;
    m.track_only = wheels_given; /* the wheels' models: one per case, in the library */
    if ((rc = cli_model_build_loads(&m, &loads, "loads", cmd.name))) return rc;
    rp.sim = m.sim;
    const int ncase = ns * loads.n;
    wr_random_case *cases = calloc((size_t)ncase, sizeof *cases);
    if (!cases) {
        cli_error(cmd.name, "out of memory");
        cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    fprintf(stderr, "wrsim study: %d spectra x %d loads x %d realisations (seeds %u..%u)%s\n", ns,
            loads.n, nreal, sp.seed, sp.seed + (uint32_t)(nreal - 1),
            any_tm852(info, ns) ? "; the paper's Fig. 11 spectra are RECONSTRUCTED (model.md 5.4)"
                                : "");
    const int NW = wheels_given ? mb.wheels : 1;
    mb_row *mrows = wheels_given ? calloc((size_t)ncase * (size_t)NW, sizeof *mrows) : NULL;
    if (wheels_given && !mrows) {
        cli_error(cmd.name, "out of memory");
        rc = WR_EXIT_FAIL;
    } else {
        rc = run_grid(wheels_given ? &mb : NULL, &m, &rp, bs, ns, &loads, &so, info, speed,
                      cases, mrows, cmd.name);
    }
    if (rc) {
        free(cases);
        free(mrows);
        cli_model_free(&m);
        return rc;
    }
    warn_unconverged(cases, ncase);
    rc = write_results(outdir, cases, ncase, info, ns, &so, mrows, NW, cmd.name);
    if (!rc && plot) rc = plot_study(plot, cases, ncase, info, ns, nreal, sp.seed) ? WR_EIO : 0;
    free(cases);
    free(mrows);
    cli_model_free(&m);
    return rc ? WR_EXIT_FAIL : WR_EXIT_OK;
}
