/*
 * The track decay rate (wrsim/decay.h, issue 22 section 1), against what it was not built
 * from:
 *   1. the summation over transfer receptances against the wave decay 8.686 |Im k| of the
 *      continuous track, in every 1/3-octave band where the wave propagates (Re k > 20 |Im k|):
 *      within 0.5 dB/m (the tolerance; measured at most 0.38 dB/m, at 1 kHz, where the
 *      near-field wave still adds to the point receptance);
 *   2. a single decaying wave: at 5 kHz the near field is negligible and the two agree within
 *      1 %;
 *   3. the discrete track shows the pinned-pinned stop band: its decay rate in the 1.25 kHz band
 *      (above f_pp = 1058 Hz) is at least twice the continuous track's and above both
 *      neighbouring bands (measured 3.5 against 1.1 dB/m; 1.8 and 0.8 dB/m at 1 and 1.6 kHz);
 *   4. a stiffer pad raises the decay rate above 500 Hz: pad x 3 raises it in every band
 *      630 Hz - 5 kHz (measured 5.9 -> 25.9 dB/m at 630 Hz, 0.82 -> 1.15 dB/m at 5 kHz);
 *   5. bad input named: a rational track, a grid step beyond max/4, 0 points per band.
 */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "wrsim.h"

static double band(int b) { return pow(10.0, b / 10.0); } /* exact 1/3-octave centres */

static void wave_equals_sum_where_propagating(void **state)
{
    (void)state;
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    wr_decay_params p;
    wr_decay_params_default(&p);
    wr_error e = {0};
    int checked = 0;
    double worst = 0.0;
    for (int b = 17; b <= 37; b++) {
        double dw, ds;
        wr_complex k;
        assert_int_equal(wr_track_decay_wave(&tm, band(b), &dw, &k, &e), WR_OK);
        assert_int_equal(wr_track_decay_sum(&tm, band(b), &p, &ds, NULL, &e), WR_OK);
        assert_true(fabs(dw - 8.685889638065036 * fabs(cimag(k))) < 1e-12 * dw);
        if (creal(k) > 20.0 * fabs(cimag(k))) {
            worst = fmax(worst, fabs(dw - ds));
            checked++;
        }
        if (b == 37) /* 5 kHz: one wave */
            assert_true(fabs(ds / dw - 1.0) < 0.01);
    }
    print_message("wave vs summation where the wave propagates: %d bands, max %.3f dB/m\n",
                  checked, worst);
    assert_true(checked >= 8);
    assert_true(worst < 0.5);
}

static void discrete_pinned_pinned_and_stiff_pad(void **state)
{
    (void)state;
    wr_error e = {0};
    wr_decay_params p;
    wr_decay_params_default(&p);
    p.points_per_band = 3;
    wr_track_model d, c;
    wr_track_model_default(&d, WR_TRACK_DISCRETE);
    wr_track_model_default(&c, WR_TRACK_CONTINUOUS);
    double fc[3] = {band(30), band(31), band(32)}, wd[3], sd[3], wc[3], sc[3];
    assert_int_equal(wr_track_decay_bands(&d, 3, fc, &p, wd, sd, NULL, &e), WR_OK);
    assert_int_equal(wr_track_decay_bands(&c, 3, fc, &p, wc, sc, NULL, &e), WR_OK);
    print_message("discrete 1 / 1.25 / 1.6 kHz: %.2f %.2f %.2f dB/m; continuous %.2f %.2f %.2f\n",
                  sd[0], sd[1], sd[2], sc[0], sc[1], sc[2]);
    assert_true(isnan(wd[1]) && isfinite(wc[1]));
    assert_true(sd[1] > 2.0 * sc[1] && sd[1] > sd[0] && sd[1] > sd[2]);
    /* pad x 3 (continuous, per metre) */
    wr_track_model s = c;
    s.continuous.foundation.k_pad_N_m2 *= 3.0;
    for (int b = 28; b <= 37; b++) {
        double lo, hi;
        assert_int_equal(wr_track_decay_sum(&c, band(b), &p, &lo, NULL, &e), WR_OK);
        assert_int_equal(wr_track_decay_sum(&s, band(b), &p, &hi, NULL, &e), WR_OK);
        assert_true(hi > lo);
    }
}

static void bad_input_named(void **state)
{
    (void)state;
    wr_error e = {0};
    wr_decay_params p;
    wr_decay_params_default(&p);
    wr_track_model r, c;
    wr_track_model_default(&r, WR_TRACK_RATIONAL);
    wr_track_model_default(&c, WR_TRACK_CONTINUOUS);
    double v;
    assert_int_equal(wr_track_decay_sum(&r, 500.0, &p, &v, NULL, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "transfer receptances"));
    assert_int_equal(wr_track_decay_wave(&r, 500.0, &v, NULL, &e), WR_EINVAL);
    p.step_m = 100.0;
    assert_int_equal(wr_track_decay_sum(&c, 500.0, &p, &v, NULL, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "grid step 100 m"));
    p.step_m = 0.0;
    p.points_per_band = 0;
    assert_int_equal(wr_track_decay_sum(&c, 500.0, &p, &v, NULL, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "points per band = 0"));
    p.points_per_band = 5;
    assert_int_equal(wr_track_decay_sum(&c, NAN, &p, &v, NULL, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "band centre"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(wave_equals_sum_where_propagating),
        cmocka_unit_test(discrete_pinned_pinned_and_stiff_pad),
        cmocka_unit_test(bad_input_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
