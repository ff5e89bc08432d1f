/*
 * Common-pole MIMO vector fitting, its N-port realisation, passivity check and enforcement
 * (wrsim/fit_mimo.h). Tolerances are stated at each check.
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

#include <lapacke.h>

/* The 2-port lumped track of test_system.c: two 30 kg masses on 1e8 N/m, 2e4 N s/m, coupled by
 * 5e7 N/m, 1e4 N s/m (lightly damped here, so that both modes are resonant). */
static wr_lss *lumped(void)
{
    const double m = 30.0, k = 1e8, c = 2e4, k12 = 5e7, c12 = 1e4;
    wr_lss *L = NULL;
    assert_int_equal(wr_lss_create(4, 2, &L, NULL), WR_OK);
    for (int i = 0; i < 2; i++) {
        int x = 2 * i, v = x + 1, xo = 2 - x, vo = xo + 1;
        L->A[x * 4 + v] = 1.0;
        L->A[v * 4 + x] = -(k + k12) / m;
        L->A[v * 4 + v] = -(c + c12) / m;
        L->A[v * 4 + xo] = k12 / m;
        L->A[v * 4 + vo] = c12 / m;
        L->B[v * 2 + i] = 1.0 / m;
        L->C[i * 4 + x] = 1.0;
    }
    return L;
}

#define K 120

static void sample(const wr_lss *L, double fmin, double fmax, double *f, double complex *h)
{
    for (int k = 0; k < K; k++) {
        f[k] = fmin * pow(fmax / fmin, k / (K - 1.0));
        assert_int_equal(wr_lss_freqresp(L, 2 * M_PI * f[k], h + 4 * k, NULL), WR_OK);
    }
}

/* The lumped model sampled at K points over 20 Hz - 5 kHz and fitted with 4 common poles. */
static wr_mimo_fit *fit_lumped(wr_lss **L, double *f, double complex *h)
{
    *L = lumped();
    sample(*L, 20.0, 5000.0, f, h);
    wr_mimo_fit_params p;
    wr_mimo_fit_params_default(&p);
    p.n_poles = 4;
    wr_mimo_fit *m = NULL;
    wr_error err = {0};
    assert_int_equal(wr_mimo_fit_create(&p, 2, K, f, h, &m, &err), WR_OK);
    return m;
}

/* A 2-port model that is exactly rational with 4 common poles is recovered: fit error below
 * 1e-6 dB on every entry, poles to 1e-8 relative, and the realisation (8 states) reproduces
 * the fitted model to 1e-10. */
static void exact_two_port_model_is_recovered_and_realised(void **state)
{
    (void)state;
    wr_lss *L = NULL;
    static double f[K];
    static double complex h[4 * K];
    wr_mimo_fit *m = fit_lumped(&L, f, h);
    print_message("exact 2-port: rms %.2e dB, max %.2e dB, %d iterations\n", m->rms_dB,
                  m->max_dB, m->iterations);
    assert_true(m->max_dB < 1e-6 && m->max_deg < 1e-5);
    /* poles: eigenvalues of L->A */
    double complex pe[4];
    {
        double A[16], wr[4], wi[4];
        memcpy(A, L->A, sizeof A);
        assert_int_equal(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 4, A, 4, wr, wi, NULL, 1,
                                       NULL, 1),
                         0);
        for (int i = 0; i < 4; i++) pe[i] = CMPLX(wr[i], wi[i]);
    }
    for (int j = 0; j < 4; j++) {
        double best = HUGE_VAL;
        for (int i = 0; i < 4; i++) best = fmin(best, cabs(m->poles[j] - pe[i]) / cabs(pe[i]));
        assert_true(best < 1e-8);
    }
    wr_lss *R = NULL;
    assert_int_equal(wr_mimo_fit_realise(m, &R, NULL), WR_OK);
    assert_int_equal(R->n, 8);
    double worst = 0;
    for (int k = 0; k < K; k += 7) {
        double complex Hm[4], Hr[4];
        wr_mimo_fit_eval(m, 2 * M_PI * f[k], Hm);
        assert_int_equal(wr_lss_freqresp(R, 2 * M_PI * f[k], Hr, NULL), WR_OK);
        for (int i = 0; i < 4; i++) worst = fmax(worst, cabs(Hr[i] - Hm[i]) / cabs(Hm[i]));
    }
    assert_true(worst < 1e-10);
    wr_passivity_report rep;
    assert_int_equal(wr_mimo_fit_check_passivity(m, 20.0, 20e3, 400, &rep, NULL), WR_OK);
    print_message("physical 2-port: passive %d, smallest relative eigenvalue %.3g\n",
                  rep.passive, rep.min_eig);
    assert_true(rep.passive && rep.n_violations == 0);
    wr_lss_destroy(R);
    wr_mimo_fit_destroy(m);
    wr_lss_destroy(L);
}

/* Doubling the off-diagonal residues makes the coupled model non-passive (the coupling then
 * exceeds what the point admittances can carry, G indefinite near the anti-phase mode): the
 * check finds it, and residue perturbation restores passivity with a bounded change. */
static void non_passive_model_is_detected_and_enforced(void **state)
{
    (void)state;
    wr_lss *L = NULL;
    static double f[K];
    static double complex h[4 * K];
    wr_mimo_fit *m = fit_lumped(&L, f, h);
    for (int j = 0; j < 4; j++) {
        m->r[1 * 4 + j] *= 2.0;
        m->r[2 * 4 + j] *= 2.0;
    }
    wr_passivity_report rep;
    assert_int_equal(wr_mimo_fit_check_passivity(m, 20.0, 20e3, 400, &rep, NULL), WR_OK);
    print_message("doubled coupling: passive %d, %d violating frequencies, worst %.3g at %.0f Hz\n",
                  rep.passive, rep.n_violations, rep.min_eig, rep.f_worst_Hz);
    assert_false(rep.passive);
    assert_true(rep.n_violations > 0 && rep.min_eig < -1e-3);
    wr_error err = {0};
    int rc = wr_mimo_fit_enforce_passivity(m, K, f, h, 20.0, 20e3, 400, 20, &rep, &err);
    print_message("enforcement: rc %d, %d passes, smallest eigenvalue %.3g -> %.3g, fit rms "
                  "%.2f -> %.2f dB\n",
                  rc, rep.iterations, rep.min_eig, rep.min_eig_after, rep.rms_dB_before,
                  rep.rms_dB_after);
    assert_int_equal(rc, WR_OK);
    assert_true(rep.passive && rep.enforced && !rep.refused);
    wr_passivity_report again;
    assert_int_equal(wr_mimo_fit_check_passivity(m, 20.0, 20e3, 400, &again, NULL), WR_OK);
    assert_true(again.passive);
    wr_mimo_fit_destroy(m);
    wr_lss_destroy(L);
}

/* The discrete track's 2 x 2 receptance (wheels at mid-span, 2.5 m apart) fitted with 30
 * common poles over 20 Hz - 5 kHz: the rms error over all entries must be below 1 dB; the
 * passivity over 20 Hz - 20 kHz is reported and, if violated, enforced or the order refused
 * (the contract: WR_OK means passive, WR_ECONVERGE means refused). */
static void discrete_track_two_port_fit_is_accurate_and_its_passivity_reported(void **state)
{
    (void)state;
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    const double x[2] = {0.3, 2.8};
    wr_subsys tr;
    assert_int_equal(wr_subsys_track_receptance(&tm, 2, x, &tr, NULL), WR_OK);
    enum { KD = 80 }; /* enough for 30 poles; each point costs 3 method-B quadratures */
    static double f[KD];
    static double complex h[4 * KD];
    for (int k = 0; k < KD; k++) {
        f[k] = 20.0 * pow(250.0, k / (KD - 1.0));
        assert_int_equal(tr.ops->freqresp(tr.self, 2 * M_PI * f[k], h + 4 * k, NULL), WR_OK);
    }
    wr_mimo_fit_params p;
    wr_mimo_fit_params_default(&p);
    p.n_poles = 30;
    wr_mimo_fit *m = NULL;
    wr_error err = {0};
    assert_int_equal(wr_mimo_fit_create(&p, 2, KD, f, h, &m, &err), WR_OK);
    print_message("discrete 2-port, 30 poles: rms %.3f dB (max %.2f), rms %.2f deg\n", m->rms_dB,
                  m->max_dB, m->rms_deg);
    assert_true(m->rms_dB < 1.0);
    wr_passivity_report rep;
    int rc = wr_mimo_fit_enforce_passivity(m, KD, f, h, 20.0, 20e3, 400, 10, &rep, &err);
    print_message("passivity 20 Hz-20 kHz: before %s (%d of %d frequencies, worst %.3g at %.0f "
                  "Hz); %s after %d passes; fit rms %.3f -> %.3f dB\n",
                  rep.n_violations ? "violated" : "passive", rep.n_violations, rep.n_checked,
                  rep.min_eig, rep.f_worst_Hz,
                  rc == WR_OK ? (rep.enforced ? "enforced" : "nothing to do") : "refused",
                  rep.iterations, rep.rms_dB_before, rep.rms_dB_after);
    if (rc == WR_OK)
        assert_true(rep.passive);
    else
        assert_true(rc == WR_ECONVERGE && rep.refused && !rep.passive);
    wr_mimo_fit_destroy(m);
    wr_subsys_destroy(&tr);
}

static void mimo_fit_rejects_bad_input(void **state)
{
    (void)state;
    double f[3] = {10, 20, 30};
    double complex h[12] = {0};
    wr_mimo_fit_params p;
    wr_mimo_fit_params_default(&p);
    wr_mimo_fit *m = NULL;
    wr_error err = {0};
    assert_int_equal(wr_mimo_fit_create(&p, 2, 3, f, h, &m, &err), WR_EINVAL);
    p.n_poles = 2;
    assert_int_equal(wr_mimo_fit_create(&p, 2, 3, f, h, &m, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "zero"));
    p.n_poles = 1000;
    assert_int_equal(wr_mimo_fit_create(&p, 2, 3, f, h, &m, &err), WR_EINVAL);
    assert_null(m);
    wr_mimo_fit_destroy(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(exact_two_port_model_is_recovered_and_realised),
        cmocka_unit_test(non_passive_model_is_detected_and_enforced),
        cmocka_unit_test(discrete_track_two_port_fit_is_accurate_and_its_passivity_reported),
        cmocka_unit_test(mimo_fit_rejects_bad_input),
    };
    /* WR_TEST_FILTER=pattern: run only the matching tests (developer use) */
    if (getenv("WR_TEST_FILTER")) cmocka_set_test_filter(getenv("WR_TEST_FILTER"));
    return cmocka_run_group_tests(tests, NULL, NULL);
}
