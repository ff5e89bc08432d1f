/*
 * One model, one spec (wrsim/model.h, issue 10 section 1): the track of an N-wheel model
 * given three ways gives the same model, bit for bit:
 *   - owned (spec.track_spec: the model builds the track),
 *   - borrowed (spec.track: one wr_track shared by several models; the finite track's
 *     solver work space is each model's own),
 *   - the raw pointers (spec.ss, spec.exact of the same track, the old path),
 * for two wheels 2.5 m apart on the continuous track at 30 m/s (harmonic run through the rail,
 * random run from band spectra) and on the finite track (harmonic, wheel 1 excited);
 * the N x N fit settings follow the track spec (wr_model_fit_band);
 * the seeds of wr_model_random_spectrum_run are those it documents (realisation k = 1 with a
 * rail and a wheel spectrum equals wr_model_random_run on series synthesised by hand);
 * wr_model_random_study's case equals a run on a model built at that case's load (with the
 * grid's speed, or without speeds in the grid the spec's own);
 * the library's multi-wheel random run reproduces `wrsim random --spectrum corrugated --track
 * continuous --wheels 2 --axle-spacing 2.5 --json` (every printed number is 17 significant
 * digits: equal after strtod);
 * refusals name the option or the entry to use.
 */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "wrsim.h"
#include "model/model_internal.h" /* the one-wheel entries (not public) */

/* Two wheels at 0 and 2.5 m, 25 kN each, Hertz (Table 1), speed V. */
static void spec_two(wr_model_spec *s, double V)
{
    wr_model_spec_default(s);
    s->n_wheels = 2;
    s->position_m[1] = 2.5;
    s->load_N[0] = s->load_N[1] = 25e3;
    s->speed_m_s = V;
}

static wr_model *make(const wr_model_spec *s)
{
    wr_model *m = NULL;
    wr_error err = {0};
    if (wr_model_create(s, &m, &err)) fail_msg("wr_model_create: %s", err.msg);
    return m;
}

static void harmonic_same(const wr_harmonic_result *a, const wr_harmonic_result *b, int N)
{
    for (int j = 0; j < N; j++) {
        assert_true(a[j].max_dynamic_force_N == b[j].max_dynamic_force_N);
        assert_true(a[j].min_force_N == b[j].min_force_N);
        assert_true(a[j].t_steady_s == b[j].t_steady_s);
        for (int k = 0; k < WR_HARMONIC_NHARM; k++)
            assert_true(a[j].harmonic_N[k] == b[j].harmonic_N[k]);
    }
}

static void random_same(const wr_random_result *a, const wr_random_result *b, int N)
{
    for (int j = 0; j < N; j++) {
        assert_true(a[j].mean_abs_diff_dB == b[j].mean_abs_diff_dB);
        assert_true(a[j].nl.rms_dynamic_force_N == b[j].nl.rms_dynamic_force_N);
        assert_true(a[j].lin.rms_dynamic_force_N == b[j].lin.rms_dynamic_force_N);
        assert_true(a[j].nl.max_force_N == b[j].nl.max_force_N);
        assert_int_equal(a[j].bands.n, b[j].bands.n);
        for (int k = 0; k < a[j].bands.n; k++)
            assert_true(a[j].level_eq1_dB[k] == b[j].level_eq1_dB[k]);
    }
}

static void harmonic_of(const wr_model *m, int excite, wr_harmonic_result *res, double *feq)
{
    wr_error err = {0};
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.freq_Hz = 300.0;
    hp.amplitude_m = 1e-6;
    if (wr_model_harmonic_run(m, &hp, 0, excite, res, feq, NULL, NULL, NULL, &err))
        fail_msg("harmonic: %s", err.msg);
}

static void owned_borrowed_and_raw_tracks_agree(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    ts.model = "continuous";
    wr_track *t = NULL;
    assert_int_equal(wr_track_create(&ts, &t, &err), WR_OK);
    const double V = 30.0;
    wr_model_spec so, sb, sr;
    spec_two(&so, V);
    so.track_spec = &ts;
    spec_two(&sb, V);
    sb.track = t;
    spec_two(&sr, V);
    sr.ss = wr_track_ss(t);
    sr.exact = wr_track_exact(t);
    sr.fit_poles = 20; /* the old path's defaults, which the default track spec gives too */
    sr.fit_fmin_Hz = 20.0;
    sr.fit_fmax_Hz = 5000.0;
    int np;
    double f0, f1;
    wr_model_fit_band(&sb, &np, &f0, &f1);
    assert_int_equal(np, 20);
    assert_true(f0 == 20.0 && f1 == 5000.0);
    wr_model *mo = make(&so), *mb = make(&sb), *mr = make(&sr);
    assert_ptr_equal(wr_model_track(mb), t);
    assert_ptr_not_equal(wr_model_track(mo), t);
    assert_null(wr_model_track(mr));
    wr_model_fit_report ro, rb, rr;
    wr_model_fit_report_get(mo, &ro);
    wr_model_fit_report_get(mb, &rb);
    wr_model_fit_report_get(mr, &rr);
    assert_true(ro.fitted && ro.rms_dB == rb.rms_dB && rb.rms_dB == rr.rms_dB);
    assert_int_equal(ro.n_states, rr.n_states);

    wr_harmonic_result ho[2], hb[2], hr[2];
    double fo[2], fb[2], fr[2];
    harmonic_of(mo, 0, ho, fo);
    harmonic_of(mb, 0, hb, fb);
    harmonic_of(mr, 0, hr, fr);
    harmonic_same(ho, hb, 2);
    harmonic_same(hb, hr, 2);
    assert_true(fo[1] == fb[1] && fb[1] == fr[1] && fo[0] > 0);
    assert_true(ho[1].max_dynamic_force_N > 0);

    /* random: wheel roughness (corrugated at its speed), a short period for the test */
    wr_band_spectrum bs;
    wr_random_spectrum_info info;
    assert_int_equal(wr_random_spectrum_bands("corrugated", NULL, NAN, 50, 5000, &bs, &info, &err),
                     WR_OK);
    wr_random_params rp;
    wr_random_params_default(&rp);
    wr_synth_params sy;
    wr_synth_params_default(&sy);
    sy.df_Hz = 10.0;
    wr_random_result qo[2], qb[2], qr[2];
    assert_int_equal(wr_model_random_spectrum_run(mo, &rp, NULL, &bs, &sy, 0, 0, qo, NULL, NULL,
                                                  NULL, &err), WR_OK);
    assert_int_equal(wr_model_random_spectrum_run(mb, &rp, NULL, &bs, &sy, 0, 0, qb, NULL, NULL,
                                                  NULL, &err), WR_OK);
    assert_int_equal(wr_model_random_spectrum_run(mr, &rp, NULL, &bs, &sy, 0, 0, qr, NULL, NULL,
                                                  NULL, &err), WR_OK);
    random_same(qo, qb, 2);
    random_same(qb, qr, 2);
    assert_true(qo[0].mean_abs_diff_dB > 0 && qo[0].mean_abs_diff_dB != qo[1].mean_abs_diff_dB);

    /* the seed scheme: k = 1 with a rail and a wheel spectrum, S = 3: the rail at seed + 3,
     * wheel 1 at seed + 4, wheel 2 at seed + 5 */
    wr_random_result qs[2], qh[2];
    double ds[2], dh[2];
    assert_int_equal(wr_model_random_spectrum_run(mb, &rp, &bs, &bs, &sy, 1, 0, qs, ds, NULL,
                                                  NULL, &err), WR_OK);
    wr_rough_series *rail = NULL, *wh[2] = {NULL, NULL};
    wr_synth_params s1 = sy;
    s1.seed = sy.seed + 3;
    assert_int_equal(wr_rough_synth(&bs, &s1, &rail, &err), WR_OK);
    for (int j = 0; j < 2; j++) {
        s1.seed = sy.seed + 4 + (uint32_t)j;
        assert_int_equal(wr_rough_synth(&bs, &s1, &wh[j], &err), WR_OK);
    }
    assert_int_equal(wr_model_random_run(mb, &rp, rail, (const wr_rough_series *const *)wh, qh,
                                         dh, NULL, NULL, &err), WR_OK);
    random_same(qs, qh, 2);
    assert_true(ds[1] == dh[1] && fabs(ds[1] - 2.5 / V) < 1e-5); /* rounded to a sample */
    wr_rough_series_destroy(rail);
    for (int j = 0; j < 2; j++) wr_rough_series_destroy(wh[j]);

    wr_model_destroy(mo);
    wr_model_destroy(mb);
    wr_model_destroy(mr);
    wr_track_destroy(t);
}

static void finite_track_shared_by_two_models(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    ts.model = "finite";
    assert_int_equal(wr_track_spec_set(&ts, "n-supports", 51, &err), WR_OK);
    wr_track *t = NULL;
    assert_int_equal(wr_track_create(&ts, &t, &err), WR_OK);
    wr_model_spec sb, so;
    spec_two(&sb, NAN);
    sb.track = t;
    spec_two(&so, NAN);
    so.track_spec = &ts;
    wr_model *m1 = make(&sb), *m2 = make(&sb), *mo = make(&so);
    assert_int_equal(wr_model_get_spec(m1)->exact->kind, WR_TRACK_FINITE);
    /* each model fitted in a work space of its own, freed after creation: the spec then shows
     * the track's exact model (the borrowed one, or the one the model owns) */
    assert_ptr_equal(wr_model_get_spec(m1)->exact, wr_track_exact(t));
    assert_ptr_equal(wr_model_get_spec(m2)->exact, wr_track_exact(t));
    assert_ptr_equal(wr_model_get_spec(mo)->exact, wr_track_exact(wr_model_track(mo)));
    wr_harmonic_result h1[2], h2[2], ho[2];
    double f1[2], f2[2], fo[2];
    wr_model_destroy(m2); /* m1 runs on after another model on the track is gone */
    harmonic_of(m1, 1, h1, f1);
    m2 = make(&sb);
    harmonic_of(m2, 1, h2, f2);
    harmonic_of(mo, 1, ho, fo);
    harmonic_same(h1, h2, 2);
    harmonic_same(h1, ho, 2);
    assert_true(f1[1] == fo[1] && h1[1].max_dynamic_force_N > 0); /* wheel 2 felt through the rail */
    wr_model_destroy(m1);
    wr_model_destroy(m2);
    wr_model_destroy(mo);
    wr_track_destroy(t);
}

/* The fit band from the track spec (the CLI's --fit-fmin/--fit-fmax/--fit-den). */
static void fit_band_follows_the_track(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    ts.model = "continuous";
    assert_int_equal(wr_track_spec_set(&ts, "fit-fmax", 4000, &err), WR_OK);
    assert_int_equal(wr_track_spec_set(&ts, "fit-fmin", 10, &err), WR_OK);
    assert_int_equal(wr_track_spec_set(&ts, "fit-den", 18, &err), WR_OK);
    wr_model_spec s;
    spec_two(&s, 30.0);
    s.track_spec = &ts;
    int np;
    double f0, f1;
    wr_model_fit_band(&s, &np, &f0, &f1);
    assert_int_equal(np, 18);
    assert_true(f0 == 10.0 && f1 == 4000.0);
    s.fit_poles = 12; /* given in the model spec: kept */
    wr_model_fit_band(&s, &np, &f0, &f1);
    assert_int_equal(np, 12);
    wr_model_spec d;
    wr_model_spec_default(&d); /* no track: 20 poles over 20 Hz .. 5 kHz */
    wr_model_fit_band(&d, &np, &f0, &f1);
    assert_true(np == 20 && f0 == 20.0 && f1 == 5000.0);
}

/* A number after "key": at or after p. */
static double json_after(const char **p, const char *key)
{
    char k[64];
    snprintf(k, sizeof k, "\"%s\": ", key);
    const char *q = strstr(*p, k);
    if (!q) fail_msg("%s not in the CLI's JSON", key);
    *p = q + strlen(k);
    return strtod(*p, NULL);
}

static void library_reproduces_the_cli(void **state)
{
    (void)state;
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s random --spectrum corrugated --track continuous --wheels 2 "
             "--axle-spacing 2.5 --json 2>/dev/null", WRSIM_CLI);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t cap = 1 << 20, n = 0;
    char *buf = malloc(cap);
    assert_non_null(buf);
    for (size_t r; (r = fread(buf + n, 1, cap - 1 - n, p)) > 0;) n += r;
    buf[n] = 0;
    assert_int_equal(pclose(p), 0);

    wr_error err = {0};
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    ts.model = "continuous";
    wr_band_spectrum bs;
    wr_random_spectrum_info info;
    assert_int_equal(wr_random_spectrum_bands("corrugated", NULL, NAN, 50, 5000, &bs, &info, &err),
                     WR_OK);
    wr_model_spec s;
    spec_two(&s, info.speed_m_s);
    s.track_spec = &ts;
    wr_model *m = make(&s);
    wr_random_params rp;
    wr_random_params_default(&rp);
    wr_synth_params sy;
    wr_synth_params_default(&sy);
    wr_random_result q[2];
    assert_int_equal(wr_model_random_spectrum_run(m, &rp, NULL, &bs, &sy, 0, 0, q, NULL, NULL,
                                                  NULL, &err), WR_OK);
    /* realisation 1 of rail + wheel roughness on 2 wheels starts S = 3 seeds further: it is
     * realisation 0 at seed + 3, bit for bit */
    assert_int_equal(wr_model_random_series_per_realisation(2, 1, 1), 3);
    assert_int_equal(wr_model_random_series_per_realisation(2, 0, 1), 2);
    assert_int_equal(wr_model_random_series_per_realisation(2, 1, 0), 1);
    wr_random_result q1[2], q3[2];
    wr_synth_params sy3 = sy;
    sy3.seed = sy.seed + 3;
    assert_int_equal(wr_model_random_spectrum_run(m, &rp, &bs, &bs, &sy, 1, 0, q1, NULL, NULL,
                                                  NULL, &err), WR_OK);
    assert_int_equal(wr_model_random_spectrum_run(m, &rp, &bs, &bs, &sy3, 0, 0, q3, NULL, NULL,
                                                  NULL, &err), WR_OK);
    random_same(q1, q3, 2);
    const char *c = strstr(buf, "\"wheels\": [");
    assert_non_null(c);
    for (int j = 0; j < 2; j++) {
        double mx = json_after(&c, "max_force_N");
        double mad = json_after(&c, "mean_abs_diff_dB");
        double rms = json_after(&c, "rms_dynamic_force_N");
        double rlin = json_after(&c, "rms_dynamic_force_lin_N");
        double eq1 = json_after(&c, "level_eq1_dB_re_1N"); /* the 50 Hz band */
        print_message("wheel %d: CLI mean |diff| %.17g dB, library %.17g dB\n", j + 1, mad,
                      q[j].mean_abs_diff_dB);
        assert_true(mx == q[j].nl.max_force_N);
        assert_true(mad == q[j].mean_abs_diff_dB);
        assert_true(rms == q[j].nl.rms_dynamic_force_N);
        assert_true(rlin == q[j].lin.rms_dynamic_force_N);
        assert_true(eq1 == q[j].level_eq1_dB[0]);
    }
    free(buf);
    wr_model_destroy(m);
}

/* The grid builds a model per case at the case's load and the spectrum's speed: case (0, 1)
 * at 50 kN equals one realisation on a model made at 50 kN by hand. */
static void study_grid_equals_a_run_per_case(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    ts.model = "continuous";
    wr_track *t = NULL;
    assert_int_equal(wr_track_create(&ts, &t, &err), WR_OK);
    wr_band_spectrum bs;
    wr_random_spectrum_info info;
    assert_int_equal(wr_random_spectrum_bands("corrugated", NULL, NAN, 50, 5000, &bs, &info, &err),
                     WR_OK);
    wr_random_params rp;
    wr_random_params_default(&rp);
    const double loads[2] = {25e3, 50e3}, V = 30.0;
    wr_random_grid g;
    wr_random_grid_default(&g);
    g.spectra = &bs;
    g.speeds_m_s = &V;
    g.nspectra = 1;
    g.loads_N = loads;
    g.nloads = 2;
    g.synth.df_Hz = 10.0;
    const wr_synth_params sy = g.synth;
    wr_model_spec s;
    spec_two(&s, NAN);
    s.track = t;
    wr_random_case cases[2], c2[2];
    wr_random_result wr[4];
    memset(cases, 0, sizeof cases);
    assert_int_equal(wr_model_random_study(&s, &rp, &g, NULL, NULL, cases, wr, NULL, &err), WR_OK);
    /* no speeds in the grid: the spec's own speed, V here (the same cases bit for bit) */
    spec_two(&s, V);
    s.track = t;
    g.speeds_m_s = NULL;
    memset(c2, 0, sizeof c2);
    assert_int_equal(wr_model_random_study(&s, &rp, &g, NULL, NULL, c2, NULL, NULL, &err), WR_OK);
    random_same(&c2[1].first, &cases[1].first, 1);
    spec_two(&s, V);
    s.track = t;
    s.load_N[0] = s.load_N[1] = 50e3;
    wr_model *m = make(&s);
    wr_random_params r2 = rp;
    r2.sim.load_N = 50e3;
    wr_random_result q[2];
    assert_int_equal(wr_model_random_spectrum_run(m, &r2, NULL, &bs, &sy, 0, 0, q, NULL, NULL,
                                                  NULL, &err), WR_OK);
    random_same(wr + 2, q, 2);
    random_same(&cases[1].first, q, 1);
    assert_true(cases[1].load_N == 50e3 && cases[1].spectrum == 0);
    assert_true(cases[0].first.mean_abs_diff_dB != cases[1].first.mean_abs_diff_dB);
    wr_model_destroy(m);
    wr_track_destroy(t);
}

static void refusals_name_the_option_or_the_entry(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_track_spec ts;
    wr_track_spec_default(&ts); /* mdof */
    wr_track *t = NULL;
    assert_int_equal(wr_track_create(&ts, &t, &err), WR_OK);
    wr_model_spec s;
    spec_two(&s, 30.0);
    s.track = t;
    wr_model *m = NULL;
    assert_int_equal(wr_model_create(&s, &m, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "--track mdof has no transfer receptances"));
    assert_null(m);
    s.track_spec = &ts; /* both */
    assert_int_equal(wr_model_create(&s, &m, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "not both"));
    wr_track_destroy(t);

    wr_track_spec tf;
    wr_track_spec_default(&tf);
    tf.model = "finite";
    assert_int_equal(wr_track_spec_set(&tf, "n-supports", 51, &err), WR_OK);
    wr_model_spec mv;
    wr_model_spec_default(&mv);
    mv.track_spec = &tf;
    mv.moving = 1;
    mv.speed_m_s = 30.0;
    mv.time_track = WR_TIME_TRACK_FIT; /* rolling on the finite track: the ring only */
    assert_int_equal(wr_model_create(&mv, &m, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "the fitted moving track needs the discrete track"));

    /* a one-wheel study on two wheels names the N-wheel entry */
    wr_track_spec tc;
    wr_track_spec_default(&tc);
    tc.model = "continuous";
    spec_two(&s, 30.0);
    s.track_spec = &tc;
    m = make(&s);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    wr_harmonic_result r;
    assert_int_equal(wr_harmonic_run_model(m, &hp, 0, &r, NULL, NULL, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "wr_model_harmonic_run"));
    wr_random_params rp;
    wr_random_params_default(&rp);
    wr_random_result rr;
    assert_int_equal(wr_random_run_model(m, &rp, NULL, NULL, NULL, &rr, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "wr_model_random_run"));
    wr_model_destroy(m);
}

/* wr_model_harmonic_sweep on two wheels: every row is the pair of wr_model_harmonic_run calls
 * (non-linear, linear) at R = Fig. 4 x 1.5, bit for bit, per wheel; the amplitude is
 * 10 um (1000 Hz / f) 1.5; a NaN amplitude is refused naming the frequency. The deflection
 * ratio |F|/(K_t R) is, on one wheel, eq. (1)'s own |U/R| (1e-12). */
static double amp_fig4_or_nan(void *ctx, double f_Hz)
{
    return f_Hz > 1000 ? (double)NAN : wr_fig4_amplitude_fn(ctx, f_Hz);
}

static void multiwheel_sweep_equals_single_runs(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_track_spec tc;
    wr_track_spec_default(&tc);
    tc.model = "continuous";
    wr_model_spec s;
    spec_two(&s, 30.0);
    s.load_N[1] = 40e3; /* unequal loads: each wheel's ratio must use its own K_t */
    s.track_spec = &tc;
    wr_model *m = make(&s);
    double Kt1, Kt2;
    wr_model_contact_static(m, 0, NULL, &Kt1);
    wr_model_contact_static(m, 1, NULL, &Kt2);
    assert_true(Kt2 > 1.1 * Kt1); /* K_t grows as W^(1/3) (Hertz) */
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.history_periods = 3; /* the sweep runs without a history */
    const double f[2] = {125.0, 800.0};
    double scale = 1.5;
    for (int excite = 0; excite <= 2; excite += 2) {
        wr_sweep_row rows[4];
        wr_model_sleeper_passing sp[4];
        assert_int_equal(wr_model_harmonic_sweep(m, &hp, excite, f, 2, wr_fig4_amplitude_fn,
                                                 &scale, rows, sp, &err),
                         WR_OK);
        for (int i = 0; i < 2; i++) {
            wr_harmonic_params h = hp;
            h.freq_Hz = f[i];
            h.amplitude_m = 10e-6 * 1000.0 / f[i] * 1.5;
            h.history_periods = 0;
            assert_true(fabs(rows[2 * i].amplitude_m / h.amplitude_m - 1) < 1e-15);
            h.amplitude_m = rows[2 * i].amplitude_m;
            wr_harmonic_result nl[2], lin[2];
            double feq[2];
            assert_int_equal(wr_model_harmonic_run(m, &h, 0, excite, nl, feq, NULL, NULL, NULL,
                                                   &err), WR_OK);
            assert_int_equal(wr_model_harmonic_run(m, &h, 1, excite, lin, NULL, NULL, NULL, NULL,
                                                   &err), WR_OK);
            for (int j = 0; j < 2; j++) {
                const wr_sweep_row *r = &rows[2 * i + j];
                assert_true(r->f_Hz == f[i] && r->amplitude_m == h.amplitude_m);
                harmonic_same(&r->nl, &nl[j], 1);
                harmonic_same(&r->lin, &lin[j], 1);
                assert_true(r->max_force_eq1_N == feq[j]);
                double u0, Kt;
                wr_model_contact_static(m, j, &u0, &Kt);
                assert_true(fabs(r->deflection_ratio_eq1 / (feq[j] / (Kt * h.amplitude_m)) - 1) < 1e-15);
                assert_true(r->nl.max_dynamic_force_N > 0 && r->lin.max_dynamic_force_N > 0);
                assert_int_equal(sp[2 * i + j].valid, 0); /* the model does not move */
            }
        }
    }
    wr_sweep_row rows[4];
    assert_int_equal(wr_model_harmonic_sweep(m, &hp, 0, (const double[]){500, 2000}, 2,
                                             amp_fig4_or_nan, &scale, rows, NULL, &err),
                     WR_EINVAL);
    assert_non_null(strstr(err.msg, "at 2000 Hz"));
    assert_true(isnan(wr_model_eq1_deflection_ratio(m, 0, 1e3, 0.0)));
    assert_true(isnan(wr_model_eq1_deflection_ratio(m, 2, 1e3, 1e-5))); /* no third wheel */
    assert_true(isnan(wr_model_eq1_deflection_ratio(m, -1, 1e3, 1e-5)));
    wr_model_destroy(m);
    /* one wheel: |F/R| R / (K_t R) is eq. (1)'s own |U/R| (the contact deflection of the
     * linear contact, U = F/K_t) */
    wr_model_spec s1;
    wr_model_spec_default(&s1);
    s1.track_spec = &tc;
    m = make(&s1);
    for (int i = 0; i < 3; i++) {
        const double fi = 100.0 * (1 + 3 * i), R = 5e-6;
        wr_eq1 q;
        assert_int_equal(wr_model_eq1_eval(m, fi, &q, &err), WR_OK);
        double u = wr_model_eq1_deflection_ratio(m, 0, cabs(q.F_over_R) * R, R);
        assert_true(fabs(u / cabs(q.U_over_R) - 1) < 1e-12);
    }
    wr_model_destroy(m);
}

/* Issue 17/18, "spurious fast poles": a UIC60 rail on 500 MN/m pads (per support) fitted with
 * 16 poles put a real pole at 61 kHz (the strictly proper model's stand-in for the residual
 * flexibility), and RK4 at the paper's step refused the run (needs dt <= 6.5 us). The track's
 * vector fit now holds its poles within 4 x the fit's top (20 kHz). Checked against what the
 * fit was not built from: the unconstrained fit of the same points is as accurate (within
 * 0.05 dB rms), and the time-domain force at the paper's step equals eq. (1) on the exact
 * (method B) receptance within the fit's own error there. */
static void stiff_pads_fit_has_no_fast_pole(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    ts.model = "discrete";
    assert_int_equal(wr_track_spec_set_text(&ts, "rail", "UIC60", &err), WR_OK);
    assert_int_equal(wr_track_spec_set(&ts, "pad-stiffness-per-support", 5e8, &err), WR_OK);
    wr_track *t = NULL;
    if (wr_track_create(&ts, &t, &err)) fail_msg("track: %s", err.msg);
    const wr_track_fit_report *fr = wr_track_fit_get(t);
    const double pmax = 2 * M_PI * WR_FIT_POLE_MAX_FACTOR * 5000.0;
    double fastest = 0.0;
    for (int j = 0; j < fr->fit.n_poles; j++) fastest = fmax(fastest, cabs(fr->fit.poles[j]));
    assert_true(fastest <= pmax * (1 + 1e-9));
    assert_true(fr->fit.n_poles_held >= 1);
    /* the same points fitted without the limit: the fast pole, and no better accuracy */
    const wr_track_model *ex = wr_track_exact(t);
    enum { K = 300 };
    double f[K];
    wr_complex h[K];
    for (int k = 0; k < K; k++) {
        f[k] = 50.0 * pow(100.0, (double)k / (K - 1));
        assert_int_equal(wr_track_receptance(ex, f[k], &h[k], &err), WR_OK);
    }
    wr_fit_params fp;
    wr_fit_params_default(&fp);
    fp.method = WR_FIT_VECTOR;
    fp.n = 16;
    fp.m = 15;
    wr_fit_result free_fit, held_fit;
    assert_int_equal(wr_fit(&fp, K, f, h, &free_fit, &err), WR_OK);
    fp.pole_max_rad_s = pmax;
    assert_int_equal(wr_fit(&fp, K, f, h, &held_fit, &err), WR_OK);
    double free_fastest = 0.0;
    for (int j = 0; j < free_fit.n_poles; j++)
        free_fastest = fmax(free_fastest, cabs(free_fit.poles[j]));
    print_message("fastest pole: free %.4g Hz, held %.4g Hz; rms %.4f / %.4f dB, max %.3f / "
                  "%.3f dB; %d held\n", free_fastest / (2 * M_PI), fastest / (2 * M_PI),
                  free_fit.rms_dB, held_fit.rms_dB, free_fit.max_dB, held_fit.max_dB,
                  held_fit.n_poles_held);
    assert_true(free_fastest > 2 * M_PI * 40e3);
    assert_true(held_fit.n_poles_held >= 1);
    assert_true(held_fit.rms_dB <= free_fit.rms_dB + 0.05);
    /* one wheel, 50 kN, linearised Hertz, 1 um, at the paper's step: RK4 runs, and the force
     * is eq. (1) on the exact receptance within the fit's error at that frequency */
    wr_model_spec s;
    wr_model_spec_default(&s);
    s.track = t;
    s.load_N[0] = 50e3;
    wr_model *m = make(&s);
    const double fq[] = {100.0, 500.0, 1000.0, 2000.0};
    for (size_t i = 0; i < sizeof fq / sizeof *fq; i++) {
        wr_harmonic_params hp;
        wr_harmonic_params_default(&hp);
        hp.freq_Hz = fq[i];
        hp.amplitude_m = 1e-6;
        wr_harmonic_result r;
        if (wr_harmonic_run_model(m, &hp, 1, &r, NULL, NULL, &err))
            fail_msg("%g Hz at the paper's step: %s", fq[i], err.msg);
        /* the paper's step, to a whole number of steps per period (the run's own rule, >= 128
         * steps per period, takes over above 800 Hz): RK4 refused it before */
        if (fq[i] < 800.0) assert_true(r.dt_s <= 0.2 / 20480.0 && r.dt_s > 0.99 * 0.2 / 20480.0);
        double u0, Kt;
        wr_model_contact_static(m, 0, &u0, &Kt);
        const double w = 2 * M_PI * fq[i];
        wr_complex aR, aF = wr_model_receptance_eq1(m, fq[i]);
        assert_int_equal(wr_track_receptance(ex, fq[i], &aR, &err), WR_OK);
        const double Fx = 1e-6 / cabs(-1.0 / (600.0 * w * w) + 1.0 / Kt + aR);
        const double Ff = 1e-6 / cabs(-1.0 / (600.0 * w * w) + 1.0 / Kt + aF);
        const double e_dB = 20 * log10(r.harmonic_N[0] / Fx);
        const double fit_dB = 20 * log10(Ff / Fx); /* the fit's own error, through eq. (1) */
        print_message("%6.0f Hz: time domain %.2f N, eq. (1) exact %.2f N (%+.3f dB), of the "
                      "fit %+.3f dB\n", fq[i], r.harmonic_N[0], Fx, e_dB, fit_dB);
        assert_true(fabs(e_dB - fit_dB) < 0.01); /* the time domain is its fit's eq. (1) */
        assert_true(fabs(e_dB) < 1.0);
    }
    wr_model_destroy(m);
    wr_track_destroy(t);
}

int main(void)
{
    wr_blas_serial(); /* library_reproduces_the_cli compares bytes with the CLI, which does */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(owned_borrowed_and_raw_tracks_agree),
        cmocka_unit_test(finite_track_shared_by_two_models),
        cmocka_unit_test(fit_band_follows_the_track),
        cmocka_unit_test(library_reproduces_the_cli),
        cmocka_unit_test(study_grid_equals_a_run_per_case),
        cmocka_unit_test(refusals_name_the_option_or_the_entry),
        cmocka_unit_test(multiwheel_sweep_equals_single_runs),
        cmocka_unit_test(stiff_pads_fit_has_no_fast_pole),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
