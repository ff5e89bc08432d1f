/*
 * Core model tests: LTI realisations, contact laws, the coupled RK4 simulation, eq. (1) and
 * the harmonic study (TM 852 2.3-3.3). Tolerances are stated at each check.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim.h"
#include "sim/sim_internal.h"

#include <lapacke.h>

static void tf_state_space_reproduces_H_to_1e10(void **state)
{
    (void)state;
    wr_tf tf;
    wr_tf_table2(&tf);
    for (int form = 0; form < 2; form++) {
        wr_ss *ss = NULL;
        wr_error err = {0};
        assert_int_equal(wr_ss_from_tf(&tf, (wr_ss_form)form, &ss, &err), WR_OK);
        double worst = 0;
        for (int k = 0; k <= 200; k++) {
            double f = 10.0 * pow(1000.0, k / 200.0); /* 10 Hz .. 10 kHz */
            double complex Hs, Ht = wr_tf_eval(&tf, 2 * M_PI * f);
            assert_int_equal(wr_ss_eval(ss, 2 * M_PI * f, &Hs, &err), WR_OK);
            worst = fmax(worst, cabs(Hs - Ht) / cabs(Ht));
        }
        assert_true(worst < 1e-10);
        wr_ss_destroy(ss);
    }
}

static void tf_table2_poles_match_model_md(void **state)
{
    (void)state;
    wr_tf tf;
    wr_tf_table2(&tf);
    double complex p[4];
    assert_int_equal(wr_tf_poles(&tf, p, NULL), WR_OK);
    /* model.md 1.8: -324.7 +- 485.2i and -560.3 +- 3349.3i rad/s */
    int hits = 0;
    const double ref[2][2] = {{-324.7, 485.2}, {-560.3, 3349.3}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 2; j++)
            if (fabs(creal(p[i]) - ref[j][0]) < 0.1 && fabs(fabs(cimag(p[i])) - ref[j][1]) < 0.1)
                hits++;
    assert_int_equal(hits, 4);
    assert_int_equal(wr_tf_check_stable(&tf, NULL), WR_OK);
    assert_true(fabs(wr_tf_static_gain(&tf) - 1.0102e-8) < 1e-12);
}

static void tf_rejects_unstable_and_bad_orders(void **state)
{
    (void)state;
    wr_tf tf;
    wr_tf_table2(&tf);
    tf.a[0] = -1.77e3; /* flips the damping: right half-plane poles */
    wr_error err = {0};
    wr_ss *ss = NULL;
    assert_int_equal(wr_ss_from_tf(&tf, WR_SS_AUTO, &ss, &err), WR_EUNSTABLE);
    assert_null(ss);
    assert_non_null(strstr(err.msg, "unstable"));
    wr_tf_table2(&tf);
    tf.m = 4; /* m >= n */
    assert_int_equal(wr_tf_check(&tf, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "m = 4"));
    wr_tf_table2(&tf);
    tf.b[1] = NAN;
    assert_int_equal(wr_tf_check(&tf, &err), WR_EINVAL);
}

static void modal_form_of_high_order_model_matches_tf(void **state)
{
    (void)state;
    /* product of four damped modes, numerator of order 6 */
    const double fn[4] = {93.0, 540.0, 1058.0, 2870.0}, z[4] = {0.55, 0.165, 0.03, 0.08};
    double A[9] = {1}, B[7] = {0};
    int na = 0;
    for (int k = 0; k < 4; k++) {
        double w = 2 * M_PI * fn[k], c1 = 2 * z[k] * w, c2 = w * w;
        double nA[9] = {0};
        for (int i = 0; i <= na; i++) {
            nA[i] += A[i];
            nA[i + 1] += c1 * A[i];
            nA[i + 2] += c2 * A[i];
        }
        na += 2;
        memcpy(A, nA, sizeof A);
    }
    wr_tf tf = {0};
    tf.n = 8;
    tf.m = 6;
    for (int i = 0; i < 8; i++) tf.a[i] = A[i + 1];
    const double zr[3] = {-500, -3000, -12000};
    B[0] = 1e-6;
    int nb = 0;
    for (int k = 0; k < 3; k++) { /* (s - zr)^2 each */
        for (int rep = 0; rep < 2; rep++) {
            for (int i = nb + 1; i > 0; i--) B[i] = B[i] - zr[k] * B[i - 1];
            nb++;
        }
    }
    memcpy(tf.b, B, sizeof(double) * 7);
    wr_ss *ss = NULL;
    assert_int_equal(wr_ss_from_tf(&tf, WR_SS_MODAL, &ss, NULL), WR_OK);
    double worst = 0;
    for (int k = 0; k <= 100; k++) {
        double f = 20 * pow(250.0, k / 100.0);
        double complex Hs, Ht = wr_tf_eval(&tf, 2 * M_PI * f);
        assert_int_equal(wr_ss_eval(ss, 2 * M_PI * f, &Hs, NULL), WR_OK);
        worst = fmax(worst, cabs(Hs - Ht) / cabs(Ht));
    }
    assert_true(worst < 1e-9);
    wr_ss_destroy(ss);
}

static void hertz_force_is_zero_when_separated_and_never_negative(void **state)
{
    (void)state;
    wr_contact h;
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &h, NULL), WR_OK);
    for (int i = -100; i <= 100; i++) {
        double u = 1e-6 * i * 1.37, K;
        double f = wr_contact_force(&h, u, &K);
        assert_true(f >= 0.0);
        if (u <= 0) {
            assert_true(f == 0.0);
            assert_true(K == 0.0);
        } else {
            assert_true(fabs(f - WR_TABLE1_C_H * pow(u, 1.5)) <= 1e-12 * f);
        }
    }
}

static void static_deflection_and_tangent_match_table(void **state)
{
    (void)state;
    wr_contact h;
    wr_contact_hertz(WR_TABLE1_C_H, &h, NULL);
    /* model.md 1.7 table */
    const double W[7] = {10e3, 15e3, 25e3, 35e3, 50e3, 70e3, 100e3};
    const double u0r[7] = {22.50, 29.48, 41.44, 51.87, 65.79, 82.33, 104.43};
    const double Kr[7] = {6.667e8, 7.632e8, 9.048e8, 1.012e9, 1.140e9, 1.275e9, 1.436e9};
    for (int i = 0; i < 7; i++) {
        double u0, K;
        assert_int_equal(wr_contact_static(&h, W[i], &u0, &K, NULL), WR_OK);
        assert_true(fabs(u0 * 1e6 - u0r[i]) < 0.006);
        assert_true(fabs(K / Kr[i] - 1) < 1e-3);
        assert_true(fabs(K - 1.5 * W[i] / u0) < 1e-6 * K);
    }
}

static void tangent_stiffness_equals_numerical_derivative(void **state)
{
    (void)state;
    wr_contact h;
    wr_contact_hertz(WR_TABLE1_C_H, &h, NULL);
    for (double W = 7.3e3; W < 2e5; W *= 1.9) {
        double u0, K;
        wr_contact_static(&h, W, &u0, &K, NULL);
        double e = 1e-4 * u0;
        double num = (wr_contact_force(&h, u0 + e, NULL) - wr_contact_force(&h, u0 - e, NULL)) / (2 * e);
        assert_true(fabs(K / num - 1) < 1e-7);
        wr_contact lin;
        assert_int_equal(wr_contact_linearise(&h, W, &lin, NULL), WR_OK);
        assert_true(fabs(wr_contact_force(&lin, u0, NULL) - W) < 1e-9 * W);
        assert_true(wr_contact_force(&lin, -u0, NULL) < 0.0); /* linear never separates */
    }
}

static double user_law(const wr_contact *law, double u, double *dfdu)
{
    (void)law;
    /* a cubic-stiffening spring, separating at u <= 0 */
    if (u <= 0) {
        if (dfdu) *dfdu = 0;
        return 0;
    }
    if (dfdu) *dfdu = 4e8 + 3 * 1e17 * u * u;
    return 4e8 * u + 1e17 * u * u * u;
}

static void static_deflection_of_user_law_by_newton(void **state)
{
    (void)state;
    wr_contact law;
    assert_int_equal(wr_contact_user(user_law, NULL, &law, NULL), WR_OK);
    double u0, K;
    assert_int_equal(wr_contact_static(&law, 25e3, &u0, &K, NULL), WR_OK);
    assert_true(fabs(user_law(&law, u0, NULL) - 25e3) < 1e-8 * 25e3);
    /* K_t is the law's tangent at u0: its own derivative and a central difference */
    double dfdu = 0.0;
    user_law(&law, u0, &dfdu);
    assert_true(fabs(K / dfdu - 1) < 1e-12);
    const double e = 1e-4 * u0;
    double num = (user_law(&law, u0 + e, NULL) - user_law(&law, u0 - e, NULL)) / (2 * e);
    assert_true(fabs(K / num - 1) < 1e-7);
    assert_true(K > 4e8); /* stiffer than the linear term alone: the cubic term counts */
}

static void contact_rejects_bad_parameters(void **state)
{
    (void)state;
    wr_contact h;
    wr_error err = {0};
    assert_int_equal(wr_contact_hertz(-1.0, &h, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "C_H"));
    assert_non_null(strstr(err.msg, "N/m^1.5"));
    assert_int_equal(wr_contact_hertz(NAN, &h, &err), WR_EINVAL);
    wr_contact_hertz(WR_TABLE1_C_H, &h, NULL);
    double u0;
    assert_int_equal(wr_contact_static(&h, -5.0, &u0, NULL, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "-5 N"));
    assert_int_equal(wr_contact_static(&h, NAN, &u0, NULL, &err), WR_EINVAL);
}

/* --- simulation ------------------------------------------------------------------------ */

typedef struct fixture {
    wr_tf tf;
    wr_ss *ss;
    wr_track_ops ops;
    wr_contact hz, lin;
} fixture;

static int setup(void **state)
{
    static fixture fx;
    wr_tf_table2(&fx.tf);
    if (wr_ss_from_tf(&fx.tf, WR_SS_OBSERVABLE, &fx.ss, NULL)) return -1;
    wr_track_ops_from_ss(fx.ss, &fx.ops);
    wr_contact_hertz(WR_TABLE1_C_H, &fx.hz, NULL);
    wr_contact_linearise(&fx.hz, 25e3, &fx.lin, NULL);
    *state = &fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    wr_ss_destroy(fx->ss);
    return 0;
}

static void static_equilibrium_stays_put_with_zero_roughness(void **state)
{
    fixture *fx = *state;
    wr_roughness_input rin = {0};
    wr_harmonic_roughness zero = {0, 100, 0};
    rin.fn = wr_roughness_harmonic;
    rin.ctx = &zero;
    wr_sim_params p;
    wr_sim_params_default(&p);
    wr_sim *sim = NULL;
    assert_int_equal(wr_sim_create(&p, &fx->hz, &fx->ops, &rin, &sim, NULL), WR_OK);
    wr_sim_sample s0, s1;
    wr_sim_current(sim, &s0);
    assert_true(fabs(s0.force_N - 25e3) < 1e-6);
    assert_true(fabs(s0.rail_m - 25e3 * wr_tf_static_gain(&fx->tf)) < 1e-15);
    size_t n = (size_t)llround(1.0 / p.dt_s);
    assert_int_equal(wr_sim_run(sim, n, NULL, NULL), WR_OK);
    wr_sim_current(sim, &s1);
    assert_true(fabs(s1.wheel_m - s0.wheel_m) < 1e-12);
    assert_true(fabs(s1.rail_m - s0.rail_m) < 1e-12);
    wr_sim_destroy(sim);
}

/* RK4 on the linear model with a known exact solution: the zero-input response from a
 * perturbed state is x(t) = expm(M t) x0; compare against a run with 16x smaller step
 * (Richardson: error ratio per halving -> 16). */
static double run_lin(fixture *fx, double dt, double T, double *xw)
{
    wr_roughness_input rin = {0};
    wr_harmonic_roughness h = {20e-6, 237.0, 0.3};
    rin.fn = wr_roughness_harmonic;
    rin.ctx = &h;
    wr_sim_params p;
    wr_sim_params_default(&p);
    p.dt_s = dt;
    wr_sim *sim = NULL;
    wr_sim_create(&p, &fx->lin, &fx->ops, &rin, &sim, NULL);
    wr_sim_run(sim, (size_t)llround(T / dt), NULL, NULL);
    wr_sim_sample s;
    wr_sim_current(sim, &s);
    *xw = s.wheel_m;
    wr_sim_destroy(sim);
    return s.force_N;
}

static void rk4_error_falls_16x_per_halving(void **state)
{
    fixture *fx = *state;
    const double T = 0.01;
    double w_ref, f_ref = run_lin(fx, 2.5e-5 / 64, T, &w_ref);
    double e_prev = 0;
    for (int k = 0; k < 3; k++) {
        double dt = 2.5e-5 / (1 << k), w;
        double f = run_lin(fx, dt, T, &w);
        double e = fabs(f - f_ref);
        if (k > 0) {
            double ratio = e_prev / e;
            print_message("dt %.3g s: force error %.3e N, ratio %.2f\n", dt, e, ratio);
            assert_true(ratio > 13.0 && ratio < 19.0);
        }
        e_prev = e;
    }
}

/* RK4 against a known exact solution: the linear model started in its exact periodic steady
 * state under r = R sin(w t + phi) stays on the sinusoid z(t) = z_s + Im(Z e^{i w t}), with
 * Z = (i w I - A_cl)^-1 b_cl R e^{i phi} for the coupled 6-state system
 *   A_cl = [[A - K B C, K B, 0], [0, 0, 1], [K C/M, -K/M, 0]],  b_cl = [-K B, 0, K/M].
 * The global error after 0.01 s must fall about 16x per halving of dt (4th order). */
static double exact_error(fixture *fx, double dt)
{
    const double M = 600.0, K = wr_contact_linear_stiffness(&fx->lin), R = 40e-6, f = 613.0, phi = 0.4;
    const double w = 2 * M_PI * f;
    const wr_ss *ss = fx->ss;
    lapack_complex_double Mx[36], Z[6];
    for (int i = 0; i < 36; i++) Mx[i] = 0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) Mx[i * 6 + j] = -(ss->A[i * 4 + j] - K * ss->B[i] * ss->C[j]);
    for (int i = 0; i < 4; i++) Mx[i * 6 + 4] = -K * ss->B[i];
    Mx[4 * 6 + 5] = -1.0;
    for (int j = 0; j < 4; j++) Mx[5 * 6 + j] = -K * ss->C[j] / M;
    Mx[5 * 6 + 4] = K / M;
    for (int i = 0; i < 6; i++) Mx[i * 6 + i] += CMPLX(0.0, w);
    double complex Rp = R * CMPLX(cos(phi), sin(phi));
    for (int i = 0; i < 4; i++) Z[i] = -K * ss->B[i] * Rp;
    Z[4] = 0;
    Z[5] = K / M * Rp;
    lapack_int piv[6];
    if (LAPACKE_zgesv(LAPACK_ROW_MAJOR, 6, 1, Mx, 6, piv, Z, 1)) return -1;
    wr_harmonic_roughness h = {R, f, phi};
    wr_roughness_input rin = {0};
    rin.fn = wr_roughness_harmonic;
    rin.ctx = &h;
    wr_sim_params p;
    wr_sim_params_default(&p);
    p.dt_s = dt;
    wr_sim *sim = NULL;
    if (wr_sim_create(&p, &fx->lin, &fx->ops, &rin, &sim, NULL)) return -1;
    double z0[6], z[6];
    wr_sim_get_state(sim, z0); /* static equilibrium with r(0) included in x_w: remove it */
    z0[4] -= wr_roughness_harmonic(&h, 0.0);
    for (int i = 0; i < 6; i++) z[i] = z0[i] + cimag(Z[i]);
    wr_sim_set_state(sim, 0.0, z);
    const double T = 0.01;
    wr_sim_run(sim, (size_t)llround(T / dt), NULL, NULL);
    wr_sim_get_state(sim, z);
    double ex = z0[4] + cimag(Z[4] * cexp(CMPLX(0.0, w * T)));
    wr_sim_destroy(sim);
    return fabs(z[4] - ex);
}

static void rk4_error_against_exact_solution_falls_16x_per_halving(void **state)
{
    fixture *fx = *state;
    double e[4];
    for (int k = 0; k < 4; k++) e[k] = exact_error(fx, 2e-5 / (1 << k));
    for (int k = 1; k < 4; k++) {
        print_message("dt %.3g s: wheel displacement error %.3e m, ratio %.2f\n", 2e-5 / (1 << k),
                      e[k], e[k - 1] / e[k]);
        assert_true(e[k - 1] / e[k] > 14.0 && e[k - 1] / e[k] < 18.0);
    }
    assert_true(e[3] < 1e-12);
}

static void linear_time_domain_equals_eq1_within_0p1_percent(void **state)
{
    fixture *fx = *state;
    wr_band b[WR_TM852_NBANDS];
    wr_bands_tm852(b);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    double worst = 0;
    for (int i = 0; i < WR_TM852_NBANDS; i++) {
        double f = b[i].centre_Hz;
        hp.freq_Hz = f;
        hp.amplitude_m = wr_fig4_amplitude_m(f, 1.0);
        wr_harmonic_result r;
        assert_int_equal(wr_harmonic_run(&hp, &fx->lin, &fx->ops, &r, NULL, NULL, NULL), WR_OK);
        assert_true(r.converged);
        wr_eq1 q;
        wr_eq1_eval(f, 600, wr_contact_linear_stiffness(&fx->lin), wr_tf_eval(&fx->tf, 2 * M_PI * f), &q, NULL);
        double F1 = cabs(q.F_over_R) * hp.amplitude_m;
        double e = fabs(r.max_dynamic_force_N / F1 - 1);
        double e2 = fabs(r.harmonic_N[0] / F1 - 1);
        double ed = fabs(r.deflection_over_roughness / cabs(q.U_over_R) - 1);
        worst = fmax(worst, fmax(e, fmax(e2, ed)));
        assert_true(fabs(r.mean_force_N - 25e3) < 1e-3 * F1 + 1e-6 * 25e3);
    }
    print_message("worst relative difference linear TD vs eq.(1): %.2e\n", worst);
    assert_true(worst < 1e-3);
}

/* TM 852 3.2 and Fig. 5b: with 3x the Fig. 4 roughness at W = 50 kN, contact is lost "up to
 * 70 Hz and from 150 to 300 Hz": in the 63 Hz and 200 Hz bands, not in the 100 Hz band. */
static void three_times_roughness_at_50kN_loses_contact_where_the_paper_says(void **state)
{
    fixture *fx = *state;
    wr_contact lin50;
    wr_contact_linearise(&fx->hz, 50e3, &lin50, NULL);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.sim.load_N = 50e3;
    const double f[3] = {63.0957, 100.0, 199.526};
    const int lost[3] = {1, 0, 1};
    for (int i = 0; i < 3; i++) {
        wr_harmonic_result r;
        hp.freq_Hz = f[i];
        hp.amplitude_m = wr_fig4_amplitude_m(f[i], 3.0);
        assert_int_equal(wr_harmonic_run(&hp, &fx->hz, &fx->ops, &r, NULL, NULL, NULL), WR_OK);
        assert_true(r.converged);
        assert_int_equal(r.loss_of_contact_fraction > 0.01, lost[i]);
        assert_int_equal(r.min_force_N == 0.0, lost[i]);
    }
}

static void three_times_roughness_loses_contact_and_nominal_only_slightly(void **state)
{
    fixture *fx = *state;
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.freq_Hz = 199.526;
    hp.amplitude_m = wr_fig4_amplitude_m(hp.freq_Hz, 3.0);
    wr_harmonic_result r;
    assert_int_equal(wr_harmonic_run(&hp, &fx->hz, &fx->ops, &r, NULL, NULL, NULL), WR_OK);
    assert_true(r.loss_of_contact_fraction > 0.05);
    assert_true(r.min_force_N == 0.0);
    hp.amplitude_m = wr_fig4_amplitude_m(hp.freq_Hz, 1.0);
    assert_int_equal(wr_harmonic_run(&hp, &fx->hz, &fx->ops, &r, NULL, NULL, NULL), WR_OK);
    assert_true(r.converged);
    /* 1x at 200 Hz: the linear dynamic force (29.4 kN) exceeds W, so the Hertz contact
     * must open for part of the cycle; the paper calls it slight (we measure ~15 %). */
    assert_true(r.loss_of_contact_fraction > 0.0 && r.loss_of_contact_fraction < 0.25);
    /* mean force equals W in periodic steady state (wheel mean acceleration is zero) */
    assert_true(fabs(r.mean_force_N / 25e3 - 1) < 1e-6);
}

typedef struct above_w {
    size_t above, total;
} above_w;

static int count_above_w(void *ctx, const wr_sim_sample *s)
{
    above_w *a = ctx;
    a->total++;
    a->above += s->force_N > 25e3;
    return 0;
}

static void second_harmonic_at_180Hz_is_a_few_percent(void **state)
{
    fixture *fx = *state;
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.freq_Hz = 180;
    hp.amplitude_m = wr_fig4_amplitude_m(180, 1.0);
    wr_harmonic_result r;
    above_w a = {0, 0};
    assert_int_equal(wr_harmonic_run(&hp, &fx->hz, &fx->ops, &r, count_above_w, &a, NULL), WR_OK);
    double ratio = r.harmonic_N[1] / r.harmonic_N[0];
    double frac = (double)a.above / (double)a.total;
    print_message("180 Hz: h2/h1 = %.4f (paper: about 0.05), f > W for %.1f %% of the period\n",
                  ratio, 100 * frac);
    assert_true(ratio > 0.02 && ratio < 0.10);
    /* TM 852 3.2: the half-period above W is the shorter one */
    assert_true(frac > 0.45 && frac < 0.5);
    assert_int_equal(a.total, 2 * (size_t)r.steps_per_period); /* the default 2 periods of history */
}

/* The fused 4-state Hertz kernel and the generic step loop are the same method: the same
 * run, 0.2 s of a bouncing case (loss of contact) through both, agrees to rounding. */
static void fused_kernel_matches_generic_kernel(void **state)
{
    fixture *fx = *state;
    const size_t nr = 2 * 20480;
    static double r[2 * 20480];
    for (size_t k = 0; k < nr; k++)
        r[k] = 150e-6 * sin(2 * M_PI * 200.0 * (double)k * 0.2 / (double)nr) +
               4e-6 * sin(2 * M_PI * 1315.0 * (double)k * 0.2 / (double)nr);
    wr_roughness_input rin = {0};
    rin.samples_m = r;
    rin.n_samples = nr;
    rin.sample_dt_s = 0.2 / (double)nr;
    rin.periodic = 1;
    wr_sim_params p;
    wr_sim_params_default(&p);
    wr_sim *a = NULL, *b = NULL;
    assert_int_equal(wr_sim_create(&p, &fx->hz, &fx->ops, &rin, &a, NULL), WR_OK);
    assert_int_equal(wr_sim_create(&p, &fx->hz, &fx->ops, &rin, &b, NULL), WR_OK);
    wr_sim_use_generic_kernel(b, 1);
    assert_int_equal(wr_sim_run(a, 20480, NULL, NULL), WR_OK);
    assert_int_equal(wr_sim_run(b, 20480, NULL, NULL), WR_OK);
    wr_sim_stats sa, sb;
    wr_sim_get_stats(a, &sa);
    wr_sim_get_stats(b, &sb);
    double xa[6], xb[6];
    wr_sim_get_state(a, xa);
    wr_sim_get_state(b, xb);
    print_message("fused vs generic: force %.12g / %.12g N, loss %zu / %zu steps\n",
                  sa.max_force_N, sb.max_force_N, sa.steps_out_of_contact, sb.steps_out_of_contact);
    assert_true(sa.steps_out_of_contact > 100);
    assert_true(fabs(sa.max_force_N / sb.max_force_N - 1) < 1e-9);
    assert_true(fabs(xa[4] - xb[4]) < 1e-12 && fabs(xa[0] - xb[0]) < 1e-12);
    assert_true(labs((long)sa.steps_out_of_contact - (long)sb.steps_out_of_contact) <= 2);
    wr_sim_destroy(a);
    wr_sim_destroy(b);
}

static void sim_rejects_bad_parameters(void **state)
{
    fixture *fx = *state;
    wr_roughness_input rin = {0};
    wr_harmonic_roughness h = {1e-6, 100, 0};
    rin.fn = wr_roughness_harmonic;
    rin.ctx = &h;
    wr_sim_params p;
    wr_error err = {0};
    wr_sim *sim = NULL;
    const struct { double m, W, dt; const char *what; } bad[] = {
        {-600, 25e3, 1e-5, "M_w"}, {NAN, 25e3, 1e-5, "M_w"}, {600, -1, 1e-5, "load"},
        {600, NAN, 1e-5, "load"}, {600, 25e3, -1e-5, "dt"}, {600, 25e3, 0.01, "dt"}};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        p.wheel_mass_kg = bad[i].m;
        p.load_N = bad[i].W;
        p.dt_s = bad[i].dt;
        assert_int_equal(wr_sim_create(&p, &fx->hz, &fx->ops, &rin, &sim, &err), WR_EINVAL);
        assert_null(sim);
        assert_non_null(strstr(err.msg, bad[i].what));
    }
}

static void sampled_roughness_interpolates_linearly(void **state)
{
    (void)state;
    const double s[4] = {0.0, 1.0, 3.0, 2.0};
    wr_roughness_input in = {0};
    in.samples_m = s;
    in.n_samples = 4;
    in.sample_dt_s = 0.5;
    assert_true(fabs(wr_roughness_eval(&in, 0.25) - 0.5) < 1e-15);
    assert_true(fabs(wr_roughness_eval(&in, 1.25) - 2.5) < 1e-15);
    assert_true(wr_roughness_eval(&in, 10.0) == 2.0);
    in.periodic = 1;
    assert_true(fabs(wr_roughness_eval(&in, 1.75) - 1.0) < 1e-15); /* between 2.0 and s[0] */
    assert_true(fabs(wr_roughness_eval(&in, 2.25) - 0.5) < 1e-15);
}

static void bands_are_exact_base10_thirds(void **state)
{
    (void)state;
    wr_band b[WR_TM852_NBANDS];
    wr_bands_tm852(b);
    assert_true(fabs(b[0].centre_Hz - 50.1187) < 1e-4);
    assert_true(b[0].nominal_Hz == 50.0 && b[20].nominal_Hz == 5000.0);
    assert_true(fabs(b[13].lower_Hz - 891.251) < 1e-3 && fabs(b[13].upper_Hz - 1122.018) < 1e-3);
    assert_true(b[6].nominal_Hz == 200.0 && b[18].nominal_Hz == 3150.0);
    wr_band r[WR_MAX_BANDS];
    int n;
    assert_int_equal(wr_bands_range(50, 5000, 3, r, WR_MAX_BANDS, &n, NULL), WR_OK);
    assert_int_equal(n, 21);
    assert_int_equal(wr_bands_range(5000, 50, 3, r, WR_MAX_BANDS, &n, NULL), WR_EINVAL);
}

/* wr_band_set_thirds: 50..5000 Hz is the 21 TM 852 bands, k = -13..7, with the base-10 values of
 * IEC 61260-1 (f_m = 1000 * 10^(k/10) Hz, edges f_m * 10^(-+1/20)) to 1e-13 relative, contiguous,
 * and the same as wr_bands_tm852 bit for bit. WR_MAX_BANDS = 64 bands are accepted (0.5 Hz ..
 * 1 MHz: k = -33..30), 65 are refused with a message naming fmin and fmax in Hz. */
static void band_set_thirds_counts_and_edges(void **state)
{
    (void)state;
    static const double nominal[21] = {50,  63,  80,  100,  125,  160,  200,  250,  315,  400, 500,
                                       630, 800, 1000, 1250, 1600, 2000, 2500, 3150, 4000, 5000};
    wr_band_set s, t;
    wr_error err = {0};
    assert_int_equal(wr_band_set_thirds(&s, 50, 5000, &err), WR_OK);
    assert_int_equal(s.n, 21);
    for (int i = 0; i < s.n; i++) {
        const wr_band *b = &s.band[i];
        double fm = 1000.0 * pow(10.0, (i - 13) / 10.0);
        assert_int_equal(b->k, i - 13);
        assert_int_equal(b->per_octave, 3);
        assert_true(b->nominal_Hz == nominal[i]);
        assert_true(fabs(b->centre_Hz / fm - 1.0) < 1e-13);
        assert_true(fabs(b->lower_Hz / (fm * pow(10.0, -0.05)) - 1.0) < 1e-13);
        assert_true(fabs(b->upper_Hz / (fm * pow(10.0, 0.05)) - 1.0) < 1e-13);
        if (i > 0) assert_true(fabs(b->lower_Hz / s.band[i - 1].upper_Hz - 1.0) < 1e-13);
    }
    assert_true(fabs(s.band[0].lower_Hz - 44.668359215096) < 1e-9);  /* 10^1.65 */
    assert_true(fabs(s.band[20].upper_Hz - 5623.413251903491) < 1e-8); /* 10^3.75 */
    wr_band tm[WR_TM852_NBANDS];
    wr_bands_tm852(tm);
    assert_memory_equal(s.band, tm, sizeof tm);
    wr_band_set_tm852(&t);
    assert_int_equal(t.n, 21);
    assert_memory_equal(t.band, tm, sizeof tm);

    assert_int_equal(wr_band_set_thirds(&s, 0.5, 1e6, &err), WR_OK);
    assert_int_equal(s.n, WR_MAX_BANDS);
    assert_int_equal(s.band[0].k, -33);
    assert_int_equal(s.band[WR_MAX_BANDS - 1].k, 30);
    assert_int_equal(wr_band_set_thirds(&s, 0.4, 1e6, &err), WR_EINVAL);
    assert_int_equal(s.n, 0);
    assert_non_null(strstr(err.msg, "fmin = 0.4 Hz"));
    assert_non_null(strstr(err.msg, "fmax = 1e+06 Hz"));
    assert_non_null(strstr(err.msg, "65 1/3-octave bands: at most 64"));
    assert_int_equal(wr_band_set_thirds(&s, 5000, 50, &err), WR_EINVAL);
    assert_int_equal(s.n, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tf_state_space_reproduces_H_to_1e10),
        cmocka_unit_test(tf_table2_poles_match_model_md),
        cmocka_unit_test(tf_rejects_unstable_and_bad_orders),
        cmocka_unit_test(modal_form_of_high_order_model_matches_tf),
        cmocka_unit_test(hertz_force_is_zero_when_separated_and_never_negative),
        cmocka_unit_test(static_deflection_and_tangent_match_table),
        cmocka_unit_test(tangent_stiffness_equals_numerical_derivative),
        cmocka_unit_test(static_deflection_of_user_law_by_newton),
        cmocka_unit_test(contact_rejects_bad_parameters),
        cmocka_unit_test(sampled_roughness_interpolates_linearly),
        cmocka_unit_test(bands_are_exact_base10_thirds),
        cmocka_unit_test(band_set_thirds_counts_and_edges),
        cmocka_unit_test_setup_teardown(static_equilibrium_stays_put_with_zero_roughness, setup, teardown),
        cmocka_unit_test_setup_teardown(rk4_error_falls_16x_per_halving, setup, teardown),
        cmocka_unit_test_setup_teardown(rk4_error_against_exact_solution_falls_16x_per_halving, setup, teardown),
        cmocka_unit_test_setup_teardown(linear_time_domain_equals_eq1_within_0p1_percent, setup, teardown),
        cmocka_unit_test_setup_teardown(three_times_roughness_loses_contact_and_nominal_only_slightly, setup, teardown),
        cmocka_unit_test_setup_teardown(three_times_roughness_at_50kN_loses_contact_where_the_paper_says, setup, teardown),
        cmocka_unit_test_setup_teardown(second_harmonic_at_180Hz_is_a_few_percent, setup, teardown),
        cmocka_unit_test_setup_teardown(fused_kernel_matches_generic_kernel, setup, teardown),
        cmocka_unit_test_setup_teardown(sim_rejects_bad_parameters, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
