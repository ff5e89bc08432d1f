/*
 * Unit tests of wrsim/repro.h other than the claims regression (test_repro_claims.c): the
 * one peak/minimum finder against an analytic curve, the paper's loads, the options check,
 * and a one-figure run whose table matches the closed form it tabulates (Fig. 4).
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

/* y = -(ln x - ln 300)^2 on a log grid: one peak at 300 Hz, off-grid; the parabola in ln x
 * is exact, so the refined peak is 300 Hz to rounding. y = cos(ln x) has alternating
 * extrema at ln x = k pi. */
static void extrema_of_analytic_curves(void **state)
{
    (void)state;
    enum { N = 41 };
    double x[N], y[N];
    for (int i = 0; i < N; i++) {
        x[i] = 50.0 * pow(100.0, i / (N - 1.0));
        y[i] = -pow(log(x[i]) - log(300.0), 2);
    }
    wr_extremum e[4];
    assert_int_equal(wr_local_extrema(x, y, N, e, 4), 1);
    assert_true(e[0].is_peak);
    assert_true(fabs(e[0].x_fit / 300.0 - 1) < 1e-9);
    assert_true(fabs(e[0].y_fit) < 1e-12);
    double yp;
    assert_true(fabs(wr_peak_in(x, y, N, 50, 5000, &yp) - e[0].x) == 0);
    assert_true(yp == e[0].y);
    assert_true(isnan(wr_peak_in(x, y, N, 1000, 5000, NULL))); /* no peak there */
    /* window extremes include the end samples */
    double ym;
    assert_true(wr_extreme_in(x, y, N, 50, 5000, 0, &ym) == x[N - 1]);
    assert_true(ym == y[N - 1]);
    assert_true(isnan(wr_extreme_in(x, y, N, 6000, 7000, 1, NULL)));
    for (int i = 0; i < N; i++) {
        x[i] = exp(0.05 + 4 * M_PI * i / (N - 1.0));
        y[i] = cos(log(x[i]));
    }
    int n = wr_local_extrema(x, y, N, e, 4);
    assert_int_equal(n, 3); /* minima at pi, 3 pi; a peak at 2 pi */
    for (int k = 0; k < 3; k++) {
        assert_int_equal(e[k].is_peak, k == 1);
        assert_true(fabs(log(e[k].x_fit) - (k + 1) * M_PI) < 0.01);
    }
}

static void loads_spectra_and_options(void **state)
{
    (void)state;
    const double *L = wr_tm852_loads_N();
    const double expect[WR_TM852_NLOADS] = {10e3, 15e3, 25e3, 35e3, 50e3, 70e3, 100e3};
    for (int i = 0; i < WR_TM852_NLOADS; i++) assert_true(L[i] == expect[i]);
    assert_string_equal(wr_tm852_spectrum_name(2), "corrugated");
    assert_null(wr_tm852_spectrum_name(4));
    wr_repro_options o;
    wr_repro_options_default(&o);
    wr_error err = {0};
    assert_int_equal(wr_repro_options_check(&o, &err), WR_OK);
    o.figures = "fig04,fig99";
    assert_int_equal(wr_repro_options_check(&o, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "unknown figure 'fig99'"));
    o.figures = "fig04";
    o.realisations = 1001;
    assert_int_equal(wr_repro_options_check(&o, &err), WR_EINVAL);
    o.realisations = 2;
    o.seed = UINT32_MAX;
    assert_int_equal(wr_repro_options_check(&o, &err), WR_EINVAL);
    o.seed = 1;
    assert_true(wr_repro_wanted(&o, "fig04") && !wr_repro_wanted(&o, "fig05"));
}

/* A stop from the progress callback ends the run with WR_ESTOP and no result. */
static int stop_at_once(void *ctx, const char *msg)
{
    (void)msg;
    ++*(int *)ctx;
    return 1;
}

static void fig04_table_is_the_closed_form_and_stop_works(void **state)
{
    (void)state;
    wr_repro_options o;
    wr_repro_options_default(&o);
    o.quick = 1;
    o.figures = "fig04";
    wr_repro_result *r = NULL;
    wr_error err = {0};
    assert_int_equal(wr_repro_run(&o, NULL, NULL, &r, &err), WR_OK);
    const wr_table *t = wr_repro_table_get(r, "fig04.csv");
    assert_non_null(t);
    int cf = wr_table_column(t, "f_Hz"), ca = wr_table_column(t, "amplitude_um");
    assert_true(cf >= 0 && ca >= 0 && t->nrows > 100);
    for (int i = 0; i < t->nrows; i++) {
        double f = wr_table_value(t, i, cf);
        assert_true(fabs(wr_table_value(t, i, ca) - 10.0 * 1000.0 / f) <= 1e-12 * 10000.0 / f);
    }
    /* claims of unselected figures are not computed */
    assert_int_equal(wr_repro_claim_get(r, 1)->verdict, WR_REPRO_PENDING);
    assert_int_equal(wr_repro_claim_get(r, 3)->verdict, WR_REPRO_AGREES);
    wr_repro_result_destroy(r);
    int calls = 0;
    o.figures = NULL;
    assert_int_equal(wr_repro_run(&o, stop_at_once, &calls, &r, &err), WR_ESTOP);
    assert_null(r);
    assert_int_equal(calls, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(extrema_of_analytic_curves),
        cmocka_unit_test(loads_spectra_and_options),
        cmocka_unit_test(fig04_table_is_the_closed_form_and_stop_works),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
