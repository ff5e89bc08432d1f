/*
 * The harmonic study of TM 852 section 3: Figs 4-10 and claims 3-10.
 *
 * Model: Table 1 wheel and contact, Table 2 track realised in the paper's observable form
 * (eq. 5), the Hertz law and its tangent linearisation about W (eq. 8). Fig. 4 amplitudes
 * R = 10 um (1000 Hz/f). Every time-domain number comes from wr_harmonic_run /
 * wr_harmonic_sweep (periodic steady state from static equilibrium, RK4); eq. (1) from
 * wr_eq1_eval with alpha_R = H(i omega) of Table 2, the model the time domain integrates.
 *
 * The sweep frequencies are exact base-10 fractional-octave centres, 50..5000 Hz:
 * REPRO_HARM_PER_OCT per octave (the paper's curves look continuous), 3 with quick.
 * Curves of eq. (1) alone use REPRO_HARM_FINE log-spaced points.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "repro/repro_internal.h"

#define REPRO_HARM_PER_OCT 12
#define REPRO_HARM_PER_OCT_QUICK 3
#define REPRO_HARM_FINE 400
#define REPRO_HARM_MAXF 128
#define REPRO_HIST_PERIODS 3

typedef struct harm_load {
    double W;          /* N */
    wr_contact nl, lin;
    double u0, K_t;
} harm_load;

typedef struct harm_env {
    wr_tf tf;
    wr_ss *ss;
    wr_track_ops ops;
    wr_contact hertz;
    harm_load l25, l50;
    wr_harmonic_params hp;
    double f[REPRO_HARM_MAXF];
    int nf;
    wr_sweep_row *s25, *s50, *s50x3, *s25x3; /* the Fig. 5 sweeps */
} harm_env;

static int load_init(harm_env *e, double W, harm_load *l, wr_error *err)
{
    l->W = W;
    l->nl = e->hertz;
    int rc = wr_contact_linearise(&e->hertz, W, &l->lin, err);
    l->K_t = wr_contact_linear_stiffness(&l->lin);
    l->u0 = wr_contact_linear_deflection(&l->lin);
    return rc;
}

static int sweep(harm_env *e, const harm_load *l, double scale, wr_sweep_row **rows,
                 wr_error *err)
{
    *rows = calloc((size_t)e->nf, sizeof **rows);
    if (!*rows) return wr_error_set(err, WR_ENOMEM, "out of memory (sweep)");
    wr_harmonic_params hp = e->hp;
    hp.sim.load_N = l->W;
    return wr_harmonic_sweep(&hp, e->f, e->nf, scale, &l->nl, &l->lin, &e->ops, wr_rp_tf_alpha,
                             &e->tf, *rows, err);
}

static double ratio(const wr_sweep_row *r)
{
    return r->nl.max_dynamic_force_N / r->lin.max_dynamic_force_N;
}

/* Frequency ranges with loss of contact, as text "50-63, 158-251 Hz" (or "none"). */
static void loc_ranges(const harm_env *e, const wr_sweep_row *rows, char *buf, size_t n,
                       double *fmax_loc, double *max_frac)
{
    buf[0] = '\0';
    size_t used = 0;
    *max_frac = 0;
    *fmax_loc = 0;
    for (int i = 0; i < e->nf; i++) {
        if (!(rows[i].nl.loss_of_contact_fraction > 0)) continue;
        int j = i;
        while (j + 1 < e->nf && rows[j + 1].nl.loss_of_contact_fraction > 0) j++;
        for (int k = i; k <= j; k++)
            if (rows[k].nl.loss_of_contact_fraction > *max_frac)
                *max_frac = rows[k].nl.loss_of_contact_fraction;
        *fmax_loc = e->f[j];
        if (used < n)
            used += (size_t)snprintf(buf + used, n - used, "%s%.0f-%.0f", used ? ", " : "",
                                     e->f[i], e->f[j]);
        i = j;
    }
    if (!buf[0])
        snprintf(buf, n, "none");
    else if (used < n)
        snprintf(buf + used, n - used, " Hz");
}

/* 1 if every frequency with loss of contact lies in [a1,b1] or [a2,b2]. */
static int loc_within(const harm_env *e, const wr_sweep_row *rows, double a1, double b1,
                      double a2, double b2, int *in1, int *in2)
{
    int ok = 1;
    *in1 = *in2 = 0;
    for (int i = 0; i < e->nf; i++) {
        if (!(rows[i].nl.loss_of_contact_fraction > 0)) continue;
        double f = e->f[i];
        if (f >= a1 && f <= b1)
            (*in1)++;
        else if (f >= a2 && f <= b2)
            (*in2)++;
        else
            ok = 0;
    }
    return ok;
}

static int unconverged(const harm_env *e, const wr_sweep_row *rows)
{
    int n = 0;
    for (int i = 0; i < e->nf; i++) n += !(rows[i].nl.converged && rows[i].lin.converged);
    return n;
}

/* ---------------------------------------------------------------------------------------- */

static void fig04(repro_run *run)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig04",
                                         "TM 852 Fig. 4: assumed roughness amplitude for single-frequency excitation");
    if (!fig) return;
    snprintf(fig->caption, sizeof fig->caption,
             "Harmonic roughness amplitude R = 10 um x (1000 Hz / f) (TM 852 section 3.1), "
             "and three times that (the paper's larger input, Fig. 5b).");
    wr_table *t = wr_rp_table(run, fig, "fig04.csv", NULL, "f_Hz,amplitude_um,amplitude_3x_um",
                              "%.6f,%.6e,%.6e");
    for (int i = 0; t && i < REPRO_HARM_FINE; i++) {
        double f = 50.0 * pow(100.0, (double)i / (REPRO_HARM_FINE - 1));
        wr_rp_row(run, t,
                  (double[]){f, 1e6 * wr_fig4_amplitude_m(f, 1.0),
                             1e6 * wr_fig4_amplitude_m(f, 3.0)});
    }
}

static void fig05(repro_run *run, harm_env *e)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig05",
                                         "TM 852 Fig. 5: maximum dynamic force and non-linear/linear ratio");
    if (!fig) return;
    snprintf(fig->caption, sizeof fig->caption,
             "(a) Maximum dynamic contact force (peak force - W) for harmonic roughness of the "
             "Fig. 4 amplitude: non-linear Hertz contact (RK4 time domain, periodic steady "
             "state) and linear contact (eq. 1), W = 25 and 50 kN. (b) Ratio of the "
             "non-linear to the linear force (time domain, tangent stiffness), W = 25 and "
             "50 kN, and W = 50 kN with three times the roughness. %d frequencies, exact "
             "1/%d-octave centres 50 Hz - 5 kHz; track = Table 2 H(s).",
             e->nf, run->o.quick ? REPRO_HARM_PER_OCT_QUICK : REPRO_HARM_PER_OCT);
    wr_table *t = wr_rp_table(run, fig, "fig05.csv", NULL,
                              "f_Hz,roughness_amplitude_m,F_lin_eq1_50kN_N,F_nl_50kN_N,F_lin_eq1_25kN_N,"
                              "F_nl_25kN_N,ratio_nl_lin_50kN,ratio_nl_lin_25kN,ratio_nl_lin_50kN_3x,"
                              "ratio_nl_lin_25kN_3x,loss_of_contact_25kN_percent,"
                              "loss_of_contact_50kN_3x_percent,loss_of_contact_25kN_3x_percent,converged",
                              "%.6f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.0f");
    for (int i = 0; t && i < e->nf; i++) {
        const wr_sweep_row *a = &e->s50[i], *b = &e->s25[i], *x = &e->s50x3[i],
                           *y = &e->s25x3[i];
        int conv = a->nl.converged && a->lin.converged && b->nl.converged && b->lin.converged &&
                   x->nl.converged && x->lin.converged && y->nl.converged && y->lin.converged;
        wr_rp_row(run, t,
                  (double[]){e->f[i], a->amplitude_m, a->max_force_eq1_N,
                             a->nl.max_dynamic_force_N, b->max_force_eq1_N,
                             b->nl.max_dynamic_force_N, ratio(a), ratio(b), ratio(x), ratio(y),
                             100 * b->nl.loss_of_contact_fraction,
                             100 * x->nl.loss_of_contact_fraction,
                             100 * y->nl.loss_of_contact_fraction, conv});
    }
}

/* ---- time histories (Figs 6-8) ---- */

typedef struct hist {
    wr_sim_sample *s;
    size_t n, cap;
} hist;

static int hist_obs(void *ctx, const wr_sim_sample *s)
{
    hist *h = ctx;
    if (h->n == h->cap) {
        size_t cap = h->cap ? 2 * h->cap : 4096;
        wr_sim_sample *ns = realloc(h->s, cap * sizeof *ns);
        if (!ns) return 1;
        h->s = ns;
        h->cap = cap;
    }
    h->s[h->n++] = *s;
    return 0;
}

typedef struct th_case {
    double f_Hz;
    wr_harmonic_result nl, lin;
    hist hnl, hlin;
} th_case;

static int run_history(harm_env *e, th_case *t, wr_error *err)
{
    wr_harmonic_params hp = e->hp;
    hp.sim.load_N = e->l25.W;
    hp.freq_Hz = t->f_Hz;
    hp.amplitude_m = wr_fig4_amplitude_m(t->f_Hz, 1.0);
    hp.history_periods = REPRO_HIST_PERIODS;
    int rc = wr_harmonic_run(&hp, &e->l25.nl, &e->ops, &t->nl, hist_obs, &t->hnl, err);
    if (!rc) rc = wr_harmonic_run(&hp, &e->l25.lin, &e->ops, &t->lin, hist_obs, &t->hlin, err);
    if (!rc && (t->hnl.n == 0 || t->hlin.n == 0))
        rc = wr_error_set(err, WR_ENOMEM, "no time history recorded at %g Hz", t->f_Hz);
    return rc;
}

static void fig_history(repro_run *run, harm_env *e, th_case *t, const char *id, int with_harm)
{
    int fignum = id[4] - '0';
    char title[192];
    snprintf(title, sizeof title,
             "TM 852 Fig. %d: time histories at %g Hz, W = 25 kN (non-linear vs linear)", fignum,
             t->f_Hz);
    wr_repro_figure *fig = wr_rp_fig_new(run, id, title);
    if (!fig) return;
    wr_rp_fig_value(fig, "f_Hz", t->f_Hz);
    snprintf(fig->caption, sizeof fig->caption,
             "Steady-state response to harmonic roughness at %g Hz (amplitude %.3g um, Fig. 4), "
             "W = 25 kN, %d roughness periods after steady state. (a) contact force, non-linear "
             "and linear contact; %s(%c) roughness input and dynamic contact deflection u - u0 "
             "(non-linear); (%c) dynamic wheel and rail displacements (non-linear; static "
             "values H(0) W + u0 and H(0) W removed). Displacements downward positive; "
             "roughness positive for a dip.",
             t->f_Hz, 1e6 * wr_fig4_amplitude_m(t->f_Hz, 1.0), REPRO_HIST_PERIODS,
             with_harm ? "(b) amplitudes of the 1f..5f components of the non-linear force; " : "",
             with_harm ? 'c' : 'b', with_harm ? 'd' : 'c');
    char name[48];
    snprintf(name, sizeof name, "%s.csv", id);
    wr_table *tb = wr_rp_table(run, fig, name, NULL,
                               "t_ms,roughness_um,force_nl_kN,force_lin_kN,deflection_dyn_nl_um,"
                               "deflection_dyn_lin_um,wheel_dyn_nl_um,rail_dyn_nl_um,wheel_dyn_lin_um,"
                               "rail_dyn_lin_um",
                               "%.6f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e");
    double xr0 = wr_tf_static_gain(&e->tf) * e->l25.W, u0 = e->l25.u0;
    size_t n = t->hnl.n < t->hlin.n ? t->hnl.n : t->hlin.n;
    double t0 = t->hnl.s[0].t_s;
    for (size_t i = 0; tb && i < n; i++) {
        const wr_sim_sample *a = &t->hnl.s[i], *b = &t->hlin.s[i];
        wr_rp_row(run, tb,
                  (double[]){1e3 * (a->t_s - t0), 1e6 * a->roughness_m, 1e-3 * a->force_N,
                             1e-3 * b->force_N, 1e6 * (a->deflection_m - u0),
                             1e6 * (b->deflection_m - u0), 1e6 * (a->wheel_m - xr0 - u0),
                             1e6 * (a->rail_m - xr0), 1e6 * (b->wheel_m - xr0 - u0),
                             1e6 * (b->rail_m - xr0)});
    }
    if (with_harm) {
        snprintf(name, sizeof name, "%s_harmonics.csv", id);
        wr_table *th = wr_rp_table(run, fig, name, NULL,
                                   "harmonic,f_Hz,amplitude_nl_N,percent_of_1f_nl,amplitude_lin_N",
                                   "%.0f,%.6f,%.6e,%.4f,%.6e");
        for (int k = 0; th && k < WR_HARMONIC_NHARM; k++)
            wr_rp_row(run, th,
                      (double[]){k + 1, (k + 1) * t->f_Hz, t->nl.harmonic_N[k],
                                 100 * t->nl.harmonic_N[k] / t->nl.harmonic_N[0],
                                 t->lin.harmonic_N[k]});
    }
}

/* Fraction of the recorded (whole-period) time with f > W. */
static double frac_above(const hist *h, double W)
{
    size_t k = 0;
    for (size_t i = 0; i < h->n; i++) k += h->s[i].force_N > W;
    return h->n ? (double)k / (double)h->n : (double)NAN;
}

/* ---- Fig. 9 ---- */

static void fig09(repro_run *run, harm_env *e)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig09",
                                         "TM 852 Fig. 9: contact force-deflection, tangents and NL/L ratio");
    if (!fig) return;
    snprintf(fig->caption, sizeof fig->caption,
             "(a) Hertz law f = C_H u^(3/2), C_H = %.3g N/m^1.5, with the tangents "
             "f = W + K_t (u - u0) at W = 25 kN (u0 = %.2f um, K_t = %.4g N/m) and 50 kN "
             "(u0 = %.2f um, K_t = %.4g N/m) (eq. 8). (b) Ratio of the non-linear to the "
             "linear contact force (shown where the linear force is positive).",
             wr_contact_hertz_constant(&e->hertz), 1e6 * e->l25.u0, e->l25.K_t, 1e6 * e->l50.u0, e->l50.K_t);
    wr_table *t = wr_rp_table(run, fig, "fig09.csv", NULL,
                              "deflection_um,force_hertz_kN,force_lin_25kN_kN,force_lin_50kN_kN,"
                              "ratio_nl_lin_25kN,ratio_nl_lin_50kN",
                              "%.4f,%.6e,%.6e,%.6e,%.6f,%.6f");
    const int np = 301;
    const double umax = 150e-6;
    for (int i = 0; t && i < np; i++) {
        double u = umax * i / (np - 1);
        double f = wr_contact_force(&e->hertz, u, NULL);
        double f25 = wr_contact_force(&e->l25.lin, u, NULL);
        double f50 = wr_contact_force(&e->l50.lin, u, NULL);
        /* the ratio only where the linear force is positive (NAN: an empty cell) */
        wr_rp_row(run, t,
                  (double[]){1e6 * u, 1e-3 * f, 1e-3 * f25, 1e-3 * f50, f25 > 0 ? f / f25 : (double)NAN,
                             f50 > 0 ? f / f50 : (double)NAN});
    }
    wr_table *s = wr_rp_table(run, fig, "fig09_static.csv", NULL, "load_kN,u0_um,K_t_N_m",
                              "%.6g,%.6f,%.6e");
    if (s) {
        wr_rp_row(run, s, (double[]){1e-3 * e->l25.W, 1e6 * e->l25.u0, e->l25.K_t});
        wr_rp_row(run, s, (double[]){1e-3 * e->l50.W, 1e6 * e->l50.u0, e->l50.K_t});
    }
}

/* max |f_hertz/f_lin - 1| for u in [u0 - du, u0 + du] */
static double contact_dev(const wr_contact *hz, const harm_load *l, double du)
{
    double m = 0;
    for (int i = 0; i <= 200; i++) {
        double u = l->u0 - du + 2 * du * i / 200.0;
        double fl = wr_contact_force(&l->lin, u, NULL);
        if (fl <= 0) continue;
        double d = fabs(wr_contact_force(hz, u, NULL) / fl - 1);
        if (d > m) m = d;
    }
    return m;
}

/* ---- Fig. 10 ---- */

static void fig10(repro_run *run, harm_env *e)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig10",
                                         "TM 852 Fig. 10: receptances and contact deflection / roughness");
    if (!fig) return;
    snprintf(fig->caption, sizeof fig->caption,
             "(a) Receptance magnitudes: rail (Table 2 H(i omega)), wheel 1/(M_w omega^2), and the "
             "tangent contact spring 1/K_t at 25 and 50 kN. (b) Ratio of the amplitude of the "
             "dynamic contact deflection to the roughness amplitude, W = 50 kN: linear contact "
             "(eq. 1, |alpha_C/(alpha_W + alpha_C + alpha_R)|) and non-linear contact (time "
             "domain, (max u - min u)/(2R), Fig. 4 amplitudes); the linear curve at 25 kN is "
             "added for reference (not in the paper).");
    wr_table *t = wr_rp_table(run, fig, "fig10.csv", NULL,
                              "f_Hz,rail_receptance_m_N,wheel_receptance_m_N,contact_25kN_m_N,"
                              "contact_50kN_m_N,deflection_ratio_lin_50kN,deflection_ratio_lin_25kN",
                              "%.6f,%.6e,%.6e,%.6e,%.6e,%.6f,%.6f");
    wr_error err = {0};
    for (int i = 0; t && i < REPRO_HARM_FINE; i++) {
        double f = 50.0 * pow(100.0, (double)i / (REPRO_HARM_FINE - 1));
        wr_complex aR = wr_rp_tf_alpha(&e->tf, f);
        wr_eq1 q50, q25;
        wr_eq1_eval(f, e->hp.sim.wheel_mass_kg, e->l50.K_t, aR, &q50, &err);
        wr_eq1_eval(f, e->hp.sim.wheel_mass_kg, e->l25.K_t, aR, &q25, &err);
        wr_rp_row(run, t,
                  (double[]){f, cabs(aR), cabs(q50.alpha_W), 1.0 / e->l25.K_t, 1.0 / e->l50.K_t,
                             cabs(q50.U_over_R), cabs(q25.U_over_R)});
    }
    wr_table *td = wr_rp_table(run, fig, "fig10_td.csv", NULL,
                               "f_Hz,deflection_ratio_nl_50kN,deflection_ratio_lin_td_50kN,"
                               "deflection_ratio_nl_25kN",
                               "%.6f,%.6f,%.6f,%.6f");
    for (int i = 0; td && i < e->nf; i++)
        wr_rp_row(run, td,
                  (double[]){e->f[i], e->s50[i].nl.deflection_over_roughness,
                             e->s50[i].lin.deflection_over_roughness,
                             e->s25[i].nl.deflection_over_roughness});
}

/* ---- claims ---- */

static void claims(repro_run *run, harm_env *e, th_case th[3])
{
    char buf[512], tol[256], why[768];
    wr_error err = {0};
    /* --- claim 3: force follows 1/receptance up to ~900 Hz --- */
    {
        enum { NF = REPRO_HARM_FINE };
        double *x = malloc(sizeof(double) * NF * 3);
        if (x) {
            double *F = x + NF, *H = x + 2 * NF;
            double fx25 = NAN, fx50 = NAN;
            for (int i = 0; i < NF; i++) {
                x[i] = 50.0 * pow(100.0, (double)i / (NF - 1));
                wr_complex aR = wr_rp_tf_alpha(&e->tf, x[i]);
                wr_eq1 q;
                wr_eq1_eval(x[i], e->hp.sim.wheel_mass_kg, e->l25.K_t, aR, &q, &err);
                F[i] = cabs(q.F_over_R) * wr_fig4_amplitude_m(x[i], 1.0);
                H[i] = cabs(aR);
                if (isnan(fx25) && x[i] > 300 && H[i] < 1.0 / e->l25.K_t) fx25 = x[i];
                if (isnan(fx50) && x[i] > 300 && H[i] < 1.0 / e->l50.K_t) fx50 = x[i];
            }
            double Fmx, Fmn, Hmn, Hmx;
            double fFmax = wr_extreme_in(x, F, NF, 100, 400, 1, &Fmx);
            double fHmin = wr_extreme_in(x, H, NF, 100, 400, 0, &Hmn);
            double fFmin = wr_extreme_in(x, F, NF, 350, 900, 0, &Fmn);
            double fHmax = wr_extreme_in(x, H, NF, 350, 900, 1, &Hmx);
            int ok = fabs(fFmax / fHmin - 1) < 0.25 && fabs(fFmin / fHmax - 1) < 0.25 &&
                     fx25 > 600 && fx25 < 1500;
            snprintf(tol, sizeof tol,
                     "force maximum/minimum within 25 %% of the receptance minimum/maximum "
                     "(100-900 Hz) and |alpha_R| < |alpha_C| only above 600-1500 Hz");
            snprintf(why, sizeof why,
                     "Shape test on eq. (1), 25 kN, Fig. 4 amplitudes. Above the crossover the "
                     "contact spring, not the track, sets the force.%s",
                     ok ? "" : " The shape criterion failed.");
            wr_rp_claim_set(run, 3, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS, tol, why,
                            "force max at %.0f Hz vs |H| min at %.0f Hz; force min at %.0f Hz vs "
                            "|H| max at %.0f Hz; |alpha_R| < 1/K_t above %.0f Hz (25 kN), %.0f Hz "
                            "(50 kN)",
                            fFmax, fHmin, fFmin, fHmax, fx25, fx50);
            wr_rp_claim_values(run, 3, 6,
                               (const char *const[]){"force_max_Hz", "receptance_min_Hz",
                                 "force_min_Hz", "receptance_max_Hz", "crossover_25kN_Hz",
                                 "crossover_50kN_Hz"},
                               (const double[]){fFmax, fHmin, fFmin, fHmax, fx25, fx50});
            free(x);
        }
    }
    /* --- claim 4: NL effects only ~200 Hz and ~900 Hz, lighter load, max ~5 % --- */
    {
        double m25 = 0, f25 = NAN, m50 = 0, f50 = NAN, m25hi = 0, f25hi = NAN;
        for (int i = 0; i < e->nf; i++) {
            double d25 = fabs(ratio(&e->s25[i]) - 1), d50 = fabs(ratio(&e->s50[i]) - 1);
            if (d25 > m25) m25 = d25, f25 = e->f[i];
            if (d50 > m50) m50 = d50, f50 = e->f[i];
            if (e->f[i] > 500 && d25 > m25hi) m25hi = d25, f25hi = e->f[i];
        }
        double r25 = ratio(&e->s25[0]);
        for (int i = 0; i < e->nf; i++)
            if (e->f[i] == f25) r25 = ratio(&e->s25[i]);
        int ok = m25 > 0.03 && m25 < 0.07 && f25 > 150 && f25 < 260 && m50 < m25 &&
                 f25hi > 600 && f25hi < 1300;
        snprintf(tol, sizeof tol,
                 "greatest |NL/L - 1| at 25 kN in 3-7 %% at 150-260 Hz, second maximum (above "
                 "500 Hz) at 600-1300 Hz, 50 kN smaller");
        wr_rp_claim_set(run, 4, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS, tol,
                        ok ? "" : "see Fig. 5b",
                        "25 kN: NL/L = %.3f (%+.1f %%) at %.1f Hz; above 500 Hz greatest %.1f %% "
                        "at %.0f Hz; 50 kN: greatest %.1f %% at %.0f Hz",
                        r25, 100 * (r25 - 1), f25, 100 * m25hi, f25hi, 100 * m50, f50);
        wr_rp_claim_values(run, 4, 5,
                           (const char *const[]){"ratio_nl_lin_25kN_max", "f_max_25kN_Hz",
                             "dev_above_500Hz_25kN", "f_max_above_500Hz_25kN_Hz", "dev_max_50kN"},
                           (const double[]){r25, f25, m25hi, f25hi, m50});
    }
    /* --- claim 5: slight loss of contact at ~200-250 Hz, 25 kN --- */
    {
        double fl, mx;
        loc_ranges(e, e->s25, buf, sizeof buf, &fl, &mx);
        int in1, in2;
        int within = loc_within(e, e->s25, 160, 320, 0, 0, &in1, &in2);
        double dmax = 0;
        for (int i = 0; i < e->nf; i++)
            if (e->s25[i].nl.loss_of_contact_fraction > 0) {
                double d = fabs(ratio(&e->s25[i]) - 1);
                if (d > dmax) dmax = d;
            }
        int ok = in1 > 0 && within && dmax < 0.10;
        snprintf(tol, sizeof tol,
                 "loss of contact only within 160-320 Hz, and |NL/L - 1| < 10 %% where it "
                 "occurs");
        wr_rp_claim_set(run, 5, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS, tol,
                        "\"slight\" is qualitative: wrsim loses contact for up to this fraction of "
                        "the period",
                        "loss of contact at %s (at most %.1f %% of the time); |NL/L - 1| <= %.1f %% "
                        "there",
                        buf, 100 * mx, 100 * dmax);
        wr_rp_claim_values(run, 5, 3,
                           (const char *const[]){"loss_of_contact_max_percent",
                             "loss_of_contact_highest_Hz", "dev_max_where_lost"},
                           (const double[]){100 * mx, fl, dmax});
    }
    /* --- claim 6: 3x roughness: significant; loss of contact <= 70 Hz and 150-300 Hz --- */
    {
        double fl, mx, fl25, mx25;
        char b25[256];
        loc_ranges(e, e->s50x3, buf, sizeof buf, &fl, &mx);
        loc_ranges(e, e->s25x3, b25, sizeof b25, &fl25, &mx25);
        int in1, in2;
        int within = loc_within(e, e->s50x3, 0, 80, 140, 330, &in1, &in2);
        double rmin = INFINITY, rmax = -INFINITY;
        for (int i = 0; i < e->nf; i++) {
            double r = ratio(&e->s50x3[i]);
            if (r < rmin) rmin = r;
            if (r > rmax) rmax = r;
        }
        int ok = within && in1 > 0 && in2 > 0 && (rmax - 1 > 0.2 || 1 - rmin > 0.2);
        snprintf(tol, sizeof tol,
                 "W = 50 kN (Fig. 5b caption): loss of contact only within 50-80 Hz and "
                 "140-330 Hz, in both, and |NL/L - 1| > 20 %% somewhere");
        snprintf(why, sizeof why,
                 "The 3x case is at W = 50 kN (Fig. 5b caption). At 25 kN with 3x roughness "
                 "wrsim loses contact at %s (up to %.0f %% of the time): there eq. (1)'s linear "
                 "force amplitude exceeds W.",
                 b25, 100 * mx25);
        wr_rp_claim_set(run, 6, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS, tol, why,
                        "50 kN, 3x: loss of contact at %s (up to %.0f %% of the time); NL/L from "
                        "%.2f to %.2f",
                        buf, 100 * mx, rmin, rmax);
        wr_rp_claim_values(run, 6, 4,
                           (const char *const[]){"loss_of_contact_max_50kN_3x_percent",
                             "ratio_min_50kN_3x", "ratio_max_50kN_3x",
                             "loss_of_contact_max_25kN_3x_percent"},
                           (const double[]){100 * mx, rmin, rmax, 100 * mx25});
    }
    /* --- claim 7: 180 Hz: half-period above W shorter; 2f ~ 5 % of 1f --- */
    {
        const th_case *t = &th[0];
        double h21 = t->nl.harmonic_N[1] / t->nl.harmonic_N[0];
        double fa = frac_above(&t->hnl, e->l25.W);
        int ok = h21 > 0.03 && h21 < 0.07 && fa < 0.5;
        snprintf(tol, sizeof tol, "2f/1f in 3-7 %% and time above W < 50 %% of the period");
        wr_rp_claim_set(run, 7, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS, tol, "",
                        "f > W for %.1f %% of the period; 360 Hz component = %.1f %% of the 180 Hz "
                        "one (%.0f N of %.0f N)",
                        100 * fa, 100 * h21, t->nl.harmonic_N[1], t->nl.harmonic_N[0]);
        wr_rp_claim_values(run, 7, 3,
                           (const char *const[]){"time_above_W_percent",
                             "harmonic2_over_1_percent", "harmonic1_N"},
                           (const double[]){100 * fa, 100 * h21, t->nl.harmonic_N[0]});
    }
    /* --- claim 8: wheel/rail amplitudes at 180 Hz, 1 kHz, 3 kHz --- */
    {
        double w[3], r[3];
        for (int k = 0; k < 3; k++) {
            double R = th[k].nl.amplitude_m;
            w[k] = th[k].nl.wheel_amplitude_m / R;
            r[k] = th[k].nl.rail_amplitude_m / R;
        }
        int ok = w[0] >= 0.5 && r[0] >= 0.5 && w[1] <= 0.05 && r[2] <= 0.2 && w[2] <= 0.01;
        snprintf(tol, sizeof tol,
                 "amplitude / roughness amplitude: 'large' >= 0.5, 'small' <= 0.2, 'very small' "
                 "<= 0.05, 'almost stationary' <= 0.01");
        wr_rp_claim_set(run, 8, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS, tol,
                        "non-linear contact, 25 kN; the thresholds are wrsim's reading of the "
                        "paper's qualitative words",
                        "wheel/R, rail/R: 180 Hz %.2f, %.2f; 1 kHz %.3f, %.2f; 3 kHz %.4f, %.3f",
                        w[0], r[0], w[1], r[1], w[2], r[2]);
        static const char *wn[3] = {"wheel_over_R_180Hz", "wheel_over_R_1kHz", "wheel_over_R_3kHz"};
        static const char *rn[3] = {"rail_over_R_180Hz", "rail_over_R_1kHz", "rail_over_R_3kHz"};
        for (int k = 0; k < 3; k++) {
            wr_rp_claim_value(run, 8, wn[k], w[k]);
            wr_rp_claim_value(run, 8, rn[k], r[k]);
        }
    }
    /* --- claim 9: closer to linear at greater static load --- */
    {
        double du = 0.5 * e->l25.u0;
        double d25 = contact_dev(&e->hertz, &e->l25, du), d50 = contact_dev(&e->hertz, &e->l50, du);
        double m25 = 0, m50 = 0;
        for (int i = 0; i < e->nf; i++) {
            double a = fabs(ratio(&e->s25[i]) - 1), b = fabs(ratio(&e->s50[i]) - 1);
            if (a > m25) m25 = a;
            if (b > m50) m50 = b;
        }
        int ok = d50 < d25 && m50 < m25;
        snprintf(tol, sizeof tol, "both measures smaller at 50 kN than at 25 kN");
        wr_rp_claim_set(run, 9, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS, tol, "",
                        "max |f_Hertz/f_lin - 1| for |u - u0| <= %.1f um: %.1f %% (25 kN), %.1f %% "
                        "(50 kN); Fig. 5b max |NL/L - 1|: %.1f %% (25 kN), %.1f %% (50 kN)",
                        1e6 * du, 100 * d25, 100 * d50, 100 * m25, 100 * m50);
        wr_rp_claim_values(run, 9, 4,
                           (const char *const[]){"contact_dev_25kN", "contact_dev_50kN",
                             "sweep_dev_25kN", "sweep_dev_50kN"},
                           (const double[]){d25, d50, m25, m50});
    }
    /* --- claim 10: deflection/roughness ~0.6 at 200 Hz, ~1 at 900 Hz, >1 stable above 1 kHz --- */
    {
        wr_eq1 q;
        double r200, r900, r200_25, lo = INFINITY, hi = -INFINITY;
        wr_eq1_eval(200, e->hp.sim.wheel_mass_kg, e->l50.K_t, wr_rp_tf_alpha(&e->tf, 200), &q,
                    &err);
        r200 = cabs(q.U_over_R);
        wr_eq1_eval(900, e->hp.sim.wheel_mass_kg, e->l50.K_t, wr_rp_tf_alpha(&e->tf, 900), &q,
                    &err);
        r900 = cabs(q.U_over_R);
        wr_eq1_eval(200, e->hp.sim.wheel_mass_kg, e->l25.K_t, wr_rp_tf_alpha(&e->tf, 200), &q,
                    &err);
        r200_25 = cabs(q.U_over_R);
        for (int i = 0; i <= 200; i++) {
            double f = 1000.0 * pow(5.0, i / 200.0);
            wr_eq1_eval(f, e->hp.sim.wheel_mass_kg, e->l50.K_t, wr_rp_tf_alpha(&e->tf, f), &q,
                        &err);
            double v = cabs(q.U_over_R);
            if (v < lo) lo = v;
            if (v > hi) hi = v;
        }
        double nlpk = 0, pk = 0, fpk = NAN;
        for (int i = 0; i < e->nf; i++)
            if (e->f[i] >= 150 && e->f[i] <= 300 && e->s50[i].nl.deflection_over_roughness > nlpk)
                nlpk = e->s50[i].nl.deflection_over_roughness;
        for (int i = 0; i <= 300; i++) {
            double f = 150.0 * pow(2.0, i / 300.0);
            wr_eq1_eval(f, e->hp.sim.wheel_mass_kg, e->l50.K_t, wr_rp_tf_alpha(&e->tf, f), &q,
                        &err);
            if (cabs(q.U_over_R) > pk) pk = cabs(q.U_over_R), fpk = f;
        }
        int ok = fabs(pk - 0.6) <= 0.15 && fabs(r900 - 1) <= 0.2 && lo >= 0.98 && hi <= 1.25 &&
                 hi - lo <= 0.2;
        snprintf(tol, sizeof tol,
                 "peak at 150-300 Hz 0.6 +/- 0.15, 1 +/- 0.2 at 900 Hz, within [0.98, 1.25] and "
                 "varying by < 0.2 over 1-5 kHz");
        snprintf(why, sizeof why,
                 "W = 50 kN as in the Fig. 10b caption, linear contact (eq. 1); non-linear time "
                 "domain peak at 150-300 Hz: %.2f; linear at 25 kN, 200 Hz: %.2f",
                 nlpk, r200_25);
        wr_rp_claim_set(run, 10, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS, tol, why,
                        "peak %.2f at %.0f Hz (%.2f at 200 Hz), %.2f at 900 Hz, %.3f-%.3f over "
                        "1-5 kHz",
                        pk, fpk, r200, r900, lo, hi);
        wr_rp_claim_values(run, 10, 7,
                           (const char *const[]){"peak_ratio", "peak_Hz", "ratio_200Hz",
                             "ratio_900Hz", "ratio_min_1_5kHz", "ratio_max_1_5kHz",
                             "peak_ratio_nl_td"},
                           (const double[]){pk, fpk, r200, r900, lo, hi, nlpk});
    }
}

int wr_rp_harm(repro_run *run, wr_error *err)
{
    static const int ids[] = {4, 5, 6, 7, 8, 9, 10};
    int any = 0;
    char id[16];
    for (size_t k = 0; k < sizeof ids / sizeof *ids; k++) {
        snprintf(id, sizeof id, "fig%02d", ids[k]);
        any |= wr_rp_wanted(run, id);
    }
    if (!any) return WR_OK;
    harm_env e;
    memset(&e, 0, sizeof e);
    th_case th[3];
    memset(th, 0, sizeof th);
    th[0].f_Hz = 180;
    th[1].f_Hz = 1000;
    th[2].f_Hz = 3000;
    int rc = 0;
    const int per_oct = run->o.quick ? REPRO_HARM_PER_OCT_QUICK : REPRO_HARM_PER_OCT;
    wr_tf_table2(&e.tf);
    wr_harmonic_params_default(&e.hp);
    wr_band bands[REPRO_HARM_MAXF];
    if ((rc = wr_ss_from_tf(&e.tf, WR_SS_OBSERVABLE, &e.ss, err)) ||
        (rc = wr_contact_hertz(WR_TABLE1_C_H, &e.hertz, err)) ||
        (rc = load_init(&e, 25e3, &e.l25, err)) || (rc = load_init(&e, 50e3, &e.l50, err)) ||
        (rc = wr_bands_range(50, 5000, per_oct, bands, REPRO_HARM_MAXF, &e.nf, err)))
        goto done;
    wr_track_ops_from_ss(e.ss, &e.ops);
    for (int i = 0; i < e.nf; i++) e.f[i] = bands[i].centre_Hz;
    wr_rp_param(run, "harmonic study: %d frequencies (1/%d octave) 50 Hz - 5 kHz, RK4 dt <= %.6g s, "
                     ">= %d steps/period, steady-state tol %.0e",
                e.nf, per_oct, e.hp.sim.dt_s, e.hp.min_steps_per_period, e.hp.tol);

    static const char *const what[4] = {"25 kN", "50 kN", "50 kN, 3x roughness",
                                        "25 kN, 3x roughness"};
    const harm_load *loads[4] = {&e.l25, &e.l50, &e.l50, &e.l25};
    const double scales[4] = {1.0, 1.0, 3.0, 3.0};
    wr_sweep_row **rows[4] = {&e.s25, &e.s50, &e.s50x3, &e.s25x3};
    for (int k = 0; k < 4; k++) {
        if (wr_rp_progress(run, "harmonic sweeps (Fig. 5): %s", what[k])) {
            rc = WR_ESTOP;
            goto done;
        }
        if ((rc = sweep(&e, loads[k], scales[k], rows[k], err))) goto done;
    }
    int nu = unconverged(&e, e.s25) + unconverged(&e, e.s50) + unconverged(&e, e.s50x3) +
             unconverged(&e, e.s25x3);
    wr_rp_param(run, "harmonic sweeps: %d of %d cases reached periodic steady state",
                8 * e.nf - nu, 8 * e.nf);
    if (wr_rp_progress(run, "time histories (Figs 6-8)")) {
        rc = WR_ESTOP;
        goto done;
    }
    for (int k = 0; k < 3; k++)
        if ((rc = run_history(&e, &th[k], err))) goto done;

    if (wr_rp_wanted(run, "fig04")) fig04(run);
    if (wr_rp_wanted(run, "fig05")) fig05(run, &e);
    if (wr_rp_wanted(run, "fig06")) fig_history(run, &e, &th[0], "fig06", 1);
    if (wr_rp_wanted(run, "fig07")) fig_history(run, &e, &th[1], "fig07", 0);
    if (wr_rp_wanted(run, "fig08")) fig_history(run, &e, &th[2], "fig08", 0);
    if (wr_rp_wanted(run, "fig09")) fig09(run, &e);
    if (wr_rp_wanted(run, "fig10")) fig10(run, &e);
    claims(run, &e, th);
done:
    for (int k = 0; k < 3; k++) {
        free(th[k].hnl.s);
        free(th[k].hlin.s);
    }
    free(e.s25);
    free(e.s50);
    free(e.s50x3);
    free(e.s25x3);
    wr_ss_destroy(e.ss);
    return rc;
}
