/*
 * The model options shared by every simulating command: wheel, load, contact, time step and
 * track. Defaults are TM 852 Tables 1 and 2.
 */
#include <math.h>
#include <unistd.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

void wr_cli_model_defaults(wr_cli_model *m)
{
    memset(m, 0, sizeof *m);
    wr_sim_params_default(&m->sim);
    m->C_H = WR_TABLE1_C_H;
    m->contact = "hertz";
    m->track = "mdof";
    wr_cli_track_defaults(&m->tk);
    /* track_a/track_b: n = 0 means not given (Table 2's, for --track mdof only) */
}

void wr_cli_model_options(wr_cli_model *m, wr_optset *s)
{
    wr_opt_add(s, (wr_opt){"load", OPT_DOUBLE, Q_FORCE, &m->sim.load_N, "N",
                           "static wheel load W (default 25000 N)", NULL});
    wr_opt_add(s, (wr_opt){"wheel-mass", OPT_DOUBLE, Q_MASS, &m->sim.wheel_mass_kg, "KG",
                           "wheel (unsprung) mass M_w (default 600 kg, Table 1)", NULL});
    wr_opt_add(s, (wr_opt){"hertz-constant", OPT_DOUBLE, Q_HERTZ, &m->C_H, "N/m^1.5",
                           "Hertz constant C_H (default 9.37e10 N/m^1.5, Table 1)", NULL});
    wr_opt_add(s, (wr_opt){"contact", OPT_STRING, Q_NUMBER, &m->contact, "hertz|linear",
                           "contact law: non-linear Hertz (default) or its tangent linearisation",
                           NULL});
    wr_opt_add(s, (wr_opt){"dt", OPT_DOUBLE, Q_TIME, &m->sim.dt_s, "S",
                           "largest RK4 time step (default 0.2/20480 = 9.765625e-6 s)", NULL});
    wr_opt_add(s, (wr_opt){"track", OPT_STRING, Q_NUMBER, &m->track, "MODEL",
                           "mdof (rational H(s), Table 2 unless --track-a/-b; default), continuous, "
                           "discrete, finite (exact models, fitted for the time domain), FILE.json (a "
                           "saved fit), FILE.csv (measured receptance f_Hz,re_m_N,im_m_N, fitted on "
                           "load). A track option the chosen model does not use is an error",
                           NULL});
    wr_opt_add(s, (wr_opt){"track-a", OPT_DLIST, Q_NUMBER, &m->track_a, "a1,..,an",
                           "--track mdof: denominator of H(s), monic, descending (s^-j units)", NULL});
    wr_opt_add(s, (wr_opt){"track-b", OPT_DLIST, Q_NUMBER, &m->track_b, "b1,..,bm+1",
                           "--track mdof: numerator of H(s), descending (m/N units)", NULL});
    wr_cli_track_options(&m->tk, s, 1);
}

/* The rational model for --track: given, loaded, or fitted to an exact or measured
 * receptance over fit_fmin..fit_fmax (fit_points log-spaced points). */
static int build_tf(wr_cli_model *m, const char *cmd)
{
    wr_error err = {0};
    int rc;
    m->fitted = 0;
    m->has_exact = 0;
    memset(&m->tf, 0, sizeof m->tf);
    if ((rc = wr_cli_track_refuse_unused(&m->tk, m->track, cmd))) return rc;
    if (strcmp(m->track, "mdof") != 0 && (m->track_a.n || m->track_b.n)) {
        wr_cli_error(cmd, "--%s is a parameter of --track mdof; --track %s does not use it",
                     m->track_a.n ? "track-a" : "track-b", m->track);
        return WR_EXIT_USAGE;
    }
    if (!strcmp(m->track, "mdof")) {
        wr_tf t2;
        wr_tf_table2(&t2);
        m->tf = t2;
        if (m->track_a.n > WR_TF_MAX_ORDER || m->track_b.n > WR_TF_MAX_ORDER) {
            int a = m->track_a.n > WR_TF_MAX_ORDER;
            wr_cli_error(cmd, "--track-%s: %d coefficients, at most %d", a ? "a" : "b",
                         a ? m->track_a.n : m->track_b.n, WR_TF_MAX_ORDER);
            return WR_EXIT_USAGE;
        }
        if (m->track_a.n) {
            m->tf.n = m->track_a.n;
            memcpy(m->tf.a, m->track_a.v, sizeof(double) * (size_t)m->tf.n);
        }
        if (m->track_b.n) {
            m->tf.m = m->track_b.n - 1;
            memset(m->tf.b, 0, sizeof m->tf.b);
            memcpy(m->tf.b, m->track_b.v, sizeof(double) * (size_t)m->track_b.n);
        }
        return WR_EXIT_OK;
    }
    size_t len = strlen(m->track);
    if (len > 5 && !strcmp(m->track + len - 5, ".json")) {
        int st = wr_fit_load_tf_json(m->track, &m->tf, &err);
        if (st) { /* unreadable (a directory, missing): 2; malformed or unstable: 1 */
            wr_cli_error(cmd, "--track %s: %s", m->track, err.msg);
            return wr_cli_exit_code(st);
        }
        return WR_EXIT_OK;
    }
    const wr_cli_track_opts *t = &m->tk;
    if (!(t->fit_fmin_Hz > 0 && t->fit_fmax_Hz > t->fit_fmin_Hz && isfinite(t->fit_fmax_Hz))) {
        wr_cli_error(cmd, "fit range fmin = %g Hz, fmax = %g Hz: need 0 < fmin < fmax",
                     t->fit_fmin_Hz, t->fit_fmax_Hz);
        return WR_EXIT_USAGE;
    }
    int n = 0, discrete = 0;
    double *f = NULL;
    double complex *h = NULL;
    wr_receptance *meas = NULL;
    if (len > 4 && !strcmp(m->track + len - 4, ".csv")) {
        if (wr_receptance_load_csv(m->track, &meas, &err)) {
            wr_cli_error(cmd, "--track %s: %s", m->track, err.msg);
            return err.status == WR_EIO ? WR_EXIT_FAIL : WR_EXIT_USAGE;
        }
        f = malloc(sizeof(double) * (size_t)meas->n);
        h = malloc(sizeof(double complex) * (size_t)meas->n);
        for (int i = 0; f && h && i < meas->n; i++)
            if (meas->f_Hz[i] >= t->fit_fmin_Hz && meas->f_Hz[i] <= t->fit_fmax_Hz) {
                f[n] = meas->f_Hz[i];
                h[n++] = meas->alpha_m_N[i];
            }
    } else {
        if (t->fit_points < 8 || t->fit_points > 100000) {
            wr_cli_error(cmd, "fit points = %d: must be 8..100000", t->fit_points);
            return WR_EXIT_USAGE;
        }
        wr_track_model tm;
        if ((rc = wr_cli_track_exact(t, m->track, NULL, &tm, NULL, cmd))) return rc;
        discrete = tm.kind == WR_TRACK_DISCRETE || tm.kind == WR_TRACK_FINITE;
        n = t->fit_points;
        f = malloc(sizeof(double) * (size_t)n);
        h = malloc(sizeof(double complex) * (size_t)n);
        rc = f && h ? wr_track_sample_log(&tm, t->fit_fmin_Hz, t->fit_fmax_Hz, n, f, h, &err) : 0;
        wr_finite_track_destroy(tm.finite);
        tm.finite = NULL;
        m->exact = tm;
        m->has_exact = 1;
        if (rc) {
            wr_cli_error(cmd, "track receptance: %s", err.msg);
            free(f);
            free(h);
            return rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
        }
    }
    rc = WR_EXIT_FAIL;
    if (!f || !h) {
        wr_cli_error(cmd, "out of memory");
    } else if (n < 8) {
        wr_cli_error(cmd, "--track %s: %d receptance points within %g..%g Hz: need >= 8",
                     m->track, n, t->fit_fmin_Hz, t->fit_fmax_Hz);
        rc = WR_EXIT_USAGE;
    } else if (!(rc = wr_cli_track_fit(t, discrete, n, f, h, &m->fit, &m->fit_method, cmd))) {
        m->tf = m->fit.tf;
        m->fitted = 1;
        m->fit_npts = n;
        if (!m->quiet)
        fprintf(stderr,
                "wrsim %s: track '%s' fitted with m = %d, n = %d over %g-%g Hz: rms error %.3g dB, "
                "max %.3g dB\n",
                cmd, m->track, m->tf.m, m->tf.n, t->fit_fmin_Hz, t->fit_fmax_Hz, m->fit.rms_dB,
                m->fit.max_dB);
    }
    free(f);
    free(h);
    wr_receptance_destroy(meas);
    return rc;
}

int wr_cli_model_build(wr_cli_model *m, const char *cmd)
{
    wr_error err = {0};
    if (wr_sim_params_check(&m->sim, &err) ||
        wr_contact_hertz(m->C_H, &m->law_nl, &err)) {
        wr_cli_error(cmd, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    if (strcmp(m->contact, "hertz") != 0 && strcmp(m->contact, "linear") != 0) {
        wr_cli_error(cmd, "--contact %s: unknown contact law (hertz or linear)", m->contact);
        return WR_EXIT_USAGE;
    }
    int rc;
    if ((rc = build_tf(m, cmd))) return rc;
    /* Every check that can fail comes before the state space is allocated, so that a
     * failed build owns nothing (the caller frees only after success). */
    if (wr_tf_check(&m->tf, &err)) {
        wr_cli_error(cmd, "track model: %s", err.msg);
        return WR_EXIT_USAGE;
    }
    if (!(wr_tf_static_gain(&m->tf) > 0.0)) {
        wr_cli_error(cmd, "track model: static receptance H(0) = %g m/N must be positive",
                     wr_tf_static_gain(&m->tf));
        return WR_EXIT_USAGE;
    }
    if (wr_contact_linearise(&m->law_nl, m->sim.load_N, &m->law_lin, &err)) {
        wr_cli_error(cmd, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    if ((rc = wr_ss_from_tf(&m->tf, WR_SS_AUTO, &m->ss, &err))) {
        wr_cli_error(cmd, "track model: %s", err.msg);
        m->ss = NULL;
        return rc == WR_ENOMEM ? WR_EXIT_FAIL : WR_EXIT_USAGE;
    }
    wr_track_ops_from_ss(m->ss, &m->ops);
    m->u0 = m->law_lin.p[2];
    m->K_t = m->law_lin.p[1];
    return WR_EXIT_OK;
}

void wr_cli_model_free(wr_cli_model *m)
{
    wr_ss_destroy(m->ss);
    m->ss = NULL;
}

const wr_contact *wr_cli_model_law(const wr_cli_model *m)
{
    return strcmp(m->contact, "linear") == 0 ? &m->law_lin : &m->law_nl;
}

double complex wr_cli_model_alpha_R(const wr_cli_model *m, double f_Hz)
{
    return wr_tf_eval(&m->tf, 2.0 * M_PI * f_Hz);
}
