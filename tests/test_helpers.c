/*
 * Library routines that the CLI used to compute itself (issue 10: "cli/ holds no domain
 * logic"), each against an independent answer:
 *   - wr_freq_grid: log and lin grids end exactly at fmin and fmax with the ratio / step of
 *     the formula; thirds over 50 Hz .. 5 kHz are TM 852's 21 bands (wr_bands_tm852);
 *   - wr_pole_mode: the pole -zeta w_n + i w_n sqrt(1 - zeta^2) of a 100 Hz, zeta 0.1 mode
 *     gives back 100 Hz and 0.1 (1e-12);
 *   - wr_sim_check_contact_step: sqrt(K_t/M) dt = 2.5 is the limit (just below passes, just
 *     above fails, the message gives the resonance sqrt(K_t/M)/(2 pi));
 *   - wr_track_effective_receptance with one wheel is the point receptance (the limiting case
 *     of alpha_11 - a_1^T (...)^-1 a_1 with no other wheel), to 1e-12; with a second wheel
 *     2.5 m away it differs (the neighbour is felt) but by less than the point value;
 *   - wr_cnossos_emission_corrected: with rolling noise only (no superstructure, bridge or
 *     impact) every band's sound power moves by exactly the correction dL_F, because both
 *     the track and the vehicle part pass the same L_R + dL_F (docs/noise.md);
 *   - wr_band_spectrum_check: +-200 dB re 1 um pass, 200.001 dB, -200.001 dB, NaN and -inf
 *     fail naming the band;
 *   - wr_contact_filter_hertz_load: a at 25 kN is c (R_x/R_y)^(1/3) with
 *     c = (3 W sqrt(R_x R_y) / (4 E*))^(1/3), E* = E / (2 (1 - nu^2)), evaluated here (1e-12),
 *     and the levels are those of wr_contact_filter_apply at that a, bit for bit; 0 m/s fails
 *     and leaves the spectrum as it was;
 *   - wr_random_result_check: a periodic mean force 0.99 % off the load passes, 1.01 % off
 *     fails; a non-finite band fails either way; a non-periodic record is judged on
 *     finiteness only;
 *   - wr_rail_mass_kg_m: Table 1's rail is 7850 kg/m^3 x 7.69e-3 m^2 = 60.3665 kg/m; a given
 *     mass per metre wins;
 *   - wr_contact_resonance_Hz: 1e9 N/m on 600 kg is 205.46 Hz, the resonance that
 *     wr_sim_check_contact_step names;
 *   - wr_wheel_bogie_Hz: 1 MN/m between 1000 kg and 600 kg is 8.21873 Hz; a bogie 1e9 times
 *     the wheel's mass tends to the wheel alone on the spring, sqrt(k_s/M_w)/(2 pi); no bogie
 *     gives NAN;
 *   - wr_receptance_extrema: one peak for a single mass-spring-damper (k 1e8 N/m, 100 kg,
 *     zeta 0.05) on a 1.2 % log grid, refined to the analytic f_n sqrt(1 - 2 zeta^2) and
 *     |alpha|max = 1/(2 zeta k sqrt(1 - zeta^2));
 *   - wr_flat_lead_in_s, wr_flat_step_s: a 50 mm flat starts 20 ms in at 20 m/s (2 l/V =
 *     5 ms) and 0.1 s in at 1 m/s; its step is 6.25 us at 40 m/s (l/(200 V)) and the 9.77 us
 *     default at 20 m/s, and wr_flat_run_model runs with that step and
 *     ceil((t_centre + tail)/dt) steps;
 *   - wr_random_analysis_periods: 0.6 s of 0.2 s periods is 3 (0.6/0.2 = 2.9999999999999996),
 *     0.61 s is 4, 0.05 s is 1;
 *   - wr_random_result_max_abs_diff: diffs 0.5, -2.25, 2.25 (and a NaN) give 2.25 dB at the
 *     250 Hz, the first band of the tie; all zero give 0 and NAN.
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

/* One 600 kg wheel at 25 kN, Hertz (Table 1), on the Table 2 track (mdof). */
static wr_model *table1_model(void)
{
    wr_error err = {0};
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    ts.model = "mdof";
    wr_contact hz;
    wr_model_spec ms;
    wr_model *m = NULL;
    if (wr_contact_hertz(WR_TABLE1_C_H, &hz, &err)) fail_msg("%s", err.msg);
    wr_model_spec_one_wheel(&ms, 600, 25e3, &hz, &ts);
    if (wr_model_create(&ms, &m, &err)) fail_msg("wr_model_create: %s", err.msg);
    return m;
}

static void test_freq_grid(void **state)
{
    (void)state;
    wr_error err = {0};
    double f[64];
    int n = 0;
    assert_int_equal(wr_freq_grid(WR_FREQ_LOG, 10, 1e4, 4, f, &n, &err), WR_OK);
    assert_int_equal(n, 4);
    assert_true(f[0] == 10 && f[3] == 1e4);
    assert_true(fabs(f[1] / 100 - 1) < 1e-14 && fabs(f[2] / 1000 - 1) < 1e-14);
    assert_int_equal(wr_freq_grid(WR_FREQ_LIN, 100, 400, 4, f, NULL, &err), WR_OK);
    assert_true(f[0] == 100 && f[1] == 200 && f[2] == 300 && f[3] == 400);
    assert_int_equal(wr_freq_grid(WR_FREQ_THIRDS, 50, 5000, 64, f, &n, &err), WR_OK);
    wr_band b[21];
    wr_bands_tm852(b);
    assert_int_equal(n, 21);
    for (int i = 0; i < 21; i++) assert_true(f[i] == b[i].centre_Hz);
    assert_int_equal(wr_freq_grid(WR_FREQ_LOG, 100, 10, 4, f, &n, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "fmin must be below fmax"));
}

static void test_pole_mode(void **state)
{
    (void)state;
    const double wn = 2 * M_PI * 100, z = 0.1;
    double f, zeta;
    wr_pole_mode(CMPLX(-z * wn, wn * sqrt(1 - z * z)), &f, &zeta);
    assert_true(fabs(f - 100) < 1e-12 * 100);
    assert_true(fabs(zeta - 0.1) < 1e-12);
}

static void test_contact_step(void **state)
{
    (void)state;
    wr_error err = {0};
    const double K = 1e9, M = 600, lam = sqrt(K / M), dt = 2.5 / lam;
    assert_int_equal(wr_sim_check_contact_step(K, M, dt * (1 - 1e-9), &err), WR_OK);
    assert_int_equal(wr_sim_check_contact_step(K, M, dt * (1 + 1e-9), &err), WR_EINVAL);
    char want[64];
    snprintf(want, sizeof want, "resonate at %.3g Hz", lam / (2 * M_PI));
    assert_non_null(strstr(err.msg, want));
    assert_int_equal(wr_sim_check_contact_step(INFINITY, M, 1e-6, &err), WR_EINVAL);
}

static void test_effective_one_wheel_is_point(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    wr_contact hz;
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &hz, &err), WR_OK);
    const double f[3] = {150, 1000, 3000}, pos[2] = {0, 2.5};
    wr_complex eff[3], eff2[3], pt[3];
    assert_int_equal(wr_track_effective_receptance(&tm, 1, pos, &wp, NULL, &hz, 3, f, eff, &err),
                     WR_OK);
    assert_int_equal(wr_track_sample(&tm, 3, f, pt, &err), WR_OK);
    for (int i = 0; i < 3; i++) assert_true(fabs(cabs(eff[i] - pt[i])) <= 1e-12 * cabs(pt[i]));
    assert_int_equal(wr_track_effective_receptance(&tm, 2, pos, &wp, NULL, &hz, 3, f, eff2, &err),
                     WR_OK);
    for (int i = 0; i < 3; i++) {
        double d = cabs(eff2[i] - pt[i]);
        assert_true(d > 1e-6 * cabs(pt[i]) && d < cabs(pt[i]));
    }
}

static void test_emission_corrected_shifts_by_delta(void **state)
{
    (void)state;
    wr_error err = {0};
    static const struct { int table; const char *spec; } T[] = {
        {WR_CNOSSOS_WHEEL_ROUGHNESS, "cnossos:3"}, {WR_CNOSSOS_RAIL_ROUGHNESS, "cnossos:3"},
        {WR_CNOSSOS_CONTACT_FILTER, "cnossos:6"}, {WR_CNOSSOS_VEHICLE_TRANSFER, "cnossos:6"},
        {WR_CNOSSOS_TRACK_TRANSFER, "cnossos:7"}};
    wr_cnossos_row *rows = calloc(5, sizeof *rows);
    for (int i = 0; i < 5; i++)
        assert_int_equal(wr_cnossos_row_load(T[i].table, T[i].spec, WRSIM_DATA_DIR, &rows[i], &err),
                         WR_OK);
    wr_cnossos_input in;
    wr_cnossos_input_default(&in);
    in.wheel_roughness = &rows[0];
    in.rail_roughness = &rows[1];
    in.contact_filter = &rows[2];
    in.vehicle_transfer = &rows[3];
    in.track_transfer = &rows[4];
    wr_cnossos_result lin, res;
    assert_int_equal(wr_cnossos_emission(&in, &lin, &err), WR_OK);
    wr_model *m = table1_model();
    wr_model_siso v;
    assert_int_equal(wr_model_siso_get(m, 0.2 / 20480, &v, &err), WR_OK);
    wr_noise_nl_params np;
    wr_noise_nl_params_default(&np);
    np.random.sim = v.sim;
    np.synth.df_Hz = 10;
    np.nreal = 1;
    wr_noise_nl_result *nl = malloc(sizeof *nl);
    assert_int_equal(wr_cnossos_emission_corrected(&in, &lin, &np, &v.law_nl, &v.ops, v.alpha_R,
                                                   v.alpha_ctx, &res, nl, &err),
                     WR_OK);
    assert_true(nl->nsim > 10);
    int moved = 0;
    for (int j = 0; j < nl->nsim; j++) {
        double d = isnan(nl->delta_dB[j]) ? 0 : nl->delta_dB[j];
        assert_true(fabs(res.lw_rolling_dB[j] - lin.lw_rolling_dB[j] - d) < 1e-9);
        moved += fabs(d) > 1e-3;
    }
    for (int j = nl->nsim; j < WR_CNOSSOS_NFREQ; j++)
        assert_true(res.lw_rolling_dB[j] == lin.lw_rolling_dB[j]);
    assert_true(moved > 0);
    free(nl);
    wr_model_destroy(m);
    free(rows);
}

static void test_band_spectrum_check(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_band_spectrum s;
    wr_band_set_tm852(&s.bands);
    for (int b = 0; b < s.bands.n; b++) s.level_dB[b] = b % 2 ? 200.0 : -200.0;
    assert_int_equal(wr_band_spectrum_check(&s, &err), WR_OK);
    const double bad[4] = {200.001, -200.001, NAN, -INFINITY};
    for (int i = 0; i < 4; i++) {
        s.level_dB[5] = bad[i];
        assert_int_equal(wr_band_spectrum_check(&s, &err), WR_EINVAL);
        assert_non_null(strstr(err.msg, "band 160 Hz level"));
    }
}

static void test_contact_filter_hertz_load(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_band_spectrum s, t;
    wr_band_set_tm852(&s.bands);
    for (int b = 0; b < s.bands.n; b++) s.level_dB[b] = 10.0 - b;
    t = s;
    const double W = 25e3, V = 30.0;
    const double Es = 2.1e11 / (2 * (1 - 0.3 * 0.3)), c = cbrt(3 * W * sqrt(0.46 * 0.30) / (4 * Es));
    const double a_want = c * cbrt(0.46 / 0.30);
    double a = 0;
    assert_int_equal(wr_contact_filter_hertz_load(&s, W, V, &a, &err), WR_OK);
    assert_true(fabs(a / a_want - 1) < 1e-12);
    assert_true(a > 4.4e-3 && a < 4.6e-3); /* 4.5 mm at 25 kN */
    assert_int_equal(wr_contact_filter_apply(&t, V, a, &err), WR_OK);
    assert_memory_equal(s.level_dB, t.level_dB, sizeof s.level_dB[0] * (size_t)s.bands.n);
    /* 50 Hz: ka = 0.047, |2 J1(x)/x|^2 = 1 - x^2/4 + ..., -0.0024 dB */
    const double x = 2 * M_PI * 50 / V * a;
    assert_true(fabs(s.level_dB[0] - 10.0 - 10 * log10(1 - x * x / 4)) < 2e-4);
    /* 5 kHz: ka = 4.7, near the first null of J1 (3.83): about -19 dB band-averaged */
    assert_true(s.level_dB[20] - (10.0 - 20) < -15 && s.level_dB[20] - (10.0 - 20) > -25);
    wr_band_spectrum u = t;
    assert_int_equal(wr_contact_filter_hertz_load(&u, W, 0.0, NULL, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "speed_m_s"));
    assert_memory_equal(u.level_dB, t.level_dB, sizeof u.level_dB);
}

static void test_random_result_check(void **state)
{
    (void)state;
    wr_error err = {0};
    const double W = 25e3;
    wr_random_result *q = calloc(1, sizeof *q);
    wr_band_set_tm852(&q->bands);
    q->periodic = 1;
    q->nl.mean_force_N = W * 1.0099;
    assert_int_equal(wr_random_result_check(q, W, &err), WR_OK);
    q->nl.mean_force_N = W * (1 - 0.0099);
    assert_int_equal(wr_random_result_check(q, W, &err), WR_OK);
    q->nl.mean_force_N = W * 1.0101;
    assert_int_equal(wr_random_result_check(q, W, &err), WR_ENUMERIC);
    assert_non_null(strstr(err.msg, "no steady response"));
    assert_non_null(strstr(err.msg, "mean force 2.525e+04 N"));
    q->nl.mean_force_N = W;
    q->lin.level_dB[3] = -INFINITY;
    assert_int_equal(wr_random_result_check(q, W, &err), WR_ENUMERIC);
    assert_non_null(strstr(err.msg, "never returns to the rail"));
    q->periodic = 0;
    assert_int_equal(wr_random_result_check(q, W, &err), WR_ENUMERIC);
    assert_non_null(strstr(err.msg, "welch_segment_s"));
    q->lin.level_dB[3] = 80.0;
    q->nl.mean_force_N = 0.5 * W; /* a record is not judged on its mean */
    assert_int_equal(wr_random_result_check(q, W, &err), WR_OK);
    q->max_force_over_load = NAN;
    assert_int_equal(wr_random_result_check(q, W, &err), WR_ENUMERIC);
    free(q);
}

static void test_rail_mass(void **state)
{
    (void)state;
    wr_rail r;
    wr_rail_default(&r);
    assert_true(fabs(wr_rail_mass_kg_m(&r) - 7850 * 7.69e-3) < 1e-12 * 60);
    assert_true(fabs(wr_rail_mass_kg_m(&r) - 60.3665) < 1e-9);
    r.m_kg_m = 55.0;
    assert_true(wr_rail_mass_kg_m(&r) == 55.0);
}

static void test_resonances(void **state)
{
    (void)state;
    assert_true(fabs(wr_contact_resonance_Hz(1e9, 600) - 205.4681) < 1e-3);
    assert_true(fabs(wr_contact_resonance_Hz(1e9, 600) - sqrt(1e9 / 600) / (2 * M_PI)) < 1e-12);
    wr_error err = {0};
    assert_int_equal(wr_sim_check_contact_step(1e9, 600, 1e-2, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "resonate at 205 Hz"));
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    assert_true(isnan(wr_wheel_bogie_Hz(&wp)));
    wp.k_susp_N_m = 1e6;
    wp.bogie_mass_kg = 1000;
    assert_true(fabs(wr_wheel_bogie_Hz(&wp) - 8.2187259) < 1e-6);
    wp.bogie_mass_kg = 600e9;
    assert_true(fabs(wr_wheel_bogie_Hz(&wp) / (sqrt(1e6 / 600) / (2 * M_PI)) - 1) < 1e-9);
}

static void test_receptance_extrema(void **state)
{
    (void)state;
    const double k = 1e8, M = 100, z = 0.05, c = 2 * z * sqrt(k * M);
    enum { N = 200 };
    double f[N];
    wr_complex a[N];
    for (int i = 0; i < N; i++) {
        f[i] = 50 * pow(10.0, i / (N - 1.0));
        double w = 2 * M_PI * f[i];
        a[i] = 1.0 / CMPLX(k - M * w * w, c * w);
    }
    wr_extremum x[N];
    int found = -1;
    wr_error err = {0};
    assert_int_equal(wr_receptance_extrema(f, a, N, x, N - 2, &found, &err), WR_OK);
    assert_int_equal(found, 1);
    assert_true(x[0].is_peak);
    const double fp = sqrt(k / M) / (2 * M_PI) * sqrt(1 - 2 * z * z);
    const double amax = 1 / (2 * z * k * sqrt(1 - z * z));
    assert_true(fabs(x[0].x_fit / fp - 1) < 2e-4); /* the grid step is 1.2 % */
    assert_true(fabs(x[0].y_fit - 20 * log10(amax)) < 0.005);
}

static void test_flat_lead_in_and_step(void **state)
{
    (void)state;
    wr_flat f;
    wr_flat_default(&f);
    f.length_m = 0.05;
    f.speed_m_s = 20;
    assert_true(wr_flat_lead_in_s(&f) == 0.02);
    assert_true(wr_flat_step_s(&f, 0.2 / 20480) == 0.2 / 20480);
    f.speed_m_s = 1;
    assert_true(fabs(wr_flat_lead_in_s(&f) - 0.1) < 1e-15);
    f.speed_m_s = 40;
    assert_true(fabs(wr_flat_step_s(&f, 0.2 / 20480) - 6.25e-6) < 1e-18);
    f.t_centre_s = wr_flat_lead_in_s(&f);
    wr_error err = {0};
    wr_model *m = table1_model();
    wr_flat_result r;
    assert_int_equal(wr_flat_run_model(m, 0.2 / 20480, &f, 0.01, 0, NULL, NULL, &r, &err), WR_OK);
    assert_true(r.dt_s == wr_flat_step_s(&f, 0.2 / 20480));
    assert_true(fabs((double)r.steps - ceil((f.t_centre_s + 0.01) / r.dt_s)) <= 1);
    wr_model_destroy(m);
}

static void test_analysis_periods(void **state)
{
    (void)state;
    assert_true(0.6 / 0.2 < 3.0); /* the rounding the 1e-9 absorbs */
    assert_true(wr_random_analysis_periods(0.6, 0.2) == 3.0);
    assert_true(wr_random_analysis_periods(0.6, 1.0 / 5.0) == 3.0);
    assert_true(wr_random_analysis_periods(0.61, 0.2) == 4.0);
    assert_true(wr_random_analysis_periods(0.05, 0.2) == 1.0);
    assert_true(wr_random_analysis_periods(2000.01, 0.2) > WR_RANDOM_MAX_ANALYSIS_PERIODS);
}

static void test_max_abs_diff(void **state)
{
    (void)state;
    wr_random_result *q = calloc(1, sizeof *q);
    wr_band_set_tm852(&q->bands);
    double f;
    assert_true(wr_random_result_max_abs_diff(q, &f) == 0.0 && isnan(f));
    q->diff_dB[0] = NAN;
    q->diff_dB[3] = 0.5;
    q->diff_dB[7] = -2.25;
    q->diff_dB[12] = 2.25;
    assert_true(wr_random_result_max_abs_diff(q, &f) == 2.25);
    assert_true(f == q->bands.band[7].nominal_Hz && f == 250);
    free(q);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_freq_grid),
        cmocka_unit_test(test_pole_mode),
        cmocka_unit_test(test_contact_step),
        cmocka_unit_test(test_effective_one_wheel_is_point),
        cmocka_unit_test(test_emission_corrected_shifts_by_delta),
        cmocka_unit_test(test_band_spectrum_check),
        cmocka_unit_test(test_contact_filter_hertz_load),
        cmocka_unit_test(test_random_result_check),
        cmocka_unit_test(test_rail_mass),
        cmocka_unit_test(test_resonances),
        cmocka_unit_test(test_receptance_extrema),
        cmocka_unit_test(test_flat_lead_in_and_step),
        cmocka_unit_test(test_analysis_periods),
        cmocka_unit_test(test_max_abs_diff),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
