/*
 * Trust at the boundary (issue 8): the integrator stops on a non-finite state instead of
 * reporting it as loss of contact, and the file readers are bounded (line length, lines,
 * bytes, binary data), accept a byte-order mark and CRLF, and refuse what they cannot read
 * exactly (a receptance CSV without header, a fractional model order).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "wrsim.h"
#include "common/textio.h"
#include "roughness/csv2.h"
#include "sim/sim_internal.h"

/* ---- the integrator ------------------------------------------------------------------- */

typedef struct bad_rough {
    double t_bad_s; /* from this time on, r(t) = bad_m */
    double bad_m;
} bad_rough;

static double bad_roughness(const void *ctx, double t_s)
{
    const bad_rough *b = ctx;
    return t_s >= b->t_bad_s ? b->bad_m : 10e-6 * sin(2 * M_PI * 180.0 * t_s);
}

typedef struct table2_sim {
    wr_ss *ss;
    wr_track_ops ops;
    wr_contact hz;
    wr_sim_params p;
} table2_sim;

static void table2_setup(table2_sim *m)
{
    wr_tf tf;
    wr_tf_table2(&tf);
    assert_int_equal(wr_ss_from_tf(&tf, WR_SS_OBSERVABLE, &m->ss, NULL), WR_OK);
    wr_track_ops_from_ss(m->ss, &m->ops);
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &m->hz, NULL), WR_OK);
    wr_sim_params_default(&m->p);
}

/* A NaN (or infinite) roughness from t_bad on: the run stops at the first step that reaches
 * it, with WR_ENUMERIC, the time in the message, and no step counted out of contact (a NaN
 * deflection makes the Hertz force 0, which used to read as 100 % loss of contact). Both the
 * fused 4-state kernel and the generic one. */
static void check_stops_at_bad_roughness(double bad_m, int generic)
{
    table2_sim m;
    table2_setup(&m);
    const double dt = m.p.dt_s, t_bad = 1000.5 * dt; /* between steps 1000 and 1001 */
    bad_rough b = {t_bad, bad_m};
    wr_roughness_input rin = {0};
    rin.fn = bad_roughness;
    rin.ctx = &b;
    wr_sim *sim = NULL;
    wr_error err = {0};
    assert_int_equal(wr_sim_create(&m.p, &m.hz, &m.ops, &rin, &sim, &err), WR_OK);
    wr_sim_use_generic_kernel(sim, generic);
    assert_int_equal(wr_sim_run(sim, 5000, NULL, NULL), WR_ENUMERIC);
    assert_int_equal(wr_sim_error(sim, &err), WR_ENUMERIC);
    /* step 1001 evaluates r at t_1000 + dt/2 > t_bad: steps 1..1000 are good */
    wr_sim_stats st;
    wr_sim_get_stats(sim, &st);
    assert_int_equal(st.steps, 1000);
    assert_int_equal(st.steps_out_of_contact, 0);
    assert_true(fabs(wr_sim_time(sim) - 1000 * dt) < 1e-12);
    char want[64];
    snprintf(want, sizeof want, "t = %.9g s (step 1001", 1001 * dt);
    assert_non_null(strstr(err.msg, want));
    assert_non_null(strstr(err.msg, "roughness"));
    /* the failure is final until reset */
    assert_int_equal(wr_sim_run(sim, 1, NULL, NULL), WR_ENUMERIC);
    assert_int_equal(wr_sim_reset(sim, &err), WR_OK);
    assert_int_equal(wr_sim_error(sim, NULL), WR_OK);
    assert_int_equal(wr_sim_run(sim, 1000, NULL, NULL), WR_OK);
    wr_sim_destroy(sim);
    wr_ss_destroy(m.ss);
}

static void nan_roughness_stops_the_run_fused_kernel(void **state)
{
    (void)state;
    check_stops_at_bad_roughness(NAN, 0);
}

static void nan_roughness_stops_the_run_generic_kernel(void **state)
{
    (void)state;
    check_stops_at_bad_roughness(NAN, 1);
}

static void infinite_roughness_stops_the_run(void **state)
{
    (void)state;
    check_stops_at_bad_roughness(INFINITY, 0);
    check_stops_at_bad_roughness(-INFINITY, 1);
}

/* A NaN in the state itself (the wheel velocity): caught at the first step, both kernels. */
static void nan_state_is_caught_at_the_first_step(void **state)
{
    (void)state;
    for (int generic = 0; generic < 2; generic++) {
        table2_sim m;
        table2_setup(&m);
        wr_harmonic_roughness h = {10e-6, 180.0, 0.0};
        wr_roughness_input rin = {0};
        rin.fn = wr_roughness_harmonic;
        rin.ctx = &h;
        wr_sim *sim = NULL;
        assert_int_equal(wr_sim_create(&m.p, &m.hz, &m.ops, &rin, &sim, NULL), WR_OK);
        wr_sim_use_generic_kernel(sim, generic);
        double x[6];
        wr_sim_get_state(sim, x);
        x[5] = NAN;
        wr_sim_set_state(sim, 0.25, x);
        wr_error err = {0};
        assert_int_equal(wr_sim_run(sim, 100, NULL, NULL), WR_ENUMERIC);
        assert_int_equal(wr_sim_error(sim, &err), WR_ENUMERIC);
        char want[64];
        snprintf(want, sizeof want, "t = %.9g s (step 1,", 0.25 + m.p.dt_s);
        assert_non_null(strstr(err.msg, want));
        assert_non_null(strstr(err.msg, "diverged"));
        wr_sim_destroy(sim);
        wr_ss_destroy(m.ss);
    }
}

/* An unstable one-state track x' = a x + b f (a > 0), y = x: the state grows as e^{a t} from
 * rounding and the harmonic excitation until it overflows; the run must end in WR_ENUMERIC,
 * not in a "result" with loss of contact. e^{a t} reaches 1e308 after t = ln(1e308)/a. */
typedef struct unstable1 {
    double a, b;
} unstable1;
static void u1_deriv(const void *self, const double *x, double f, double *dx)
{
    const unstable1 *u = self;
    dx[0] = u->a * x[0] + u->b * f;
}
static double u1_output(const void *self, const double *x)
{
    (void)self;
    return x[0];
}
static int u1_equilibrium(const void *self, double f, double *x, wr_error *err)
{
    (void)err;
    const unstable1 *u = self;
    x[0] = -u->b * f / u->a;
    return WR_OK;
}

static void diverging_track_ends_in_an_error_not_a_result(void **state)
{
    (void)state;
    unstable1 u = {400.0, 1e-9};
    wr_track_ops ops = {1, u1_deriv, u1_output, u1_equilibrium, &u};
    wr_contact hz;
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL), WR_OK);
    wr_sim_params p;
    wr_sim_params_default(&p);
    wr_harmonic_roughness h = {10e-6, 180.0, 0.0};
    wr_roughness_input rin = {0};
    rin.fn = wr_roughness_harmonic;
    rin.ctx = &h;
    wr_sim *sim = NULL;
    wr_error err = {0};
    assert_int_equal(wr_sim_create(&p, &hz, &ops, &rin, &sim, &err), WR_OK);
    size_t n = (size_t)(3.0 * log(1e308) / u.a / p.dt_s); /* 3x the overflow time */
    assert_int_equal(wr_sim_run(sim, n, NULL, NULL), WR_ENUMERIC);
    assert_int_equal(wr_sim_error(sim, &err), WR_ENUMERIC);
    assert_true(wr_sim_time(sim) < 3.0 * log(1e308) / u.a);
    assert_non_null(strstr(err.msg, "non-finite state at t = "));
    wr_sim_destroy(sim);
}

/* ---- bounded readers -------------------------------------------------------------------- */

static char tmpdir[64];

static int make_tmpdir(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/wrsim-boundary-XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int remove_tmpdir(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

/* Write len bytes of data to tmpdir/name; returns the path (one of 4 static buffers, used in
 * turn). */
static const char *put(const char *name, const char *data, size_t len)
{
    static char paths[4][160];
    static int next;
    char *path = paths[next++ % 4];
    snprintf(path, sizeof paths[0], "%s/%s", tmpdir, name);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(data, 1, len, fp), len);
    fclose(fp);
    return path;
}
#define PUTS(name, lit) put(name, lit, sizeof lit - 1)

static void series_csv_accepts_bom_and_crlf(void **state)
{
    (void)state;
    const char *p = PUTS("bom.csv", "\xEF\xBB\xBFt_s,roughness_m\r\n0,1e-6\r\n0.5,2e-6\r\n1,3e-6\r\n");
    wr_rough_series *s = NULL;
    wr_error err = {0};
    assert_int_equal(wr_rough_series_load(p, 1e-6, &s, &err), WR_OK);
    assert_int_equal(s->n, 3);
    assert_true(fabs(s->dt_s - 0.5) < 1e-15);
    assert_true(fabs(s->r_m[2] - 3e-6) < 1e-21);
    assert_true(isnan(s->speed_m_s));
    wr_rough_series_destroy(s);
    p = PUTS("bomspec.csv", "\xEF\xBB\xBF" "f_Hz,level_dB_re_1um\r\n100,3.5\r\n200,2.25\r\n");
    wr_rough_spectrum *sp = NULL;
    assert_int_equal(wr_rough_spectrum_load(p, &sp, &err), WR_OK);
    assert_int_equal(sp->n, 2);
    assert_true(fabs(sp->level_dB_re_1um[1] - 2.25) < 1e-15);
    wr_rough_spectrum_destroy(sp);
}

/* x_m at V = 25 m/s is the time series t = x / V; roughness_um is 1e-6 m. */
static void distance_series_converts_at_the_speed(void **state)
{
    (void)state;
    const char *pt = PUTS("t.csv", "t_s,roughness_m\n0.004,1.5e-6\n0.006,-2.5e-6\n0.008,4e-7\n");
    const char *px = PUTS("x.csv", "x_m,roughness_um\n0.1,1.5\n0.15,-2.5\n0.2,0.4\n");
    wr_rough_series *a = NULL, *b = NULL;
    wr_error err = {0};
    assert_int_equal(wr_rough_series_load_speed(pt, NAN, 1e-6, &a, &err), WR_OK);
    assert_int_equal(wr_rough_series_load_speed(px, 25.0, 1e-6, &b, &err), WR_OK);
    assert_int_equal(a->n, b->n);
    assert_true(fabs(a->t0_s - b->t0_s) < 1e-15 && fabs(a->dt_s - b->dt_s) < 1e-15);
    for (size_t i = 0; i < a->n; i++) assert_true(fabs(a->r_m[i] - b->r_m[i]) < 1e-20);
    assert_true(b->speed_m_s == 25.0);
    wr_rough_series_destroy(a);
    wr_rough_series_destroy(b);
    /* a distance file needs a speed; a time file refuses one */
    assert_int_equal(wr_rough_series_load_speed(px, NAN, 1e-6, &b, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "speed"));
    assert_int_equal(wr_rough_series_load_speed(pt, 25.0, 1e-6, &a, &err), WR_EINVAL);
    assert_int_equal(wr_rough_series_load_speed(px, -3.0, 1e-6, &b, &err), WR_EINVAL);
    /* non-uniform x: refused naming the line of x = 0.17 (line 5) */
    px = PUTS("xn.csv", "x_m,roughness_m\n0,0\n0.05,0\n0.1,0\n0.17,0\n0.2,0\n");
    assert_int_equal(wr_rough_series_load_speed(px, 25.0, 1e-6, &b, &err), WR_EFORMAT);
    assert_non_null(strstr(err.msg, "xn.csv:5: x_m = 0.17"));
    assert_null(b);
}

static void reader_limits_name_the_limit(void **state)
{
    (void)state;
    wr_csv2 c;
    wr_error err = {0};
    wr_text_limits lim = {16, 4, 1000};
    /* lines */
    const char *p = PUTS("lines.csv", "a,b\n1,2\n3,4\n5,6\n7,8\n");
    assert_int_equal(wr_csv2_read(p, &lim, NULL, NULL, &c, &err), WR_EFORMAT);
    assert_non_null(strstr(err.msg, "more than 4 lines"));
    lim.max_lines = 5;
    assert_int_equal(wr_csv2_read(p, &lim, NULL, NULL, &c, &err), WR_OK);
    assert_int_equal(c.n, 4);
    wr_csv2_free(&c);
    /* line length: 16 characters pass, 17 do not */
    p = PUTS("len.csv", "a,b\n1.000000000000,2\n");
    assert_int_equal(wr_csv2_read(p, &lim, NULL, NULL, &c, &err), WR_OK);
    wr_csv2_free(&c);
    p = PUTS("len2.csv", "a,b\n1.0000000000000,2\n");
    assert_int_equal(wr_csv2_read(p, &lim, NULL, NULL, &c, &err), WR_EFORMAT);
    assert_non_null(strstr(err.msg, ":2: line longer than 16 characters"));
    /* bytes */
    lim.max_bytes = 10;
    p = PUTS("bytes.csv", "a,b\n1,2\n3,4\n");
    assert_int_equal(wr_csv2_read(p, &lim, NULL, NULL, &c, &err), WR_EFORMAT);
    assert_non_null(strstr(err.msg, "larger than 10 bytes"));
    /* binary data */
    p = put("nul.csv", "a,b\n1,\0002\n", 9);
    assert_int_equal(wr_csv2_read(p, NULL, NULL, NULL, &c, &err), WR_EFORMAT);
    assert_non_null(strstr(err.msg, ":2: NUL byte"));
    /* endless binary input stops at once; a directory is an I/O error */
    assert_int_equal(wr_csv2_read("/dev/zero", NULL, NULL, NULL, &c, &err), WR_EFORMAT);
    assert_int_equal(wr_csv2_read(tmpdir, NULL, NULL, NULL, &c, &err), WR_EIO);
    assert_non_null(strstr(err.msg, "directory"));
    assert_int_equal(wr_csv2_read("/nonexistent-dir/x.csv", NULL, NULL, NULL, &c, &err), WR_EIO);
}

static void receptance_csv_refuses_a_missing_header(void **state)
{
    (void)state;
    wr_receptance *r = NULL;
    wr_error err = {0};
    const char *p = PUTS("nohdr.csv", "100,1e-9,-2e-9\n200,5e-10,-1e-9\n");
    assert_int_equal(wr_receptance_load_csv(p, &r, &err), WR_EFORMAT);
    assert_non_null(strstr(err.msg, ":1: the first line is data, not a header"));
    assert_null(r);
    p = PUTS("hdr.csv", "\xEF\xBB\xBF" "f_Hz,re_m_N,im_m_N\r\n100,1e-9,-2e-9\r\n200,5e-10,-1e-9\r\n");
    assert_int_equal(wr_receptance_load_csv(p, &r, &err), WR_OK);
    assert_int_equal(r->n, 2);
    assert_true(fabs(r->f_Hz[0] - 100.0) < 1e-12);
    wr_receptance_destroy(r);
    assert_int_equal(wr_receptance_load_csv("/dev/zero", &r, &err), WR_EFORMAT);
    assert_non_null(strstr(err.msg, "NUL byte"));
}

static void fit_json_refuses_fractional_orders(void **state)
{
    (void)state;
    wr_tf tf, t2;
    wr_tf_table2(&tf);
    char path[160];
    snprintf(path, sizeof path, "%s/tf.json", tmpdir);
    wr_error err = {0};
    assert_int_equal(wr_fit_save_tf_json(path, &tf, &err), WR_OK);
    assert_int_equal(wr_fit_load_tf_json(path, &t2, &err), WR_OK);
    assert_int_equal(t2.n, tf.n);
    const char *p = PUTS("frac.json", "{\"format\": \"wrsim-tf\", \"n\": 1.9, \"m\": 0, "
                                      "\"a\": [2.5], \"b\": [1e-9]}");
    assert_int_equal(wr_fit_load_tf_json(p, &t2, &err), WR_EFORMAT);
    assert_non_null(strstr(err.msg, "whole numbers"));
    assert_int_equal(wr_fit_load_tf_json("/dev/zero", &t2, &err), WR_EFORMAT);
    assert_int_equal(wr_fit_load_tf_json(tmpdir, &t2, &err), WR_EIO);
}

static void long_spectrum_expression_is_refused_not_cut(void **state)
{
    (void)state;
    char spec[1100];
    memset(spec, 'a', sizeof spec - 1);
    spec[sizeof spec - 1] = '\0';
    wr_band_spectrum bs;
    wr_error err = {0};
    assert_int_equal(wr_random_spectrum_bands(spec, NULL, NAN, 50, 5000, &bs, NULL, &err),
                     WR_EINVAL);
    assert_non_null(strstr(err.msg, "1099 characters"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(nan_roughness_stops_the_run_fused_kernel),
        cmocka_unit_test(nan_roughness_stops_the_run_generic_kernel),
        cmocka_unit_test(infinite_roughness_stops_the_run),
        cmocka_unit_test(nan_state_is_caught_at_the_first_step),
        cmocka_unit_test(diverging_track_ends_in_an_error_not_a_result),
        cmocka_unit_test(series_csv_accepts_bom_and_crlf),
        cmocka_unit_test(distance_series_converts_at_the_speed),
        cmocka_unit_test(reader_limits_name_the_limit),
        cmocka_unit_test(receptance_csv_refuses_a_missing_header),
        cmocka_unit_test(fit_json_refuses_fractional_orders),
        cmocka_unit_test(long_spectrum_expression_is_refused_not_cut),
    };
    return cmocka_run_group_tests(tests, make_tmpdir, remove_tmpdir);
}
