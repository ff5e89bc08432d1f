/*
 * Library-wide settings: the thread count of the parallel loops and the run-time version.
 * The sweep (wr_harmonic_sweep, TM 852 Fig. 5) must give bit-identical rows on 1 and 2 threads,
 * and its parallel loop must run on exactly the team size set (seen from inside the loop,
 * through a track whose derivative records omp_get_num_threads()).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <omp.h>
#include <stdatomic.h>
#include <string.h>

#include "wrsim.h"

static void version_matches_the_header(void **state)
{
    (void)state;
    assert_string_equal(wr_version(), WRSIM_VERSION);
}

static void thread_count_rejects_negative_and_restores_default(void **state)
{
    (void)state;
    wr_error err = {0};
    assert_int_equal(wr_set_num_threads(-2, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "-2"));
    assert_int_equal(wr_set_num_threads(3, &err), WR_OK);
    assert_int_equal(wr_get_num_threads(), 3);
    assert_int_equal(wr_set_num_threads(0, &err), WR_OK);
    assert_int_equal(wr_get_num_threads(), omp_get_max_threads());
}

/* A track that forwards to the Table 2 state space and records the OpenMP team size. */
typedef struct spy {
    wr_track_ops inner;
    atomic_int team;
} spy;

static void spy_deriv(const void *self, const double *x, double f, double *dxdt)
{
    spy *s = (spy *)self;
    atomic_store(&s->team, omp_get_num_threads());
    s->inner.deriv(s->inner.self, x, f, dxdt);
}
static double spy_output(const void *self, const double *x)
{
    const spy *s = self;
    return s->inner.output(s->inner.self, x);
}
static int spy_equilibrium(const void *self, double f, double *x, wr_error *err)
{
    const spy *s = self;
    return s->inner.equilibrium(s->inner.self, f, x, err);
}

static wr_complex alpha_table2(const void *ctx, double f_Hz)
{
    return wr_tf_eval(ctx, 2.0 * M_PI * f_Hz);
}

static void sweep_runs_on_the_set_team_and_rows_do_not_depend_on_it(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_tf tf;
    wr_tf_table2(&tf);
    wr_ss *ss = NULL;
    assert_int_equal(wr_ss_from_tf(&tf, WR_SS_AUTO, &ss, &err), WR_OK);
    spy s;
    wr_track_ops_from_ss(ss, &s.inner);
    atomic_init(&s.team, 0);
    wr_track_ops ops = s.inner;
    ops.deriv = spy_deriv;
    ops.output = spy_output;
    ops.equilibrium = spy_equilibrium;
    ops.self = &s;
    wr_contact nl, lin;
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &nl, &err), WR_OK);
    assert_int_equal(wr_contact_linearise(&nl, hp.sim.load_N, &lin, &err), WR_OK);
    const double f_Hz[4] = {113.7, 180.0, 237.5, 412.9};
    static wr_sweep_row rows[2][4];
    for (int t = 1; t <= 2; t++) {
        assert_int_equal(wr_set_num_threads(t, &err), WR_OK);
        assert_int_equal(wr_harmonic_sweep(&hp, f_Hz, 4, 1.0, &nl, &lin, &ops, alpha_table2, &tf,
                                           rows[t - 1], &err),
                         WR_OK);
        assert_int_equal(atomic_load(&s.team), t);
    }
    for (int i = 0; i < 4; i++) {
        assert_true(rows[0][i].nl.max_dynamic_force_N > 0.0);
        /* bit-identical: the same arithmetic in the same order on any thread */
        assert_memory_equal(&rows[0][i].nl, &rows[1][i].nl, sizeof rows[0][i].nl);
        assert_memory_equal(&rows[0][i].lin, &rows[1][i].lin, sizeof rows[0][i].lin);
    }
    assert_int_equal(wr_set_num_threads(0, &err), WR_OK);
    wr_ss_destroy(ss);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(version_matches_the_header),
        cmocka_unit_test(thread_count_rejects_negative_and_restores_default),
        cmocka_unit_test(sweep_runs_on_the_set_team_and_rows_do_not_depend_on_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
