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
    assert_int_equal(wr_api_set_text(a, "load", "25kN", &err), WR_EINVAL);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(settings_are_checked_by_name),
        cmocka_unit_test(harmonic_equals_the_direct_call),
        cmocka_unit_test(receptance_and_roughness_equal_the_direct_calls),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
