/*
 * Noise tests (docs/noise.md): the CNOSSOS-EU emission against hand computations from the
 * shipped tables (two vehicles, two speeds, an impact case, bridge, superstructure, flow), an
 * independent cross-check against the reference numbers of NoiseModelling's tests, the
 * A-weighting table against the IEC 61672 formula, the joint geometry, the equivalent roughness
 * in the linear limit, the load trend of flat impacts, and the non-linear correction.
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
#include "model/model_internal.h" /* wr_model_siso_get: the chain compared with */

#define NEAR(a, b, tol) assert_true(fabs((a) - (b)) <= (tol))

static double esum(double a, double b) { return 10 * log10(pow(10, a / 10) + pow(10, b / 10)); }

static void load(int table, const char *spec, wr_cnossos_row *row)
{
    wr_error err = {0};
    int rc = wr_cnossos_row_load(table, spec, WRSIM_DATA_DIR, row, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, WR_OK);
}

typedef struct vehicle {
    wr_cnossos_row w, r, a3, veh, trk, imp, sup, br;
} vehicle;

static void vehicle_rows(vehicle *v, const char *w, const char *r, const char *a3,
                         const char *veh, const char *trk, wr_cnossos_input *in)
{
    load(WR_CNOSSOS_WHEEL_ROUGHNESS, w, &v->w);
    load(WR_CNOSSOS_RAIL_ROUGHNESS, r, &v->r);
    load(WR_CNOSSOS_CONTACT_FILTER, a3, &v->a3);
    load(WR_CNOSSOS_VEHICLE_TRANSFER, veh, &v->veh);
    load(WR_CNOSSOS_TRACK_TRANSFER, trk, &v->trk);
    wr_cnossos_input_default(in);
    in->wheel_roughness = &v->w;
    in->rail_roughness = &v->r;
    in->contact_filter = &v->a3;
    in->vehicle_transfer = &v->veh;
    in->track_transfer = &v->trk;
}

static void rows_load_by_id_and_refuse_bad_rows(void **state)
{
    (void)state;
    wr_cnossos_row row;
    load(WR_CNOSSOS_WHEEL_ROUGHNESS, "cnossos:3", &row);
    assert_int_equal(row.nvalues, 35);
    NEAR(row.value_dB[0], 2.168461586134174, 1e-15);
    NEAR(row.value_dB[34], 3.097108457482452, 1e-15);
    assert_string_equal(row.description, "cast iron tread");
    load(WR_CNOSSOS_VEHICLE_TRANSFER, "cnossos:4", &row); /* quoted description with a comma */
    assert_string_equal(row.description, "Wheel with diameter 840 mm, no measure");
    NEAR(row.value_dB[23], 116.2, 1e-12);
    load(WR_CNOSSOS_IMPACT_ROUGHNESS, "cnossos:3", &row);
    NEAR(row.join_density_per_100m, 1.0, 0);
    NEAR(row.value_dB[34], -50.0, 0);
    load(WR_CNOSSOS_BRIDGE, "cnossos:2", &row);
    assert_int_equal(row.nvalues, 0);
    NEAR(row.constant_dB, 9.0, 0);
    wr_error err = {0};
    /* the source's "empty" impact row holds 32 of 35 values */
    assert_int_equal(wr_cnossos_row_load(WR_CNOSSOS_IMPACT_ROUGHNESS, "cnossos:0", WRSIM_DATA_DIR,
                                         &row, &err), WR_EFORMAT);
    assert_non_null(strstr(err.msg, "32 of the 35"));
    assert_int_equal(wr_cnossos_row_load(WR_CNOSSOS_TRACK_TRANSFER, "cnossos:99", WRSIM_DATA_DIR,
                                         &row, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "no row with id 99"));
    assert_int_equal(wr_cnossos_row_load(WR_CNOSSOS_TRACK_TRANSFER, "cnossos:x", WRSIM_DATA_DIR,
                                         &row, &err), WR_EINVAL);
    assert_int_equal(wr_cnossos_row_load(WR_CNOSSOS_TRACK_TRANSFER, "/nonexistent.csv",
                                         WRSIM_DATA_DIR, &row, &err), WR_EIO);
    /* a wavelength table read as a frequency table: header mismatch */
    assert_int_equal(wr_cnossos_row_load(WR_CNOSSOS_TRACK_TRANSFER,
                                         WRSIM_DATA_DIR "/cnossos-eu/wheel_roughness.csv:3",
                                         WRSIM_DATA_DIR, &row, &err), WR_EFORMAT);
    /* several rows need an id */
    assert_int_equal(wr_cnossos_row_load(WR_CNOSSOS_WHEEL_ROUGHNESS,
                                         WRSIM_DATA_DIR "/cnossos-eu/wheel_roughness.csv",
                                         WRSIM_DATA_DIR, &row, &err), WR_EINVAL);
}

static void a_weighting_table_matches_iec_formula(void **state)
{
    (void)state;
    /* the tabulated values are the formula at the exact base-10 centres, rounded to 0.1 dB */
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        double t = wr_noise_a_weighting_dB(wr_cnossos_freq_nominal_Hz(j));
        double e = wr_noise_a_weighting_exact_dB(wr_cnossos_freq_Hz(j));
        assert_true(fabs(t - e) <= 0.05 + 1e-3); /* 158.5 Hz: -13.350 tabulated -13.4 */
    }
    NEAR(wr_noise_a_weighting_exact_dB(1000.0), 0.0, 2e-3);
    NEAR(wr_noise_a_weighting_dB(50), -30.2, 0);
    assert_true(isnan(wr_noise_a_weighting_dB(47)));
}

/* Speeds v = 10^(k/10) m/s map the exact wavelength-band centre i = j + 20 - k onto the exact
 * frequency-band centre j (v = f_j lambda_i), so the conversion needs no interpolation and the
 * Directive's formulas can be evaluated by hand from the table rows. */
static void emission_matches_hand_computation_two_vehicles_two_speeds(void **state)
{
    (void)state;
    vehicle v;
    wr_cnossos_input in;
    wr_cnossos_result r;
    wr_error err = {0};
    /* vehicle 1: cast-iron tread brake, ISO 3095 rail, 50 kN / 920 mm filter, 920 mm wheel,
     * bi-block medium pads, 4 axles, v = 10^1.3 = 19.95 m/s (71.8 km/h): i = j + 7 */
    vehicle_rows(&v, "cnossos:3", "cnossos:3", "cnossos:6", "cnossos:3", "cnossos:7", &in);
    in.speed_m_s = pow(10, 1.3);
    in.axles = 4;
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_OK);
    assert_int_equal(r.n_held, 0);
    /* 50 Hz (j = 0, lambda 400 mm): wheel 2.168461586134174, rail 17.1, A3 0; L_H,TR 50,
     * L_H,VEH 75.4 */
    double LR = esum(2.168461586134174, 17.1) + 0.0;
    NEAR(r.roughness_total_dB[0], LR, 1e-9);
    NEAR(r.lw_track_dB[0], LR + 50.0 + 10 * log10(4), 1e-9);
    NEAR(r.lw_vehicle_dB[0], LR + 75.4 + 10 * log10(4), 1e-9);
    NEAR(r.lw_rolling_dB[0], esum(LR + 50.0, LR + 75.4) + 10 * log10(4), 1e-9);
    /* 1000 Hz (j = 13, lambda 20 mm): wheel 5.148695207491488, rail -6.2, A3 -8.0;
     * L_H,TR 104.7, L_H,VEH 94.9 */
    LR = esum(5.148695207491488, -6.2) - 8.0;
    NEAR(r.roughness_total_dB[13], LR, 1e-9);
    NEAR(r.lw_rolling_dB[13], esum(LR + 104.7, LR + 94.9) + 10 * log10(4), 1e-9);
    /* 5000 Hz (j = 20, lambda 4 mm): wheel 0.271557355244967, rail -10.4, A3 -22.8;
     * L_H,TR 110.0, L_H,VEH 115.5 */
    LR = esum(0.271557355244967, -10.4) - 22.8;
    NEAR(r.lw_rolling_dB[20], esum(LR + 110.0, LR + 115.5) + 10 * log10(4), 1e-9);
    /* the A-weighted total is the energy sum of the weighted bands */
    double s = 0;
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++)
        s += pow(10, (r.lw_rolling_dB[j] + wr_noise_a_weighting_dB(r.f_nominal_Hz[j])) / 10);
    NEAR(r.lw_rolling_dBA, 10 * log10(s), 1e-9);
    assert_true(!r.has_superstructure && !r.has_bridge && !r.has_flow && isnan(r.lw_bridge_dB[0]));
    /* same vehicle at the second speed v = 10^1.5 = 31.62 m/s (113.8 km/h): i = j + 5;
     * 500 Hz (j = 10, lambda 63 mm): wheel 8.778461586134174, rail 0.9, A3 -0.6;
     * L_H,TR 90.6, L_H,VEH 88.8 */
    in.speed_m_s = pow(10, 1.5);
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_OK);
    LR = esum(8.778461586134174, 0.9) - 0.6;
    NEAR(r.lw_rolling_dB[10], esum(LR + 90.6, LR + 88.8) + 10 * log10(4), 1e-9);

    /* vehicle 2: disc brake, "average network" rail, 25 kN / 920 mm filter, 680 mm wheel,
     * mono-block soft pads, 2 axles, v = 31.62 m/s; 2000 Hz (j = 16, lambda 16 mm):
     * wheel -9.32, rail -7.0, A3 -7.9; L_H,TR 109.7, L_H,VEH 99.6 */
    vehicle_rows(&v, "cnossos:5", "cnossos:4", "cnossos:5", "cnossos:5", "cnossos:3", &in);
    in.speed_m_s = pow(10, 1.5);
    in.axles = 2;
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_OK);
    LR = esum(-9.32, -7.0) - 7.9;
    NEAR(r.lw_track_dB[16], LR + 109.7 + 10 * log10(2), 1e-9);
    NEAR(r.lw_rolling_dB[16], esum(LR + 109.7, LR + 99.6) + 10 * log10(2), 1e-9);
    /* and at 19.95 m/s: 250 Hz (j = 7, lambda 80 mm): wheel 0.92, rail 2.0, A3 -0.1;
     * L_H,TR 88.6, L_H,VEH 86.3 */
    in.speed_m_s = pow(10, 1.3);
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_OK);
    LR = esum(0.92, 2.0) - 0.1;
    NEAR(r.lw_rolling_dB[7], esum(LR + 88.6, LR + 86.3) + 10 * log10(2), 1e-9);
    /* where images hit the centres both interpolations agree */
    in.interp = WR_CNOSSOS_INTERP_LEVEL;
    wr_cnossos_result r2;
    assert_int_equal(wr_cnossos_emission(&in, &r2, &err), WR_OK);
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) NEAR(r2.lw_rolling_dB[j], r.lw_rolling_dB[j], 1e-9);
}

static void emission_impact_bridge_superstructure_and_flow_by_hand(void **state)
{
    (void)state;
    vehicle v;
    wr_cnossos_input in;
    wr_cnossos_result r;
    wr_error err = {0};
    vehicle_rows(&v, "cnossos:3", "cnossos:3", "cnossos:6", "cnossos:3", "cnossos:7", &in);
    load(WR_CNOSSOS_IMPACT_ROUGHNESS, "cnossos:3", &v.imp);
    load(WR_CNOSSOS_SUPERSTRUCTURE, "cnossos:3", &v.sup);
    load(WR_CNOSSOS_BRIDGE, "cnossos:3", &v.br);
    in.impact = &v.imp;
    in.joint_density_per_100m = 2.385;
    in.superstructure = &v.sup;
    in.bridge = &v.br;
    in.speed_m_s = pow(10, 1.3);
    in.axles = 4;
    in.flow_veh_h = 37.0;
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_OK);
    /* 400 Hz (j = 9, lambda 50 mm): wheel 11.11001151291529, rail -1.1, impact 6.0, A3 -1.1;
     * L_H,TR 89.7, L_H,VEH 89.0, L_H,SUP 0, L_H,BRIDGE 99.4 */
    double A3 = -1.1, LR = esum(esum(11.11001151291529, -1.1) + A3, 6.0 + 10 * log10(2.385) + A3);
    double lg4 = 10 * log10(4);
    NEAR(r.roughness_total_dB[9], LR, 1e-9);
    NEAR(r.roughness_rolling_dB[9], esum(11.11001151291529, -1.1) + A3, 1e-9);
    NEAR(r.lw_superstructure_dB[9], LR + 0.0 + lg4, 1e-9);
    double roll = esum(esum(LR + 89.7 + lg4, LR + 89.0 + lg4), LR + lg4);
    NEAR(r.lw_rolling_dB[9], roll, 1e-9);
    NEAR(r.lw_bridge_dB[9], LR + 99.4 + lg4, 1e-9);
    /* per metre: (rolling (+) bridge) + 10 lg(Q / (1000 v_km/h)) */
    NEAR(r.lw_per_metre_dB[9], esum(roll, LR + 99.4 + lg4) + 10 * log10(37.0 / (1000 * 3.6 * pow(10, 1.3))),
         1e-9);
    assert_true(r.has_impact && r.has_superstructure && r.has_bridge && r.has_flow);
    /* a bridge given by a constant: the track part plus C_bridge */
    load(WR_CNOSSOS_BRIDGE, "cnossos:2", &v.br);
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_OK);
    NEAR(r.lw_bridge_dB[9], LR + 89.7 + lg4 + 9.0, 1e-9);
    /* the row's own JoinDensity (1) when none is given */
    in.joint_density_per_100m = NAN;
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_OK);
    NEAR(r.roughness_total_dB[9], esum(esum(11.11001151291529, -1.1) + A3, 6.0 + A3), 1e-9);
    /* errors name the input */
    in.vehicle_transfer = NULL;
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "vehicle transfer"));
    in.vehicle_transfer = &v.w; /* a row of the wrong table */
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_EINVAL);
    in.vehicle_transfer = &v.veh;
    in.speed_m_s = -1;
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "speed v = -1 m/s"));
}

/* Independent cross-check: NoiseModelling's RailwayCnossosTest (Universite-Gustave-Eiffel/
 * NoiseModelling, noisemodelling-emission/src/test/.../railway/RailwayCnossosTest.java,
 * Test_Cnossos_Rail_emission_section_1..3) for vehicle SNCF-BB66400 (4 axles, wheel roughness
 * 3, contact filter 6, vehicle transfer 6) at 80 km/h on track transfer 7, rail roughness 3.
 * Their expected values are per-metre levels for Q = 1000 v and n tracks, i.e. L_W,0 minus
 * 10 lg(80000 n); here they are added back. Section 1: impact 1 (the "min" row, -40 dB),
 * section 2: impact 3 (one joint per 100 m), section 3: bridge 3 (n = 4). */
static void emission_matches_noisemodelling_reference(void **state)
{
    (void)state;
    static const double s1[24] = {
        46.62923937074308, 47.5930887825746, 49.48855395436553, 50.84525150627218,
        48.290416823553656, 47.55991120199147, 48.36598621415334, 53.685023895294904,
        55.17947382327178, 56.44358069598965, 57.381090582936295, 58.06233085323542,
        59.82942366487711, 59.45435581560096, 56.541564191934896, 52.173989709214666,
        54.51129722944201, 53.2570463370446, 51.118153521942574, 48.73174211849708,
        49.13517759611298, 48.60046539576308, 48.58746317902302, 50.14566621392022};
    static const double s2[24] = {
        48.855812075460975, 49.80224950461141, 52.61908165678001, 54.982731704412586,
        52.61987147312681, 52.041501361148036, 53.19288499441544, 57.95824500346427,
        58.13283629462971, 58.077111652037416, 58.250150682153944, 58.69354673204066,
        60.388651969482424, 59.76608857751005, 56.71229509132594, 52.262588086680765,
        54.5627556471335, 53.29375923552483, 51.141539208928265, 48.745028050980125,
        49.141647244090876, 48.601924082363865, 48.58782710304959, 50.14560443243711};
    static const double s3[24] = {
        53.4064322512979, 54.34996854728857, 56.292454005425355, 57.44443070664133,
        56.09001937038818, 55.850224380375366, 50.77211422502701, 54.73176879056412,
        56.54047921437049, 60.021829591883076, 61.70329906171462, 61.814271693033106,
        62.815222205922, 61.219380439980284, 58.2171385791744, 47.325930549012355,
        41.87698711397513, 40.78750686616502, 30.548614051062998, 20.206802528787065,
        15.647517245266428, 7.866155280296219, 2.887065725857539, -0.5220958068212198};
    vehicle v;
    wr_cnossos_input in;
    wr_cnossos_result r;
    wr_error err = {0};
    vehicle_rows(&v, "cnossos:3", "cnossos:3", "cnossos:6", "cnossos:6", "cnossos:7", &in);
    in.speed_m_s = 80 / 3.6;
    in.axles = 4;
    load(WR_CNOSSOS_IMPACT_ROUGHNESS, "cnossos:1", &v.imp);
    in.impact = &v.imp;
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_OK);
    for (int j = 0; j < 24; j++) NEAR(r.lw_rolling_dB[j], s1[j] + 10 * log10(80000.0 * 2), 1e-6);
    load(WR_CNOSSOS_IMPACT_ROUGHNESS, "cnossos:3", &v.imp);
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_OK);
    for (int j = 0; j < 24; j++) NEAR(r.lw_rolling_dB[j], s2[j] + 10 * log10(80000.0 * 2), 1e-6);
    load(WR_CNOSSOS_IMPACT_ROUGHNESS, "cnossos:1", &v.imp);
    load(WR_CNOSSOS_BRIDGE, "cnossos:3", &v.br);
    in.bridge = &v.br;
    assert_int_equal(wr_cnossos_emission(&in, &r, &err), WR_OK);
    for (int j = 0; j < 24; j++) NEAR(r.lw_bridge_dB[j], s3[j] + 10 * log10(80000.0 * 4), 1e-6);
}

/* Between the images the energy interpolation lies above the level one (the mean of 10^(L/10)
 * is at least 10^(mean L/10)), equal at the images; the difference stays below 1 dB here. */
static void energy_interpolation_is_at_least_the_level_one(void **state)
{
    (void)state;
    double L[WR_CNOSSOS_NLAMBDA], fe[WR_CNOSSOS_NFREQ], fl[WR_CNOSSOS_NFREQ];
    wr_cnossos_row w;
    load(WR_CNOSSOS_WHEEL_ROUGHNESS, "cnossos:3", &w);
    memcpy(L, w.value_dB, sizeof L);
    wr_error err = {0};
    int held = -1;
    assert_int_equal(wr_cnossos_lambda_to_freq(L, 80 / 3.6, WR_CNOSSOS_INTERP_ENERGY, fe, &held, &err), 0);
    assert_int_equal(held, 0);
    assert_int_equal(wr_cnossos_lambda_to_freq(L, 80 / 3.6, WR_CNOSSOS_INTERP_LEVEL, fl, NULL, &err), 0);
    double dmax = 0;
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        assert_true(fe[j] >= fl[j] - 1e-12);
        dmax = fmax(dmax, fe[j] - fl[j]);
    }
    assert_true(dmax > 0.01 && dmax < 1.0);
    /* a slow train: the 50 Hz band lies beyond the 2 m band's image (v/2 m > 44.7 Hz needs
     * v > 89 m/s; here the top end: v/0.8 mm < 10 kHz for v < 8 m/s) */
    assert_int_equal(wr_cnossos_lambda_to_freq(L, 5.0, WR_CNOSSOS_INTERP_ENERGY, fe, &held, &err), 0);
    assert_true(held > 0);
    NEAR(fe[23], L[34], 0);
}

/* ---- impacts ----------------------------------------------------------------------------- */

static void joint_trajectory_follows_the_rail_edges(void **state)
{
    (void)state;
    const double R = 0.46;
    /* step down 2 mm, no gap: pivot on the edge until the wheel lands at x = sqrt(2Rh - h^2) */
    wr_joint j = {2e-3, 0.0, R};
    NEAR(wr_joint_profile_m(&j, -0.01), 0.0, 0);
    NEAR(wr_joint_profile_m(&j, 0.01), R - sqrt(R * R - 1e-4), 1e-15);
    double xl = sqrt(2 * R * 2e-3 - 4e-6);
    NEAR(wr_joint_profile_m(&j, xl - 1e-4), R - sqrt(R * R - (xl - 1e-4) * (xl - 1e-4)), 1e-15);
    NEAR(wr_joint_profile_m(&j, xl + 1e-4), 2e-3, 1e-15);
    /* step up 1 mm after a 5 mm gap: the wheel meets the raised corner at x = g - sqrt(2R|h| - h^2) */
    wr_joint u = {-1e-3, 5e-3, R};
    double xc = 5e-3 - sqrt(2 * R * 1e-3 - 1e-6);
    NEAR(wr_joint_profile_m(&u, xc - 1e-4), 0.0, 0);
    assert_true(wr_joint_profile_m(&u, xc + 1e-4) < -1e-7);
    NEAR(wr_joint_profile_m(&u, 5e-3), -1e-3, 1e-15);
    NEAR(wr_joint_profile_m(&u, 0.2), -1e-3, 1e-15);
    /* a plain 10 mm gap: deepest midway, g^2/(8R) to second order */
    wr_joint g = {0.0, 10e-3, R};
    NEAR(wr_joint_profile_m(&g, 5e-3), R - sqrt(R * R - 25e-6), 1e-15);
    NEAR(wr_joint_profile_m(&g, 5e-3) / (1e-4 / (8 * R)), 1.0, 1e-4);
    wr_dip d = {1e-3, 0.6};
    NEAR(wr_dip_profile_m(&d, 0.3), 1e-3, 1e-15);
    NEAR(wr_dip_profile_m(&d, 0.7), 0, 0);
    wr_impact imp;
    wr_impact_default(&imp);
    imp.kind = WR_IMPACT_DIP;
    imp.dip = (wr_dip){5e-3, 0.2}; /* curvature 2 pi^2 d/L^2 = 2.47 1/m > 1/R */
    wr_error err = {0};
    assert_int_equal(wr_impact_check(&imp, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "could not follow"));
}

/* The impact as `wrsim impact`'s options give it: the specs parse with units, the options'
 * rules refuse with the option, its value and unit, and the words describe the impact. */
static void impact_options_parse_with_units_and_refuse_naming_the_option(void **state)
{
    (void)state;
    wr_impact imp;
    wr_error err = {0};
    wr_impact_default(&imp);
    assert_int_equal(wr_impact_parse("step:-1mm:8mm", NULL, &imp, &err), WR_OK);
    assert_int_equal(imp.kind, WR_IMPACT_JOINT);
    NEAR(imp.joint.height_m, -1e-3, 0);
    NEAR(imp.joint.gap_m, 8e-3, 0);
    wr_impact_default(&imp);
    assert_int_equal(wr_impact_parse("step:2.385mm", "1.5mm:0.75m", &imp, &err), WR_OK);
    assert_int_equal(imp.kind, WR_IMPACT_DIP);
    assert_true(imp.dip_with_joint);
    NEAR(imp.joint.gap_m, 5e-3, 0); /* the default gap kept */
    NEAR(imp.dip.depth_m, 1.5e-3, 0);
    NEAR(imp.dip.length_m, 0.75, 0);
    char w[160];
    wr_impact_describe(&imp, w, sizeof w);
    assert_string_equal(w, "dipped joint 1.5 mm over 0.75 m with a +2.38 mm step");
    const struct { const char *joint, *dip, *msg; } bad[] = {
        {"2mm", NULL, "--joint 2mm: expected step:H[:GAP], e.g. step:2mm or step:-1mm:10mm"},
        {"step:2kN", NULL, "--joint step:2kN: '2kN': unit 'kN' is not a unit of m"},
        {"step:1mm:x", NULL, "--joint step:1mm:x: 'x' is not a decimal number (expected m)"},
        {NULL, "5mm", "--dip 5mm: expected D:L, e.g. 1mm:0.6m"},
        {NULL, "1mm:2kg", "--dip 1mm:2kg: expected D:L, e.g. 1mm:0.6m"},
        {NULL, "1xx:0.6m", "--dip 1xx:0.6m: expected D:L, e.g. 1mm:0.6m: '1xx': unknown unit 'xx' "
                           "(expected m)"}};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        wr_impact_default(&imp);
        assert_int_equal(wr_impact_parse(bad[i].joint, bad[i].dip, &imp, &err), WR_EINVAL);
        assert_string_equal(err.msg, bad[i].msg);
    }
    /* the options */
    wr_impact_options o;
    wr_impact_options_default(&o);
    o.speed_m_s = 30.0;
    assert_int_equal(wr_impact_from_options(&o, &imp, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "give one of --flat, --joint or --dip"));
    o.flat_m = 0.0425;
    o.rounded = 1;
    o.depth_m = 0.2e-3;
    o.wheel_radius_m = 0.5;
    assert_int_equal(wr_impact_from_options(&o, &imp, &err), WR_OK);
    assert_true(imp.kind == WR_IMPACT_FLAT && imp.flat.kind == WR_FLAT_ROUNDED);
    NEAR(imp.flat.length_m, 0.0425, 0);
    NEAR(imp.flat.depth_m, 0.2e-3, 0);
    NEAR(imp.flat.wheel_radius_m, 0.5, 0);
    NEAR(imp.speed_m_s, 30.0, 0);
    char d[160];
    wr_impact_description(&imp, 27.5e3, d, sizeof d);
    assert_string_equal(d, "wrsim impact: rounded 42.5 mm wheel flat, 108 km/h, 27.5 kN");
    const struct {
        double flat, depth, density, speed;
        int rounded;
        const char *joint, *msg;
    } ko[] = {
        {0.05, NAN, 2.0, 30, 0, NULL, "--joint-density applies to --joint and --dip"},
        {0.05, NAN, NAN, NAN, 0, NULL, "--speed is required"},
        {NAN, NAN, NAN, 30, 1, "step:1mm", "--rounded and --depth apply to a --flat"},
        {0.05, 0.0, NAN, 30, 1, NULL, "--depth 0 m: a rounded flat's depth must be positive"},
        {0.05, 1e-4, NAN, 30, 0, NULL, "--depth 0.0001 m applies to a --rounded flat"},
        {NAN, NAN, 0.0, 30, 0, "step:1mm", "joint density = 0 joints per 100 m"},
        {NAN, NAN, NAN, 30, 0, "step:30mm", "joint step 0.03 m, gap 0.005 m: at most 20 mm"}};
    for (size_t i = 0; i < sizeof ko / sizeof *ko; i++) {
        wr_impact_options_default(&o);
        o.flat_m = ko[i].flat;
        o.depth_m = ko[i].depth;
        o.joint_density_per_100m = ko[i].density;
        o.speed_m_s = ko[i].speed;
        o.rounded = ko[i].rounded;
        o.joint = ko[i].joint;
        assert_int_equal(wr_impact_from_options(&o, &imp, &err), WR_EINVAL);
        if (!strstr(err.msg, ko[i].msg)) fprintf(stderr, "case %zu: %s\n", i, err.msg);
        assert_non_null(strstr(err.msg, ko[i].msg));
    }
}

typedef struct fx {
    wr_tf tf;
    wr_ss *ss;
    wr_track_ops ops;
    wr_contact hz;
} fx;

static double complex alpha(const void *ctx, double f)
{
    return wr_tf_eval(&((const fx *)ctx)->tf, 2 * M_PI * f);
}

static int setup(void **state)
{
    static fx x;
    wr_tf_table2(&x.tf);
    if (wr_ss_from_tf(&x.tf, WR_SS_OBSERVABLE, &x.ss, NULL)) return -1;
    wr_track_ops_from_ss(x.ss, &x.ops);
    wr_contact_hertz(WR_TABLE1_C_H, &x.hz, NULL);
    *state = &x;
    return 0;
}

static int teardown(void **state)
{
    wr_ss_destroy(((fx *)*state)->ss);
    return 0;
}

/* Linear limit: with the linearised contact, F = R / |alpha_W + alpha_C + alpha_R| exactly, so
 * the equivalent roughness of a plain 10 mm gap equals the gap's own roughness band levels
 * (same zero-padded DFT of r(t), times the same passage rate) wherever |R|^2 is nearly flat
 * across a band (the pulse lasts 0.5 ms: below 1 kHz). Tolerance 0.3 dB: the band average of
 * |F/R|^2 is unweighted, the true one is weighted by |R|^2. */
static void equivalent_roughness_is_the_input_in_the_linear_limit(void **state)
{
    fx *x = *state;
    wr_impact_params p;
    wr_impact_params_default(&p);
    p.sim.load_N = 25e3;
    p.fmax_Hz = 2000;
    wr_impact imp;
    wr_impact_default(&imp);
    imp.kind = WR_IMPACT_JOINT;
    imp.joint = (wr_joint){0.0, 10e-3, 0.46};
    imp.speed_m_s = 20.0;
    imp.joint_density_per_100m = 2.385;
    wr_contact lin;
    wr_error err = {0};
    assert_int_equal(wr_contact_linearise(&x->hz, p.sim.load_N, &lin, &err), WR_OK);
    wr_impact_result r;
    int rc = wr_impact_run(&p, &imp, &lin, &x->ops, alpha, x, NULL, &r, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, WR_OK);
    /* the input's band levels from the same analysis of r(t) sampled at the run's step */
    size_t N = 1024;
    while ((double)N < 1.0 / r.dt_s / p.df_Hz) N *= 2;
    wr_analysis_params ap;
    wr_analysis_params_default(&ap, N, 1.0 / r.dt_s);
    ap.remove_mean = 0;
    wr_cnossos_bands(ap.bands.band);
    ap.bands.n = 17; /* 50 .. 2000 Hz */
    static double buf[1 << 20];
    assert_true(N <= sizeof buf / sizeof buf[0]);
    memset(buf, 0, sizeof buf);
    for (size_t n = 0; n < N; n++) buf[n] = wr_joint_profile_m(&imp.joint, -0.05 + imp.speed_m_s * (double)n * r.dt_s);
    wr_analysis *a;
    assert_int_equal(wr_analysis_create(&ap, &a, &err), WR_OK);
    double ms[WR_MAX_BANDS];
    assert_int_equal(wr_analysis_execute(a, buf, N, ms, &err), WR_OK);
    wr_analysis_destroy(a);
    for (int j = 0; j < 13; j++) { /* 50 .. 800 Hz */
        double Lr = 10 * log10(r.rate_per_s * ms[j] * (double)N * r.dt_s) + 120;
        if (fabs(r.roughness_eq_dB[j] - Lr) > 0.3)
            fprintf(stderr, "band %g Hz: L_eq %.3f, input %.3f\n", r.f_nominal_Hz[j],
                    r.roughness_eq_dB[j], Lr);
        NEAR(r.roughness_eq_dB[j], Lr, 0.3);
    }
    NEAR(r.rate_per_s, 20.0 * 2.385 / 100, 1e-12);
    assert_true(isnan(r.roughness_eq_dB[23]));
}

/* Wu & Thompson (JSV 251, 2002): doubling the load adds about 3 dB to the impact noise of a
 * flat. Here the A-weighted CNOSSOS sound power (no contact filter: the trajectory input is
 * already the point-contact input) of the equivalent roughness of a 50 mm flat at 150 km/h,
 * 50 kN against 25 kN: 2.9 dB (accepted 2..4 dB). At lower speeds the increase is smaller
 * (docs/noise.md: about 1 dB at 50 km/h, 1.9 dB at 100 km/h). */
static void flat_impact_noise_rises_about_3_dB_when_the_load_doubles(void **state)
{
    fx *x = *state;
    wr_impact_params p;
    wr_impact_params_default(&p);
    wr_impact imp;
    wr_impact_default(&imp);
    imp.speed_m_s = 150 / 3.6;
    wr_error err = {0};
    vehicle v;
    wr_cnossos_input in;
    vehicle_rows(&v, "cnossos:1", "cnossos:1", "cnossos:0", "cnossos:3", "cnossos:7", &in);
    in.speed_m_s = imp.speed_m_s;
    double dBA[2];
    for (int k = 0; k < 2; k++) {
        p.sim.load_N = k ? 50e3 : 25e3;
        wr_impact_result r;
        assert_int_equal(wr_impact_run(&p, &imp, &x->hz, &x->ops, alpha, x, NULL, &r, &err), WR_OK);
        assert_true(r.max_force_over_load > 1.5 && r.separations >= 1); /* above V_c */
        wr_impact_to_cnossos_row(&r, 1, "flat", &v.imp);
        in.impact = &v.imp;
        wr_cnossos_result e;
        assert_int_equal(wr_cnossos_emission(&in, &e, &err), WR_OK);
        NEAR(e.impact_joint_density_per_100m, 100 / (2 * M_PI * 0.46), 1e-9);
        dBA[k] = e.lw_rolling_dBA;
    }
    fprintf(stderr, "flat 50 mm, 150 km/h: %.2f dB(A) at 25 kN, %.2f at 50 kN\n", dBA[0], dBA[1]);
    assert_true(dBA[1] - dBA[0] > 2.0 && dBA[1] - dBA[0] < 4.0);
}

/* The impact on a model is the run on the model's law, track ops, eq. (1) receptance, mass and
 * load (wr_model_siso_get + wr_impact_run, the chain the command ran before), bit for bit, for
 * its Hertz law and its tangent; a wheel with a suspension is refused, naming the model. */
static void model_impact_run_is_the_run_on_the_models_law_and_track(void **state)
{
    (void)state;
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    wr_contact hz;
    wr_error err = {0};
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &hz, &err), WR_OK);
    wr_model_spec ms;
    wr_model_spec_one_wheel(&ms, 585.0, 38.5e3, &hz, &ts);
    wr_model *m = NULL;
    assert_int_equal(wr_model_create(&ms, &m, &err), WR_OK);
    wr_impact imp;
    wr_impact_default(&imp);
    imp.kind = WR_IMPACT_JOINT;
    imp.joint.height_m = 1.5e-3;
    imp.speed_m_s = 23.85;
    wr_impact_params p;
    wr_impact_params_default(&p);
    p.tail_s = 0.03;
    p.sim.load_N = 1.0; /* not read: the model's */
    p.sim.wheel_mass_kg = 1.0;
    double A3[WR_CNOSSOS_NLAMBDA];
    for (int i = 0; i < WR_CNOSSOS_NLAMBDA; i++) A3[i] = -0.25 * i;
    double peak[2];
    for (int linear = 0; linear < 2; linear++) {
        wr_impact_result a, b;
        assert_int_equal(wr_model_impact_run(m, linear, &p, &imp, A3, &a, &err), WR_OK);
        wr_model_siso v;
        assert_int_equal(wr_model_siso_get(m, p.sim.dt_s, &v, &err), WR_OK);
        wr_impact_params q = p;
        q.sim = v.sim;
        assert_int_equal(wr_impact_run(&q, &imp, linear ? &v.law_lin : &v.law_nl, &v.ops,
                                       v.alpha_R, v.alpha_ctx, A3, &b, &err), WR_OK);
        assert_memory_equal(&a, &b, sizeof a);
        NEAR(a.load_N, 38.5e3, 0);
        peak[linear] = a.max_force_N;
    }
    assert_true(peak[0] != peak[1]); /* the flag chose the law */
    wr_model_destroy(m);
    ms.wheel.k_susp_N_m = 1e6;
    ms.wheel.c_susp_N_s_m = 1e4;
    ms.wheel.bogie_mass_kg = 1500.0;
    assert_int_equal(wr_model_create(&ms, &m, &err), WR_OK);
    wr_impact_result r;
    assert_int_equal(wr_model_impact_run(m, 0, &p, &imp, NULL, &r, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "impact run on a model of 1 wheel, with radial modes or a "
                                    "suspension"));
    wr_model_destroy(m);
}

/* ---- the non-linear correction ---------------------------------------------------------- */

static void nonlinear_correction_verdicts_and_corrected_power(void **state)
{
    fx *x = *state;
    vehicle v;
    wr_cnossos_input in;
    wr_cnossos_result lin, cor;
    wr_error err = {0};
    vehicle_rows(&v, "cnossos:3", "cnossos:3", "cnossos:6", "cnossos:3", "cnossos:7", &in);
    in.speed_m_s = 100 / 3.6;
    assert_int_equal(wr_cnossos_emission(&in, &lin, &err), WR_OK);
    wr_noise_nl_params p;
    wr_noise_nl_params_default(&p);
    p.random.sim.load_N = 50e3;
    p.nreal = 2;
    wr_noise_nl_result nl;
    int rc = wr_noise_nl_correction(&p, &x->hz, &x->ops, lin.roughness_total_dB, alpha, x, &nl, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, WR_OK);
    /* smooth CNOSSOS roughness at 50 kN: nearly linear by both criteria */
    assert_int_equal(nl.nsim, 21);
    assert_true(nl.linear_adequate && nl.rms_criterion_linear);
    assert_true(nl.max_abs_delta_dB < 0.5 && nl.rms_over_u0 < 0.2);
    assert_true(isnan(nl.delta_dB[21]));
    in.roughness_correction_dB = nl.delta_dB;
    assert_int_equal(wr_cnossos_emission(&in, &cor, &err), WR_OK);
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++)
        NEAR(cor.lw_rolling_dB[j] - lin.lw_rolling_dB[j], j < 21 ? nl.delta_dB[j] : 0.0, 1e-9);
    /* 25 dB rougher (about 18 x the rms) at 25 kN: far from linear */
    double L[WR_CNOSSOS_NFREQ];
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) L[j] = lin.roughness_total_dB[j] + 25.0;
    p.random.sim.load_N = 25e3;
    assert_int_equal(wr_noise_nl_correction(&p, &x->hz, &x->ops, L, alpha, x, &nl, &err), WR_OK);
    fprintf(stderr, "rough case: max |dL_F| %.2f dB at %g Hz, rms/u0 %.2f, contact lost %.1f %%\n",
            nl.max_abs_delta_dB, nl.max_abs_delta_f_Hz, nl.rms_over_u0, nl.loss_of_contact_percent);
    assert_true(!nl.linear_adequate && !nl.rms_criterion_linear);
    assert_true(nl.rms_over_u0 > 0.35 && nl.max_abs_delta_dB > 1.0);
    /* the spread brackets the mean */
    for (int j = 0; j < nl.nsim; j++)
        assert_true(nl.delta_spread_dB[j].min <= nl.delta_dB[j] + 1e-12 &&
                    nl.delta_dB[j] <= nl.delta_spread_dB[j].max + 1e-12);
    p.wheels_per_rail = 2;
    assert_int_equal(wr_noise_nl_correction(&p, &x->hz, &x->ops, L, alpha, x, &nl, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "multi-wheel"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rows_load_by_id_and_refuse_bad_rows),
        cmocka_unit_test(a_weighting_table_matches_iec_formula),
        cmocka_unit_test(emission_matches_hand_computation_two_vehicles_two_speeds),
        cmocka_unit_test(emission_impact_bridge_superstructure_and_flow_by_hand),
        cmocka_unit_test(emission_matches_noisemodelling_reference),
        cmocka_unit_test(energy_interpolation_is_at_least_the_level_one),
        cmocka_unit_test(joint_trajectory_follows_the_rail_edges),
        cmocka_unit_test(impact_options_parse_with_units_and_refuse_naming_the_option),
        cmocka_unit_test(model_impact_run_is_the_run_on_the_models_law_and_track),
        cmocka_unit_test_setup_teardown(equivalent_roughness_is_the_input_in_the_linear_limit, setup, teardown),
        cmocka_unit_test_setup_teardown(flat_impact_noise_rises_about_3_dB_when_the_load_doubles, setup, teardown),
        cmocka_unit_test_setup_teardown(nonlinear_correction_verdicts_and_corrected_power, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
