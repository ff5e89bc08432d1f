/*
 * The model options shared by every simulating command: wheel, load, contact, time step and
 * track (TM 852 Tables 1 and 2), and the one-wheel wr_model they make. The chain receptance
 * -> fit -> state space -> track ops is the library's (wr_track_spec, wr_model_create); this
 * file holds the option table, the CLI's capacity check of --track-a/-b and the messages.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

void cli_model_defaults(cli_model *m)
{
    memset(m, 0, sizeof *m);
    wr_sim_params_default(&m->sim);
    m->C_H = WR_TABLE1_C_H;
    m->contact = "hertz";
    m->track = "mdof";
    cli_track_defaults(&m->tk);
    /* track_a/track_b: n = 0 means not given (Table 2's, for --track mdof only) */
}

void cli_model_options(cli_model *m, cli_optset *s)
{
    cli_opt_add(s, (cli_opt){"load", OPT_DOUBLE, Q_FORCE, &m->sim.load_N, "N",
                           "static wheel load W (default 25000 N)", NULL});
    cli_opt_add(s, (cli_opt){"wheel-mass", OPT_DOUBLE, Q_MASS, &m->sim.wheel_mass_kg, "KG",
                           "wheel (unsprung) mass M_w (default 600 kg, Table 1)", NULL});
    cli_opt_add(s, (cli_opt){"hertz-constant", OPT_DOUBLE, Q_HERTZ, &m->C_H, "N/m^1.5",
                           "Hertz constant C_H (default 9.37e10 N/m^1.5, Table 1)", NULL});
    cli_opt_add(s, (cli_opt){"contact", OPT_STRING, Q_NUMBER, &m->contact, "hertz|linear",
                           "contact law: non-linear Hertz (default) or its tangent linearisation",
                           NULL});
    cli_opt_add(s, (cli_opt){"dt", OPT_DOUBLE, Q_TIME, &m->sim.dt_s, "S",
                           "largest RK4 time step (default 0.2/20480 = 9.765625e-6 s)", NULL});
    cli_opt_add(s, (cli_opt){"track", OPT_STRING, Q_NUMBER, &m->track, "MODEL",
                           "mdof (rational H(s), Table 2 unless --track-a/-b; default), continuous, "
                           "discrete, finite (exact models, fitted for the time domain), FILE.json (a "
                           "saved fit), FILE.csv (measured receptance f_Hz,re_m_N,im_m_N, fitted on "
                           "load). A track option the chosen model does not use is an error. (receptance "
                           "defaults to continuous: the exact model it computes from)",
                           NULL});
    cli_opt_add(s, (cli_opt){"track-a", OPT_DLIST, Q_NUMBER, &m->track_a, "a1,..,an",
                           "--track mdof: denominator of H(s), monic, descending (s^-j units)", NULL});
    cli_opt_add(s, (cli_opt){"track-b", OPT_DLIST, Q_NUMBER, &m->track_b, "b1,..,bm+1",
                           "--track mdof: numerator of H(s), descending (m/N units)", NULL});
    cli_track_options(&m->tk, s, 1);
}

/* The spec of the command's model at load W (every wheel; mb's --loads win). */
static int model_spec(const cli_model *m, double W, wr_model_spec *ms, const char *cmd)
{
    if (m->mb) {
        int rc = cli_mb_spec(m->mb, m, W, m->speed_m_s, ms, cmd);
        ms->fit_any = m->report_only;
        return rc;
    }
    wr_model_spec_default(ms);
    ms->wheel.mass_kg = m->sim.wheel_mass_kg;
    ms->load_N[0] = W;
    ms->law = m->law_nl;
    ms->track = m->trk;
    ms->fit_any = m->report_only;
    return WR_EXIT_OK;
}

/* Build (or rebuild) m->model at load W on m->trk; report: print the wheels' fit report. */
static int model_make(cli_model *m, double W, int report, const char *cmd)
{
    wr_error err = {0};
    wr_model_spec ms;
    int rc = model_spec(m, W, &ms, cmd);
    if (rc) return rc;
    if (m->mb && report) { /* the library says what takes seconds before it does it */
        ms.notice = cli_mb_notice;
        ms.notice_ctx = (void *)cmd;
    }
    wr_model_destroy(m->model);
    m->model = NULL;
    if ((rc = wr_model_create(&ms, &m->model, &err))) {
        cli_error(cmd, "%s", err.msg);
        return cli_exit_code(rc);
    }
    wr_model_fit_report rep;
    wr_model_fit_report_get(m->model, &rep);
    /* the next load of a load loop keeps the model (wr_model_set_load) unless an N x N fit
     * was made at this one (its decoupling follows the load); the ring (3-5 s to build) is
     * the track's, whatever the load: the same numbers as a model built at that load
     * (tests/cli_multibody.sh) */
    const wr_model_spec *sp = wr_model_get_spec(m->model);
    m->reusable = !m->mb || (rep.ring && (sp->moving || sp->time_track == WR_TIME_TRACK_RING));
    m->built_speed = m->speed_m_s;
    if (m->mb && report) cli_mb_report(m->model, cmd);
    return WR_EXIT_OK;
}

/* The track of the options (wr_track_create: receptance, fit, state space), then the one
 * model of the command on it (model_make). The CLI only turns wr_error into messages and
 * fills the fields other commands read. */
int cli_model_build(cli_model *m, const char *cmd)
{
    wr_error err = {0};
    m->model = NULL;
    m->trk = NULL;
    if (wr_sim_params_check(&m->sim, &err) ||
        wr_contact_hertz(m->C_H, &m->law_nl, &err)) {
        cli_error(cmd, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    if (strcmp(m->contact, "hertz") != 0 && strcmp(m->contact, "linear") != 0) {
        cli_error(cmd, "--contact %s: unknown contact law (hertz or linear)", m->contact);
        return WR_EXIT_USAGE;
    }
    wr_track_spec ts = m->tk;
    ts.model = m->track;
    if (m->track_a.n) ts.given |= 1ULL << WR_TRACK_P_TRACK_A;
    if (m->track_b.n) ts.given |= 1ULL << WR_TRACK_P_TRACK_B;
    if (wr_track_spec_check_unused(&ts, &err)) {
        cli_error(cmd, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    const cli_dlist *ab[2] = {&m->track_a, &m->track_b};
    for (int k = 0; k < 2; k++) {
        if (ab[k]->n > WR_TF_MAX_ORDER) {
            cli_error(cmd, "--track-%s: %d coefficients, at most %d", k ? "b" : "a",
                         ab[k]->n, WR_TF_MAX_ORDER);
            return WR_EXIT_USAGE;
        }
    }
    for (int k = 0; k < 2; k++)
        if (ab[k]->n && wr_track_spec_set_array(&ts, k ? "track-b" : "track-a", ab[k]->n,
                                                ab[k]->v, &err)) {
            cli_error(cmd, "%s", err.msg);
            return WR_EXIT_USAGE;
        }
    int rc = wr_track_create(&ts, &m->trk, &err);
    if (rc) {
        cli_error(cmd, "%s", err.msg);
        cli_model_free(m);
        return cli_exit_code(rc);
    }
    const wr_track *t = m->trk;
    const wr_track_fit_report *rep = wr_track_fit_get(t);
    const wr_track_model *ex = wr_track_exact(t);
    m->tf = *wr_track_tf(t);
    m->ss = wr_track_ss(t);
    m->ops = *wr_track_get_ops(t);
    m->has_exact = ex != NULL;
    if (ex) m->exact = *ex;
    m->fitted = rep->fitted;
    if (rep->fitted) {
        m->fit = rep->fit;
        m->fit_method = rep->method == WR_FIT_VECTOR ? "vf" : "invfreqs";
        m->fit_npts = rep->points;
    }
    if (!wr_contact_linearise(&m->law_nl, m->sim.load_N, &m->law_lin, &err)) {
        m->u0 = wr_contact_linear_deflection(&m->law_lin);
        m->K_t = wr_contact_linear_stiffness(&m->law_lin);
    }
    /* the wheels' model is not built to check a batch row (its fits and ring take seconds;
     * the one-wheel model is, its fit's limits are the row's input errors) */
    if (m->track_only || (m->mb && cli_validate_only())) return WR_EXIT_OK;
    if ((rc = model_make(m, m->sim.load_N, !m->quiet, cmd))) {
        cli_model_free(m);
        return rc;
    }
    /* the one-wheel rational fit: reported where the model integrates it */
    wr_model_fit_report mrep;
    wr_model_fit_report_get(m->model, &mrep);
    const wr_model_spec *sp = wr_model_get_spec(m->model);
    if (rep->fitted && !m->quiet && !mrep.ring && !mrep.fitted && sp->n_wheels == 1 &&
        !sp->moving) {
        char held[96] = "";
        if (m->fit.n_poles_held > 0)
            snprintf(held, sizeof held, "; %d pole%s held at %g Hz (%g x the band's top)",
                     m->fit.n_poles_held, m->fit.n_poles_held > 1 ? "s" : "",
                     WR_FIT_POLE_MAX_FACTOR * rep->fmax_Hz, WR_FIT_POLE_MAX_FACTOR);
        fprintf(stderr,
                "wrsim %s: track '%s' fitted with m = %d, n = %d over %g-%g Hz: rms error "
                "%.3g dB, max %.3g dB%s\n",
                cmd, m->track, m->tf.m, m->tf.n, rep->fmin_Hz, rep->fmax_Hz, m->fit.rms_dB,
                m->fit.max_dB, held);
    }
    return WR_EXIT_OK;
}

/* Load W on the command's model: its loads changed, or the model rebuilt at W (header). */
int cli_model_load_(cli_model *m, double W, const char *opt, const char *cmd)
{
    if (!m->reusable) {
        const wr_model_spec *sp = wr_model_get_spec(m->model);
        int same = 1; /* built at this load already: nothing to do */
        for (int j = 0; j < sp->n_wheels; j++)
            same &= sp->load_N[j] == (m->mb && m->mb->loads.n ? m->mb->loads.v[j] : W);
        return same ? WR_EXIT_OK : model_make(m, W, 0, cmd);
    }
    wr_error err = {0};
    const int N = wr_model_get_spec(m->model)->n_wheels;
    for (int j = 0; j < N; j++) {
        double Wj = m->mb && m->mb->loads.n ? m->mb->loads.v[j] : W;
        if (wr_model_set_load(m->model, j, Wj, &err)) {
            cli_error(cmd, "--%s %g N: %s", opt, Wj, err.msg);
            return cli_exit_code(err.status);
        }
    }
    return WR_EXIT_OK;
}

int cli_model_set_speed(cli_model *m, double V, const char *cmd)
{
    m->speed_m_s = V;
    if (!m->mb || !m->mb->moving || V == m->built_speed) return WR_EXIT_OK;
    return model_make(m, m->sim.load_N, 0, cmd); /* the moving model follows the speed */
}

void cli_model_free(cli_model *m)
{
    wr_model_destroy(m->model);
    wr_track_destroy(m->trk);
    m->model = NULL;
    m->trk = NULL;
    m->ss = NULL;
}
