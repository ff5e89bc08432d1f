/*
 * The track specification and the built track (wrsim/track_spec.h), the model that owns it
 * (wr_model_spec.track_spec) and the contact getters (wrsim/contact.h):
 *   - mdof gives Table 2's H(s) as it is; a fitted continuous track equals the chain done by
 *     hand (exact receptance at 300 log-spaced points, invfreqs 3/4), bit for bit;
 *   - eq. (1)'s receptance is H(i omega) of the integrated H(s), and the model's eq. (1)
 *     (the coupled system's) equals wr_eq1_eval on it;
 *   - a parameter the model does not use is refused, naming it; setters check types;
 *   - the contact getters return the constructors' parameters; K_t = 1.5 W / u0 (eq. 8).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "wrsim.h"

static int tf_equal(const wr_tf *a, const wr_tf *b)
{
    if (a->n != b->n || a->m != b->m) return 0;
    for (int i = 0; i < a->n; i++)
        if (a->a[i] != b->a[i]) return 0;
    for (int i = 0; i <= a->m; i++)
        if (a->b[i] != b->b[i]) return 0;
    return 1;
}

static void mdof_is_table2_and_eq1_uses_it(void **state)
{
    (void)state;
    wr_track_spec s;
    wr_track_spec_default(&s);
    wr_track *t = NULL;
    wr_error err = {0};
    assert_int_equal(wr_track_create(&s, &t, &err), WR_OK);
    wr_tf t2;
    wr_tf_table2(&t2);
    assert_true(tf_equal(wr_track_tf(t), &t2));
    assert_null(wr_track_exact(t));
    assert_int_equal(wr_track_fit_get(t)->fitted, 0);
    assert_non_null(wr_track_ss(t));
    assert_int_equal(wr_track_get_ops(t)->nstate, t2.n);
    const double f[3] = {63.0, 613.0, 4100.0};
    for (int k = 0; k < 3; k++) {
        wr_complex a = wr_track_receptance_eq1(t, f[k]), b = wr_tf_eval(&t2, 2 * M_PI * f[k]);
        assert_true(creal(a) == creal(b) && cimag(a) == cimag(b));
    }
    wr_track_destroy(t);
}

static void continuous_fit_equals_the_chain_by_hand(void **state)
{
    (void)state;
    wr_track_spec s;
    wr_track_spec_default(&s);
    s.model = "continuous";
    wr_track *t = NULL;
    wr_error err = {0};
    assert_int_equal(wr_track_create(&s, &t, &err), WR_OK);
    /* by hand: Table 1 continuous track, 300 points over 50..5000 Hz, invfreqs m = 3, n = 4 */
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    double f[300];
    wr_complex h[300];
    assert_int_equal(wr_track_sample_log(&tm, 50.0, 5000.0, 300, f, h, &err), WR_OK);
    wr_fit_params fp;
    wr_fit_params_default(&fp);
    static wr_fit_result r;
    assert_int_equal(wr_fit(&fp, 300, f, h, &r, &err), WR_OK);
    assert_true(tf_equal(wr_track_tf(t), &r.tf));
    const wr_track_fit_report *rep = wr_track_fit_get(t);
    assert_int_equal(rep->fitted, 1);
    assert_int_equal(rep->points, 300);
    assert_int_equal(rep->method, WR_FIT_INVFREQS);
    assert_true(rep->fit.rms_dB == r.rms_dB && rep->fit.rms_dB < 1.0);
    assert_non_null(wr_track_exact(t));
    assert_int_equal(wr_track_exact(t)->kind, WR_TRACK_CONTINUOUS);
    wr_track_destroy(t);
}

static void model_owns_its_track_and_eq1_agrees(void **state)
{
    (void)state;
    wr_track_spec s;
    wr_track_spec_default(&s);
    wr_error err = {0};
    assert_int_equal(wr_track_spec_set(&s, "fit-den", 8, &err), WR_OK);
    s.model = "continuous";
    wr_contact law;
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &law, &err), WR_OK);
    wr_model_spec ms;
    wr_model_spec_one_wheel(&ms, 600.0, 25e3, &law, &s);
    wr_model *m = NULL;
    assert_int_equal(wr_model_create(&ms, &m, &err), WR_OK);
    const wr_track *t = wr_model_track(m);
    assert_non_null(t);
    assert_int_equal(wr_track_tf(t)->n, 8);
    assert_ptr_equal(wr_model_get_spec(m)->ss, wr_track_ss(t));
    assert_null(wr_model_get_spec(m)->track_spec);
    double u0, K;
    wr_model_contact_static(m, 0, &u0, &K);
    for (double fr = 80.0; fr < 3000.0; fr *= 2.7) {
        wr_eq1 q;
        assert_int_equal(wr_eq1_eval(fr, 600.0, K, wr_track_receptance_eq1(t, fr), &q, &err), WR_OK);
        wr_complex R = 1e-6, F;
        if (wr_model_eq1(m, fr, &R, &F, &err)) fail_msg("%s", err.msg);
        /* two computations of eq. (1) on the same H(s): the coupled system's and the formula */
        assert_true(fabs(cabs(F) / (1e-6 * cabs(q.F_over_R)) - 1.0) < 1e-9);
    }
    wr_model_destroy(m);
    /* a borrowed track still works: the same ss given, no spec */
    wr_track *own = NULL;
    assert_int_equal(wr_track_create(&s, &own, &err), WR_OK);
    wr_model_spec_one_wheel(&ms, 600.0, 25e3, &law, NULL);
    ms.ss = wr_track_ss(own);
    assert_int_equal(wr_model_create(&ms, &m, &err), WR_OK);
    assert_null(wr_model_track(m));
    wr_model_destroy(m);
    wr_track_destroy(own);
}

static void two_wheels_get_the_exact_track_from_the_spec(void **state)
{
    (void)state;
    wr_track_spec s;
    wr_track_spec_default(&s);
    s.model = "discrete";
    wr_contact law;
    wr_error err = {0};
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &law, &err), WR_OK);
    wr_model_spec ms;
    wr_model_spec_one_wheel(&ms, 600.0, 25e3, &law, &s);
    ms.n_wheels = 2;
    ms.position_m[1] = 2.5;
    ms.load_N[1] = 25e3;
    wr_model *m = NULL;
    assert_int_equal(wr_model_create(&ms, &m, &err), WR_OK);
    const wr_model_spec *got = wr_model_get_spec(m);
    assert_non_null(got->exact);
    assert_int_equal(got->exact->kind, WR_TRACK_DISCRETE);
    assert_true(got->exact->x_m == 0.3); /* mid-span of d = 0.6 m */
    wr_model_fit_report rep;
    wr_model_fit_report_get(m, &rep);
    assert_int_equal(rep.fitted, 1);
    wr_model_destroy(m);
}

static void unused_parameters_are_refused_by_name(void **state)
{
    (void)state;
    wr_track_spec s;
    wr_track_spec_default(&s);
    wr_error err = {0};
    wr_track *t = NULL;
    assert_int_equal(wr_track_spec_set(&s, "pad-stiffness", 4e8, &err), WR_OK);
    assert_int_equal(wr_track_create(&s, &t, &err), WR_EINVAL);
    assert_null(t);
    assert_string_equal(err.msg, "--pad-stiffness is a parameter of --track continuous, discrete "
                                 "or finite; --track mdof does not use it");
    s.model = "discrete";
    assert_int_equal(wr_track_spec_check_unused(&s, &err), WR_OK);
    assert_int_equal(wr_track_spec_set(&s, "pad-stiffness-per-support", 2.4e8, &err), WR_OK);
    assert_int_equal(wr_track_spec_check_unused(&s, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "the same quantity given twice"));
    wr_track_spec_default(&s);
    s.model = "continuous";
    const double a[2] = {400.0, 4e7};
    assert_int_equal(wr_track_spec_set_array(&s, "track-a", 2, a, &err), WR_OK);
    assert_int_equal(wr_track_spec_check_unused(&s, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "--track-a is a parameter of --track mdof"));
    wr_track_spec_default(&s);
    s.model = "bumpy";
    assert_int_equal(wr_track_create(&s, &t, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "--track bumpy: unknown track"));
    /* setters: types and names */
    assert_int_equal(wr_track_spec_set(&s, "supports", 1.5, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "supports"));
    assert_int_equal(wr_track_spec_set_text(&s, "beam", "steel", &err), WR_EINVAL);
    assert_int_equal(wr_track_spec_set(&s, "beam", 1.0, &err), WR_EINVAL);
    assert_int_equal(wr_track_spec_set(&s, "no-such", 1.0, &err), WR_EINVAL);
    assert_int_equal(wr_track_spec_set_text(&s, "position", "0.137", &err), WR_OK);
    assert_true(s.position == WR_TRACK_AT_X && s.position_m == 0.137);
    assert_true(wr_track_spec_given(&s, WR_TRACK_P_POSITION));
    assert_string_equal(wr_track_param_name(wr_track_param_find("rail-I")), "rail-I");
    assert_int_equal(wr_track_param_uses(WR_TRACK_P_N_SUPPORTS), WR_TRACK_USE_FINITE);
    assert_int_equal(wr_track_model_uses("m.CSV"), WR_TRACK_USE_MEASURED);
}

static void contact_getters_return_the_parameters(void **state)
{
    (void)state;
    wr_contact h, p2, lin;
    wr_error err = {0};
    assert_int_equal(wr_contact_hertz(9.37e10, &h, &err), WR_OK);
    assert_int_equal(wr_contact_power(5e9, 2.0, &p2, &err), WR_OK);
    assert_true(wr_contact_is_hertz(&h) && !wr_contact_is_hertz(&p2));
    assert_true(wr_contact_hertz_constant(&h) == 9.37e10 && wr_contact_exponent(&h) == 1.5);
    assert_true(wr_contact_exponent(&p2) == 2.0);
    assert_int_equal(wr_contact_get_kind(&h), WR_CONTACT_HERTZ);
    assert_true(isnan(wr_contact_linear_stiffness(&h)));
    assert_int_equal(wr_contact_linearise(&h, 25e3, &lin, &err), WR_OK);
    assert_int_equal(wr_contact_get_kind(&lin), WR_CONTACT_LINEAR);
    double W = wr_contact_linear_load(&lin), K = wr_contact_linear_stiffness(&lin),
           u0 = wr_contact_linear_deflection(&lin);
    assert_true(W == 25e3);
    assert_true(fabs(u0 / pow(25e3 / 9.37e10, 2.0 / 3.0) - 1) < 1e-14);
    assert_true(fabs(K / (1.5 * W / u0) - 1) < 1e-12); /* eq. (8) */
    assert_true(fabs(u0 - 41.44e-6) < 0.01e-6);          /* Table 1 values, model.md 1.7 */
    assert_true(isnan(wr_contact_hertz_constant(&lin)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(mdof_is_table2_and_eq1_uses_it),
        cmocka_unit_test(continuous_fit_equals_the_chain_by_hand),
        cmocka_unit_test(model_owns_its_track_and_eq1_agrees),
        cmocka_unit_test(two_wheels_get_the_exact_track_from_the_spec),
        cmocka_unit_test(unused_parameters_are_refused_by_name),
        cmocka_unit_test(contact_getters_return_the_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
