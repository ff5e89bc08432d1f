/*
 * Rational fitting (src/fit): exact recovery of rational functions by both methods, the
 * Table 2 reproduction from the continuous Table 1 track (model.md 4.4), a high-order vector
 * fit of the discrete track's pinned-pinned peak, error statistics, JSON I/O and every
 * rejection path. Measured values are quoted at each assertion.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "wrsim.h"

#define TWO_PI 6.283185307179586476925286766559
#define K 300

static double f[K];
static double complex h[K];

static void sample(wr_track_kind kind)
{
    wr_track_model tm;
    wr_track_model_default(&tm, kind);
    assert_int_equal(wr_track_sample_log(&tm, 50.0, 5000.0, K, f, h, NULL), WR_OK);
}

static double worst_coef_dev(const wr_tf *a, const wr_tf *b)
{
    double w = 0.0;
    for (int j = 0; j < a->n; j++)
        w = fmax(w, fabs(a->a[j] / b->a[j] - 1.0));
    for (int j = 0; j <= a->m; j++)
        w = fmax(w, fabs(a->b[j] / b->b[j] - 1.0));
    return w;
}

/* wr_fit that prints the library's message when it fails. */
static int fit(const wr_fit_params *p, wr_fit_result *r)
{
    wr_error e;
    int rc = wr_fit(p, K, f, h, r, &e);
    if (rc)
        print_message("%s\n", e.msg);
    return rc;
}

static void all_poles_stable(const wr_fit_result *r)
{
    for (int j = 0; j < r->n_poles; j++)
        assert_true(creal(r->poles[j]) < 0.0);
    assert_int_equal(wr_tf_check_stable(&r->tf, NULL), WR_OK);
}

static void both_methods_recover_an_exactly_rational_function(void **st)
{
    (void)st;
    sample(WR_TRACK_RATIONAL); /* Table 2's H(i omega) */
    wr_tf t2;
    wr_tf_table2(&t2);
    for (int method = 0; method < 2; method++) {
        wr_fit_params p;
        wr_fit_params_default(&p);
        p.method = (wr_fit_method)method;
        wr_fit_result r;
        assert_int_equal(fit(&p, &r), WR_OK);
        print_message("method %d: worst coefficient deviation from Table 2 %.2e, rms %.2e dB\n",
                      method, worst_coef_dev(&r.tf, &t2), r.rms_dB);
        assert_true(worst_coef_dev(&r.tf, &t2) < 1e-8); /* measured ~1e-12 */
        assert_true(r.rms_dB < 1e-8 && r.max_deg < 1e-6);
        all_poles_stable(&r);
    }
    /* invfreqs with m < n - 1 and a real pole: H = 2.385e3 (s + 700) / ((s + 300)(s^2 + 400 s
     * + 4e6)), i.e. n = 3, m = 1. */
    wr_tf t = {.n = 3, .m = 1, .a = {700.0, 4e6 + 1.2e5, 1.2e9}, .b = {2.385e3, 2.385e3 * 700.0}};
    for (int k = 0; k < K; k++)
        h[k] = wr_tf_eval(&t, TWO_PI * f[k]);
    wr_fit_params p;
    wr_fit_params_default(&p);
    p.n = 3;
    p.m = 1;
    wr_fit_result r;
    assert_int_equal(wr_fit(&p, K, f, h, &r, NULL), WR_OK);
    assert_true(worst_coef_dev(&r.tf, &t) < 1e-8);
}

static void vector_fit_recovers_real_and_complex_poles(void **st)
{
    (void)st;
    /* 5 poles: one real (-800 rad/s) and two lightly damped pairs, residues chosen freely. */
    const double complex p[5] = {-800.0, CMPLX(-150.0, 3000.0), CMPLX(-150.0, -3000.0),
                                 CMPLX(-90.0, 9000.0), CMPLX(-90.0, -9000.0)};
    const double complex r[5] = {2e-6, CMPLX(3e-7, 1e-6), CMPLX(3e-7, -1e-6),
                                 CMPLX(-2e-7, 4e-7), CMPLX(-2e-7, -4e-7)};
    for (int k = 0; k < K; k++) {
        f[k] = 50.0 * pow(100.0, (double)k / (K - 1));
        h[k] = 0.0;
        for (int j = 0; j < 5; j++)
            h[k] += r[j] / (CMPLX(0.0, TWO_PI * f[k]) - p[j]);
    }
    wr_fit_params prm;
    wr_fit_params_default(&prm);
    prm.method = WR_FIT_VECTOR;
    prm.n = 5;
    prm.m = 4;
    wr_fit_result res;
    assert_int_equal(wr_fit(&prm, K, f, h, &res, NULL), WR_OK);
    for (int j = 0; j < 5; j++) {
        double best = HUGE_VAL;
        for (int i = 0; i < 5; i++)
            best = fmin(best, cabs(res.poles[i] - p[j]) / cabs(p[j]));
        assert_true(best < 1e-8);
    }
    assert_true(res.rms_dB < 1e-8);
}

static void invfreqs_fit_of_continuous_track_lands_near_table2(void **st)
{
    (void)st;
    sample(WR_TRACK_CONTINUOUS);
    wr_tf t2;
    wr_tf_table2(&t2);
    wr_fit_params p;
    wr_fit_params_default(&p);
    wr_fit_result r, sk, t2r;
    assert_int_equal(wr_fit(&p, K, f, h, &r, NULL), WR_OK);
    p.gn_iter = 0;
    assert_int_equal(wr_fit(&p, K, f, h, &sk, NULL), WR_OK);
    assert_int_equal(wr_fit_assess(&t2, K, f, h, &t2r, NULL), WR_OK);
    print_message("SK+GN: worst coefficient dev %.3f, rms %.3f dB, max %.3f dB at %.0f Hz\n",
                  worst_coef_dev(&r.tf, &t2), r.rms_dB, r.max_dB, r.f_max_dB_Hz);
    print_message("SK only: worst coefficient dev %.3f, rms %.3f dB; Table 2 itself: rms %.3f "
                  "dB, max %.3f dB\n", worst_coef_dev(&sk.tf, &t2), sk.rms_dB, t2r.rms_dB,
                  t2r.max_dB);
    /* model.md 4.4: within ~10-15 % per coefficient, rms ~0.6 dB, max ~2 dB at 50 Hz */
    assert_true(worst_coef_dev(&r.tf, &t2) < 0.15);  /* measured 0.124 (a1) */
    assert_true(worst_coef_dev(&sk.tf, &t2) < 0.10); /* measured 0.084 (b1) */
    assert_true(r.rms_dB < 0.60 && r.rms_dB <= sk.rms_dB); /* measured 0.572 and 0.621 */
    assert_true(sk.rms_dB < 0.65);
    assert_true(r.max_dB < 2.1 && r.f_max_dB_Hz == 50.0);  /* measured 1.99 dB at 50 Hz */
    assert_true(fabs(t2r.rms_dB - 0.725) < 0.01);          /* model.md 1.8: 0.73 dB */
    assert_true(r.rms_dB < t2r.rms_dB);
    all_poles_stable(&r);
    all_poles_stable(&sk);
    /* 1/3-octave band errors: 21 bands 50..5000 Hz holding all 300 points */
    assert_int_equal(r.n_bands, 21);
    int total = 0;
    double bmax = 0.0;
    for (int b = 0; b < r.n_bands; b++) {
        total += r.bands[b].npts;
        bmax = fmax(bmax, r.bands[b].max_dB);
        assert_true(r.bands[b].rms_dB <= r.bands[b].max_dB + 1e-15);
    }
    assert_int_equal(total, K);
    assert_true(bmax == r.max_dB);
}

static void vector_fit_of_continuous_track_lands_near_table2(void **st)
{
    (void)st;
    sample(WR_TRACK_CONTINUOUS);
    wr_tf t2;
    wr_tf_table2(&t2);
    wr_fit_params p;
    wr_fit_params_default(&p);
    p.method = WR_FIT_VECTOR;
    wr_fit_result r, r8;
    assert_int_equal(wr_fit(&p, K, f, h, &r, NULL), WR_OK);
    print_message("VF 4 poles: worst coefficient dev %.3f, rms %.3f dB\n",
                  worst_coef_dev(&r.tf, &t2), r.rms_dB);
    assert_true(worst_coef_dev(&r.tf, &t2) < 0.10); /* measured 0.089 (a1); model.md: ~10 % */
    assert_true(r.rms_dB < 0.60);                   /* measured 0.590 */
    all_poles_stable(&r);
    /* poles near 95 Hz and 530 Hz (model.md 4.5) */
    int found = 0;
    for (int j = 0; j < 4; j++) {
        double fp = cabs(r.poles[j]) / TWO_PI;
        found += fabs(fp - 95.0) < 5.0 || fabs(fp - 530.0) < 10.0;
    }
    assert_int_equal(found, 4);
    /* higher order gains little (seed's remark; model.md 4.5: 8 poles 0.56 dB) and needs a
     * real pole */
    p.n = 8;
    p.m = 7;
    assert_int_equal(wr_fit(&p, K, f, h, &r8, NULL), WR_OK);
    print_message("VF 8 poles: rms %.3f dB\n", r8.rms_dB);
    assert_true(r8.rms_dB < r.rms_dB && r8.rms_dB > 0.45); /* measured 0.528 */
    int nreal = 0;
    for (int j = 0; j < 8; j++)
        nreal += cimag(r8.poles[j]) == 0.0;
    assert_true(nreal >= 1);
    all_poles_stable(&r8);
}

static void vector_fit_of_discrete_midspan_reproduces_pinned_pinned_peak(void **st)
{
    (void)st;
    sample(WR_TRACK_DISCRETE);
    wr_rail rail;
    wr_rail_default(&rail);
    double fpp;
    assert_int_equal(wr_rail_pinned_pinned_Hz(&rail, 0.6, &fpp, NULL), WR_OK);
    wr_fit_params p;
    wr_fit_params_default(&p);
    p.method = WR_FIT_VECTOR;
    p.n = 16;
    p.m = 15;
    wr_fit_result r;
    assert_int_equal(fit(&p, &r), WR_OK);
    all_poles_stable(&r);
    double best = HUGE_VAL, zeta = 0.0;
    for (int j = 0; j < r.n_poles; j++) {
        double fp = cabs(r.poles[j]) / TWO_PI;
        if (fabs(fp - fpp) < best) {
            best = fabs(fp - fpp);
            zeta = -creal(r.poles[j]) / cabs(r.poles[j]);
        }
    }
    /* the peak of the fitted |H| between 900 and 1200 Hz */
    double fpk = 0.0, vpk = 0.0;
    for (double fr = 900.0; fr <= 1200.0; fr += 1.0) {
        double v = cabs(wr_tf_eval(&r.tf, TWO_PI * fr));
        if (v > vpk) {
            vpk = v;
            fpk = fr;
        }
    }
    print_message("VF 16 poles: rms %.3f dB, max %.3f dB; pole %.1f Hz (zeta %.4f), |H| peak "
                  "%.0f Hz vs pinned-pinned %.1f Hz\n", r.rms_dB, r.max_dB, fpp + best, zeta,
                  fpk, fpp);
    assert_true(best < 0.02 * fpp);          /* measured 1059.8 Hz vs 1058.2 Hz */
    assert_true(zeta < 0.05);                /* measured 0.010: a sharp resonance */
    assert_true(fabs(fpk - fpp) < 0.02 * fpp);
    assert_true(r.rms_dB < 0.6);             /* measured 0.46 dB */
    assert_true(r.tf_dev_dB < 1e-6);         /* polynomial form still faithful */
}

static void overparameterised_fit_is_reported_ill_conditioned(void **st)
{
    (void)st;
    sample(WR_TRACK_RATIONAL); /* exactly 4 poles: an 8/7 equation-error problem is singular */
    wr_fit_params p;
    wr_fit_params_default(&p);
    p.n = 8;
    p.m = 7;
    wr_fit_result r;
    wr_error e;
    assert_int_equal(wr_fit(&p, K, f, h, &r, &e), WR_ENUMERIC);
    assert_non_null(strstr(e.msg, "ill-conditioned"));
}

static void tf_json_round_trip_is_exact_and_rejects_bad_files(void **st)
{
    (void)st;
    char path[64];
    snprintf(path, sizeof path, "/tmp/wrsim_test_fit_%d.json", (int)getpid());
    wr_tf t, u;
    wr_tf_table2(&t);
    t.a[2] = 7.8712345678901234e9;
    assert_int_equal(wr_fit_save_tf_json(path, &t, NULL), WR_OK);
    assert_int_equal(wr_fit_load_tf_json(path, &u, NULL), WR_OK);
    assert_int_equal(u.n, 4);
    assert_int_equal(u.m, 3);
    assert_memory_equal(u.a, t.a, 4 * sizeof(double));
    assert_memory_equal(u.b, t.b, 4 * sizeof(double));
    FILE *fp = fopen(path, "w");
    fputs("{\"format\": \"wrsim-tf\", \"n\": 4, \"m\": 3, \"a\": [1, 2, 3], \"b\": [1,2,3,4]}",
          fp);
    fclose(fp);
    wr_error e;
    assert_int_equal(wr_fit_load_tf_json(path, &u, &e), WR_EFORMAT);
    assert_non_null(strstr(e.msg, "\"a\""));
    fp = fopen(path, "w");
    fputs("{not json", fp);
    fclose(fp);
    assert_int_equal(wr_fit_load_tf_json(path, &u, &e), WR_EFORMAT);
    fp = fopen(path, "w");
    fputs("{\"format\": \"wrsim-tf\", \"n\": 3, \"m\": 3, \"a\": [1,2,3], \"b\": [1,2,3,4]}", fp);
    fclose(fp);
    assert_int_equal(wr_fit_load_tf_json(path, &u, &e), WR_EFORMAT);
    unlink(path);
    assert_int_equal(wr_fit_load_tf_json("/nonexistent/x.json", &u, &e), WR_EIO);
    assert_int_equal(wr_fit_save_tf_json("/nonexistent/dir/x.json", &t, &e), WR_EIO);
}

static void invalid_fit_inputs_are_rejected(void **st)
{
    (void)st;
    sample(WR_TRACK_RATIONAL);
    wr_fit_params p;
    wr_fit_result r;
    wr_error e;
    wr_fit_params_default(&p);
    p.m = 4; /* m >= n */
    assert_int_equal(wr_fit(&p, K, f, h, &r, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "m = 4"));
    wr_fit_params_default(&p);
    p.n = 0;
    assert_int_equal(wr_fit(&p, K, f, h, &r, &e), WR_EINVAL);
    wr_fit_params_default(&p);
    p.method = WR_FIT_VECTOR;
    p.m = 2;
    assert_int_equal(wr_fit(&p, K, f, h, &r, &e), WR_EINVAL);
    wr_fit_params_default(&p);
    p.omega_ref_rad_s = NAN;
    assert_int_equal(wr_fit(&p, K, f, h, &r, &e), WR_EINVAL);
    wr_fit_params_default(&p);
    assert_int_equal(wr_fit(&p, 4, f, h, &r, &e), WR_EINVAL); /* too few points */
    double fs = f[10];
    f[10] = f[9];
    assert_int_equal(wr_fit(&p, K, f, h, &r, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "f_Hz[10]"));
    f[10] = fs;
    double complex hs = h[7];
    h[7] = NAN;
    assert_int_equal(wr_fit(&p, K, f, h, &r, &e), WR_EINVAL);
    h[7] = 0.0;
    assert_int_equal(wr_fit(&p, K, f, h, &r, &e), WR_EINVAL);
    h[7] = hs;
    double w[K];
    for (int k = 0; k < K; k++)
        w[k] = 1.0;
    w[3] = -1.0;
    p.weights = w;
    assert_int_equal(wr_fit(&p, K, f, h, &r, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "weight"));
    w[3] = 1.0; /* uniform weights are accepted */
    assert_int_equal(wr_fit(&p, K, f, h, &r, &e), WR_OK);
    p.weights = NULL;
    assert_int_equal(wr_fit(&p, K, f, h, NULL, &e), WR_EINVAL);
}

/* The pole limit (wr_fit_params.pole_max_rad_s): a receptance of two modes plus a flat
 * residual that the free fit spreads over fast real poles (at about 60 and 260 kHz). Held at
 * 20 kHz they stay distinct (two at one point made the residue fit rank-deficient), every pole
 * is within the limit, the count is reported, and the fit stays accurate over the band; with no
 * limit nothing is held. */
static void fast_poles_are_held_distinct(void **state)
{
    (void)state;
    enum { KF = 200 };
    double ff[KF];
    double complex hf[KF];
    const double w1 = TWO_PI * 300.0, w2 = TWO_PI * 1500.0;
    for (int k = 0; k < KF; k++) {
        ff[k] = 50.0 * pow(100.0, (double)k / (KF - 1));
        const double complex s = CMPLX(0.0, TWO_PI * ff[k]);
        hf[k] = 1e-9 / (s * s / (w1 * w1) + 0.1 * s / w1 + 1.0) +
               5e-10 / (s * s / (w2 * w2) + 0.05 * s / w2 + 1.0) +
               2e-10 / (1.0 + s / (TWO_PI * 60e3)) + 1e-10 / (1.0 + s / (TWO_PI * 150e3)) +
               5e-11 / (1.0 + s / (TWO_PI * 400e3));
    }
    wr_fit_params p;
    wr_fit_params_default(&p);
    p.method = WR_FIT_VECTOR;
    p.n = 6;
    p.m = 5;
    wr_fit_result r0, r1;
    wr_error e = {0};
    assert_int_equal(wr_fit(&p, KF, ff, hf, &r0, &e), WR_OK);
    assert_int_equal(r0.n_poles_held, 0);
    int fast = 0;
    for (int j = 0; j < r0.n_poles; j++) fast += cabs(r0.poles[j]) > TWO_PI * 20e3;
    assert_true(fast >= 2);
    p.pole_max_rad_s = TWO_PI * 20e3;
    if (wr_fit(&p, KF, ff, hf, &r1, &e)) fail_msg("held fit: %s", e.msg);
    for (int j = 0; j < r1.n_poles; j++) assert_true(cabs(r1.poles[j]) <= p.pole_max_rad_s * (1 + 1e-9));
    print_message("free fit: %d poles above 20 kHz, rms %.2e dB; held: %d held, rms %.3f dB, max "
                  "%.3f dB\n", fast, r0.rms_dB, r1.n_poles_held, r1.rms_dB, r1.max_dB);
    assert_int_equal(r1.n_poles_held, fast);
    assert_true(r1.max_dB < 0.5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(both_methods_recover_an_exactly_rational_function),
        cmocka_unit_test(vector_fit_recovers_real_and_complex_poles),
        cmocka_unit_test(invfreqs_fit_of_continuous_track_lands_near_table2),
        cmocka_unit_test(vector_fit_of_continuous_track_lands_near_table2),
        cmocka_unit_test(vector_fit_of_discrete_midspan_reproduces_pinned_pinned_peak),
        cmocka_unit_test(overparameterised_fit_is_reported_ill_conditioned),
        cmocka_unit_test(tf_json_round_trip_is_exact_and_rejects_bad_files),
        cmocka_unit_test(invalid_fit_inputs_are_rejected),
        cmocka_unit_test(fast_poles_are_held_distinct),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
