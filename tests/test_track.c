/*
 * Track receptance models (src/track): analytic limits, cross-checks between methods, the
 * model.md 2.6 / 3.4 reference numbers, the generic model, the CSV loader and every
 * validation path. Tolerances are stated at each assertion.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "track/track_internal.h"
#include "wrsim.h"

#define TWO_PI 6.283185307179586476925286766559

static double rel(double complex a, double complex b) { return cabs(a - b) / cabs(b); }

/* Location of the extremum of |alpha| of a model over [f0, f1] at step df (Hz). */
static double scan(const wr_track_model *tm, double f0, double f1, double df, int want_max,
                   double *value)
{
    double best_f = f0, best = want_max ? -1.0 : HUGE_VAL;
    for (double f = f0; f <= f1 + 1e-9; f += df) {
        double complex a;
        assert_int_equal(wr_track_receptance(tm, f, &a, NULL), WR_OK);
        double v = cabs(a);
        if (want_max ? v > best : v < best) {
            best = v;
            best_f = f;
        }
    }
    *value = best;
    return best_f;
}

static void euler_bernoulli_static_limit_is_1_over_8EIbeta3(void **state)
{
    (void)state;
    wr_track_continuous tc;
    wr_track_continuous_default(&tc);
    tc.rail.beam = WR_BEAM_EULER_BERNOULLI;
    tc.rail.eta = 0.0;
    tc.foundation.eta_pad = tc.foundation.eta_ballast = 0.0;
    double EI = tc.rail.E_Pa * tc.rail.I_m4;
    for (int layers = 1; layers <= 2; layers++) {
        tc.foundation.layers = layers;
        double kp = tc.foundation.k_pad_N_m2, kb = tc.foundation.k_ballast_N_m2;
        double s = layers == 1 ? kp : kp * kb / (kp + kb);
        double beta = pow(s / (4.0 * EI), 0.25);
        double complex a;
        assert_int_equal(wr_track_continuous_receptance(&tc, 0.0, 0.0, &a, NULL), WR_OK);
        double exact = 1.0 / (8.0 * EI * beta * beta * beta);
        assert_true(fabs(creal(a) - exact) < 1e-12 * exact); /* machine precision */
        assert_true(fabs(cimag(a)) < 1e-12 * exact);
        /* The deflection shape e^{-beta x}(cos + sin) of the static beam on elastic
         * foundation, at x = 1.37 m. */
        double x = 1.37;
        assert_int_equal(wr_track_continuous_receptance(&tc, x, 0.0, &a, NULL), WR_OK);
        double shape = exp(-beta * x) * (cos(beta * x) + sin(beta * x));
        assert_true(fabs(creal(a) - exact * shape) < 1e-12 * exact);
    }
}

static void timoshenko_tends_to_euler_bernoulli_for_stiff_shear_no_rotary_inertia(void **st)
{
    (void)st;
    wr_rail rail;
    wr_rail_default(&rail);
    wr_beam_coef t, e;
    wr_beam_coef_from_rail(&rail, &t);
    e = t;
    e.timoshenko = 0;
    t.kGA *= 1e8;
    t.rhoI = 0.0;
    wr_foundation fdn;
    wr_foundation_default(&fdn);
    const double f[] = {30.0, 548.8, 2385.0, 5000.0};
    for (int i = 0; i < 4; i++) {
        double complex s = wr_foundation_stiffness(&fdn, f[i]);
        wr_rail_waves wt, we;
        assert_int_equal(wr_rail_waves_compute(&t, TWO_PI * f[i], s, &wt, NULL), WR_OK);
        assert_int_equal(wr_rail_waves_compute(&e, TWO_PI * f[i], s, &we, NULL), WR_OK);
        for (double x = 0.0; x < 2.0; x += 0.45) {
            double complex at = wr_rail_waves_eval(&wt, x), ae = wr_rail_waves_eval(&we, x);
            assert_true(rel(at, ae) < 1e-6); /* O(EI k^2 / kGA) = O(1e-8) */
        }
    }
}

static void continuous_table1_track_matches_model_md_2_6(void **st)
{
    (void)st;
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    double complex a0;
    assert_int_equal(wr_track_receptance(&tm, 0.0, &a0, NULL), WR_OK);
    /* model.md 2.6: 6.59e-9 - 3.62e-9i m/N (3 digits) */
    assert_true(fabs(creal(a0) - 6.59e-9) < 0.01e-9 && fabs(cimag(a0) + 3.62e-9) < 0.01e-9);
    double v;
    double f1 = scan(&tm, 60.0, 100.0, 0.1, 1, &v);
    assert_true(fabs(f1 - 75.7) <= 0.3);         /* measured 75.7 Hz */
    assert_true(fabs(v - 9.10e-9) < 0.02e-9);    /* measured 9.101e-9 m/N */
    double f2 = scan(&tm, 500.0, 600.0, 0.1, 1, &v);
    assert_true(fabs(f2 - 548.8) <= 0.5);        /* measured 548.8 Hz */
    assert_true(fabs(v - 4.20e-9) < 0.02e-9);
    double fmin = scan(&tm, 200.0, 320.0, 0.5, 0, &v);
    assert_true(fabs(fmin - 258.0) <= 2.0);      /* measured 258 Hz, 1.078e-9 m/N */
    assert_true(fabs(v - 1.08e-9) < 0.02e-9);
    /* Euler-Bernoulli peaks at 76.7 and 552 Hz (model.md 2.6). */
    tm.continuous.rail.beam = WR_BEAM_EULER_BERNOULLI;
    assert_true(fabs(scan(&tm, 60.0, 100.0, 0.1, 1, &v) - 76.7) <= 0.3);
    assert_true(fabs(scan(&tm, 500.0, 600.0, 0.5, 1, &v) - 552.0) <= 1.0);
}

static void continuous_transfer_receptance_is_even_and_decays(void **st)
{
    (void)st;
    wr_track_continuous tc;
    wr_track_continuous_default(&tc);
    double complex ap, am, a0, afar;
    assert_int_equal(wr_track_continuous_receptance(&tc, 0.83, 1000.0, &ap, NULL), WR_OK);
    assert_int_equal(wr_track_continuous_receptance(&tc, -0.83, 1000.0, &am, NULL), WR_OK);
    assert_int_equal(wr_track_continuous_receptance(&tc, 0.0, 1000.0, &a0, NULL), WR_OK);
    assert_int_equal(wr_track_continuous_receptance(&tc, 40.0, 1000.0, &afar, NULL), WR_OK);
    assert_true(cabs(ap - am) == 0.0);
    assert_true(cabs(afar) < 0.2 * cabs(a0)); /* decay ~ exp(-eta k x / 4) with eta_r, pads */
    assert_true(cabs(ap) < cabs(a0));
}

/* Method A with 2 n_half + 1 supports of the discrete track td, centred on x = 0. */
static wr_finite_track *finite_like(const wr_track_discrete *td, int n_half)
{
    double x[401];
    assert_true(n_half <= 200);
    assert_int_equal(wr_finite_track_regular(n_half, td->d_m, x, NULL), WR_OK);
    wr_finite_track_params fp;
    memset(&fp, 0, sizeof fp);
    fp.rail = td->rail;
    fp.n_supports = 2 * n_half + 1;
    fp.x_m = x;
    fp.support = td->support;
    wr_finite_track *ft = NULL;
    assert_int_equal(wr_finite_track_create(&fp, &ft, NULL), WR_OK);
    return ft;
}

static void discrete_methods_A_and_B_agree(void **st)
{
    (void)st;
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    wr_finite_track *ft = finite_like(&td, 100);
    const double f[] = {50.0, 75.0, 160.0, 525.0, 1060.0, 1095.0, 2000.0, 3000.0};
    const double xf[] = {0.0, 0.3, 0.137};
    double worst = 0.0;
    for (int i = 0; i < 8; i++) {
        for (int j = 0; j < 3; j++) {
            double complex a, b;
            assert_int_equal(wr_track_discrete_receptance(&td, xf[j], f[i], &b, NULL, NULL),
                             WR_OK);
            assert_int_equal(wr_finite_track_receptance(ft, xf[j], xf[j], f[i], &a, NULL), WR_OK);
            worst = fmax(worst, rel(a, b));
        }
    }
    print_message("method A (201 supports) vs B: worst relative difference %.2e\n", worst);
    assert_true(worst < 1e-4); /* measured 1.3e-5: truncation of method A at N = 100 */
    wr_finite_track_destroy(ft);
    wr_finite_track_destroy(NULL);
}

static void discrete_quadrature_adapts_and_converges(void **st)
{
    (void)st;
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    double complex a, b;
    int q50 = 0, q3k = 0;
    assert_int_equal(wr_track_discrete_receptance(&td, 0.3, 50.0, &a, &q50, NULL), WR_OK);
    assert_int_equal(wr_track_discrete_receptance(&td, 0.3, 3000.0, &a, &q3k, NULL), WR_OK);
    /* With the free-rail poles subtracted the integrand is smooth: a few hundred points
     * (before subtraction 65 537 were needed at 50 Hz). */
    print_message("trapezoid points: %d at 50 Hz, %d at 3 kHz\n", q50, q3k);
    assert_true(q50 >= 257 && q50 <= 4097);
    assert_true(q3k >= 257 && q3k <= 16385);
    td.rel_tol = 1e-6;
    assert_int_equal(wr_track_discrete_receptance(&td, 0.3, 50.0, &a, NULL, NULL), WR_OK);
    td.rel_tol = 1e-12;
    assert_int_equal(wr_track_discrete_receptance(&td, 0.3, 50.0, &b, NULL, NULL), WR_OK);
    assert_true(rel(a, b) < 1e-6);
    /* A cap too low for two agreeing doublings is an error, never a silent answer. */
    td.max_q_points = 128;
    assert_int_equal(wr_track_discrete_receptance(&td, 0.3, 50.0, &a, NULL, NULL), WR_ECONVERGE);
    /* Undamped rail and supports: the Bloch wave propagates without decay and the integral
     * has a pole on the axis; reported as not converged, never as a number. */
    wr_track_discrete_default(&td);
    td.rail.eta = td.support.eta_pad = td.support.eta_ballast = 0.0;
    assert_int_equal(wr_track_discrete_receptance(&td, 0.3, 87.0, &a, NULL, NULL), WR_ECONVERGE);
}

/* Issue 8: a lossless rail (eta_r = 0) on damped supports failed "quadrature not converged"
 * (the free-rail poles lie on the integration path). It must converge, agree with method A
 * (whose truncation error falls as supports are added: measured 4.9e-2, 2.8e-3, 9.0e-6 at
 * 101, 201, 401 supports, 20-2000 Hz) and be the limit of a small rail loss factor. */
static void discrete_lossless_rail_converges_and_matches_method_A(void **st)
{
    (void)st;
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    td.rail.eta = 0.0;
    wr_finite_track *ft = finite_like(&td, 200);
    const double f[] = {20.0, 75.0, 300.0, 525.0, 1012.25, 1100.0, 1500.0, 2000.0};
    const double xf[] = {0.0, 0.3, 0.137};
    double worst = 0.0, worst_eta = 0.0;
    for (int i = 0; i < 8; i++) {
        for (int j = 0; j < 3; j++) {
            double complex a, b, c;
            int q = 0;
            td.rail.eta = 0.0;
            assert_int_equal(wr_track_discrete_receptance(&td, xf[j], f[i], &b, &q, NULL), WR_OK);
            assert_true(q <= 65537);
            assert_int_equal(wr_finite_track_receptance(ft, xf[j], xf[j], f[i], &a, NULL), WR_OK);
            worst = fmax(worst, rel(a, b));
            td.rail.eta = 1e-7; /* continuity: the change is O(eta) */
            assert_int_equal(wr_track_discrete_receptance(&td, xf[j], f[i], &c, NULL, NULL), WR_OK);
            worst_eta = fmax(worst_eta, rel(c, b));
        }
    }
    print_message("lossless rail: method A (401) vs B %.2e; eta 1e-7 vs 0 %.2e\n", worst, worst_eta);
    assert_true(worst < 1e-4);  /* measured 9.0e-6 */
    assert_true(worst_eta < 2e-5); /* measured 5.0e-6, at 1100 Hz near the pinned-pinned edge */
    wr_finite_track_destroy(ft);
    /* Limiting case: without rail loss the pinned-pinned mode (nodes at the supports) is
     * undamped, a band edge at f_pp where the mid-span receptance grows as |f - f_pp|^-1/2:
     * ten times closer is sqrt(10) = 3.162 times larger (measured 3.138 above, 3.163 below). */
    td.rail.eta = 0.0;
    double fpp, r[2];
    assert_int_equal(wr_rail_pinned_pinned_Hz(&td.rail, td.d_m, &fpp, NULL), WR_OK);
    for (int side = 0; side < 2; side++) {
        double sgn = side ? 1.0 : -1.0;
        double complex a1, a2;
        assert_int_equal(wr_track_discrete_receptance(&td, 0.3, fpp + sgn * 0.1, &a1, NULL, NULL), WR_OK);
        assert_int_equal(wr_track_discrete_receptance(&td, 0.3, fpp + sgn * 0.01, &a2, NULL, NULL), WR_OK);
        r[side] = cabs(a2) / cabs(a1);
    }
    print_message("lossless band edge at %.4f Hz: ratios %.4f below, %.4f above\n", fpp, r[0], r[1]);
    assert_true(fabs(r[0] - sqrt(10.0)) < 0.03 * sqrt(10.0));
    assert_true(fabs(r[1] - sqrt(10.0)) < 0.03 * sqrt(10.0));
}

static void discrete_tends_to_continuous_as_spacing_shrinks(void **st)
{
    (void)st;
    wr_track_continuous tc;
    wr_track_continuous_default(&tc);
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    const double f[] = {75.0, 300.0, 548.8, 1000.0};
    double prev = HUGE_VAL;
    for (double d = 0.6; d > 0.03; d /= 4.0) {
        td.d_m = d;
        assert_int_equal(wr_support_from_foundation(&tc.foundation, d, &td.support, NULL), WR_OK);
        double worst = 0.0;
        for (int i = 0; i < 4; i++) {
            double complex ac, ad;
            assert_int_equal(wr_track_continuous_receptance(&tc, 0.0, f[i], &ac, NULL), WR_OK);
            assert_int_equal(wr_track_discrete_receptance(&td, 0.5 * d, f[i], &ad, NULL, NULL),
                             WR_OK);
            worst = fmax(worst, rel(ad, ac));
        }
        print_message("d = %.4f m: worst |discrete - continuous| / |continuous| = %.2e\n", d,
                      worst);
        assert_true(worst < prev);
        prev = worst;
    }
    assert_true(prev < 2e-3); /* d = 0.0375 m */
}

static void pinned_pinned_resonance_and_antiresonance_near_model_md_3_4(void **st)
{
    (void)st;
    wr_rail rail;
    wr_rail_default(&rail);
    double fpp;
    assert_int_equal(wr_rail_pinned_pinned_Hz(&rail, 0.6, &fpp, NULL), WR_OK);
    assert_true(fabs(fpp - 1058.25) < 0.1); /* model.md 3.4: 1058 Hz */
    rail.beam = WR_BEAM_EULER_BERNOULLI;
    double feb;
    assert_int_equal(wr_rail_pinned_pinned_Hz(&rail, 0.6, &feb, NULL), WR_OK);
    assert_true(fabs(feb - 1422.0) < 1.0);

    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_DISCRETE); /* mid-span */
    double v, fpk = scan(&tm, 950.0, 1200.0, 1.0, 1, &v);
    print_message("mid-span peak %.0f Hz, %.3e m/N; free-rail pinned-pinned %.1f Hz\n", fpk, v,
                  fpp);
    assert_true(fabs(fpk - fpp) < 0.01 * fpp); /* measured 1058 Hz (1 Hz grid) vs 1058.2 Hz */
    assert_true(fabs(v - 4.505e-9) < 0.02e-9); /* measured 4.505e-9 m/N at the peak */
    double complex a1060;
    assert_int_equal(wr_track_receptance(&tm, 1060.0, &a1060, NULL), WR_OK);
    assert_true(fabs(cabs(a1060) - 4.41e-9) < 0.01e-9); /* model.md 3.4 (its 5 Hz grid) */
    double f525 = scan(&tm, 450.0, 600.0, 1.0, 1, &v);
    assert_true(fabs(f525 - 525.0) <= 5.0 && fabs(v - 5.55e-9) < 0.05e-9);
    tm.x_m = 0.0; /* above a sleeper */
    double fa = scan(&tm, 1000.0, 1200.0, 1.0, 0, &v);
    print_message("above-sleeper anti-resonance %.0f Hz, %.3e m/N\n", fa, v);
    assert_true(fabs(fa - 1095.0) <= 5.0);       /* model.md 3.4: 1095 Hz, 6.6e-11 m/N */
    assert_true(fabs(v - 6.6e-11) < 0.3e-11);
}

static void finite_track_takes_irregular_spacing_and_per_sleeper_supports(void **st)
{
    (void)st;
    enum { N = 81 };
    double x[N];
    wr_support sup[N];
    wr_finite_track_params fp;
    memset(&fp, 0, sizeof fp);
    wr_rail_default(&fp.rail);
    for (int i = 0; i < N; i++) {
        x[i] = 0.6 * (i - N / 2) + 0.05 * sin(2.385 * i); /* irregular, still increasing */
        wr_support_default(&sup[i]);
    }
    fp.n_supports = N;
    fp.x_m = x;
    fp.supports = sup;
    wr_finite_track *ft = NULL, *ft2 = NULL;
    assert_int_equal(wr_finite_track_create(&fp, &ft, NULL), WR_OK);
    /* per-sleeper array of identical supports == the shared support */
    fp.supports = NULL;
    wr_support_default(&fp.support);
    assert_int_equal(wr_finite_track_create(&fp, &ft2, NULL), WR_OK);
    double complex a1, a2, t12, t21;
    assert_int_equal(wr_finite_track_receptance(ft, 0.1, 0.1, 300.0, &a1, NULL), WR_OK);
    assert_int_equal(wr_finite_track_receptance(ft2, 0.1, 0.1, 300.0, &a2, NULL), WR_OK);
    assert_true(rel(a1, a2) < 1e-12);
    /* reciprocity: alpha(x1, x2) = alpha(x2, x1) */
    assert_int_equal(wr_finite_track_receptance(ft, 0.1, 1.9, 300.0, &t12, NULL), WR_OK);
    assert_int_equal(wr_finite_track_receptance(ft, 1.9, 0.1, 300.0, &t21, NULL), WR_OK);
    assert_true(rel(t12, t21) < 1e-10);
    wr_finite_track_destroy(ft);
    /* a failed (hanging) sleeper under the force raises the low-frequency receptance */
    sup[N / 2].K_pad_N_m = 1.0;
    fp.supports = sup;
    assert_int_equal(wr_finite_track_create(&fp, &ft, NULL), WR_OK);
    double xs = x[N / 2];
    assert_int_equal(wr_finite_track_receptance(ft, xs, xs, 100.0, &a1, NULL), WR_OK);
    assert_int_equal(wr_finite_track_receptance(ft2, xs, xs, 100.0, &a2, NULL), WR_OK);
    assert_true(cabs(a1) > 1.1 * cabs(a2));
    wr_finite_track_destroy(ft);
    wr_finite_track_destroy(ft2);
}

static void generic_model_dispatches_and_samples(void **st)
{
    (void)st;
    wr_track_model tm;
    double complex a, b;
    wr_track_model_default(&tm, WR_TRACK_RATIONAL);
    assert_int_equal(wr_track_receptance(&tm, 536.0, &a, NULL), WR_OK);
    assert_true(fabs(cabs(a) - 4.208e-9) < 0.002e-9); /* model.md 1.8 */
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    assert_true(tm.x_m == 0.3);
    assert_int_equal(wr_track_receptance(&tm, 700.0, &a, NULL), WR_OK);
    assert_int_equal(wr_track_discrete_receptance(&tm.discrete, 0.3, 700.0, &b, NULL, NULL), WR_OK);
    assert_true(a == b);
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    double f[21];
    double complex h[21];
    int n = 0;
    assert_int_equal(wr_track_sample_bands(&tm, 50.0, 5000.0, 21, f, h, &n, NULL), WR_OK);
    assert_int_equal(n, 21);
    assert_true(fabs(f[0] - 50.1187) < 1e-4 && fabs(f[20] - 5011.87) < 1e-2);
    assert_int_equal(wr_track_sample_bands(&tm, 50.0, 5000.0, 20, f, h, &n, NULL), WR_EINVAL);
    assert_int_equal(wr_track_sample_log(&tm, 50.0, 5000.0, 21, f, h, NULL), WR_OK);
    assert_true(f[0] == 50.0 && f[20] == 5000.0 && fabs(f[10] - 500.0) < 1e-9);
    assert_int_equal(wr_track_receptance(&tm, 5000.0, &b, NULL), WR_OK);
    assert_true(h[20] == b);
    /* finite kind through a borrowed handle */
    wr_track_model_default(&tm, WR_TRACK_FINITE);
    assert_int_equal(wr_track_receptance(&tm, 100.0, &a, NULL), WR_EINVAL);
}

static void rail_sections_by_name(void **st)
{
    (void)st;
    wr_rail r;
    assert_int_equal(wr_rail_section("uic60", &r, NULL), WR_OK);
    assert_true(r.A_m2 == 76.86e-4 && r.I_m4 == 3055e-8);
    assert_int_equal(wr_rail_section("54E1", &r, NULL), WR_OK);
    assert_true(r.A_m2 == 69.77e-4 && r.I_m4 == 2337.9e-8);
    assert_int_equal(wr_rail_section("TM852", &r, NULL), WR_OK);
    assert_true(r.A_m2 == 7.69e-3 && r.G_Pa == 0.77e11);
    wr_error e;
    assert_int_equal(wr_rail_section("UIC71", &r, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "UIC71"));
}

static char *write_tmp(const char *text)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/wrsim_test_track_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fputs(text, fp);
    fclose(fp);
    return path;
}

static void receptance_csv_round_trip_and_rejections(void **st)
{
    (void)st;
    wr_error e;
    wr_receptance *r = NULL;
    const double f[3] = {50.0, 63.1, 1000.0};
    const double complex a[3] = {1.5e-9 - 2.25e-9 * WR_I, 3e-9, -7.125e-10 + 1e-12 * WR_I};
    char path[64];
    snprintf(path, sizeof path, "/tmp/wrsim_test_csv_%d.csv", (int)getpid());
    assert_int_equal(wr_receptance_save_csv(path, 3, f, a, NULL), WR_OK);
    assert_int_equal(wr_receptance_load_csv(path, &r, NULL), WR_OK);
    assert_int_equal(r->n, 3);
    for (int i = 0; i < 3; i++)
        assert_true(r->f_Hz[i] == f[i] && r->alpha_m_N[i] == a[i]); /* %.17g: exact */
    wr_receptance_destroy(r);
    wr_receptance_destroy(NULL);
    unlink(path);

    struct {
        const char *text, *needle;
    } bad[] = {
        {"", "empty"},
        {"f_Hz,re_m_N,im_m_N\n", "no data"},
        {"f_Hz,re,im\n10,1e-9,0\n20,abc,0\n", ":3:"},
        {"f_Hz,re,im\n10,1e-9,0\n5,1e-9,0\n", ":3:"},
        {"f_Hz,re,im\n10,nan,0\n", ":2:"},
        {"f_Hz,re,im\n10,1e-9\n", ":2:"},
        {"f_Hz,re,im\n10,1e-9,inf\n", ":2:"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char *p = write_tmp(bad[i].text);
        r = (wr_receptance *)&e; /* must be reset to NULL on failure */
        assert_int_equal(wr_receptance_load_csv(p, &r, &e), WR_EFORMAT);
        assert_null(r);
        assert_non_null(strstr(e.msg, bad[i].needle));
        unlink(p);
    }
    assert_int_equal(wr_receptance_load_csv("/nonexistent/x.csv", &r, &e), WR_EIO);
    assert_int_equal(wr_receptance_save_csv("/nonexistent/dir/x.csv", 3, f, a, &e), WR_EIO);
}

/* Frequency lists: a column f_Hz anywhere, BOM, CRLF, blank lines; every rejection names
 * path:line; an endless input stops at the line limit. */
static void frequency_list_csv_reads_its_column_and_rejects_bad_rows(void **st)
{
    (void)st;
    wr_error e;
    double *f = NULL;
    int n = 0;
    char *p = write_tmp("\xEF\xBB\xBFre_m_N, f_Hz ,x\r\n1,12.5,a\r\n\r\n2,100,b\r\n3,2.5e3\r\n");
    assert_int_equal(wr_freq_list_load_csv(p, &f, &n, &e), WR_OK);
    assert_int_equal(n, 3);
    assert_true(f[0] == 12.5 && f[1] == 100.0 && f[2] == 2500.0);
    free(f);
    unlink(p);
    struct {
        const char *text, *needle;
    } bad[] = {
        {"", "empty file"},
        {"\n\n", "empty file"},
        {"f_Hz\n", "no frequencies"},
        {"freq,re\n1,2\n", ":1: the header has no column f_Hz"},
        {"f_Hz\n10\nabc\n", ":3: column 1 (f_Hz) is not a number"},
        {"a,f_Hz\n1\n", ":2: column 2"},
        {"f_Hz\n10\n10\n", ":3: f_Hz = 10 Hz"},
        {"f_Hz\n-1\n", ":2:"},
        {"f_Hz\ninf\n", ":2:"},
        {"f_Hz\n10 Hz\n", ":2:"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        p = write_tmp(bad[i].text);
        f = (double *)&e; /* reset to NULL on failure */
        assert_int_equal(wr_freq_list_load_csv(p, &f, &n, &e), WR_EFORMAT);
        assert_null(f);
        if (!strstr(e.msg, bad[i].needle)) print_message("%zu: %s\n", i, e.msg);
        assert_non_null(strstr(e.msg, bad[i].needle));
        unlink(p);
    }
    assert_int_equal(wr_freq_list_load_csv("/dev/zero", &f, &n, &e), WR_EFORMAT);
    assert_non_null(strstr(e.msg, "NUL byte"));
    assert_int_equal(wr_freq_list_load_csv("/nonexistent/f.csv", &f, &n, &e), WR_EIO);
    assert_int_equal(wr_freq_list_load_csv("/tmp", &f, &n, &e), WR_EIO);
    assert_int_equal(wr_freq_list_load_csv(NULL, &f, &n, &e), WR_EINVAL);
}

/* Rail mass per metre and viscous rail damping (issue 8). */
static void rail_mass_and_viscous_damping_enter_as_stated(void **st)
{
    (void)st;
    wr_rail r;
    wr_error e;
    wr_rail_default(&r);
    r.beam = WR_BEAM_EULER_BERNOULLI;
    double f1, f2;
    /* Euler-Bernoulli pinned-pinned w = (pi/d)^2 sqrt(EI/m'): twice the mass, 1/sqrt 2 */
    assert_int_equal(wr_rail_pinned_pinned_Hz(&r, 0.6, &f1, NULL), WR_OK);
    r.m_kg_m = 2.0 * r.rho_kg_m3 * r.A_m2;
    assert_int_equal(wr_rail_pinned_pinned_Hz(&r, 0.6, &f2, NULL), WR_OK);
    assert_true(fabs(f2 / f1 - M_SQRT1_2) < 1e-14);
    /* the continuous track on pads alone: rail damping c_r is the pad's viscous term */
    wr_track_continuous a, b;
    wr_track_continuous_default(&a);
    a.foundation.layers = 1;
    b = a;
    a.rail.c_N_s_m2 = 3.7e4;
    b.foundation.c_pad_N_s_m2 = 3.7e4;
    const double f[] = {1.0, 80.0, 549.0, 2385.0};
    for (int i = 0; i < 4; i++) {
        double complex x, y;
        assert_int_equal(wr_track_continuous_receptance(&a, 0.0, f[i], &x, NULL), WR_OK);
        assert_int_equal(wr_track_continuous_receptance(&b, 0.0, f[i], &y, NULL), WR_OK);
        assert_true(rel(x, y) < 1e-13);
    }
    /* m_kg_m = rho A is the default exactly; negative values are refused by name */
    wr_track_discrete td, tm;
    wr_track_discrete_default(&td);
    tm = td;
    tm.rail.m_kg_m = td.rail.rho_kg_m3 * td.rail.A_m2;
    double complex x, y;
    assert_int_equal(wr_track_discrete_receptance(&td, 0.3, 700.0, &x, NULL, NULL), WR_OK);
    assert_int_equal(wr_track_discrete_receptance(&tm, 0.3, 700.0, &y, NULL, NULL), WR_OK);
    assert_true(x == y);
    wr_rail_default(&r);
    r.m_kg_m = -1.0;
    assert_int_equal(wr_rail_check(&r, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "m_kg_m"));
    wr_rail_default(&r);
    r.c_N_s_m2 = -1.0;
    assert_int_equal(wr_rail_check(&r, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "c_N_s_m2"));
    /* wr_track_sample is wr_track_receptance at each frequency */
    wr_track_model m;
    wr_track_model_default(&m, WR_TRACK_DISCRETE);
    double complex h[4];
    assert_int_equal(wr_track_sample(&m, 4, f, h, NULL), WR_OK);
    for (int i = 0; i < 4; i++) {
        assert_int_equal(wr_track_receptance(&m, f[i], &x, NULL), WR_OK);
        assert_true(h[i] == x);
    }
    assert_int_equal(wr_track_sample(&m, 0, f, h, &e), WR_EINVAL);
}

static void invalid_parameters_are_rejected_with_named_messages(void **st)
{
    (void)st;
    wr_error e;
    double complex a;
    wr_track_continuous tc;
    wr_track_continuous_default(&tc);
    tc.foundation.k_pad_N_m2 = -5.83e8;
    assert_int_equal(wr_track_continuous_receptance(&tc, 0.0, 100.0, &a, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "k_pad_N_m2"));
    assert_non_null(strstr(e.msg, "N/m^2"));
    wr_track_continuous_default(&tc);
    tc.foundation.m_sleeper_kg_m = -1.0;
    assert_int_equal(wr_track_continuous_check(&tc, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "m_sleeper_kg_m"));
    wr_track_continuous_default(&tc);
    tc.rail.E_Pa = NAN;
    assert_int_equal(wr_track_continuous_check(&tc, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "E_Pa"));
    wr_track_continuous_default(&tc);
    tc.foundation.layers = 3;
    assert_int_equal(wr_track_continuous_check(&tc, &e), WR_EINVAL);
    wr_track_continuous_default(&tc);
    assert_int_equal(wr_track_continuous_receptance(&tc, 0.0, -1.0, &a, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "f_Hz"));
    assert_int_equal(wr_track_continuous_receptance(&tc, NAN, 1.0, &a, &e), WR_EINVAL);

    wr_track_discrete td;
    wr_track_discrete_default(&td);
    td.d_m = 0.0;
    assert_int_equal(wr_track_discrete_receptance(&td, 0.0, 100.0, &a, NULL, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "d_m"));
    wr_track_discrete_default(&td);
    td.support.M_sleeper_kg = -162.0;
    assert_int_equal(wr_track_discrete_check(&td, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "M_sleeper_kg"));
    wr_track_discrete_default(&td);
    td.support.K_ballast_N_m = 0.0;
    assert_int_equal(wr_track_discrete_check(&td, &e), WR_EINVAL);
    wr_support s;
    wr_foundation fdn;
    wr_foundation_default(&fdn);
    assert_int_equal(wr_support_from_foundation(&fdn, -0.6, &s, &e), WR_EINVAL);

    wr_rail rail;
    wr_rail_default(&rail);
    double fpp;
    assert_int_equal(wr_rail_pinned_pinned_Hz(&rail, 0.0, &fpp, &e), WR_EINVAL);
    rail.kappa = -0.4;
    assert_int_equal(wr_rail_check(&rail, &e), WR_EINVAL);

    double x[3] = {0.0, 0.6, 0.6};
    wr_finite_track_params fp;
    memset(&fp, 0, sizeof fp);
    wr_rail_default(&fp.rail);
    wr_support_default(&fp.support);
    fp.n_supports = 3;
    fp.x_m = x;
    wr_finite_track *ft = (wr_finite_track *)&e;
    assert_int_equal(wr_finite_track_create(&fp, &ft, &e), WR_EINVAL);
    assert_null(ft);
    fp.n_supports = 0;
    assert_int_equal(wr_finite_track_create(&fp, &ft, &e), WR_EINVAL);

    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    double f[4];
    double complex h[4];
    assert_int_equal(wr_track_sample_log(&tm, 500.0, 50.0, 4, f, h, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "fmin"));
    assert_int_equal(wr_track_sample_log(&tm, 50.0, 500.0, 1, f, h, &e), WR_EINVAL);
    tm.kind = (wr_track_kind)7;
    assert_int_equal(wr_track_receptance(&tm, 100.0, &a, &e), WR_EINVAL);
    wr_track_model_default(&tm, WR_TRACK_RATIONAL);
    tm.tf.m = 4;
    assert_int_equal(wr_track_receptance(&tm, 100.0, &a, &e), WR_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(euler_bernoulli_static_limit_is_1_over_8EIbeta3),
        cmocka_unit_test(timoshenko_tends_to_euler_bernoulli_for_stiff_shear_no_rotary_inertia),
        cmocka_unit_test(continuous_table1_track_matches_model_md_2_6),
        cmocka_unit_test(continuous_transfer_receptance_is_even_and_decays),
        cmocka_unit_test(discrete_methods_A_and_B_agree),
        cmocka_unit_test(discrete_quadrature_adapts_and_converges),
        cmocka_unit_test(discrete_lossless_rail_converges_and_matches_method_A),
        cmocka_unit_test(frequency_list_csv_reads_its_column_and_rejects_bad_rows),
        cmocka_unit_test(rail_mass_and_viscous_damping_enter_as_stated),
        cmocka_unit_test(discrete_tends_to_continuous_as_spacing_shrinks),
        cmocka_unit_test(pinned_pinned_resonance_and_antiresonance_near_model_md_3_4),
        cmocka_unit_test(finite_track_takes_irregular_spacing_and_per_sleeper_supports),
        cmocka_unit_test(generic_model_dispatches_and_samples),
        cmocka_unit_test(rail_sections_by_name),
        cmocka_unit_test(receptance_csv_round_trip_and_rejections),
        cmocka_unit_test(invalid_parameters_are_rejected_with_named_messages),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
