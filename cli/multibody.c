/*
 * The multibody options of every simulating command (issue #9): several wheels, a moving
 * contact, wheel modes, suspension and bogie. This file only reads options, checks their
 * combinations and fills a wr_model_spec; the command's one model is built from it by
 * cli/model.c, and the studies are the library's (wrsim/model.h). Without any of these
 * options the model is one rigid fixed wheel (the paper's) and the output shows no wheels.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char *const mb_names[] = {
    "wheels", "axle-spacing", "wheel-positions", "loads", "rail-spectrum", "wheel-spectrum",
    "excite", "moving", "moving-split", "wheel-modes", "suspension-stiffness", "suspension-damping",
    "bogie-mass", "time-track", "integrator"};

void cli_mb_options(cli_mb *o, cli_optset *s, unsigned what)
{
    memset(o, 0, sizeof *o);
    o->wheels = 1;
    o->axle_spacing = NAN;
    o->excite = 0;
    o->what = what;
    cli_opt_add(s, (cli_opt){"wheels", OPT_INT, Q_NUMBER, &o->wheels, "N",
                           "wheels on the rail (default 1); N > 1 needs --track continuous, "
                           "discrete or finite (transfer receptances, fitted with common poles) "
                           "and --axle-spacing or --wheel-positions. Results of wheel 1 stay at "
                           "the top level; the JSON adds wheels: [...]", NULL});
    cli_opt_add(s, (cli_opt){"axle-spacing", OPT_DOUBLE, Q_LENGTH, &o->axle_spacing, "L",
                           "equal spacing of the --wheels (m)", NULL});
    cli_opt_add(s, (cli_opt){"wheel-positions", OPT_DLIST, Q_LENGTH, &o->positions, "X1,X2,..",
                           "wheel positions along the rail (m), wheel 1 first", NULL});
    if (!(what & WR_CLI_MB_NO_LOADS))
        cli_opt_add(s, (cli_opt){"loads", OPT_DLIST, Q_FORCE, &o->loads, "W1,W2,..",
                               "static load of each wheel (default --load for every wheel)", NULL});
    if (what & WR_CLI_MB_SPECTRA) {
        cli_opt_add(s, (cli_opt){"rail-spectrum", OPT_STRING, Q_NUMBER, &o->rail_spectrum, "S",
                               "rail roughness: one profile reaching wheel j delayed by "
                               "(x_j - x_1)/V (needs --speed with several wheels)", NULL});
        cli_opt_add(s, (cli_opt){"wheel-spectrum", OPT_STRING, Q_NUMBER, &o->wheel_spectrum, "S",
                               "wheel roughness: independent at each wheel (seed + j - 1 at "
                               "wheel j); --spectrum alone means the same", NULL});
    }
    if (what & WR_CLI_MB_EXCITE)
        cli_opt_add(s, (cli_opt){"excite", OPT_INT, Q_NUMBER, &o->excite, "J",
                               "harmonic roughness under wheel J only (default: every wheel, "
                               "through the rail, delayed: needs --speed)", NULL});
    if (what & WR_CLI_MB_MOVING)
        cli_opt_add(s, (cli_opt){"moving", OPT_FLAG, Q_NUMBER, &o->moving, NULL,
                               "the contact travels along the rail at --speed from --position "
                               "(exact continuous, discrete or finite track, any number of "
                               "wheels; over sleepers they run on the ring track, --time-track); "
                               "reports sleeper_passing_Hz "
                               "and its harmonics (none on the continuous track, which has no "
                               "sleepers)", NULL});
    if (what & WR_CLI_MB_MOVING)
        cli_opt_add(s, (cli_opt){"moving-split", OPT_STRING, Q_NUMBER, &o->split, "B|C|SQRT",
                               "--moving, one wheel: run on the fitted moving track (as "
                               "--time-track fit) with this split of each residue between the "
                               "input map (B, default) and the output map (C) of the "
                               "time-varying track, or SQRT (modal); frozen they agree, moving "
                               "they bracket the exact answer and miss the sleeper-passing force "
                               "by 20-57 % (docs/multibody.md)", NULL});
    if (what & WR_CLI_MB_MOVING) /* the simulating commands */
        cli_opt_add(s, (cli_opt){"time-track", OPT_STRING, Q_NUMBER, &o->time_track,
                           "auto|fit|ring",
                           "the time-domain track of several wheels or a moving wheel: fit (the "
                           "rational fits, refused beyond their accuracy limits), ring (the "
                           "modal ring of the exact continuous, discrete or finite track: any number of "
                           "wheels, fixed or --moving; its accuracy in docs/multibody.md \"The "
                           "ring track\") or auto (default: the fit where it is accurate "
                           "enough, else the ring, saying why; wheels rolling over the "
                           "sleepers: the ring)", NULL});
    if (what & WR_CLI_MB_MOVING) /* the simulating commands */
        cli_opt_add(s, (cli_opt){"integrator", OPT_STRING, Q_NUMBER, &o->integrator,
                           "auto|rk4|exp",
                           "the time integration: rk4 (TM 852's), exp (the exponential step: "
                           "the linear track and wheels stepped exactly, the contacts solved "
                           "implicitly at each step's end; no stability limit on --dt; not with "
                           "the fitted moving track) or auto (default: exp on the ring track, "
                           "rk4 elsewhere). Given, it runs the multi-wheel model path; its "
                           "accuracy in docs/multibody.md \"The exponential step\"", NULL});
    cli_opt_add(s, (cli_opt){"wheel-modes", OPT_STRING, Q_NUMBER, &o->wheel_modes, "FILE.csv",
                           "radial wheel modes at the contact: f_Hz,modal_mass_kg,damping_ratio "
                           "(two states each)", NULL});
    cli_opt_add(s, (cli_opt){"suspension-stiffness", OPT_DOUBLE, Q_STIFFNESS, &o->k_s, "N/M",
                           "primary suspension between wheel and bogie (needs --bogie-mass)", NULL});
    cli_opt_add(s, (cli_opt){"suspension-damping", OPT_DOUBLE, Q_DAMPING, &o->c_s, "NS/M",
                           "primary suspension damping (default 0)", NULL});
    cli_opt_add(s, (cli_opt){"bogie-mass", OPT_DOUBLE, Q_MASS, &o->M_b, "KG",
                           "bogie mass carried by the suspension (the static load still reaches "
                           "the contact)", NULL});
}

int cli_mb_active(const cli_mb *o, const cli_optset *s)
{
    for (size_t i = 0; i < sizeof mb_names / sizeof *mb_names; i++)
        if (!((o->what & WR_CLI_MB_NO_LOADS) && !strcmp(mb_names[i], "loads")) &&
            cli_opt_given(s, mb_names[i]))
            return 1;
    return 0;
}

/* Checks every combination that does not need the built track model. */
int cli_mb_check(cli_mb *o, const cli_optset *s, double speed, const char *cmd)
{
    if (o->wheel_modes) { /* read now, so that a bad file is an input error of the case (a
                             batch's row check catches it before anything runs) */
        wr_wheel_params wp;
        wr_error err = {0};
        wr_wheel_params_default(&wp);
        if (wr_wheel_modes_load_csv(o->wheel_modes, &wp, &err)) {
            cli_error(cmd, "--wheel-modes %s", err.msg);
            return cli_exit_code(err.status);
        }
    }
    if (o->what & WR_CLI_MB_NO_LOADS) o->loads.n = 0; /* the command's --loads are its own */
    wr_wheels_options w; /* the library's rules (wr_wheels_resolve), with its messages */
    wr_wheels_options_default(&w);
    w.wheels = o->wheels;
    w.wheels_given = cli_opt_given(s, "wheels");
    w.axle_spacing_m = o->axle_spacing;
    w.n_positions = o->positions.n;
    w.positions_m = o->positions.v;
    w.n_loads = o->loads.n;
    w.loads_N = o->loads.v;
    w.load_given = cli_opt_given(s, "load");
    w.excite = o->excite;
    w.excite_given = cli_opt_given(s, "excite");
    w.excite_applies = (o->what & WR_CLI_MB_EXCITE) != 0;
    w.moving = o->moving;
    w.speed_m_s = speed;
    w.time_track = o->time_track;
    w.integrator = o->integrator;
    w.moving_split = o->split;
    /* the simulating commands choose the time-domain track (auto); the others fit */
    w.time_track_default = (o->what & WR_CLI_MB_MOVING) ? WR_TIME_TRACK_AUTO : WR_TIME_TRACK_FIT;
    w.periodic = o->periodic;
    w.rail_spectrum = o->rail_spectrum != NULL;
    w.k_susp_N_m = o->k_s;
    w.c_susp_N_s_m = o->c_s;
    w.bogie_mass_kg = o->M_b;
    wr_wheels_resolved r;
    wr_error err = {0};
    if (wr_wheels_resolve(&w, &r, &err)) {
        cli_error(cmd, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    o->wheels = r.n_wheels;
    memcpy(o->pos, r.position_m, sizeof o->pos);
    o->time_track_id = r.time_track;
    o->integrator_id = r.integrator;
    o->split_id = r.moving_split;
    return WR_EXIT_OK;
}

int cli_mb_wheel(const cli_mb *o, const cli_model *m, wr_wheel_params *wp,
                    const char *cmd)
{
    wr_error err = {0};
    wr_wheel_params_default(wp);
    wp->mass_kg = m->sim.wheel_mass_kg;
    wp->load_N = m->sim.load_N;
    wp->k_susp_N_m = o->k_s;
    wp->c_susp_N_s_m = o->c_s;
    wp->bogie_mass_kg = o->M_b;
    if (o->wheel_modes && wr_wheel_modes_load_csv(o->wheel_modes, wp, &err)) {
        cli_error(cmd, "--wheel-modes %s", err.msg);
        return cli_exit_code(err.status);
    }
    return WR_EXIT_OK;
}

int cli_mb_spec(const cli_mb *o, const cli_model *m, double W, double speed,
                   wr_model_spec *sp, const char *cmd)
{
    wr_model_spec_default(sp);
    int rc;
    if ((rc = cli_mb_wheel(o, m, &sp->wheel, cmd))) return rc;
    sp->n_wheels = o->wheels;
    for (int j = 0; j < o->wheels; j++) {
        sp->position_m[j] = o->pos[j];
        sp->load_N[j] = o->loads.n ? o->loads.v[j] : W;
    }
    sp->law = m->law_nl;
    sp->track = m->trk;
    sp->moving = o->moving;
    sp->moving_split = o->split_id;
    sp->time_track = o->time_track_id;
    sp->integrator = o->integrator_id;
    sp->speed_m_s = speed;
    return WR_EXIT_OK;
}

/* The library's notice of a long step of wr_model_create (wr_model_spec.notice). */
void cli_mb_notice(void *cmd, const char *what)
{
    fprintf(stderr, "wrsim %s: %s ...\n", (const char *)cmd, what);
}

void cli_mb_report(const wr_model *model, const char *cmd)
{
    const wr_model_spec *sp = wr_model_get_spec(model);
    wr_model_fit_report rep;
    wr_model_fit_report_get(model, &rep);
    if (rep.ring && rep.ring_reason[0])
        fprintf(stderr, "wrsim %s: using the exact ring track: %s\n", cmd, rep.ring_reason);
    if (rep.ring)
        fprintf(stderr, "wrsim %s: ring track: %.4g m, %d modes, %d states; point receptance "
                "against the exact one at 100 Hz - 3.15 kHz: rms %.3g dB, max %.3g dB\n", cmd,
                rep.ring_length_m, rep.n_poles, rep.n_states, rep.rms_dB, rep.max_dB);
    if (rep.ring && sp->exact && sp->exact->kind == WR_TRACK_FINITE)
        fprintf(stderr, "wrsim %s: the ring carries the finite track as the infinite discrete "
                "track of the same supports: they differ by %.2g dB at most at the wheels\n", cmd,
                rep.finite_truncation_dB);
    if (rep.fitted)
        fprintf(stderr, "wrsim %s: track fitted: %d poles, %d states, rms %.3g dB, max %.3g dB%s%s\n",
                cmd, rep.n_poles, rep.n_states, rep.rms_dB, rep.max_dB,
                sp->moving ? "" : rep.passivity.enforced ? ", passivity enforced" : ", passive",
                rep.n_poles_held ? "; poles held at 4 x the band's top" : "");
    if (rep.fitted && !sp->moving && rep.n_blocks > 1)
        fprintf(stderr, "wrsim %s: the wheels form %d uncoupled groups (largest transfer "
                "neglected %.3g of the diagonal of eq. 1): fitted as separate blocks\n", cmd,
                rep.n_blocks, rep.decoupled_max_ratio);
}

void cli_mb_json_model(FILE *f, const wr_model *model, const char *ind)
{
    char *buf = NULL;
    size_t n = 0;
    wr_error err = {0};
    int rc = wr_model_json(model, ind, NULL, 0, &n, &err);
    if (!rc && (buf = malloc(n + 1))) rc = wr_model_json(model, ind, buf, n + 1, NULL, &err);
    if (rc || !buf) fprintf(stderr, "wrsim: %s\n", rc ? err.msg : "out of memory");
    else fprintf(f, ",\n%s%s", ind, buf);
    free(buf);
}

/* {"index": j+1, "position_m": .., "load_N": .. (no closing brace) */
void cli_mb_json_wheel_head(FILE *f, const wr_model *model, int j, double load_N)
{
    const wr_model_spec *sp = wr_model_get_spec(model);
    fprintf(f, "{\"index\": %d, \"position_m\": ", j + 1);
    cli_json_num(f, sp->position_m[j] - sp->position_m[0]);
    fprintf(f, ", \"load_N\": ");
    cli_json_num(f, load_N);
}

void cli_mb_history_header(FILE *f, int N)
{
    fprintf(f, "t_s");
    for (int j = 1; j <= N; j++)
        fprintf(f, ",roughness_%d_m,wheel_%d_m,rail_%d_m,deflection_%d_m,force_%d_N", j, j, j, j, j);
}

void cli_mb_history_row(FILE *f, int N, const wr_sim_sample *s)
{
    fprintf(f, "%.10e", s[0].t_s);
    for (int j = 0; j < N; j++)
        fprintf(f, ",%.10e,%.10e,%.10e,%.10e,%.10e", s[j].roughness_m, s[j].wheel_m, s[j].rail_m,
                s[j].deflection_m, s[j].force_N);
}

void cli_sleeper_json(FILE *f, const wr_model_sleeper_passing *sp, const char *sep)
{
    fprintf(f, ",%s\"sleeper_passing_Hz\": ", sep);
    cli_json_num(f, sp->valid ? sp->sleeper_passing_Hz : (double)NAN);
    fprintf(f, ",%s\"sleeper_passing_harmonics\": [", sep);
    for (int h = 0; sp->valid && h < sp->n_harm; h++) {
        fprintf(f, "%s{\"f_Hz\": ", h ? ", " : "");
        cli_json_num(f, sp->harm[h].f_Hz);
        fprintf(f, ", \"amplitude_N\": ");
        cli_json_num(f, sp->harm[h].amplitude_N);
        fprintf(f, "}");
    }
    fprintf(f, "]");
}

void cli_mb_json_sleeper(FILE *f, const cli_mb *o, const wr_model *model, int j,
                         const char *sep)
{
    if (!o || !model || !wr_model_get_spec(model)->moving) return;
    cli_sleeper_json(f, &o->sp[j], sep);
}

void cli_mb_sleeper_save(const cli_mb *o, wr_model_sleeper_passing *sp)
{
    for (int j = 0; j < o->wheels; j++) sp[j] = o->sp[j];
}

void cli_mb_print_sleeper(FILE *f, const cli_mb *o, const wr_model *model, int j)
{
    if (!o || !model || !wr_model_get_spec(model)->moving) return;
    cli_sleeper_print(f, &o->sp[j], wr_model_sleeper_spacing_m(model) > 0);
}

void cli_sleeper_print(FILE *f, const wr_model_sleeper_passing *psp, int discrete)
{
    const wr_model_sleeper_passing sp = *psp;
    if (!sp.valid) {
        fprintf(f, "  sleeper passing        none (%s)\n",
                discrete ? "no whole passing period analysed" : "the track has no sleepers");
        return;
    }
    fprintf(f, "  sleeper passing        %.4g Hz:", sp.sleeper_passing_Hz);
    for (int h = 0; h < sp.n_harm; h++)
        fprintf(f, " %.4g Hz %.4g N%s", sp.harm[h].f_Hz, sp.harm[h].amplitude_N,
                h + 1 < sp.n_harm ? "," : "");
    fprintf(f, "\n");
}
