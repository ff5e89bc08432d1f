/*
 * The emission and study cases of `wrsim emission` / `wrsim study` as library calls (the CLI
 * and wr_api_emission / wr_api_study run them): wr_emission_rows_load gives the rows of the row
 * loaders and refuses with the CLI's messages (the option named, the loader's status kept, the
 * CLI's order), wr_model_emission_corrected is wr_cnossos_emission_corrected on the model's own
 * law, track and eq. (1) bit for bit (the model's load, not the parameters'), and refuses a
 * model that is not one rigid wheel; wr_random_spectrum_list gives each item's
 * wr_random_spectrum_bands and refuses empty items, too many and a missing speed by name.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "wrsim.h"
#include "model/model_internal.h" /* wr_model_siso_get: the chain compared with */

static int starts(const char *s, const char *prefix) { return !strncmp(s, prefix, strlen(prefix)); }

static void emission_rows_are_the_row_loaders_rows(void **state)
{
    (void)state;
    wr_emission_spec s;
    wr_emission_spec_default(&s);
    s.data_dir = WRSIM_DATA_DIR;
    s.impact = "cnossos:2";
    wr_cnossos_row rows[WR_CNOSSOS_NTABLES], want;
    wr_cnossos_input in;
    wr_cnossos_input_default(&in);
    wr_error err = {0};
    assert_int_equal(wr_emission_rows_load(&s, rows, &in, &err), WR_OK);
    const struct { int table; const char *spec; const wr_cnossos_row *got; } check[] = {
        {WR_CNOSSOS_WHEEL_ROUGHNESS, "cnossos:3", in.wheel_roughness},
        {WR_CNOSSOS_RAIL_ROUGHNESS, "cnossos:3", in.rail_roughness},
        {WR_CNOSSOS_CONTACT_FILTER, "cnossos:6", in.contact_filter},
        {WR_CNOSSOS_VEHICLE_TRANSFER, "cnossos:6", in.vehicle_transfer},
        {WR_CNOSSOS_TRACK_TRANSFER, "cnossos:7", in.track_transfer},
        {WR_CNOSSOS_IMPACT_ROUGHNESS, "cnossos:2", in.impact}};
    for (size_t i = 0; i < sizeof check / sizeof *check; i++) {
        assert_int_equal(wr_cnossos_row_load(check[i].table, check[i].spec, WRSIM_DATA_DIR, &want,
                                             &err), WR_OK);
        assert_ptr_equal(check[i].got, &rows[check[i].table]);
        assert_int_equal(check[i].got->nvalues, want.nvalues);
        assert_memory_equal(check[i].got->value_dB, want.value_dB,
                            sizeof(double) * (size_t)want.nvalues);
        assert_string_equal(check[i].got->source, want.source);
    }
    assert_null(in.superstructure);
    assert_null(in.bridge);
    assert_int_equal(in.interp, WR_CNOSSOS_INTERP_ENERGY);
    /* a roughness spectrum as the wheel's row, the level interpolation */
    s.wheel_roughness = "cnossos-disc";
    s.interp = "level";
    assert_int_equal(wr_emission_rows_load(&s, rows, &in, &err), WR_OK);
    assert_int_equal(wr_cnossos_roughness_row_load(WR_CNOSSOS_WHEEL_ROUGHNESS, "cnossos-disc",
                                                   WRSIM_DATA_DIR, &want, &err), WR_OK);
    assert_memory_equal(in.wheel_roughness->value_dB, want.value_dB,
                        sizeof(double) * WR_CNOSSOS_NLAMBDA);
    assert_int_equal(in.interp, WR_CNOSSOS_INTERP_LEVEL);
}

static void emission_rows_refuse_with_the_option_named_and_the_status_kept(void **state)
{
    (void)state;
    wr_emission_spec s;
    wr_cnossos_row rows[WR_CNOSSOS_NTABLES];
    wr_cnossos_input in;
    wr_error err = {0};
    const struct {
        const char **field;
        const char *value;
        int status;
        const char *prefix;
    } bad[] = {
        {&s.track_transfer, "cnossos:42", WR_EINVAL, "--track-transfer: "},
        {&s.wheel_roughness, "cnossos:abc", WR_EINVAL, "--wheel-roughness: 'cnossos:abc': "},
        {&s.impact, "/nonexistent/imp.csv", WR_EIO, "--impact: cannot open"},
        {&s.impact, "cnossos:0", WR_EFORMAT, "--impact: "},
        {&s.interp, "cubic", WR_EINVAL, "--interp cubic: must be energy or level"}};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        wr_emission_spec_default(&s);
        s.data_dir = WRSIM_DATA_DIR;
        wr_cnossos_input_default(&in);
        *bad[i].field = bad[i].value;
        assert_int_equal(wr_emission_rows_load(&s, rows, &in, &err), bad[i].status);
        assert_true(starts(err.msg, bad[i].prefix));
    }
    /* two bad rows: the first in the CLI's order (wheel before rail) is reported */
    wr_emission_spec_default(&s);
    s.rail_roughness = "cnossos:99";
    s.wheel_roughness = "cnossos:98";
    assert_int_equal(wr_emission_rows_load(&s, rows, &in, &err), WR_EINVAL);
    assert_true(starts(err.msg, "--wheel-roughness: "));
    /* a joint density belongs to an impact row */
    wr_emission_spec_default(&s);
    in.joint_density_per_100m = 2.5;
    assert_int_equal(wr_emission_rows_load(&s, rows, &in, &err), WR_EINVAL);
    assert_string_equal(err.msg, "--joint-density applies to an --impact row");
}

static wr_model *one_wheel(double W, double k_susp_N_m)
{
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    wr_contact hz;
    wr_error err = {0};
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &hz, &err), WR_OK);
    wr_model_spec ms;
    wr_model_spec_one_wheel(&ms, 600.0, W, &hz, &ts);
    ms.wheel.k_susp_N_m = k_susp_N_m;
    ms.wheel.c_susp_N_s_m = k_susp_N_m > 0 ? 1e4 : 0.0;
    ms.wheel.bogie_mass_kg = k_susp_N_m > 0 ? 1000.0 : 0.0; /* a suspension joins a bogie */
    wr_model *m = NULL;
    assert_int_equal(wr_model_create(&ms, &m, &err), WR_OK);
    return m;
}

static void emission_correction_on_a_model_is_the_correction_on_its_parts(void **state)
{
    (void)state;
    wr_emission_spec s;
    wr_emission_spec_default(&s);
    s.data_dir = WRSIM_DATA_DIR;
    wr_cnossos_row rows[WR_CNOSSOS_NTABLES];
    wr_cnossos_input in;
    wr_cnossos_input_default(&in);
    in.speed_m_s = 31.7;
    wr_cnossos_result lin, got, want;
    wr_noise_nl_result nl_got, nl_want;
    wr_error err = {0};
    assert_int_equal(wr_emission_rows_load(&s, rows, &in, &err), WR_OK);
    assert_int_equal(wr_cnossos_emission(&in, &lin, &err), WR_OK);
    wr_noise_nl_params p;
    wr_noise_nl_params_default(&p);
    p.synth.fs_Hz = 102400.0;
    p.synth.df_Hz = 10.0;
    p.synth.seed = 7;
    p.nreal = 2;
    p.random.sim.load_N = 1.0; /* not read: the model's load is */
    wr_model *m = one_wheel(43.5e3, 0.0);
    assert_int_equal(wr_model_emission_corrected(m, &in, &lin, &p, &got, &nl_got, &err), WR_OK);
    wr_model_siso v;
    assert_int_equal(wr_model_siso_get(m, p.random.sim.dt_s, &v, &err), WR_OK);
    wr_noise_nl_params q = p;
    q.random.sim = v.sim;
    assert_int_equal(wr_cnossos_emission_corrected(&in, &lin, &q, &v.law_nl, &v.ops, v.alpha_R,
                                                   v.alpha_ctx, &want, &nl_want, &err), WR_OK);
    assert_true(nl_got.load_N == 43.5e3);
    assert_memory_equal(nl_got.delta_dB, nl_want.delta_dB, sizeof nl_got.delta_dB);
    assert_memory_equal(got.lw_rolling_dB, want.lw_rolling_dB, sizeof got.lw_rolling_dB);
    assert_true(got.lw_rolling_dBA == want.lw_rolling_dBA);
    assert_true(nl_got.max_abs_delta_dB == nl_want.max_abs_delta_dB);
    wr_model_destroy(m);
    /* a wheel on a suspension and bogie is not the correction's one rigid wheel */
    m = one_wheel(43.5e3, 1e6);
    assert_int_equal(wr_model_emission_corrected(m, &in, &lin, &p, &got, &nl_got, &err),
                     WR_EINVAL);
    wr_model_destroy(m);
    assert_int_equal(wr_model_emission_corrected(NULL, &in, &lin, &p, &got, &nl_got, &err),
                     WR_EINVAL);
}

static void spectrum_list_resolves_each_item_and_refuses_by_name(void **state)
{
    (void)state;
    wr_band_spectrum bs[WR_SPECTRUM_LIST_MAX], one;
    wr_random_spectrum_info info[WR_SPECTRUM_LIST_MAX], i1;
    int n = -1;
    wr_error err = {0};
    assert_int_equal(wr_random_spectrum_list("corrugated,cnossos-disc+iso3095", WRSIM_DATA_DIR,
                                             27.5, 50, 5000, WR_SPECTRUM_LIST_MAX, bs, info, &n,
                                             &err), WR_OK);
    assert_int_equal(n, 2);
    const char *item[2] = {"corrugated", "cnossos-disc+iso3095"};
    for (int i = 0; i < 2; i++) {
        assert_int_equal(wr_random_spectrum_bands(item[i], WRSIM_DATA_DIR, 27.5, 50, 5000, &one,
                                                  &i1, &err), WR_OK);
        assert_int_equal(bs[i].bands.n, one.bands.n);
        assert_memory_equal(bs[i].level_dB, one.level_dB, sizeof(double) * (size_t)one.bands.n);
        assert_string_equal(info[i].name, i1.name);
        assert_true(info[i].speed_m_s == 27.5);
    }
    const struct { const char *list; int max, status; const char *msg; } bad[] = {
        {"corrugated,,iso3095", 16, WR_EINVAL, "--spectra 'corrugated,,iso3095': empty item in "
                                                "the list"},
        {",corrugated", 16, WR_EINVAL, "--spectra ',corrugated': empty item in the list"},
        {"", 16, WR_EINVAL, "--spectra '': empty item in the list"},
        {"corrugated,extreme", 1, WR_EINVAL, "--spectra: at most 1 spectra"},
        {"corrugated,/nonexistent/s.csv", 16, WR_EIO, "cannot open"}};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        assert_int_equal(wr_random_spectrum_list(bad[i].list, WRSIM_DATA_DIR, NAN, 50, 5000,
                                                 bad[i].max, bs, info, &n, &err), bad[i].status);
        assert_true(starts(err.msg, bad[i].msg));
    }
    /* a wavelength-domain file with no speed: the option that gives one is named */
    assert_int_equal(wr_random_spectrum_list("cnossos-rail", WRSIM_DATA_DIR, NAN, 50, 5000, 16,
                                             bs, info, &n, &err), WR_EINVAL);
    const size_t len = strlen(err.msg), tail = strlen(" (give --speed M/S)");
    assert_true(len > tail && !strcmp(err.msg + len - tail, " (give --speed M/S)"));
    char longlist[WR_SPECTRUM_LIST_MAX_CHARS + 2];
    memset(longlist, 'a', sizeof longlist - 1);
    longlist[sizeof longlist - 1] = '\0';
    assert_int_equal(wr_random_spectrum_list(longlist, WRSIM_DATA_DIR, NAN, 50, 5000, 16, bs,
                                             info, &n, &err), WR_EINVAL);
    assert_string_equal(err.msg, "--spectra: a list of 4096 characters, longer than 4095");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(emission_rows_are_the_row_loaders_rows),
        cmocka_unit_test(emission_rows_refuse_with_the_option_named_and_the_status_kept),
        cmocka_unit_test(emission_correction_on_a_model_is_the_correction_on_its_parts),
        cmocka_unit_test(spectrum_list_resolves_each_item_and_refuses_by_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
