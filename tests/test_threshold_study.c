/*
 * The threshold study on a model (wrsim/threshold_study.h), against independent answers:
 *   - linear contact (linear = 1), harmonic roughness at 200 Hz, 25 kN, over the amplitude:
 *     the force is W + Re(F e^{i omega t}) with F = (F/R) R of eq. (1), so its minimum reaches
 *     0 at R0 = W / |F/R| (a limiting case derived by hand); the bisection's bracket
 *     [lo, hi] holds R0 within the time-domain model's agreement with eq. (1) (2e-5 relative,
 *     as tests/cli_threshold.sh) and is no wider than rel_tol = 1e-4; runs = simulations;
 *   - Hertz law: direct runs at the bracket ends (second method) show no loss of contact at lo
 *     (min force > 0) and some at hi;
 *   - over the load (model modified): loss of contact at the low end, none at the high one,
 *     checked by direct runs at lo and hi after wr_model_set_load; the model's load is 25 kN
 *     again on return;
 *   - no crossing in range: WR_OK, found = 0, value NAN; a level of 100 % and an amplitude given
 *     over amplitude are refused (WR_EINVAL naming the level / amplitude);
 *   - the study from the command's options (wr_threshold_study_from_options): the names, the
 *     defaults (level, scan range) and the options into the study field by field, and each rule
 *     refusing with the option named; a study so made gives what the same study set by hand
 *     gives, bit for bit.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "wrsim.h"
#include "model/model_internal.h" /* the one-wheel entries (not public) */

typedef struct fixture {
    wr_track_spec ts;
    wr_contact hertz;
    wr_model *m;
    wr_threshold_study_result *res;
} fixture;

static int setup(void **state)
{
    fixture *fx = calloc(1, sizeof *fx);
    wr_error err = {0};
    wr_track_spec_default(&fx->ts);
    fx->ts.model = "mdof";
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &fx->hertz, &err), WR_OK);
    wr_model_spec ms;
    wr_model_spec_one_wheel(&ms, 600.0, 25e3, &fx->hertz, &fx->ts);
    assert_int_equal(wr_model_create(&ms, &fx->m, &err), WR_OK);
    fx->res = malloc(sizeof *fx->res);
    *state = fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    wr_model_destroy(fx->m);
    free(fx->res);
    free(fx);
    return 0;
}

static wr_harmonic_result run_at(const wr_model *m, double f_Hz, double R_m, int linear)
{
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.freq_Hz = f_Hz;
    hp.amplitude_m = R_m;
    wr_harmonic_result r;
    wr_error err = {0};
    assert_int_equal(wr_harmonic_run_model(m, &hp, linear, &r, NULL, NULL, &err), WR_OK);
    assert_true(r.converged);
    return r;
}

static void amplitude_study(wr_threshold_study *s)
{
    wr_threshold_study_default(s);
    s->freq_Hz = 200;
    s->search.from = 30e-6;
    s->search.to = 60e-6;
    s->search.scan_points = 4;
}

static void test_linear_onset_eq1(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_eq1 e;
    assert_int_equal(wr_model_eq1_eval(fx->m, 200, &e, &err), WR_OK);
    const double R0 = 25e3 / cabs(e.F_over_R);
    wr_threshold_study s;
    amplitude_study(&s);
    s.linear = 1;
    s.search.rel_tol = 1e-4;
    wr_threshold_study_result *r = fx->res;
    assert_int_equal(wr_threshold_study_run(fx->m, &s, r, &err), WR_OK);
    assert_true(r->converged && r->bracket.found && r->bracket.holds_above);
    assert_string_equal(r->unit, "m");
    const double lo = r->bracket.lo, hi = r->bracket.hi;
    assert_true(hi - lo <= 1e-4 * hi);
    assert_true(lo * (1 - 2e-5) <= R0 && R0 <= hi * (1 + 2e-5));
    assert_true(fabs(r->value - R0) <= 1e-4 * R0);
    assert_int_equal(r->simulations, r->bracket.runs);
    assert_true(r->bracket.runs < 30);
}

static void test_hertz_onset_bracket(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_threshold_study s;
    amplitude_study(&s);
    wr_threshold_study_result *r = fx->res;
    assert_int_equal(wr_threshold_study_run(fx->m, &s, r, &err), WR_OK);
    assert_true(r->converged);
    assert_true(r->bracket.hi - r->bracket.lo <= 1e-3 * r->bracket.hi);
    wr_harmonic_result a = run_at(fx->m, 200, r->bracket.lo, 0);
    wr_harmonic_result b = run_at(fx->m, 200, r->bracket.hi, 0);
    assert_true(a.loss_of_contact_fraction == 0 && a.min_force_N > 0);
    assert_true(b.loss_of_contact_fraction > 0);
    /* the Hertz onset is not the linear one: the two differ by more than the tolerance */
    wr_eq1 e;
    assert_int_equal(wr_model_eq1_eval(fx->m, 200, &e, &err), WR_OK);
    const double R0 = 25e3 / cabs(e.F_over_R);
    assert_true(fabs(r->value / R0 - 1) > 1e-2);
}

static void test_over_load(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_threshold_study s;
    wr_threshold_study_default(&s);
    s.over = WR_THRESHOLD_OVER_LOAD;
    s.freq_Hz = 200;
    s.amplitude_m = 40e-6;
    s.search.from = 5e3;
    s.search.to = 100e3;
    s.search.scan_points = 5;
    s.search.rel_tol = 1e-2;
    wr_threshold_study_result *r = fx->res;
    assert_int_equal(wr_threshold_study_run(fx->m, &s, r, &err), WR_OK);
    assert_true(r->converged && !r->bracket.holds_above);
    assert_string_equal(r->unit, "N");
    assert_true(wr_model_get_spec(fx->m)->load_N[0] == 25e3);
    double lo = r->bracket.lo, hi = r->bracket.hi;
    assert_true(hi - lo <= 1e-2 * hi);
    assert_int_equal(wr_model_set_load(fx->m, 0, lo, &err), WR_OK);
    wr_harmonic_result a = run_at(fx->m, 200, 40e-6, 0);
    assert_int_equal(wr_model_set_load(fx->m, 0, hi, &err), WR_OK);
    wr_harmonic_result b = run_at(fx->m, 200, 40e-6, 0);
    assert_int_equal(wr_model_set_load(fx->m, 0, 25e3, &err), WR_OK);
    assert_true(a.loss_of_contact_fraction > 0);
    assert_true(b.loss_of_contact_fraction == 0 && b.min_force_N > 0);
    /* a search that fails after it has set a load (no periodic steady state within 25 ms,
     * 5 periods at 200 Hz: a run needs ~70 ms) still leaves the load at W0 */
    s.harmonic.t_max_s = 25e-3;
    assert_int_equal(wr_threshold_study_run(fx->m, &s, r, &err), WR_ECONVERGE);
    assert_non_null(strstr(err.msg, "t_max_s = 0.025 s"));
    assert_false(r->converged);
    assert_string_equal(r->unit, "N");
    assert_true(wr_model_get_spec(fx->m)->load_N[0] == 25e3);
}

static void test_not_found_and_refused(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_threshold_study s;
    amplitude_study(&s);
    s.search.from = 1e-6;
    s.search.to = 1e-5;
    wr_threshold_study_result *r = fx->res;
    assert_int_equal(wr_threshold_study_run(fx->m, &s, r, &err), WR_OK);
    assert_false(r->bracket.found);
    assert_false(r->converged);
    assert_true(isnan(r->value));
    assert_int_equal(r->simulations, s.search.scan_points);
    amplitude_study(&s);
    s.level = 100;
    assert_int_equal(wr_threshold_study_run(fx->m, &s, r, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "level 100 %"));
    amplitude_study(&s);
    s.amplitude_m = 1e-5;
    assert_int_equal(wr_threshold_study_check(fx->m, &s, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "amplitude_m = 1e-05 m"));
}

static void test_from_options(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_threshold_options o;
    wr_threshold_options_default(&o);
    o.quantity = "loss-of-contact";
    o.over = "load";
    o.freq_Hz = 237.5;
    o.amp_scale = 1.5;
    o.search.scan_points = 4;
    o.search.rel_tol = 2e-2;
    wr_threshold_study s;
    wr_threshold_study_default(&s);
    assert_int_equal(wr_threshold_study_from_options(&o, &s, &err), WR_OK);
    assert_true(s.quantity == WR_THRESHOLD_LOSS && s.over == WR_THRESHOLD_OVER_LOAD);
    assert_true(!s.random && !s.linear && s.level == 0.0);
    assert_true(s.search.from == 1e3 && s.search.to == 3e5); /* the default range, resolved */
    assert_true(s.search.scan_points == 4 && s.search.rel_tol == 2e-2);
    assert_true(s.freq_Hz == 237.5 && isnan(s.wavelength_m) && isnan(s.amplitude_m));
    assert_true(s.amp_scale == 1.5 && isnan(s.speed_m_s) && s.spectrum == NULL);
    assert_string_equal(wr_threshold_study_quantity_name(s.quantity), "loss-of-contact");
    assert_string_equal(wr_threshold_study_over_name(s.over), "load");
    /* the same study by hand: the same search, bit for bit */
    wr_threshold_study h;
    wr_threshold_study_default(&h);
    h.over = WR_THRESHOLD_OVER_LOAD;
    h.freq_Hz = 237.5;
    h.amp_scale = 1.5;
    h.search.scan_points = 4;
    h.search.rel_tol = 2e-2;
    wr_threshold_study_result *a = fx->res, *b = malloc(sizeof *b);
    assert_int_equal(wr_threshold_study_run(fx->m, &s, a, &err), WR_OK);
    assert_int_equal(wr_threshold_study_run(fx->m, &h, b, &err), WR_OK);
    assert_true(a->bracket.found && a->bracket.runs == b->bracket.runs);
    assert_true(a->bracket.lo == b->bracket.lo && a->bracket.hi == b->bracket.hi);
    free(b);
    /* nl-difference: its default level; linear contact with loss of contact: s.linear */
    o.quantity = "nl-difference";
    assert_int_equal(wr_threshold_study_from_options(&o, &s, &err), WR_OK);
    assert_true(s.level == 1.0);
    o.quantity = "loss-of-contact";
    o.contact = "linear";
    assert_int_equal(wr_threshold_study_from_options(&o, &s, &err), WR_OK);
    assert_true(s.linear);
    const struct { const char *q, *ov, *spectrum, *synth, *contact; double freq, wl, amp, scale,
                   speed, level, from; const char *msg; } ko[] = {
        {"loss", "amplitude", NULL, NULL, "hertz", 200, NAN, NAN, 1, NAN, NAN, NAN,
         "--quantity loss: unknown (loss-of-contact, nl-difference)"},
        {"loss-of-contact", NULL, NULL, NULL, "hertz", 200, NAN, NAN, 1, NAN, NAN, NAN,
         "--over (missing): unknown (amplitude, load or speed)"},
        {"loss-of-contact", "amplitude", "corrugated", NULL, "hertz", 200, NAN, NAN, 1, NAN, NAN,
         NAN, "give one roughness"},
        {"loss-of-contact", "speed", NULL, NULL, "hertz", 200, NAN, NAN, 1, NAN, NAN, NAN,
         "--over speed with harmonic roughness needs --wavelength M"},
        {"loss-of-contact", "amplitude", NULL, NULL, "hertz", 200, NAN, 1e-5, 1, NAN, NAN, NAN,
         "the amplitude is what --over amplitude varies"},
        {"loss-of-contact", "load", NULL, NULL, "hertz", 200, NAN, 1e-5, 2, NAN, NAN, NAN,
         "give --amplitude or --amp-scale, not both"},
        {"loss-of-contact", "amplitude", NULL, "fs", "hertz", 200, NAN, NAN, 1, NAN, NAN, NAN,
         "--fs applies to random roughness"},
        {"loss-of-contact", "amplitude", NULL, NULL, "hertz", 200, NAN, NAN, 1, 20, NAN, NAN,
         "--speed applies to --spectrum"},
        {"loss-of-contact", "speed", "corrugated", NULL, "hertz", NAN, NAN, NAN, 1, 20, NAN, NAN,
         "--speed: the speed is what --over speed varies"},
        {"nl-difference", "load", NULL, NULL, "linear", 200, NAN, NAN, 1, NAN, NAN, NAN,
         "--contact linear: nl-difference compares"},
        {"loss-of-contact", "amplitude", "corrugated", NULL, "linear", NAN, NAN, NAN, 1, NAN, NAN,
         NAN, "--contact linear: random roughness runs the Hertz law"},
        {"loss-of-contact", "amplitude", NULL, NULL, "hertz", 200, NAN, NAN, 1, NAN, 100, NAN,
         "--level 100: a percentage of the time, 0 <= level < 100"},
        {"loss-of-contact", "amplitude", NULL, NULL, "hertz", 200, NAN, NAN, 1, NAN, NAN, -1,
         "--from -1, --to 0.001: the amplitude must stay positive"},
        {"loss-of-contact", "amplitude", NULL, NULL, "hertz", -5, NAN, NAN, 1, NAN, NAN, NAN,
         "--freq -5 Hz: must be a positive frequency"},
        {"loss-of-contact", "load", NULL, NULL, "hertz", 200, NAN, NAN, 0, NAN, NAN, NAN,
         "roughness amplitude (--amplitude nan m, --amp-scale 0): must be positive"}};
    for (size_t i = 0; i < sizeof ko / sizeof *ko; i++) {
        wr_threshold_options_default(&o);
        o.quantity = ko[i].q;
        o.over = ko[i].ov;
        o.spectrum = ko[i].spectrum;
        o.synth_option = ko[i].synth;
        o.contact = ko[i].contact;
        o.freq_Hz = ko[i].freq;
        o.wavelength_m = ko[i].wl;
        o.amplitude_m = ko[i].amp;
        o.amp_scale = ko[i].scale;
        o.speed_m_s = ko[i].speed;
        o.level = ko[i].level;
        o.search.from = ko[i].from;
        assert_int_equal(wr_threshold_study_from_options(&o, &s, &err), WR_EINVAL);
        if (!strstr(err.msg, ko[i].msg)) fprintf(stderr, "case %zu: %s\n", i, err.msg);
        assert_non_null(strstr(err.msg, ko[i].msg));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_linear_onset_eq1, setup, teardown),
        cmocka_unit_test_setup_teardown(test_hertz_onset_bracket, setup, teardown),
        cmocka_unit_test_setup_teardown(test_over_load, setup, teardown),
        cmocka_unit_test_setup_teardown(test_not_found_and_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_from_options, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
