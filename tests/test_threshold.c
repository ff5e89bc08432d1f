/*
 * Threshold search (wrsim/threshold.h): the bracket holds the exact crossing of analytic
 * measures, is as narrow as the tolerance asks, costs the runs bisection predicts, finds where
 * a condition that holds at the start stops holding, reports no crossing, and refuses bad
 * parameters. The physical thresholds are tested against eq. (1) in tests/cli_threshold.sh.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include "wrsim.h"

typedef struct lin {
    double x0;   /* crossing */
    int calls;
    int fail_at; /* fail on this call (0: never) */
} lin;

/* g = x0 - x: positive below the crossing, the condition holds above it */
static int g_line(void *ctx, double x, double *g, wr_error *err)
{
    lin *c = ctx;
    if (++c->calls == c->fail_at) return wr_error_set(err, WR_ECONVERGE, "failing on purpose");
    *g = c->x0 - x;
    return WR_OK;
}

/* a step: 1 below x0, 0 (the condition holds, g <= 0) from x0 on: only the sign is usable */
static int g_step(void *ctx, double x, double *g, wr_error *err)
{
    (void)err;
    lin *c = ctx;
    c->calls++;
    *g = x < c->x0 ? 1.0 : 0.0;
    return WR_OK;
}

static void bracket_holds_exact_crossing_to_tolerance(void **state)
{
    (void)state;
    wr_threshold_params p;
    wr_threshold_params_default(&p);
    p.from = 1e-6;
    p.to = 1e-3;
    p.rel_tol = 1e-4;
    lin c = {4.2385e-5, 0, 0};
    wr_threshold_result r;
    wr_error err = {0};
    assert_int_equal(wr_threshold_find(&p, g_line, &c, &r, &err), WR_OK);
    assert_true(r.found && r.holds_above);
    assert_true(r.lo <= c.x0 && c.x0 <= r.hi);
    assert_true(r.hi - r.lo <= 1e-4 * r.hi);
    assert_true(r.g_lo > 0 && r.g_hi <= 0);
    assert_int_equal(r.runs, c.calls);
    /* geometric grid of 9 points over 3 decades: ratio 10^(3/8); bisection in log x halves it
     * until log(hi/lo) <= ~1e-4: ceil(log2(ln(10^(3/8)) / 1e-4)) = 14 steps (+- 1 for the
     * relative-width test) */
    int bis = r.runs - r.scan_runs;
    assert_true(bis >= 13 && bis <= 15);
    assert_true(r.scan_runs == 6); /* x0 lies between grid points 4 and 5 (0-based), 3.2e-5..7.5e-5 */
}

static void step_measure_converges_and_uniform_grid_without_positive_range(void **state)
{
    (void)state;
    wr_threshold_params p;
    wr_threshold_params_default(&p);
    p.from = -2.0;
    p.to = 3.0; /* not both positive: uniform grid, arithmetic bisection */
    p.rel_tol = 1e-6;
    lin c = {0.7531, 0, 0};
    wr_threshold_result r;
    assert_int_equal(wr_threshold_find(&p, g_step, &c, &r, NULL), WR_OK);
    assert_true(r.found && r.lo < c.x0 && c.x0 <= r.hi && r.hi - r.lo <= 1e-6 * fabs(r.hi));
    assert_true(fabs(r.value - c.x0) < 1e-6);
}

static void condition_holding_at_start_finds_where_it_stops(void **state)
{
    (void)state;
    /* g = x - x0 <= 0 below x0: e.g. loss of contact at low loads */
    wr_threshold_params p;
    wr_threshold_params_default(&p);
    p.from = 1e3;
    p.to = 3e5;
    lin c = {-46294.3, 0, 0};
    wr_threshold_result r;
    /* g_line gives x0 - x = -46294.3 - x < 0 always: no crossing */
    assert_int_equal(wr_threshold_find(&p, g_line, &c, &r, NULL), WR_OK);
    assert_false(r.found);
    assert_true(isnan(r.value) && r.lo == 1e3 && r.hi == 3e5 && r.runs == 9);
    /* scanning downwards from 3e5 towards 1e3 with g = x0 - x, x0 = 46294.3: the condition
     * holds at the start (g < 0) and stops below x0 */
    c = (lin){46294.3, 0, 0};
    p.from = 3e5;
    p.to = 1e3;
    assert_int_equal(wr_threshold_find(&p, g_line, &c, &r, NULL), WR_OK);
    assert_true(r.found && r.holds_above && r.lo <= c.x0 && c.x0 <= r.hi);
    assert_true(r.g_from < 0);
}

static void failures_and_bad_parameters_are_reported(void **state)
{
    (void)state;
    wr_threshold_params p;
    wr_threshold_params_default(&p);
    wr_threshold_result r;
    wr_error err = {0};
    lin c = {2.385, 0, 0};
    assert_int_equal(wr_threshold_find(&p, g_line, &c, &r, &err), WR_EINVAL); /* from = NAN */
    p.from = 1;
    p.to = 1;
    assert_int_equal(wr_threshold_find(&p, g_line, &c, &r, &err), WR_EINVAL);
    p.to = 10;
    p.scan_points = 1;
    assert_int_equal(wr_threshold_find(&p, g_line, &c, &r, &err), WR_EINVAL);
    p.scan_points = 9;
    p.rel_tol = 0;
    assert_int_equal(wr_threshold_find(&p, g_line, &c, &r, &err), WR_EINVAL);
    p.rel_tol = 1e-12;
    p.max_runs = 12;
    assert_int_equal(wr_threshold_find(&p, g_line, &c, &r, &err), WR_ECONVERGE);
    assert_int_equal(r.runs, 12);
    assert_true(r.lo <= c.x0 && c.x0 <= r.hi); /* the bracket so far is still valid */
    p.rel_tol = 1e-3;
    p.max_runs = 100;
    c = (lin){2.385, 0, 3};
    assert_int_equal(wr_threshold_find(&p, g_line, &c, &r, &err), WR_ECONVERGE);
    assert_string_equal(err.msg, "failing on purpose");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bracket_holds_exact_crossing_to_tolerance),
        cmocka_unit_test(step_measure_converges_and_uniform_grid_without_positive_range),
        cmocka_unit_test(condition_holding_at_start_finds_where_it_stops),
        cmocka_unit_test(failures_and_bad_parameters_are_reported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
