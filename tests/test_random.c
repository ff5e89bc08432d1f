/*
 * Tests of the broadband random-roughness simulation (include/wrsim/random.h; TM 852 section 4,
 * model.md 8.3, 8.4). Seeds are fixed and printed. Heavy cases are few: each run simulates
 * 2-3 periods of 0.2 s (20480 RK4 steps each) for two models.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim.h"

typedef struct model {
    wr_tf tf;
    wr_ss *ss;
    wr_track_ops ops;
    wr_contact hertz;
} model;

static double complex alpha_R(const void *ctx, double f_Hz)
{
    const model *m = ctx;
    return wr_tf_eval(&m->tf, 2.0 * M_PI * f_Hz);
}

static void model_init(model *m)
{
    wr_error err = {0};
    wr_tf_table2(&m->tf);
    assert_int_equal(wr_ss_from_tf(&m->tf, WR_SS_AUTO, &m->ss, &err), WR_OK);
    wr_track_ops_from_ss(m->ss, &m->ops);
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &m->hertz, &err), WR_OK);
}

static void bands_of(const char *name, wr_band_spectrum *bs)
{
    wr_error err = {0};
    int rc = wr_random_spectrum_bands(name, WRSIM_DATA_DIR, NAN, 50, 5000, bs, NULL, &err);
    if (rc) print_error("%s: %s\n", name, err.msg);
    assert_int_equal(rc, WR_OK);
}

/* One realisation of spectrum name at load_N with seed; series returned if out_series. */
static void run_case(const char *name, double load_N, uint32_t seed, wr_random_result *res,
                     wr_rough_series **out_series)
{
    model m;
    model_init(&m);
    wr_band_spectrum bs;
    bands_of(name, &bs);
    wr_synth_params sp;
    wr_synth_params_default(&sp);
    sp.seed = seed;
    wr_rough_series *s = NULL;
    wr_error err = {0};
    assert_int_equal(wr_rough_synth(&bs, &sp, &s, &err), WR_OK);
    wr_random_params p;
    wr_random_params_default(&p);
    p.sim.load_N = load_N;
    int rc = wr_random_run(&p, &m.hertz, &m.ops, s, alpha_R, &m, NULL, NULL, res, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, WR_OK);
    print_message("  %s %.0f N seed %u: mean|dL| %.4f dB, loss %.3f %%, peak/W %.3f, "
                  "rms/u0 %.3f, transient %d periods\n",
                  name, load_N, seed, res->mean_abs_diff_dB,
                  100 * res->nl.loss_of_contact_fraction, res->max_force_over_load,
                  res->rms_over_u0, res->transient_periods);
    if (out_series)
        *out_series = s;
    else
        wr_rough_series_destroy(s);
    wr_ss_destroy(m.ss);
}

/* Shared runs (computed once, used by several tests). */
static wr_random_result corr25, corr50;

static void linear_time_domain_matches_eq1_line_sum_within_0_05_dB_every_band(void **state)
{
    (void)state;
    double worst = 0.0;
    int wb = 0;
    for (int b = 0; b < corr25.bands.n; b++) {
        double d = fabs(corr25.lin.level_dB[b] - corr25.level_eq1_dB[b]);
        if (d > worst) {
            worst = d;
            wb = b;
        }
    }
    print_message("  corrugated 25 kN: worst |L_lin - L_eq1| = %.2e dB (%g Hz band)\n", worst,
                  corr25.bands.band[wb].nominal_Hz);
    assert_true(worst < 0.05);
    assert_true(corr25.periodic && corr25.lin.transient_converged);
    assert_true(corr25.transient_periods >= 1);
}

static void mean_nonlinear_force_equals_load_in_steady_state(void **state)
{
    (void)state;
    double rel25 = fabs(corr25.nl.mean_force_N / 25000.0 - 1.0);
    double rel50 = fabs(corr50.nl.mean_force_N / 50000.0 - 1.0);
    double rell = fabs(corr25.lin.mean_force_N / 25000.0 - 1.0);
    print_message("  |mean f/W - 1|: NL 25 kN %.2e, NL 50 kN %.2e, L 25 kN %.2e\n", rel25, rel50,
                  rell);
    assert_true(rel25 < 1e-4 && rel50 < 1e-4 && rell < 1e-4);
}

static void corrugated_25kN_loses_contact_and_deviates_more_than_50kN(void **state)
{
    (void)state;
    print_message("  corrugated mean|dL|: 25 kN %.3f dB, 50 kN %.3f dB; loss 25 kN %.3f %%, "
                  "50 kN %.3f %%\n",
                  corr25.mean_abs_diff_dB, corr50.mean_abs_diff_dB,
                  100 * corr25.nl.loss_of_contact_fraction,
                  100 * corr50.nl.loss_of_contact_fraction);
    assert_true(corr25.nl.loss_of_contact_fraction > 0.0);
    assert_true(corr25.nl.separations > 0);
    assert_true(corr25.mean_abs_diff_dB > corr50.mean_abs_diff_dB);
    assert_true(corr25.nl.min_force_N == 0.0);
    assert_true(corr25.lin.min_force_N < 0.0); /* the linear contact pulls */
    /* rms roughness >= 250 Hz of the corrugated spectrum is 24.95 um (docs/roughness.md) */
    assert_true(fabs(corr25.rms_roughness_m / 24.946e-6 - 1.0) < 1e-3);
    assert_true(fabs(corr25.u0_m / 41.44e-6 - 1.0) < 1e-3);
}

static void tread_braked_at_50kN_differs_less_than_0_5_dB_every_band(void **state)
{
    (void)state;
    wr_random_result r;
    run_case("tread-braked", 50000.0, 1, &r, NULL);
    double worst = 0.0;
    for (int b = 0; b < r.bands.n; b++)
        if (fabs(r.diff_dB[b]) > worst) worst = fabs(r.diff_dB[b]);
    print_message("  tread-braked 50 kN: max |dL| = %.4f dB, loss %.3f %%\n", worst,
                  100 * r.nl.loss_of_contact_fraction);
    assert_true(worst < 0.5);
    assert_true(r.nl.loss_of_contact_fraction == 0.0);
}

static void same_seed_same_bytes_different_seed_different_series_same_bands(void **state)
{
    (void)state;
    wr_random_result a, b, c;
    wr_rough_series *sa, *sc;
    run_case("intermediate", 35000.0, 7, &a, &sa);
    run_case("intermediate", 35000.0, 7, &b, NULL);
    run_case("intermediate", 35000.0, 8, &c, &sc);
    assert_memory_equal(&a, &b, sizeof a);
    assert_int_equal(a.seed, 7);
    assert_int_equal(c.seed, 8);
    double dmax = 0.0;
    for (size_t i = 0; i < sa->n; i++) dmax = fmax(dmax, fabs(sa->r_m[i] - sc->r_m[i]));
    double lmax = 0.0;
    for (int k = 0; k < a.bands.n; k++)
        lmax = fmax(lmax, fabs(a.roughness_level_dB[k] - c.roughness_level_dB[k]));
    print_message("  seeds 7 vs 8: max |r7 - r8| = %.3g um, max input band level diff %.2e dB\n",
                  dmax * 1e6, lmax);
    assert_true(dmax > 1e-6);
    assert_true(lmax < 1e-9);
    assert_true(memcmp(a.nl.level_dB, c.nl.level_dB, sizeof a.nl.level_dB) != 0);
    wr_rough_series_destroy(sa);
    wr_rough_series_destroy(sc);
}

static void run_realisations(int nthreads, wr_random_stats *st, wr_random_result *res)
{
    model m;
    model_init(&m);
    wr_band_spectrum bs;
    bands_of("corrugated", &bs);
    wr_synth_params sp;
    wr_synth_params_default(&sp);
    sp.seed = 11;
    wr_random_params p;
    wr_random_params_default(&p);
    p.sim.load_N = 35000.0;
    wr_error err = {0};
    omp_set_num_threads(nthreads);
    int rc = wr_random_realisations(&p, &m.hertz, &m.ops, &bs, &sp, 3, alpha_R, &m, res, st,
                                    &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, WR_OK);
    wr_ss_destroy(m.ss);
}

static void realisations_spread_nondegenerate_and_independent_of_thread_count(void **state)
{
    (void)state;
    wr_random_stats s1, s2;
    wr_random_result r1[3], r2[3];
    memset(&s1, 0, sizeof s1);
    memset(&s2, 0, sizeof s2);
    run_realisations(1, &s1, r1);
    run_realisations(2, &s2, r2);
    assert_memory_equal(&s1, &s2, sizeof s1);
    assert_memory_equal(r1, r2, sizeof r1);
    assert_int_equal(s1.nreal, 3);
    assert_int_equal(s1.first_seed, 11);
    const wr_spread *m = &s1.mean_abs_diff_dB;
    print_message("  corrugated 35 kN, 3 realisations (seeds 11..13): mean|dL| mean %.3f "
                  "[%.3f, %.3f] p05 %.3f p95 %.3f dB; loss %.3f [%.3f, %.3f] %%\n",
                  m->mean, m->min, m->max, m->p05, m->p95, s1.loss_of_contact_percent.mean,
                  s1.loss_of_contact_percent.min, s1.loss_of_contact_percent.max);
    assert_true(m->max > m->min);
    assert_true(m->min <= m->p05 && m->p05 <= m->mean && m->mean <= m->p95 && m->p95 <= m->max);
    int nondeg = 0;
    for (int b = 0; b < s1.bands.n; b++) {
        const wr_spread *d = &s1.level_nl_dB[b];
        assert_true(d->min <= d->mean && d->mean <= d->max);
        assert_true(d->min <= d->p05 && d->p95 <= d->max);
        nondeg += d->max > d->min;
    }
    assert_int_equal(nondeg, s1.bands.n);
}

static void spread_percentiles_follow_type7_interpolation(void **state)
{
    (void)state;
    const double v[5] = {3.25, -1.5, 7.0, 2.125, 0.5};
    wr_spread s;
    wr_spread_of(v, 5, NULL, &s);
    /* sorted: -1.5 0.5 2.125 3.25 7; h = 4 q: p05 at 0.2 -> -1.1, p95 at 3.8 -> 6.25 */
    assert_true(fabs(s.mean - 2.275) < 1e-12);
    assert_true(s.min == -1.5 && s.max == 7.0);
    assert_true(fabs(s.p05 - -1.1) < 1e-12 && fabs(s.p95 - 6.25) < 1e-12);
    const double bad[2] = {1.0, NAN};
    wr_spread_of(bad, 2, NULL, &s);
    assert_true(isnan(s.mean));
}

/* A synthesised series written out as 2 periods and loaded back: declared periodic it gives
 * the same result; as a non-periodic record (Welch/Hann) the levels move by the leakage. */
static void loaded_record_with_period_is_periodic_and_welch_leaks(void **state)
{
    (void)state;
    model m;
    model_init(&m);
    wr_band_spectrum bs;
    bands_of("tread-braked", &bs);
    wr_synth_params sp;
    wr_synth_params_default(&sp);
    wr_rough_series *s = NULL, *l = NULL;
    wr_error err = {0};
    assert_int_equal(wr_rough_synth(&bs, &sp, &s, &err), WR_OK);
    char path[] = "/tmp/wrsim_test_random_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fprintf(fp, "t_s,roughness_m\n");
    for (size_t i = 0; i < 6 * s->n; i++)
        fprintf(fp, "%.17g,%.17g\n", (double)i / s->fs_Hz, s->r_m[i % s->n]);
    fclose(fp);
    assert_int_equal(wr_rough_series_load(path, 1e-6, &l, &err), WR_OK);
    wr_random_params p;
    wr_random_params_default(&p);
    p.sim.load_N = 50000.0;
    wr_random_result rw, rp, rs;
    int rc = wr_random_run(&p, &m.hertz, &m.ops, l, alpha_R, &m, NULL, NULL, &rw, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, WR_OK);
    assert_int_equal(rw.periodic, 0);
    assert_true(rw.welch_segments >= 9);
    assert_true(isnan(rw.level_eq1_dB[0]));
    /* wrong period rejected, right period accepted */
    assert_int_equal(wr_random_series_set_period(l, 0.15, 1e-6, &err), WR_EINVAL);
    assert_int_equal(wr_random_series_set_period(l, 0.2, 1e-6, &err), WR_OK);
    assert_int_equal((int)l->n, (int)s->n);
    assert_int_equal(wr_random_run(&p, &m.hertz, &m.ops, l, alpha_R, &m, NULL, NULL, &rp, &err),
                     WR_OK);
    assert_int_equal(wr_random_run(&p, &m.hertz, &m.ops, s, alpha_R, &m, NULL, NULL, &rs, &err),
                     WR_OK);
    double dp = 0.0, dw = 0.0;
    int bw = 0;
    for (int b = 0; b < rp.bands.n; b++) {
        dp = fmax(dp, fabs(rp.nl.level_dB[b] - rs.nl.level_dB[b]));
        double d = fabs(rw.lin.level_dB[b] - rs.lin.level_dB[b]);
        if (d > dw) {
            dw = d;
            bw = b;
        }
    }
    print_message("  loaded + period vs synthesised: max %.2e dB; Welch (%zu segments) vs exact: "
                  "max %.3f dB (%g Hz band)\n",
                  dp, rw.welch_segments, dw, rs.bands.band[bw].nominal_Hz);
    assert_true(rp.periodic == 1 && dp < 1e-6);
    assert_true(dw < 3.0);
    remove(path);
    wr_rough_series_destroy(s);
    wr_rough_series_destroy(l);
    wr_ss_destroy(m.ss);
}

static void invalid_inputs_give_EINVAL(void **state)
{
    (void)state;
    model m;
    model_init(&m);
    wr_error err = {0};
    wr_band_spectrum bs;
    assert_int_equal(wr_random_spectrum_bands("no-such-spectrum", WRSIM_DATA_DIR, NAN, 50, 5000,
                                              &bs, NULL, &err),
                     WR_EINVAL);
    assert_int_equal(wr_random_spectrum_bands("corrugated", WRSIM_DATA_DIR, -3.0, 50, 5000, &bs,
                                              NULL, &err),
                     WR_EINVAL);
    assert_non_null(strstr(err.msg, "speed"));
    bands_of("corrugated", &bs);
    wr_synth_params sp;
    wr_synth_params_default(&sp);
    wr_random_params p;
    wr_random_params_default(&p);
    assert_int_equal(wr_random_realisations(&p, &m.hertz, &m.ops, &bs, &sp, 0, alpha_R, &m, NULL,
                                            NULL, &err),
                     WR_EINVAL);
    assert_non_null(strstr(err.msg, "realisations"));
    p.analysis_periods = 1.5;
    assert_int_equal(wr_random_params_check(&p, &err), WR_EINVAL);
    wr_random_params_default(&p);
    p.max_transient_periods = 0;
    assert_int_equal(wr_random_params_check(&p, &err), WR_EINVAL);
    wr_ss_destroy(m.ss);
}

static int setup(void **state)
{
    (void)state;
    run_case("corrugated", 25000.0, 1, &corr25, NULL);
    run_case("corrugated", 50000.0, 1, &corr50, NULL);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(linear_time_domain_matches_eq1_line_sum_within_0_05_dB_every_band),
        cmocka_unit_test(mean_nonlinear_force_equals_load_in_steady_state),
        cmocka_unit_test(corrugated_25kN_loses_contact_and_deviates_more_than_50kN),
        cmocka_unit_test(tread_braked_at_50kN_differs_less_than_0_5_dB_every_band),
        cmocka_unit_test(same_seed_same_bytes_different_seed_different_series_same_bands),
        cmocka_unit_test(realisations_spread_nondegenerate_and_independent_of_thread_count),
        cmocka_unit_test(spread_percentiles_follow_type7_interpolation),
        cmocka_unit_test(loaded_record_with_period_is_periodic_and_welch_leaks),
        cmocka_unit_test(invalid_inputs_give_EINVAL),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
