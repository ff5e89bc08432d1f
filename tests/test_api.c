/*
 * The flat binding interface (wrsim/api.h) against the library called directly: the same
 * case through wr_api_* and through wr_harmonic_run / wr_track_receptance / wr_rough_synth must
 * give identical numbers (same arithmetic), and every error path names the setting. Runs under
 * the sanitizers too (the Python tests, which use the same interface, do not).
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

static int key_index(int (*nkeys)(void), const char *(*key)(int), const char *name)
{
    for (int i = 0; i < nkeys(); i++)
        if (!strcmp(key(i), name)) return i;
    return -1;
}

static void settings_are_checked_by_name(void **state)
{
    (void)state;
    wr_api *a = NULL;
    wr_error err = {0};
    assert_int_equal(wr_api_create(&a, &err), WR_OK);
    assert_int_equal(wr_api_set(a, "no-such", 1.0, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "'no-such'"));
    assert_int_equal(wr_api_set(a, "supports", 1.5, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "supports"));
    assert_int_equal(wr_api_set(a, "track", 3.0, &err), WR_EINVAL);
    /* a number as text takes its unit, as the CLI's option (wrsim/units.h) */
    assert_int_equal(wr_api_set_text(a, "load", "25kX", &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "setting 'load': '25kX': unknown unit 'kX' (expected N)"));
    assert_int_equal(wr_api_set_text(a, "load", "25km/h", &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "unit 'km/h' is not a unit of N"));
    assert_int_equal(wr_api_set_text(a, "load", "50kN", &err), WR_OK);
    double pv[32];
    assert_true(wr_api_params_nkeys() <= 32);
    assert_int_equal(wr_api_params(a, pv, &err), WR_OK);
    assert_string_equal(wr_api_params_key(0), "load_N");
    assert_true(pv[0] == 50e3); /* exactly: 50 x 1e3 */
    assert_int_equal(wr_api_set_array(a, "track-a", 0, NULL, &err), WR_EINVAL);
    assert_int_equal(wr_api_set_text(a, "track", "bumpy", &err), WR_OK);
    double v[64];
    assert_int_equal(wr_api_harmonic(a, 180.0, NAN, 1.0, v, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "'bumpy'"));
    assert_int_equal(wr_api_set_text(a, "track", "mdof", &err), WR_OK);
    assert_int_equal(wr_api_harmonic(a, -3.0, NAN, 1.0, v, &err), WR_EINVAL);
    assert_null(wr_api_harmonic_key(-1));
    assert_null(wr_api_random_col(wr_api_random_ncols()));
    wr_api_destroy(a);
    wr_api_destroy(NULL);
}

static void harmonic_equals_the_direct_call(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_api *a = NULL;
    assert_int_equal(wr_api_create(&a, &err), WR_OK);
    assert_int_equal(wr_api_set(a, "load", 37.3e3, &err), WR_OK);
    double v[64];
    assert_true(wr_api_harmonic_nkeys() <= 64);
    assert_int_equal(wr_api_harmonic(a, 217.4, NAN, 1.7, v, &err), WR_OK);
    /* direct: Table 2 track, Hertz of Table 1 */
    wr_tf tf;
    wr_tf_table2(&tf);
    wr_ss *ss = NULL;
    assert_int_equal(wr_ss_from_tf(&tf, WR_SS_AUTO, &ss, &err), WR_OK);
    wr_track_ops ops;
    wr_track_ops_from_ss(ss, &ops);
    wr_contact law;
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &law, &err), WR_OK);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.sim.load_N = 37.3e3;
    hp.freq_Hz = 217.4;
    hp.amplitude_m = wr_fig4_amplitude_m(217.4, 1.7);
    wr_harmonic_result r;
    assert_int_equal(wr_harmonic_run(&hp, &law, &ops, &r, NULL, NULL, &err), WR_OK);
    int i = key_index(wr_api_harmonic_nkeys, wr_api_harmonic_key, "max_dynamic_force_N");
    assert_true(i >= 0);
    assert_true(v[i] == r.max_dynamic_force_N); /* bit-identical */
    i = key_index(wr_api_harmonic_nkeys, wr_api_harmonic_key, "harmonic_2_N");
    assert_true(v[i] == r.harmonic_N[1]);
    i = key_index(wr_api_harmonic_nkeys, wr_api_harmonic_key, "converged");
    assert_true(v[i] == 1.0);
    wr_ss_destroy(ss);
    wr_api_destroy(a);
}

static void receptance_and_roughness_equal_the_direct_calls(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_api *a = NULL;
    assert_int_equal(wr_api_create(&a, &err), WR_OK);
    assert_int_equal(wr_api_set_text(a, "track", "discrete", &err), WR_OK);
    assert_int_equal(wr_api_set_text(a, "position", "0.137", &err), WR_OK);
    const double f[2] = {413.0, 1071.0};
    double h[4];
    assert_int_equal(wr_api_receptance(a, 2, f, h, &err), WR_OK);
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    tm.x_m = 0.137;
    for (int k = 0; k < 2; k++) {
        wr_complex want;
        assert_int_equal(wr_track_receptance(&tm, f[k], &want, &err), WR_OK);
        assert_true(h[2 * k] == creal(want) && h[2 * k + 1] == cimag(want));
    }
    assert_int_equal(wr_api_set_text(a, "position", "near", &err), WR_OK);
    assert_int_equal(wr_api_receptance(a, 2, f, h, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "'near'"));
    /* roughness: 1.5 periods of a 2.5 Hz-spaced, 12.8 kHz series, seed 9 */
    assert_int_equal(wr_api_set(a, "seed", 9, &err), WR_OK);
    assert_int_equal(wr_api_set(a, "df", 2.5, &err), WR_OK);
    assert_int_equal(wr_api_set(a, "fs", 12800.0, &err), WR_OK);
    static double r[7680];
    assert_int_equal(wr_api_roughness(a, "corrugated", NAN, 7680, r, &err), WR_OK);
    wr_band_spectrum bs;
    assert_int_equal(wr_random_spectrum_bands("corrugated", NULL, NAN, 50, 5000, &bs, NULL, &err),
                     WR_OK);
    wr_synth_params sp;
    wr_synth_params_default(&sp);
    sp.seed = 9;
    sp.df_Hz = 2.5;
    sp.fs_Hz = 12800.0;
    wr_rough_series *s = NULL;
    assert_int_equal(wr_rough_synth(&bs, &sp, &s, &err), WR_OK);
    assert_int_equal(s->n, 5120);
    for (size_t i = 0; i < 7680; i++) assert_true(r[i] == s->r_m[i % s->n]);
    wr_rough_series_destroy(s);
    assert_int_equal(wr_api_set(a, "seed", -1, &err), WR_OK);
    assert_int_equal(wr_api_roughness(a, "corrugated", NAN, 10, r, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "seed"));
    wr_api_destroy(a);
}

/* One handle, two cases: one wheel, then two wheels with a longer history. The history's rows
 * widen from 6 to 11 doubles (its buffer counts doubles, not rows: the second run overran the
 * first run's buffer before), each wheel's values come back, and a setting or a failed run
 * leaves no stale results behind. */
static void history_and_wheels_follow_the_handle(void **state)
{
    (void)state;
    wr_api *a = NULL;
    wr_error err = {0};
    double v[64], w[64];
    size_t n1 = 0, n2 = 0;
    int nw = 0;
    assert_int_equal(wr_api_create(&a, &err), WR_OK);
    assert_int_equal(wr_api_harmonic(a, 500.0, NAN, 1.0, v, &err), WR_OK);
    assert_int_equal(wr_api_history(a, NULL, 0, &n1, &nw, &err), WR_OK);
    assert_true(n1 > 0 && nw == 1);
    assert_int_equal(wr_api_set_text(a, "track", "continuous", &err), WR_OK);
    assert_int_equal(wr_api_history(a, NULL, 0, &n2, &nw, &err), WR_OK);
    assert_true(n2 == 0); /* a setting: the old model's history is gone */
    assert_int_equal(wr_api_set(a, "wheels", 2, &err), WR_OK);
    assert_int_equal(wr_api_set(a, "axle-spacing", 2.5, &err), WR_OK);
    assert_int_equal(wr_api_set(a, "speed", 30.0, &err), WR_OK);
    assert_int_equal(wr_api_set(a, "periods", 20, &err), WR_OK);
    assert_int_equal(wr_api_harmonic(a, 500.0, NAN, 1.0, v, &err), WR_OK);
    assert_int_equal(wr_api_history(a, NULL, 0, &n2, &nw, &err), WR_OK);
    assert_true(nw == 2 && n2 > 4 * n1);
    double *h = malloc(sizeof(double) * n2 * 11);
    assert_int_equal(wr_api_history(a, h, n2 * 11, &n2, &nw, &err), WR_OK);
    const int kf1 = 1 + 4, kf = 1 + 5 * 1 + 4; /* wheel 1's and wheel 2's force_N */
    double fmax = 0, fmax1 = 0, dt_min = INFINITY;
    for (size_t i = 0; i < n2; i++) {
        assert_true(isfinite(h[i * 11]) && isfinite(h[i * 11 + kf]));
        fmax = fmax > h[i * 11 + kf] ? fmax : h[i * 11 + kf];
        fmax1 = fmax1 > h[i * 11 + kf1] ? fmax1 : h[i * 11 + kf1];
        if (i) dt_min = fmin(dt_min, h[i * 11] - h[(i - 1) * 11]);
    }
    assert_true(dt_min > 0); /* rows in time order */
    const int kd = key_index(wr_api_harmonic_nkeys, wr_api_harmonic_key, "max_force_N");
    assert_int_equal(wr_api_harmonic_wheel(a, 1, w, &err), WR_OK);
    /* the history's largest force is wheel 2's peak (the analysed periods and the history's
     * 20 agree to 1e-5; measured 8e-7), not wheel 1's */
    assert_true(fabs(fmax - w[kd]) <= 1e-5 * w[kd]);
    assert_true(fabs(fmax1 - v[kd]) <= 1e-5 * v[kd]); /* and wheel 1's, at the top level */
    assert_int_equal(wr_api_harmonic_wheel(a, 2, w, &err), WR_EINVAL);
    /* a failed run (no steady state within t-max) leaves neither wheels nor history */
    assert_int_equal(wr_api_set(a, "t-max", 8e-3, &err), WR_OK); /* 4 periods */
    assert_int_equal(wr_api_harmonic(a, 500.0, NAN, 1.0, v, &err), WR_ECONVERGE);
    assert_int_equal(wr_api_harmonic_wheel(a, 0, w, &err), WR_EINVAL);
    assert_int_equal(wr_api_history(a, NULL, 0, &n2, &nw, &err), WR_OK);
    assert_true(n2 == 0);
    free(h);
    wr_api_destroy(a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(settings_are_checked_by_name),
        cmocka_unit_test(harmonic_equals_the_direct_call),
        cmocka_unit_test(receptance_and_roughness_equal_the_direct_calls),
        cmocka_unit_test(history_and_wheels_follow_the_handle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
