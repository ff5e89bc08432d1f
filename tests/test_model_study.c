/*
 * The studies on a model (wrsim/model.h "studies on a one-wheel model"):
 *   - wr_harmonic_run_model, wr_harmonic_sweep_model, wr_random_run_model and
 *     wr_flat_run_model give, bit for bit, what the low-level functions give with the law,
 *     track ops, eq. (1) receptance, mass and load the model holds (Table 2 track, Hertz);
 *   - the one study entry of any model (wr_model_harmonic_run, wr_model_harmonic_sweep,
 *     wr_model_flat_run) on one rigid fixed wheel is that path bit for bit (Table 2 and a
 *     fitted continuous track), its eq. (1) the coupled system's to 1e-12, and the
 *     exponential step on the same model (the generic driver) within 0.1 %;
 *   - the random run of any model (wr_model_random_run, wr_model_random_spectrum_run) on one
 *     wheel is wr_random_run_model's, and wr_model_random_realisations in lanes equals the
 *     realisations run one by one (rail or wheel spectrum: one wheel has one roughness);
 *   - wr_model_harmonic_run_many / wr_model_random_run_many over a mix of models (one wheel in
 *     lanes, equal models grouped, two wheels alone and last) equal each model's single run;
 *   - the sweep's amplitude callback: Fig. 4 x 3 through wr_fig4_amplitude_fn equals the
 *     low-level sweep with amp_scale 3; a constant 5 um callback sets every row's amplitude
 *     and row 0 equals a single harmonic run at 5 um;
 *   - wr_model_set_load: the model at 25 kN moved to 50 kN runs and reports (u0, K_t, eq. 1)
 *     exactly as a model created at 50 kN; eq. (1) of the coupled system agrees with
 *     wr_model_eq1_eval within 1e-9; a negative load is refused and changes nothing;
 *   - a flexible wheel is refused by the one-wheel studies (WR_EINVAL, naming the modes);
 *   - the study grid (wr_random_grid): wr_random_study_model on a grid of 1 spectrum x 2 loads
 *     x 2 realisations equals wr_random_study with the model's law, track and receptance and,
 *     case by case, wr_random_run at the case's load and seed (bit for bit); the statistics
 *     of a case are wr_random_stats_of its realisations;
 *   - wr_random_grid_check refuses each bad field with its name, value and unit, and the three
 *     study entries refuse a bad grid before running.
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
    wr_contact hertz, lin;
    wr_model *m;
    wr_tf tf;
    wr_ss *ss;
    wr_track_ops ops;
} fixture;

static wr_complex alpha_tf(const void *ctx, double f_Hz) { return wr_tf_eval(ctx, 2 * M_PI * f_Hz); }

static wr_model *model_at(fixture *fx, double W)
{
    wr_model_spec ms;
    wr_model_spec_one_wheel(&ms, 600.0, W, &fx->hertz, &fx->ts);
    wr_model *m = NULL;
    wr_error err = {0};
    assert_int_equal(wr_model_create(&ms, &m, &err), WR_OK);
    return m;
}

static int setup(void **state)
{
    fixture *fx = calloc(1, sizeof *fx);
    wr_error err = {0};
    wr_track_spec_default(&fx->ts);
    fx->ts.model = "mdof";
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &fx->hertz, &err), WR_OK);
    assert_int_equal(wr_contact_linearise(&fx->hertz, 25e3, &fx->lin, &err), WR_OK);
    fx->m = model_at(fx, 25e3);
    /* the low-level side built by hand: Table 2 H(s), its state space as the track builds it */
    wr_tf_table2(&fx->tf);
    assert_int_equal(wr_ss_from_tf(&fx->tf, WR_SS_AUTO, &fx->ss, &err), WR_OK);
    wr_track_ops_from_ss(fx->ss, &fx->ops);
    *state = fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    wr_model_destroy(fx->m);
    wr_ss_destroy(fx->ss);
    free(fx);
    return 0;
}

static void harmonic_same(const wr_harmonic_result *a, const wr_harmonic_result *b)
{
    assert_true(a->max_dynamic_force_N == b->max_dynamic_force_N);
    assert_true(a->min_force_N == b->min_force_N);
    assert_true(a->loss_of_contact_fraction == b->loss_of_contact_fraction);
    assert_true(a->deflection_over_roughness == b->deflection_over_roughness);
    assert_true(a->t_steady_s == b->t_steady_s);
    for (int k = 0; k < WR_HARMONIC_NHARM; k++) assert_true(a->harmonic_N[k] == b->harmonic_N[k]);
}

static void harmonic_and_flat_equal_the_low_level_runs(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.freq_Hz = 310.0;
    hp.amplitude_m = wr_fig4_amplitude_m(310.0, 3.0); /* loses contact */
    hp.sim.load_N = 1.0;  /* ignored: the model's 25 kN */
    hp.sim.wheel_mass_kg = 1.0;
    for (int linear = 0; linear < 2; linear++) {
        wr_harmonic_result a, b;
        assert_int_equal(wr_harmonic_run_model(fx->m, &hp, linear, &a, NULL, NULL, &err), WR_OK);
        wr_harmonic_params lp = hp;
        wr_sim_params_default(&lp.sim);
        lp.sim.dt_s = hp.sim.dt_s;
        assert_int_equal(wr_harmonic_run(&lp, linear ? &fx->lin : &fx->hertz, &fx->ops, &b, NULL,
                                         NULL, &err), WR_OK);
        harmonic_same(&a, &b);
        if (!linear) assert_true(a.loss_of_contact_fraction > 0);
    }
    wr_flat f;
    wr_flat_default(&f);
    wr_flat_result fa, fb;
    wr_sim_params sp;
    wr_sim_params_default(&sp);
    assert_int_equal(wr_flat_run_model(fx->m, sp.dt_s, &f, 0.02, 0, NULL, NULL, &fa, &err), WR_OK);
    assert_int_equal(wr_flat_run(&sp, &f, 0.02, &fx->hertz, &fx->ops, NULL, NULL, &fb, &err), WR_OK);
    assert_true(fa.max_force_N == fb.max_force_N && fa.t_max_force_s == fb.t_max_force_s);
    assert_true(fa.loss_of_contact_s == fb.loss_of_contact_s && fa.steps == fb.steps);
}

/* The one study entry of any model (wr_model_harmonic_run, _sweep, wr_model_flat_run) on one
 * rigid fixed wheel runs the one-wheel fast path: bit for bit the one-wheel entries, on the
 * Table 2 track and on a fitted continuous track; eq. (1) equals the coupled system's
 * (wr_model_eq1, a matrix solve) to 1e-12; and the same model under the exponential step (the
 * generic driver: not the fast path) agrees with it within 0.1 % (a second integrator). */
static int count_one(void *ctx, int n_wheels, const wr_sim_sample *s)
{
    (void)s;
    int *c = ctx;
    c[0]++;
    if (n_wheels != 1) c[1]++;
    return 0;
}

static void one_entry_runs_the_paper_path(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_track_spec cs;
    wr_track_spec_default(&cs);
    cs.model = "continuous";
    for (int t = 0; t < 2; t++) {
        wr_model_spec ms;
        wr_model_spec_one_wheel(&ms, 600.0, 25e3, &fx->hertz, t ? &cs : &fx->ts);
        wr_model *m = NULL, *mx = NULL;
        assert_int_equal(wr_model_create(&ms, &m, &err), WR_OK);
        ms.integrator = WR_INTEGRATOR_EXP;
        assert_int_equal(wr_model_create(&ms, &mx, &err), WR_OK);
        wr_harmonic_params hp;
        wr_harmonic_params_default(&hp);
        hp.freq_Hz = 310.0;
        hp.amplitude_m = wr_fig4_amplitude_m(310.0, t ? 1.0 : 3.0);
        hp.history_periods = 1;
        for (int linear = 0; linear < 2; linear++) {
            wr_harmonic_result a, b, x;
            double feq = NAN, feqx = NAN;
            wr_model_sleeper_passing sp;
            int cnt[2] = {0, 0};
            assert_int_equal(wr_model_harmonic_run(m, &hp, linear, 0, &a, &feq, &sp, count_one,
                                                   cnt, &err), WR_OK);
            assert_int_equal(wr_harmonic_run_model(m, &hp, linear, &b, NULL, NULL, &err), WR_OK);
            harmonic_same(&a, &b);
            assert_true(a.period_multiple == b.period_multiple && a.residual == b.residual);
            assert_true(sp.valid == 0);
            assert_true(cnt[0] == a.period_multiple * a.steps_per_period && cnt[1] == 0);
            wr_complex R = hp.amplitude_m, F;
            assert_int_equal(wr_model_eq1(m, hp.freq_Hz, &R, &F, &err), WR_OK);
            assert_true(fabs(feq - cabs(F)) <= 1e-12 * cabs(F));
            assert_int_equal(wr_model_harmonic_run(mx, &hp, linear, 0, &x, &feqx, NULL, NULL,
                                                   NULL, &err), WR_OK);
            double d = fabs(x.max_dynamic_force_N / a.max_dynamic_force_N - 1.0);
            assert_true(d < 1e-3); /* measured 1.0e-4 (Table 2 and continuous, 310 Hz) */
            assert_true(fabs(feqx / feq - 1.0) < 1e-12);
        }
        double f[3] = {100.0, 400.0, 1600.0}, scale = 3.0;
        wr_sweep_row ra[3], rb[3];
        wr_model_sleeper_passing sp3[3];
        assert_int_equal(wr_model_harmonic_sweep(m, &hp, 0, f, 3, wr_fig4_amplitude_fn, &scale,
                                                 ra, sp3, &err), WR_OK);
        assert_int_equal(wr_harmonic_sweep_model(m, &hp, f, 3, wr_fig4_amplitude_fn, &scale, rb,
                                                 &err), WR_OK);
        for (int i = 0; i < 3; i++) {
            harmonic_same(&ra[i].nl, &rb[i].nl);
            harmonic_same(&ra[i].lin, &rb[i].lin);
            assert_true(ra[i].max_force_eq1_N == rb[i].max_force_eq1_N && !sp3[i].valid);
        }
        wr_flat fl;
        wr_flat_default(&fl);
        wr_flat_result fa, fb;
        assert_int_equal(wr_model_flat_run(m, hp.sim.dt_s, &fl, 0.02, 0, &fa, NULL, NULL, NULL,
                                           &err), WR_OK);
        assert_int_equal(wr_flat_run_model(m, hp.sim.dt_s, &fl, 0.02, 0, NULL, NULL, &fb, &err),
                         WR_OK);
        assert_true(fa.max_force_N == fb.max_force_N && fa.t_max_force_s == fb.t_max_force_s);
        assert_true(fa.loss_of_contact_s == fb.loss_of_contact_s && fa.steps == fb.steps);
        wr_model_destroy(m);
        wr_model_destroy(mx);
    }
}

/* The library's lanes over models: wr_model_harmonic_run_many over one-wheel models (two
 * distinct models of the same track and one at another load) and a two-wheel model equals
 * each model's own wr_model_harmonic_run bit for bit; wr_model_random_run_many over two
 * distinct but equal models (one lane group) and one at another load equals the single runs. */
static void many_runs_over_models_equal_the_single_runs(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_model *m1 = model_at(fx, 25e3), *m2 = model_at(fx, 25e3), *m3 = model_at(fx, 50e3);
    wr_track_spec cs;
    wr_track_spec_default(&cs);
    cs.model = "continuous";
    wr_model_spec ms;
    wr_model_spec_one_wheel(&ms, 600.0, 25e3, &fx->hertz, &cs);
    ms.n_wheels = 2;
    ms.position_m[1] = 2.5;
    ms.load_N[1] = 25e3;
    ms.speed_m_s = 30.0; /* the rail roughness reaches wheel 2 after 2.5 m / 30 m/s */
    wr_model *mw = NULL;
    assert_int_equal(wr_model_create(&ms, &mw, &err), WR_OK);
    wr_harmonic_params hp[4];
    for (int i = 0; i < 4; i++) {
        wr_harmonic_params_default(&hp[i]);
        hp[i].freq_Hz = 150.0 + 100.0 * i;
        hp[i].amplitude_m = wr_fig4_amplitude_m(hp[i].freq_Hz, 2.0);
    }
    /* the two-wheel model last: its wheel-2 result must not land past res[3] (valgrind and
     * ASan see it) */
    const wr_model *m[4] = {m1, m2, m3, mw};
    const wr_harmonic_params *pp[4] = {&hp[0], &hp[1], &hp[2], &hp[3]};
    const int lin[4] = {0, 0, 1, 0};
    wr_harmonic_result r[4], one[WR_MODEL_MAX_WHEELS];
    int st[4];
    wr_error e4[4];
    assert_int_equal(wr_model_harmonic_run_many(m, pp, lin, 4, r, st, e4), WR_OK);
    for (int i = 0; i < 4; i++) {
        assert_int_equal(st[i], WR_OK);
        assert_int_equal(wr_model_harmonic_run(m[i], pp[i], lin[i], 0, one, NULL, NULL, NULL,
                                               NULL, &err), WR_OK);
        harmonic_same(&r[i], &one[0]);
    }
    wr_band_spectrum bs;
    assert_int_equal(wr_random_spectrum_bands("corrugated", WRSIM_DATA_DIR, NAN, 50, 5000, &bs,
                                              NULL, &err), WR_OK);
    wr_synth_params sp;
    wr_synth_params_default(&sp);
    wr_rough_series *rs[3] = {NULL, NULL, NULL};
    wr_random_params rp;
    wr_random_params_default(&rp);
    for (int i = 0; i < 3; i++) {
        sp.seed = 10u + (unsigned)i;
        assert_int_equal(wr_rough_synth(&bs, &sp, &rs[i], &err), WR_OK);
    }
    /* and a two-wheel model last (its series is wheel 1's: the others take none) */
    const wr_model *rm[4] = {m1, m2, m3, mw};
    const wr_random_params *rpp[4] = {&rp, &rp, &rp, &rp};
    const wr_rough_series *rr[4] = {rs[0], rs[1], rs[2], rs[0]};
    wr_random_result *rres = calloc(4, sizeof *rres);
    wr_random_result *r1 = calloc(WR_MODEL_MAX_WHEELS, sizeof *r1);
    assert_int_equal(wr_model_random_run_many(rm, rpp, rr, 4, rres, st, e4), WR_OK);
    for (int i = 0; i < 4; i++) {
        const wr_rough_series *w[WR_MODEL_MAX_WHEELS] = {rr[i]};
        assert_int_equal(wr_model_random_run(rm[i], &rp, NULL, w, r1, NULL, NULL, NULL, &err),
                         WR_OK);
        assert_int_equal(st[i], WR_OK);
        assert_true(rres[i].mean_abs_diff_dB == r1[0].mean_abs_diff_dB);
        assert_true(rres[i].nl.max_force_N == r1[0].nl.max_force_N);
        assert_true(rres[i].nl.level_dB[5] == r1[0].nl.level_dB[5]);
    }
    for (int i = 0; i < 3; i++) wr_rough_series_destroy(rs[i]);
    free(rres);
    free(r1);
    wr_model_destroy(m1);
    wr_model_destroy(m2);
    wr_model_destroy(m3);
    wr_model_destroy(mw);
}

static double const_5um(void *ctx, double f_Hz)
{
    (void)ctx;
    (void)f_Hz;
    return 5e-6;
}

static void sweep_takes_the_amplitude_as_a_callback(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    const double f[3] = {125.0, 400.0, 1000.0};
    wr_sweep_row a[3], b[3];
    double scale = 3.0;
    assert_int_equal(wr_harmonic_sweep_model(fx->m, &hp, f, 3, wr_fig4_amplitude_fn, &scale, a,
                                             &err), WR_OK);
    assert_int_equal(wr_harmonic_sweep(&hp, f, 3, 3.0, &fx->hertz, &fx->lin, &fx->ops, alpha_tf,
                                       &fx->tf, b, &err), WR_OK);
    for (int i = 0; i < 3; i++) {
        assert_true(a[i].amplitude_m == wr_fig4_amplitude_m(f[i], 3.0));
        harmonic_same(&a[i].nl, &b[i].nl);
        harmonic_same(&a[i].lin, &b[i].lin);
        assert_true(a[i].max_force_eq1_N == b[i].max_force_eq1_N);
    }
    assert_int_equal(wr_harmonic_sweep_model(fx->m, &hp, f, 3, const_5um, NULL, a, &err), WR_OK);
    for (int i = 0; i < 3; i++) assert_true(a[i].amplitude_m == 5e-6);
    wr_harmonic_result r;
    hp.freq_Hz = f[0];
    hp.amplitude_m = 5e-6;
    assert_int_equal(wr_harmonic_run_model(fx->m, &hp, 0, &r, NULL, NULL, &err), WR_OK);
    harmonic_same(&a[0].nl, &r);
    /* eq. (1) of row 0 is |F/R| R at the model's K_t and receptance */
    wr_eq1 q;
    assert_int_equal(wr_model_eq1_eval(fx->m, f[0], &q, &err), WR_OK);
    assert_true(fabs(a[0].max_force_eq1_N - cabs(q.F_over_R) * 5e-6) <=
                1e-12 * a[0].max_force_eq1_N);
}

static void random_run_equals_the_low_level_run(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_band_spectrum bs;
    assert_int_equal(wr_random_spectrum_bands("corrugated", WRSIM_DATA_DIR, NAN, 50, 5000, &bs, NULL, &err),
                     WR_OK);
    wr_synth_params sp;
    wr_synth_params_default(&sp);
    wr_rough_series *r = NULL;
    assert_int_equal(wr_rough_synth(&bs, &sp, &r, &err), WR_OK);
    wr_random_params rp;
    wr_random_params_default(&rp);
    wr_random_result *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    assert_int_equal(wr_random_run_model(fx->m, &rp, r, NULL, NULL, a, &err), WR_OK);
    assert_int_equal(wr_random_run(&rp, &fx->hertz, &fx->ops, r, alpha_tf, &fx->tf, NULL, NULL, b,
                                   &err), WR_OK);
    assert_true(a->bands.n == b->bands.n && a->bands.n > 0);
    for (int k = 0; k < a->bands.n; k++) {
        assert_true(a->nl.level_dB[k] == b->nl.level_dB[k]);
        assert_true(a->lin.level_dB[k] == b->lin.level_dB[k]);
        assert_true(a->level_eq1_dB[k] == b->level_eq1_dB[k]);
    }
    assert_true(a->u0_m == b->u0_m && a->K_t_N_m == b->K_t_N_m);
    /* the one entry of any model: the same run (the series as the wheel's; the spectrum's
     * realisation 0 is that series), and realisations 1..2 in lanes = one by one */
    const wr_rough_series *ws[1] = {r};
    double delay = NAN;
    wr_model_sleeper_passing sl;
    assert_int_equal(wr_model_random_run(fx->m, &rp, NULL, ws, b, &delay, &sl, NULL, &err), WR_OK);
    for (int k = 0; k < a->bands.n; k++)
        assert_true(a->nl.level_dB[k] == b->nl.level_dB[k] && a->lin.level_dB[k] == b->lin.level_dB[k]);
    assert_true(delay == 0.0 && !sl.valid);
    assert_int_equal(wr_model_random_spectrum_run(fx->m, &rp, NULL, &bs, &sp, 0, 0, b, NULL, NULL,
                                                  NULL, &err), WR_OK);
    assert_true(a->mean_abs_diff_dB == b->mean_abs_diff_dB && a->nl.max_force_N == b->nl.max_force_N);
    wr_random_result *lanes = calloc(2, sizeof *lanes), *one = calloc(2, sizeof *one);
    assert_int_equal(wr_model_random_realisations(fx->m, &rp, NULL, &bs, &sp, 1, 2, 0, lanes,
                                                  &err), WR_OK);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(wr_model_random_spectrum_run(fx->m, &rp, &bs, NULL, &sp, 1 + k, 0,
                                                      &one[k], NULL, NULL, NULL, &err), WR_OK);
        assert_true(lanes[k].mean_abs_diff_dB == one[k].mean_abs_diff_dB);
        assert_true(lanes[k].nl.max_force_N == one[k].nl.max_force_N);
        assert_true(lanes[k].nl.level_dB[3] == one[k].nl.level_dB[3]);
    }
    assert_true(lanes[0].nl.max_force_N != lanes[1].nl.max_force_N); /* different seeds */
    free(lanes);
    free(one);
    free(a);
    free(b);
    wr_rough_series_destroy(r);
}

static void set_load_moves_the_whole_model(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_model *m = model_at(fx, 25e3), *m50 = model_at(fx, 50e3);
    assert_int_equal(wr_model_set_load(m, 0, 50e3, &err), WR_OK);
    double u0, Kt, u0b, Ktb, u0c, Ktc;
    wr_model_contact_static(m, 0, &u0, &Kt);
    wr_model_contact_static(m50, 0, &u0b, &Ktb);
    assert_int_equal(wr_contact_static(&fx->hertz, 50e3, &u0c, &Ktc, &err), WR_OK);
    assert_true(u0 == u0b && Kt == Ktb && u0 == u0c && Kt == Ktc);
    assert_true(wr_model_get_spec(m)->load_N[0] == 50e3);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.freq_Hz = 500.0;
    hp.amplitude_m = 20e-6;
    wr_harmonic_result a, b;
    assert_int_equal(wr_harmonic_run_model(m, &hp, 0, &a, NULL, NULL, &err), WR_OK);
    assert_int_equal(wr_harmonic_run_model(m50, &hp, 0, &b, NULL, NULL, &err), WR_OK);
    harmonic_same(&a, &b);
    assert_true(fabs(a.mean_force_N - 50e3) < 1e-6 * 50e3);
    /* eq. (1): the coupled system's (re-made at 50 kN) and the SISO formula's */
    wr_eq1 q;
    wr_complex R = 1e-6, F;
    assert_int_equal(wr_model_eq1_eval(m, 700.0, &q, &err), WR_OK);
    assert_int_equal(wr_model_eq1(m, 700.0, &R, &F, &err), WR_OK);
    assert_true(cabs(F - q.F_over_R * R) <= 1e-9 * cabs(F));
    /* refused loads leave the model as it was */
    assert_int_equal(wr_model_set_load(m, 0, -1.0, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "load"));
    assert_int_equal(wr_model_set_load(m, 1, 30e3, &err), WR_EINVAL);
    assert_true(wr_model_get_spec(m)->load_N[0] == 50e3);
    wr_model_contact_static(m, 0, &u0c, &Ktc);
    assert_true(u0c == u0 && Ktc == Kt);
    wr_model_destroy(m);
    wr_model_destroy(m50);
}

static void flexible_wheel_is_refused(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_model_spec ms;
    wr_model_spec_one_wheel(&ms, 600.0, 25e3, &fx->hertz, &fx->ts);
    ms.wheel.n_modes = 1;
    ms.wheel.modes[0] = (wr_wheel_mode){2000.0, 100.0, 0.01};
    wr_model *m = NULL;
    assert_int_equal(wr_model_create(&ms, &m, &err), WR_OK);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    wr_harmonic_result r;
    assert_int_equal(wr_harmonic_run_model(m, &hp, 0, &r, NULL, NULL, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "1 radial modes"));
    wr_flat f;
    wr_flat_default(&f);
    wr_flat_result fr;
    assert_int_equal(wr_flat_run_model(m, 1e-5, &f, 0.01, 0, NULL, NULL, &fr, &err), WR_EINVAL);
    wr_model_destroy(m);
}

static void random_same(const wr_random_result *a, const wr_random_result *b)
{
    assert_true(a->bands.n == b->bands.n && a->bands.n > 0);
    for (int k = 0; k < a->bands.n; k++) {
        assert_true(a->nl.level_dB[k] == b->nl.level_dB[k]);
        assert_true(a->lin.level_dB[k] == b->lin.level_dB[k]);
        assert_true(a->level_eq1_dB[k] == b->level_eq1_dB[k]);
        assert_true(a->diff_dB[k] == b->diff_dB[k]);
    }
    assert_true(a->mean_abs_diff_dB == b->mean_abs_diff_dB && a->u0_m == b->u0_m);
    assert_true(a->max_force_over_load == b->max_force_over_load && a->seed == b->seed);
}

/* A grid of 1 spectrum x 2 loads x 2 realisations at 10 Hz line spacing (0.1 s periods). */
static void small_grid(wr_random_grid *g, const wr_band_spectrum *bs, const double *loads)
{
    wr_random_grid_default(g);
    g->spectra = bs;
    g->nspectra = 1;
    g->loads_N = loads;
    g->nloads = 2;
    g->synth.df_Hz = 10.0;
    g->synth.seed = 7u;
    g->nrealisations = 2;
}

static void random_study_on_a_grid_equals_the_runs(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_band_spectrum bs;
    assert_int_equal(wr_random_spectrum_bands("corrugated", WRSIM_DATA_DIR, NAN, 50, 5000, &bs, NULL, &err),
                     WR_OK);
    const double loads[2] = {25e3, 50e3};
    wr_random_grid g;
    small_grid(&g, &bs, loads);
    wr_random_params rp;
    wr_random_params_default(&rp);
    wr_random_case *a = calloc(2, sizeof *a), *b = calloc(2, sizeof *b);
    wr_random_result *runs = calloc(4, sizeof *runs), *one = calloc(1, sizeof *one);
    a[1].runs = runs + 2;
    assert_int_equal(wr_random_study_model(fx->m, &rp, &g, NULL, NULL, a, &err), WR_OK);
    assert_int_equal(wr_random_study(&rp, &fx->hertz, &fx->ops, alpha_tf, &fx->tf, &g, NULL, NULL,
                                     b, &err), WR_OK);
    for (int c = 0; c < 2; c++) {
        assert_true(a[c].status == WR_OK && a[c].spectrum == 0 && a[c].load_N == loads[c]);
        random_same(&a[c].first, &b[c].first);
        assert_true(a[c].stats.mean_abs_diff_dB.mean == b[c].stats.mean_abs_diff_dB.mean);
    }
    /* case 1 (50 kN), realisation k: wr_random_run at 50 kN on the series of seed 7 + k */
    for (int k = 0; k < 2; k++) {
        wr_synth_params sp = g.synth;
        sp.seed = g.synth.seed + (uint32_t)k;
        wr_rough_series *r = NULL;
        assert_int_equal(wr_rough_synth(&bs, &sp, &r, &err), WR_OK);
        wr_random_params r50 = rp;
        r50.sim.load_N = 50e3;
        assert_int_equal(wr_random_run(&r50, &fx->hertz, &fx->ops, r, alpha_tf, &fx->tf, NULL,
                                       NULL, one, &err), WR_OK);
        random_same(&runs[2 + k], one);
        if (k == 0) random_same(&a[1].first, one);
        wr_rough_series_destroy(r);
    }
    wr_random_stats st;
    assert_int_equal(wr_random_stats_of(runs + 2, 2, &st, &err), WR_OK);
    assert_true(st.mean_abs_diff_dB.mean == a[1].stats.mean_abs_diff_dB.mean);
    assert_true(st.mean_abs_diff_dB.min < st.mean_abs_diff_dB.max); /* two different draws */
    assert_true(a[0].first.mean_abs_diff_dB != a[1].first.mean_abs_diff_dB);
    free(a);
    free(b);
    free(runs);
    free(one);
}

/* err.msg holds a and (unless NULL) b. */
static void msg_has(const wr_error *err, const char *a, const char *b)
{
    if (!strstr(err->msg, a) || (b && !strstr(err->msg, b))) fail_msg("'%s' lacks '%s'", err->msg, a);
}

static void random_grid_check_names_the_field(void **state)
{
    fixture *fx = *state;
    wr_error err = {0};
    wr_band_spectrum bs;
    assert_int_equal(wr_random_spectrum_bands("corrugated", WRSIM_DATA_DIR, NAN, 50, 5000, &bs, NULL, &err),
                     WR_OK);
    double loads[2] = {25e3, 50e3}, speeds[1] = {NAN};
    wr_random_grid g;
    wr_random_grid_default(&g); /* no spectra, no loads yet */
    assert_int_equal(wr_random_grid_check(&g, &err), WR_EINVAL);
    msg_has(&err, "random grid: nspectra = 0", "must be >= 1");
    small_grid(&g, &bs, loads);
    assert_int_equal(wr_random_grid_check(&g, &err), WR_OK);
    g.speeds_m_s = speeds; /* NAN: no speed */
    assert_int_equal(wr_random_grid_check(&g, &err), WR_OK);
    speeds[0] = 0.0;
    assert_int_equal(wr_random_grid_check(&g, &err), WR_EINVAL);
    msg_has(&err, "random grid: speeds_m_s[0] = 0 m/s", "positive");
    g.speeds_m_s = NULL;
    loads[1] = -5.0;
    assert_int_equal(wr_random_grid_check(&g, &err), WR_EINVAL);
    msg_has(&err, "random grid: loads_N[1] = -5 N", "positive");
    loads[1] = NAN;
    assert_int_equal(wr_random_grid_check(&g, &err), WR_EINVAL);
    msg_has(&err, "loads_N[1] = nan N", NULL);
    loads[1] = 50e3;
    g.nloads = 0;
    assert_int_equal(wr_random_grid_check(&g, &err), WR_EINVAL);
    msg_has(&err, "random grid: nloads = 0", NULL);
    g.nloads = 2;
    g.nrealisations = 0;
    assert_int_equal(wr_random_grid_check(&g, &err), WR_EINVAL);
    msg_has(&err, "random grid: nrealisations = 0", "must be >= 1");
    g.nrealisations = 1 << 20;
    g.nloads = 1 << 11; /* 1 x 2048 x 2^20 runs > INT_MAX */
    assert_int_equal(wr_random_grid_check(&g, &err), WR_EINVAL);
    msg_has(&err, "nspectra x nloads x nrealisations = 1 x 2048 x 1048576", NULL);
    small_grid(&g, &bs, loads);
    g.spectra = NULL;
    assert_int_equal(wr_random_grid_check(&g, &err), WR_EINVAL);
    msg_has(&err, "random grid: spectra = NULL", NULL);
    small_grid(&g, &bs, loads);
    g.synth.df_Hz = 0.0;
    assert_int_equal(wr_random_grid_check(&g, &err), WR_EINVAL);
    msg_has(&err, "random grid: synth.df_Hz = 0 Hz", NULL);
    assert_int_equal(wr_random_grid_check(NULL, &err), WR_EINVAL);
    /* the studies refuse the bad grid before running: the cases are untouched */
    wr_random_params rp;
    wr_random_params_default(&rp);
    wr_random_case c[2];
    memset(c, 0, sizeof c);
    c[0].status = 12345;
    assert_int_equal(wr_random_study_model(fx->m, &rp, &g, NULL, NULL, c, &err), WR_EINVAL);
    msg_has(&err, "synth.df_Hz = 0 Hz", NULL);
    assert_int_equal(wr_random_study(&rp, &fx->hertz, &fx->ops, NULL, NULL, &g, NULL, NULL, c,
                                     &err), WR_EINVAL);
    msg_has(&err, "synth.df_Hz = 0 Hz", NULL);
    wr_model_spec ms;
    wr_model_spec_one_wheel(&ms, 600.0, 25e3, &fx->hertz, &fx->ts);
    g.synth.df_Hz = 10.0;
    g.nrealisations = -1;
    assert_int_equal(wr_model_random_study(&ms, &rp, &g, NULL, NULL, c, NULL, NULL, &err),
                     WR_EINVAL);
    msg_has(&err, "nrealisations = -1", NULL);
    assert_int_equal(c[0].status, 12345);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(harmonic_and_flat_equal_the_low_level_runs),
        cmocka_unit_test(one_entry_runs_the_paper_path),
        cmocka_unit_test(many_runs_over_models_equal_the_single_runs),
        cmocka_unit_test(sweep_takes_the_amplitude_as_a_callback),
        cmocka_unit_test(random_run_equals_the_low_level_run),
        cmocka_unit_test(set_load_moves_the_whole_model),
        cmocka_unit_test(flexible_wheel_is_refused),
        cmocka_unit_test(random_study_on_a_grid_equals_the_runs),
        cmocka_unit_test(random_grid_check_names_the_field),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
