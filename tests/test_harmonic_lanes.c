/*
 * The harmonic sweep in SIMD lanes (src/study/harmonic_lanes.c) against one-at-a-time runs.
 *
 * Reference, per row: wr_harmonic_run() with the Hertz law and with its linearisation, and
 * wr_eq1_eval() (what the sweep computed row by row before its runs went into lanes). The
 * sweep must give every row bit for bit (memcmp of both results and the eq. 1 numbers): for
 * 1, 3, 8, 16 and 64 lanes per thread, on 1 and 2 threads, over frequencies whose periods
 * take 128 to 2560 steps (lanes of different lengths, refilled as runs finish), at two loads
 * and two roughness scales (scale 4 loses contact at some frequencies), and with rows that
 * fail (a frequency too low for the step: its status and message are the single run's).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <string.h>

#include "wrsim.h"
#include "study/harmonic_internal.h"

static wr_complex alpha_table2(const void *ctx, double f_Hz)
{
    return wr_tf_eval(ctx, 2.0 * M_PI * f_Hz);
}

enum { NF = 12 };

typedef struct fixture {
    wr_tf tf;
    wr_ss *ss;
    wr_track_ops ops;
    wr_contact hz;
} fixture;

static int setup(void **state)
{
    static fixture fx;
    wr_tf_table2(&fx.tf);
    if (wr_ss_from_tf(&fx.tf, WR_SS_OBSERVABLE, &fx.ss, NULL)) return 1;
    wr_track_ops_from_ss(fx.ss, &fx.ops);
    if (wr_contact_hertz(WR_TABLE1_C_H, &fx.hz, NULL)) return 1;
    *state = &fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    wr_ss_destroy(fx->ss);
    return 0;
}

/* One row the old way: the two runs one after the other, then eq. (1). */
static int reference_row(const wr_harmonic_params *base, double f, double scale,
                         const wr_contact *nl, const wr_contact *lin, const fixture *fx,
                         wr_sweep_row *r, wr_error *e)
{
    memset(r, 0, sizeof *r);
    r->f_Hz = f;
    r->amplitude_m = wr_fig4_amplitude_m(f, scale);
    wr_harmonic_params hp = *base;
    hp.freq_Hz = f;
    hp.amplitude_m = r->amplitude_m;
    int s = wr_harmonic_run(&hp, nl, &fx->ops, &r->nl, NULL, NULL, e);
    if (!s) s = wr_harmonic_run(&hp, lin, &fx->ops, &r->lin, NULL, NULL, e);
    wr_eq1 q;
    if (!s) s = wr_eq1_eval(f, base->sim.wheel_mass_kg, wr_contact_linear_stiffness(lin), alpha_table2(&fx->tf, f), &q, e);
    if (!s) {
        r->max_force_eq1_N = cabs(q.F_over_R) * r->amplitude_m;
        r->deflection_ratio_eq1 = cabs(q.U_over_R);
    }
    r->status = s;
    return s;
}

static void assert_rows_equal(const wr_sweep_row *a, const wr_sweep_row *b, int n)
{
    for (int i = 0; i < n; i++) {
        assert_int_equal(a[i].status, b[i].status);
        assert_memory_equal(&a[i].nl, &b[i].nl, sizeof a[i].nl);
        assert_memory_equal(&a[i].lin, &b[i].lin, sizeof a[i].lin);
        assert_memory_equal(&a[i].max_force_eq1_N, &b[i].max_force_eq1_N, sizeof(double));
        assert_memory_equal(&a[i].deflection_ratio_eq1, &b[i].deflection_ratio_eq1,
                            sizeof(double));
        assert_true(a[i].f_Hz == b[i].f_Hz && a[i].amplitude_m == b[i].amplitude_m);
    }
}

static void sweep_rows_in_lanes_equal_single_runs_bit_for_bit(void **state)
{
    fixture *fx = *state;
    /* 40 Hz: 2560 steps per period at the default dt; 800 Hz and above: 128 */
    const double f[NF] = {40.0, 57.3, 83.0, 120.0, 175.0, 250.0, 370.0, 540.0, 800.0, 1170.0,
                          1700.0, 2500.0};
    static wr_sweep_row ref[NF], got[NF];
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.t_max_s = 1.0;
    int lossy = 0, unconverged = 0, multiple = 0;
    const int lanes[5] = {1, 3, 8, 16, 64};
    for (int li = 0; li < 2; li++)
        for (int ai = 0; ai < 2; ai++) {
            wr_error err = {0};
            hp.sim.load_N = li ? 50e3 : 25e3;
            const double scale = ai ? 4.0 : 1.0;
            wr_contact lin;
            assert_int_equal(wr_contact_linearise(&fx->hz, hp.sim.load_N, &lin, &err), WR_OK);
            for (int i = 0; i < NF; i++) {
                assert_int_equal(reference_row(&hp, f[i], scale, &fx->hz, &lin, fx, &ref[i], &err),
                                 WR_OK);
                lossy += ref[i].nl.loss_of_contact_fraction > 0.0;
                unconverged += !ref[i].nl.converged;
                multiple += ref[i].nl.period_multiple > 1;
            }
            for (int t = 1; t <= 2; t++) {
                assert_int_equal(wr_set_num_threads(t, &err), WR_OK);
                for (int k = 0; k < 5; k++) {
                    memset(got, 0xa5, sizeof got);
                    assert_int_equal(wr_harmonic_sweep_lanes_(&hp, f, NF, scale, &fx->hz, &lin,
                                                              &fx->ops, alpha_table2, &fx->tf,
                                                              got, lanes[k], &err),
                                     WR_OK);
                    assert_rows_equal(ref, got, NF);
                }
                /* and the public entry point (its default lane count) */
                assert_int_equal(wr_harmonic_sweep(&hp, f, NF, scale, &fx->hz, &lin, &fx->ops,
                                                   alpha_table2, &fx->tf, got, &err),
                                 WR_OK);
                assert_rows_equal(ref, got, NF);
            }
        }
    /* the cases cover loss of contact (vector lanes with the contact mask in use) */
    assert_true(lossy > 0);
    print_message("rows: %d with loss of contact, %d not converged, %d with q > 1\n", lossy,
                  unconverged, multiple);
    assert_int_equal(wr_set_num_threads(0, NULL), WR_OK);
}

static void failing_rows_report_as_single_runs(void **state)
{
    fixture *fx = *state;
    /* 0.005 Hz needs 2e7 steps per period at dt = 1/102400 s: rejected */
    const double f[5] = {300.0, 0.005, 900.0, 0.004, 150.0};
    static wr_sweep_row ref[5], got[5];
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.t_max_s = 1.0;
    wr_contact lin;
    assert_int_equal(wr_contact_linearise(&fx->hz, hp.sim.load_N, &lin, NULL), WR_OK);
    wr_error eref = {0}, e1 = {0};
    for (int i = 0; i < 5; i++) {
        int s = reference_row(&hp, f[i], 1.0, &fx->hz, &lin, fx, &ref[i], &e1);
        if (i == 1) eref = e1;
        assert_int_equal(s, i == 1 || i == 3 ? WR_EINVAL : WR_OK);
    }
    for (int t = 1; t <= 2; t++) {
        assert_int_equal(wr_set_num_threads(t, NULL), WR_OK);
        wr_error err = {0};
        assert_int_equal(wr_harmonic_sweep_lanes_(&hp, f, 5, 1.0, &fx->hz, &lin, &fx->ops,
                                                  alpha_table2, &fx->tf, got, 8, &err),
                         WR_EINVAL);
        assert_rows_equal(ref, got, 5);
        /* the message of the first failing row, naming its frequency */
        assert_string_equal(err.msg, eref.msg);
        assert_non_null(strstr(err.msg, "0.005 Hz"));
    }
    assert_int_equal(wr_set_num_threads(0, NULL), WR_OK);
}

/* wr_harmonic_run_many: runs with their own frequency, amplitude, load, law (Hertz or
 * linearised at its own load) and track (the 4-state Table 2 track in vector lanes, and a
 * second copy of it given as a different track object), some losing contact (large
 * amplitude), one failing its parameter check (0.005 Hz: too many steps per period): every
 * result, status and message equals wr_harmonic_run's bit for bit, on 1 and 2 threads. */
static void run_many_equals_single_runs_bit_for_bit(void **state)
{
    fixture *fx = *state;
    enum { M = 23 };
    static wr_harmonic_params hp[M];
    static wr_contact law[M];
    static wr_harmonic_result ref[M], got[M];
    const wr_harmonic_params *pp[M];
    const wr_contact *lp[M];
    const wr_track_ops *tp[M];
    wr_track_ops ops2 = fx->ops;
    int sref[M], sgot[M], lossy = 0;
    wr_error eref[M], egot[M];
    memset(eref, 0, sizeof eref);
    for (int i = 0; i < M; i++) {
        wr_harmonic_params_default(&hp[i]);
        hp[i].t_max_s = 1.0;
        hp[i].freq_Hz = i == 7 ? 0.005 : 60.0 * pow(1.17, i);
        hp[i].sim.load_N = (i % 3 + 1) * 20e3;
        hp[i].amplitude_m = wr_fig4_amplitude_m(hp[i].freq_Hz, i % 4 == 1 ? 5.0 : 1.0);
        law[i] = fx->hz;
        if (i % 5 == 2)
            assert_int_equal(wr_contact_linearise(&fx->hz, hp[i].sim.load_N, &law[i], NULL), WR_OK);
        pp[i] = &hp[i];
        lp[i] = &law[i];
        tp[i] = i % 2 ? &ops2 : &fx->ops;
        sref[i] = wr_harmonic_run(pp[i], lp[i], tp[i], &ref[i], NULL, NULL, &eref[i]);
        lossy += !sref[i] && ref[i].loss_of_contact_fraction > 0;
    }
    assert_int_equal(sref[7], WR_EINVAL);
    assert_true(lossy >= 2);
    for (int t = 1; t <= 2; t++) {
        assert_int_equal(wr_set_num_threads(t, NULL), WR_OK);
        memset(got, 0, sizeof got);
        memset(egot, 0, sizeof egot);
        assert_int_equal(wr_harmonic_run_many(pp, lp, tp, M, got, sgot, egot), WR_EINVAL);
        for (int i = 0; i < M; i++) {
            assert_int_equal(sgot[i], sref[i]);
            if (sref[i]) assert_string_equal(egot[i].msg, eref[i].msg);
            else assert_memory_equal(&got[i], &ref[i], sizeof ref[i]);
        }
    }
    assert_int_equal(wr_set_num_threads(0, NULL), WR_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sweep_rows_in_lanes_equal_single_runs_bit_for_bit),
        cmocka_unit_test(failing_rows_report_as_single_runs),
        cmocka_unit_test(run_many_equals_single_runs_bit_for_bit),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
