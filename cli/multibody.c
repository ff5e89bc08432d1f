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
    if (o->wheels < 1 || o->wheels > WR_MODEL_MAX_WHEELS) {
        cli_error(cmd, "--wheels %d: must be 1..%d", o->wheels, WR_MODEL_MAX_WHEELS);
        return WR_EXIT_USAGE;
    }
    int N = o->wheels;
    if (!isnan(o->axle_spacing) && o->positions.n) {
        cli_error(cmd, "give --axle-spacing (equal spacing) or --wheel-positions, not both");
        return WR_EXIT_USAGE;
    }
    if (o->positions.n && !cli_opt_given(s, "wheels")) N = o->wheels = o->positions.n;
    if (o->positions.n && o->positions.n != N) {
        cli_error(cmd, "--wheel-positions holds %d positions for --wheels %d", o->positions.n,
                     N);
        return WR_EXIT_USAGE;
    }
    if (o->loads.n && o->loads.n != N) {
        cli_error(cmd, "--loads holds %d loads for --wheels %d (one per wheel)", o->loads.n, N);
        return WR_EXIT_USAGE;
    }
    if (o->what & WR_CLI_MB_NO_LOADS) o->loads.n = 0; /* the command's --loads are its own */
    if (o->loads.n && cli_opt_given(s, "load")) {
        cli_error(cmd, "give --load (every wheel) or --loads W1,W2,.. (one per wheel), not both");
        return WR_EXIT_USAGE;
    }
    if (N > 1 && isnan(o->axle_spacing) && !o->positions.n) {
        cli_error(cmd, "--wheels %d: give --axle-spacing L or --wheel-positions X1,X2,..", N);
        return WR_EXIT_USAGE;
    }
    if (N == 1 && !isnan(o->axle_spacing)) {
        cli_error(cmd, "--axle-spacing needs --wheels N > 1");
        return WR_EXIT_USAGE;
    }
    if (!isnan(o->axle_spacing) && !(o->axle_spacing > 0 && isfinite(o->axle_spacing))) {
        cli_error(cmd, "--axle-spacing %g m: must be positive", o->axle_spacing);
        return WR_EXIT_USAGE;
    }
    for (int j = 0; j < N; j++) {
        o->pos[j] = o->positions.n ? o->positions.v[j] : j * (isnan(o->axle_spacing) ? 0.0 : o->axle_spacing);
        if (!isfinite(o->pos[j])) {
            cli_error(cmd, "--wheel-positions: position %d is not finite", j + 1);
            return WR_EXIT_USAGE;
        }
        for (int i = 0; i < j; i++)
            if (o->pos[i] == o->pos[j]) {
                cli_error(cmd, "--wheel-positions: wheels %d and %d both at %g m", i + 1, j + 1,
                             o->pos[j]);
                return WR_EXIT_USAGE;
            }
        if (o->loads.n && !(o->loads.v[j] > 0 && isfinite(o->loads.v[j]))) {
            cli_error(cmd, "--loads: load %d = %g N must be positive", j + 1, o->loads.v[j]);
            return WR_EXIT_USAGE;
        }
    }
    if ((o->what & WR_CLI_MB_EXCITE) && cli_opt_given(s, "excite") &&
        (o->excite < 1 || o->excite > N)) {
        cli_error(cmd, "--excite %d: must name a wheel 1..%d", o->excite, N);
        return WR_EXIT_USAGE;
    }
    if ((o->what & WR_CLI_MB_EXCITE) && N > 1 && !cli_opt_given(s, "excite") && isnan(speed)) {
        cli_error(cmd, "--wheels %d: the roughness reaches the wheels through the rail, one "
                     "after the other: give --speed V, or --excite 1 (under wheel 1 only)", N);
        return WR_EXIT_USAGE;
    }
    if (o->moving && isnan(speed)) {
        cli_error(cmd, "--moving needs --speed V (the contact travels at V)");
        return WR_EXIT_USAGE;
    }
    /* the simulating commands choose the time-domain track (auto); the others fit */
    o->time_track_id = (o->what & WR_CLI_MB_MOVING) ? WR_TIME_TRACK_AUTO : WR_TIME_TRACK_FIT;
    if (o->time_track) {
        if (!strcmp(o->time_track, "ring")) o->time_track_id = WR_TIME_TRACK_RING;
        else if (!strcmp(o->time_track, "fit")) o->time_track_id = WR_TIME_TRACK_FIT;
        else if (strcmp(o->time_track, "auto")) {
            cli_error(cmd, "--time-track %s: must be auto, fit or ring", o->time_track);
            return WR_EXIT_USAGE;
        }
    }
    o->integrator_id = WR_INTEGRATOR_AUTO;
    if (o->integrator) {
        if (!strcmp(o->integrator, "rk4")) o->integrator_id = WR_INTEGRATOR_RK4;
        else if (!strcmp(o->integrator, "exp")) o->integrator_id = WR_INTEGRATOR_EXP;
        else if (strcmp(o->integrator, "auto")) {
            cli_error(cmd, "--integrator %s: must be auto, rk4 or exp", o->integrator);
            return WR_EXIT_USAGE;
        }
    }
    if (o->moving && N > 1 && o->time_track_id == WR_TIME_TRACK_FIT && !o->periodic) {
        cli_error(cmd, "--moving with --wheels %d: the fitted moving track carries one wheel; "
                     "--time-track ring (or auto, the default) carries any number", N);
        return WR_EXIT_USAGE;
    }
    /* a split names the fitted moving track: auto then means it (one wheel) */
    if (o->split && o->time_track_id == WR_TIME_TRACK_AUTO && N == 1)
        o->time_track_id = WR_TIME_TRACK_FIT;
    if (o->split && (o->time_track_id == WR_TIME_TRACK_RING ||
                     (o->time_track_id == WR_TIME_TRACK_AUTO && o->moving && N > 1))) {
        cli_error(cmd, "--moving-split applies to the fitted moving track of one wheel, not to "
                     "the ring track (its modes carry the transfer exactly)");
        return WR_EXIT_USAGE;
    }
    o->split_id = WR_MOVING_SPLIT_B;
    if (o->split) {
        static const char *const sn[] = {"C", "B", "SQRT"};
        int k = -1;
        for (int i = 0; i < 3; i++)
            if (!strcmp(o->split, sn[i])) k = i;
        if (!o->moving) {
            cli_error(cmd, "--moving-split applies to a moving contact: give --moving");
            return WR_EXIT_USAGE;
        }
        if (k < 0) {
            cli_error(cmd, "--moving-split %s: must be B, C or SQRT", o->split);
            return WR_EXIT_USAGE;
        }
        o->split_id = k;
    }
    if (o->rail_spectrum && N > 1 && isnan(speed)) {
        cli_error(cmd, "--rail-spectrum with --wheels %d: the profile reaches wheel j after "
                     "(x_j - x_1)/V: give --speed", N);
        return WR_EXIT_USAGE;
    }
    if (!(o->k_s >= 0 && isfinite(o->k_s)) || !(o->c_s >= 0 && isfinite(o->c_s)) ||
        !(o->M_b >= 0 && isfinite(o->M_b))) {
        cli_error(cmd, "--suspension-stiffness %g N/m, --suspension-damping %g N s/m, "
                     "--bogie-mass %g kg: must be non-negative", o->k_s, o->c_s, o->M_b);
        return WR_EXIT_USAGE;
    }
    if ((o->k_s > 0 || o->c_s > 0) != (o->M_b > 0)) {
        cli_error(cmd, "%s: the primary suspension joins the wheel to a bogie: give "
                     "--suspension-stiffness and --bogie-mass together",
                     o->M_b > 0 ? "--bogie-mass" : "--suspension-stiffness/-damping");
        return WR_EXIT_USAGE;
    }
    if (o->M_b > 0 && !(o->k_s > 0)) {
        cli_error(cmd, "--bogie-mass %g kg needs --suspension-stiffness > 0", o->M_b);
        return WR_EXIT_USAGE;
    }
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

void cli_mb_json_model(FILE *f, const cli_mb *o, const char *ind)
{
    char *buf = NULL;
    size_t n = 0;
    wr_error err = {0};
    int rc = wr_model_json(o->model, ind, NULL, 0, &n, &err);
    if (!rc && (buf = malloc(n + 1))) rc = wr_model_json(o->model, ind, buf, n + 1, NULL, &err);
    if (rc || !buf) fprintf(stderr, "wrsim: %s\n", rc ? err.msg : "out of memory");
    else fprintf(f, ",\n%s%s", ind, buf);
    free(buf);
}

/* {"index": j+1, "position_m": .., "load_N": .. (no closing brace) */
void cli_mb_json_wheel_head(FILE *f, const cli_mb *o, int j, double load_N)
{
    const wr_model_spec *sp = wr_model_get_spec(o->model);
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

void cli_mb_json_sleeper(FILE *f, const cli_mb *o, int j, const char *sep)
{
    if (!o || !o->model || !wr_model_get_spec(o->model)->moving) return;
    cli_sleeper_json(f, &o->sp[j], sep);
}

void cli_mb_sleeper_save(const cli_mb *o, wr_model_sleeper_passing *sp)
{
    for (int j = 0; j < o->wheels; j++) sp[j] = o->sp[j];
}

void cli_mb_print_sleeper(FILE *f, const cli_mb *o, int j)
{
    if (!o || !o->model || !wr_model_get_spec(o->model)->moving) return;
    cli_sleeper_print(f, &o->sp[j], wr_model_sleeper_spacing_m(o->model) > 0);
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
