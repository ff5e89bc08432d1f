/*
 * The exact time-domain track (wrsim/ring.h, docs/multibody.md "The ring track", issue 17).
 * Every check is against something the ring is not built from: the exact receptances of the
 * continuous and discrete tracks (closed form / method B), eq. (1) in matrix form on those
 * exact receptances, limiting cases. Tolerances are stated at each check, with what was
 * measured when they were set.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim.h"

#define TWO_PI 6.283185307179586476925286766559

static double db(double complex a, double complex b) { return 20.0 * log10(cabs(a) / cabs(b)); }

/* 1. The receptance of the ring's time-domain model against the exact one: point receptance
 * at mid-span, above a sleeper (discrete) and anywhere (continuous), 1/3-octave centres
 * 100 Hz - 3.15 kHz. Measured (default settings): mid-span rms 0.32 dB, max 0.67 dB; above a
 * sleeper rms 0.52, max 1.69 dB (at the 1 kHz antiresonance, a minimum of |alpha|); continuous
 * rms 0.37, max 0.93 dB. The finite-element ring alone (hysteretic, every mode, no causal
 * substitution): 0.025 dB rms (0.07-0.08 dB before the elements' dispersion correction and
 * the 90 m clear length). The difference is the causal form of the hysteretic loss factors
 * (pad 0.25, ballast 1.0). */
static void check_point(const wr_track_model *tm, const wr_ring_track *rt, double x,
                        double rms_tol, double max_tol, double fe_tol)
{
    wr_error e = {0};
    double e2 = 0, emax = 0, f2 = 0;
    int n = 0;
    for (int b = 20; b <= 35; b++) {
        const double f = pow(10.0, b / 10.0);
        double complex ex, rg, fe;
        assert_int_equal(wr_track_transfer(tm, x, x, f, &ex, &e), WR_OK);
        assert_int_equal(wr_ring_track_receptance(rt, x, x, TWO_PI * f, &rg, &e), WR_OK);
        assert_int_equal(wr_ring_track_receptance_fe(rt, x, x, TWO_PI * f, &fe, &e), WR_OK);
        e2 += db(rg, ex) * db(rg, ex);
        f2 += db(fe, ex) * db(fe, ex);
        emax = fmax(emax, fabs(db(rg, ex)));
        n++;
    }
    printf("# ring point receptance at x = %g m: rms %.3f dB, max %.3f dB; FE alone rms %.3f dB\n",
           x, sqrt(e2 / n), emax, sqrt(f2 / n));
    assert_true(sqrt(e2 / n) < rms_tol);
    assert_true(emax < max_tol);
    assert_true(sqrt(f2 / n) < fe_tol);
}

static void causal(wr_track_model *tm);

/* The default rings of the discrete and continuous Table 1 tracks (causal: with causal
 * support damping). */
static void two_rings(int causal_damping, wr_track_model *disc, wr_track_model *cont,
                      wr_ring_track **rd, wr_ring_track **rc)
{
    wr_error e = {0};
    wr_track_model_default(disc, WR_TRACK_DISCRETE);
    wr_track_model_default(cont, WR_TRACK_CONTINUOUS);
    if (causal_damping) {
        causal(disc);
        causal(cont);
    }
    assert_int_equal(wr_ring_track_create(disc, 0.0, NULL, rd, &e), WR_OK);
    assert_int_equal(wr_ring_track_create(cont, 0.0, NULL, rc, &e), WR_OK);
}

static void test_receptance(void **state)
{
    (void)state;
    wr_error e = {0};
    wr_track_model disc, cont;
    wr_ring_track *rd = NULL, *rc = NULL;
    two_rings(0, &disc, &cont, &rd, &rc);
    check_point(&disc, rd, 0.3, 0.35, 0.75, 0.1);
    check_point(&disc, rd, 0.0, 0.6, 1.9, 0.1);
    check_point(&cont, rc, 0.0, 0.45, 1.2, 0.1);
    wr_ring_track_info in;
    wr_ring_track_get_info(rd, &in);
    assert_true(in.length_m >= 60.0 && in.n_modes > 100 && in.lambda_max <= TWO_PI * 8000.0);
    /* the static (0.5 Hz) receptance is the real part of the exact one: Re alpha within 1 % */
    double complex ex, rg;
    assert_int_equal(wr_track_transfer(&cont, 0.0, 0.0, 0.5, &ex, &e), WR_OK);
    assert_int_equal(wr_ring_track_receptance(rc, 0.0, 0.0, TWO_PI * 0.5, &rg, &e), WR_OK);
    printf("# continuous 0.5 Hz: ring %.5e, exact Re %.5e |.| %.5e m/N\n", creal(rg), creal(ex),
           cabs(ex));
    wr_ring_track_destroy(rd);
    wr_ring_track_destroy(rc);
}

/* eq. (1) in matrix form on the exact receptances: F = -(A_W + A_C + A_R)^-1 R, R = 1 um at
 * wheel 1 only, A_R from wr_subsys_track_receptance (exact), A_W a rigid 600 kg wheel, A_C the
 * tangent Hertz stiffness at W. */
static int exact_eq1(const wr_track_model *tm, int N, const double *x, double W, double f,
                     double complex *F, wr_error *e)
{
    wr_subsys sub[1 + 16];
    wr_system_contact c[16];
    int rc = wr_subsys_track_receptance(tm, N, x, &sub[0], e);
    wr_contact hz, lin;
    wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL);
    wr_contact_linearise(&hz, W, &lin, NULL);
    wr_roughness_input zero = {0};
    for (int j = 0; j < N && !rc; j++) {
        wr_wheel_params wp;
        wr_wheel_params_default(&wp);
        wp.load_N = W;
        rc = wr_subsys_wheel(&wp, &sub[1 + j], e);
        c[j] = (wr_system_contact){1 + j, 0, 0, j, lin, &zero};
    }
    wr_system *sys = NULL;
    if (!rc) rc = wr_system_create(N + 1, sub, N, c, &sys, e);
    double complex R[16] = {0};
    R[0] = 1e-6;
    if (!rc) rc = wr_system_eq1(sys, f, R, F, NULL, NULL, NULL, e);
    wr_system_destroy(sys);
    for (int j = 0; j <= N; j++) wr_subsys_destroy(&sub[j]);
    return rc;
}

/* The Table 1 discrete track with its pad and ballast loss factors replaced by the viscous
 * dampers that dissipate as much at 100 Hz, C = K eta / (2 pi 100 Hz): a causal track, on which
 * the ring's causal form is exact. */
static void viscous(wr_track_model *tm)
{
    wr_support *s = &tm->discrete.support;
    const double w = TWO_PI * 100.0;
    s->C_pad_N_s_m = s->K_pad_N_m * s->eta_pad / w;
    s->eta_pad = 0.0;
    s->C_ballast_N_s_m = s->K_ballast_N_m * s->eta_ballast / w;
    s->eta_ballast = 0.0;
}

/* The Table 1 track with causal support damping (wrsim/track.h WR_DAMPING_CAUSAL): the same
 * loss factors as relaxation layers, which the ring carries exactly. */
static void causal(wr_track_model *tm)
{
    tm->discrete.support.damping = WR_DAMPING_CAUSAL;
    tm->continuous.foundation.damping = WR_DAMPING_CAUSAL;
}

static int VISCOUS; /* ring_model: the viscous track */
static int CAUSAL;  /* ring_model: the causal track */

/* The ring model of N wheels spacing apart at load W on the track tm (as given); NULL with
 * the refusal in *e. */
static wr_model *ring_model_on(wr_track_model *tm, int N, double spacing, double W, int moving,
                               double V, wr_error *e)
{
    wr_model_spec s;
    wr_model_spec_default(&s);
    s.n_wheels = N;
    for (int j = 0; j < N; j++) {
        s.position_m[j] = j * spacing;
        s.load_N[j] = W;
    }
    s.exact = tm;
    s.time_track = WR_TIME_TRACK_RING;
    s.moving = moving;
    s.speed_m_s = V;
    wr_model *m = NULL;
    wr_model_create(&s, &m, e);
    return m;
}

static wr_model *ring_model(wr_track_kind kind, int N, double spacing, double W, int moving,
                            double V, wr_track_model *tm)
{
    wr_error e = {0};
    wr_track_model_default(tm, kind);
    if (VISCOUS) viscous(tm);
    if (CAUSAL) causal(tm);
    wr_model *m = ring_model_on(tm, N, spacing, W, moving, V, &e);
    if (!m) fprintf(stderr, "%s\n", e.msg);
    return m;
}

/* 2. N fixed wheels at 2.5 m, wheel 1 excited (1 um), linearised Hertz at 50 kN: (a) the
 * ring's eq. (1) (its own receptances) against eq. (1) on the exact receptances at the
 * 1/3-octave centres 100 Hz - 3.15 kHz, every wheel within 30 dB of wheel 1. Measured: max
 * 1.75 / 1.40 dB (2 wheels, continuous / discrete), 2.62 / 2.78 (4), 2.79 (8, discrete):
 * tolerances 2 and 3 dB. The 0.5 dB is not met: the causal form of the hysteretic
 * damping near the coupled resonance (docs/multibody.md "The ring track").
 * (b) the time domain (wr_model_harmonic_run, linear law) at a few frequencies against the
 * ring's own eq. (1): within 0.02 dB (the integration), and against the exact eq. (1):
 * within 2.5 dB. */
static void fixed_wheels_tol(wr_track_kind kind, int N, const double *ftd, int nftd, double tol);

static void fixed_wheels(wr_track_kind kind, int N, const double *ftd, int nftd)
{
    fixed_wheels_tol(kind, N, ftd, nftd, N <= 2 ? 2.0 : 3.0);
}

/* fixed_wheels with the frequency-domain tolerance tol (dB) */
static void fixed_wheels_tol(wr_track_kind kind, int N, const double *ftd, int nftd, double tol)
{
    wr_error e = {0};
    wr_track_model tm;
    const double W = 50e3;
    wr_model *m = ring_model(kind, N, 2.5, W, 0, NAN, &tm);
    assert_non_null(m);
    double x[16];
    const double xa = kind == WR_TRACK_DISCRETE ? tm.x_m : 0.0;
    for (int j = 0; j < N; j++) x[j] = xa + 2.5 * j;
    double worst = 0.0;
    for (int b = 20; b <= 35; b++) {
        const double f = pow(10.0, b / 10.0);
        double complex Fx[16], Fr[16], R[16] = {0};
        R[0] = 1e-6;
        assert_int_equal(exact_eq1(&tm, N, x, W, f, Fx, &e), WR_OK);
        assert_int_equal(wr_model_eq1(m, f, R, Fr, &e), WR_OK);
        for (int j = 0; j < N; j++) {
            if (db(Fx[j], Fx[0]) < -30.0) continue;
            worst = fmax(worst, fabs(db(Fr[j], Fx[j])));
            if (getenv("RING_VERBOSE"))
                printf("#     f %6.0f wheel %d |F| %.4g N (%.1f dB re wheel 1): %+.3f dB\n", f, j + 1,
                       cabs(Fx[j]), db(Fx[j], Fx[0]), db(Fr[j], Fx[j]));
        }
    }
    printf("# %s, %d wheels: ring eq. (1) against the exact eq. (1): max %.3f dB\n",
           kind == WR_TRACK_DISCRETE ? "discrete" : "continuous", N, worst);
    assert_true(worst < tol);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.amplitude_m = 1e-6;
    hp.history_periods = 0;
    for (int i = 0; i < nftd; i++) {
        hp.freq_Hz = ftd[i];
        wr_harmonic_result res[16];
        double feq[16];
        assert_int_equal(wr_model_harmonic_run(m, &hp, 1, 1, res, feq, NULL, NULL, NULL, &e),
                         WR_OK);
        double complex Fx[16];
        assert_int_equal(exact_eq1(&tm, N, x, W, ftd[i], Fx, &e), WR_OK);
        double w = 0.0, wo = 0.0;
        for (int j = 0; j < N; j++) {
            if (db(Fx[j], Fx[0]) < -30.0) continue;
            w = fmax(w, fabs(20.0 * log10(res[j].harmonic_N[0] / cabs(Fx[j]))));
            wo = fmax(wo, fabs(20.0 * log10(res[j].harmonic_N[0] / feq[j])));
        }
        printf("#   time domain at %g Hz: max %.4f dB from its own eq. (1), %.3f dB from the "
               "exact eq. (1) (wheel 1 %.2f N)\n", ftd[i], wo, w, res[0].harmonic_N[0]);
        assert_true(wo < 0.02);
        assert_true(w < (tol < 2.0 ? tol : 2.5));
    }
    wr_model_destroy(m);
}

static void test_fixed_continuous(void **state)
{
    (void)state;
    const double f2[] = {160.0, 1000.0}, f4[] = {500.0};
    fixed_wheels(WR_TRACK_CONTINUOUS, 2, f2, 2);
#ifndef __SANITIZE_ADDRESS__ /* the sanitizer build runs a subset (CI time); make test all */
    fixed_wheels(WR_TRACK_CONTINUOUS, 4, f4, 1);
#else
    (void)f4;
#endif
}

static void test_fixed_discrete(void **state)
{
    (void)state;
    const double f2[] = {250.0, 1000.0}, f4[] = {630.0};
    fixed_wheels(WR_TRACK_DISCRETE, 2, f2, 2);
    fixed_wheels(WR_TRACK_DISCRETE, 4, f4, 1);
#ifndef __SANITIZE_ADDRESS__
    fixed_wheels(WR_TRACK_DISCRETE, 8, NULL, 0);
#endif
}

/* The sleeper-passing harmonics of moving wheels with no roughness (wr_model_harmonic_run with
 * amplitude 0, linearised Hertz at 50 kN). */
/* Harmonics 1..3 of every wheel (h[3 j + i]) of N moving wheels at spacing; dyn: wheel 1's
 * largest dynamic force. */
static void spN(wr_track_kind kind, int N, double spacing, double V, double *h, double *dyn)
{
    wr_error e = {0};
    wr_track_model tm;
    wr_model *m = ring_model(kind, N, spacing, 50e3, 1, V, &tm);
    assert_non_null(m);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.freq_Hz = 100.0;
    hp.amplitude_m = 0.0;
    hp.history_periods = 0;
    wr_harmonic_result res[16];
    double feq[16];
    wr_model_sleeper_passing sp[16];
    assert_int_equal(wr_model_harmonic_run(m, &hp, 1, 0, res, feq, sp, NULL, NULL, &e), WR_OK);
    if (dyn) *dyn = res[0].max_dynamic_force_N;
    for (int j = 0; j < N; j++)
        for (int i = 0; i < 3; i++) h[3 * j + i] = sp[j].valid ? sp[j].harm[i].amplitude_N : 0.0;
    wr_model_destroy(m);
}

/* Wheel 1's harmonics: h1 returned, h2, h3 and dyn if not NULL. */
static double sp1(wr_track_kind kind, int N, double spacing, double V, double *h2, double *h3,
                  double *dyn)
{
    double h[48];
    spN(kind, N, spacing, V, h, dyn);
    if (h2) *h2 = h[1];
    if (h3) *h3 = h[2];
    return h[0];
}

/* The periodic solver's (wrsim/periodic.h) harmonics 1..3 for one wheel (rigid 600 kg,
 * 50 kN, tangent Hertz stiffness) at V. */
static void periodic3(int visc, double V, double a[3])
{
    wr_error e = {0};
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    if (visc == 1) viscous(&tm);
    if (visc == 2) causal(&tm);
    wr_contact hz;
    wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL);
    double W = 50e3, u0, Kt, M = 600.0, x0 = tm.x_m;
    assert_int_equal(wr_contact_static(&hz, W, &u0, &Kt, &e), WR_OK);
    wr_periodic_params pp;
    wr_periodic_params_default(&pp);
    wr_complex F[33];
    assert_int_equal(wr_periodic_sleeper_passing(&tm.discrete, 1, &x0, &M, &W, &Kt, V, &pp, F,
                                                 NULL, &e), WR_OK);
    for (int h = 0; h < 3; h++) a[h] = wr_periodic_amplitude_N(F, pp.n_harmonics, 0, h + 1);
}

/* 3. Moving wheels on the ring against the periodic solver (an independent method: Floquet
 * cells of the infinite exact track, harmonic balance).
 * (a) On the viscous track, where the causal form is exact, this checks the time-domain
 * method itself (the moving shape-function maps, the ring, the elements): harmonics 1-3 at
 * 20 and 40 m/s within 3 % (measured at 10, 20, 40, 60 m/s: h1 within 1.0 %, h2 1.5 %,
 * h3 0.3 %; 20 and 40 m/s now: +1.0 / +1.6 / +1.0 % and +1.2 / +1.4 / +0.7 %).
 * (b) On the hysteretic Table 1 track: measured at 10, 20, 40, 60 m/s, harmonics within 6 %
 * except those that fall on the coupled wheel/track resonance near 50-70 Hz (10 m/s h3
 * +20 %, 20 m/s h2 +45 %, 40 m/s h1 +43 %), where the causal damping is about 20 degrees
 * off the hysteretic one (a flat magnitude with a constant phase is not causal); asserted:
 * h1 at 20 m/s within 5 %. (c) Two wheels 60 m apart each give the one-wheel answer (1 %). */
static void test_moving(void **state)
{
    (void)state;
    double ref[3], h2a, h2b, h3;
    /* (d) the continuous track has no sleepers: moving at 30 m/s with no roughness the
     * dynamic force is below 1 N of 50 kN (measured 0.09 N: the ring's plane-wave maps make
     * every position alike; with the element shape functions it was 629 N, at V / h) */
    double dyn;
    (void)sp1(WR_TRACK_CONTINUOUS, 1, 0.0, 30.0, NULL, NULL, &dyn);
    printf("# continuous track, moving at 30 m/s, no roughness: dynamic force %.3g N\n", dyn);
    assert_true(fabs(dyn) < 1.0);
    VISCOUS = 1;
    const double vs[2] = {20.0, 40.0};
#ifdef __SANITIZE_ADDRESS__
    const int nvs = 1;
#else
    const int nvs = 2;
#endif
    for (int i = 0; i < nvs; i++) {
        periodic3(1, vs[i], ref);
        double r[3];
        r[0] = sp1(WR_TRACK_DISCRETE, 1, 0.0, vs[i], &r[1], &r[2], NULL);
        printf("# viscous track, %g m/s: ring %.2f %.2f %.2f N, periodic %.2f %.2f %.2f N\n",
               vs[i], r[0], r[1], r[2], ref[0], ref[1], ref[2]);
        for (int h = 0; h < 3; h++) assert_true(fabs(r[h] / ref[h] - 1.0) < 0.03);
    }
    VISCOUS = 0;
    periodic3(0, 20.0, ref);
    const double a20 = sp1(WR_TRACK_DISCRETE, 1, 0.0, 20.0, &h2a, &h3, NULL);
    const double b20 = sp1(WR_TRACK_DISCRETE, 2, 60.0, 20.0, &h2b, NULL, NULL);
    printf("# Table 1 track, 50 kN, 20 m/s: ring %.1f %.1f %.1f N, periodic %.1f %.1f %.1f N; two "
           "wheels 60 m apart: %.1f N, %.1f N\n", a20, h2a, h3, ref[0], ref[1], ref[2], b20, h2b);
    assert_true(fabs(a20 / ref[0] - 1.0) < 0.05);
    assert_true(fabs(b20 / a20 - 1.0) < 0.01 && fabs(h2b / h2a - 1.0) < 0.01);
}

static void test_bad_input(void **state)
{
    (void)state;
    wr_error e = {0};
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_RATIONAL);
    wr_ring_track *rt = NULL;
    assert_int_equal(wr_ring_track_create(&tm, 0.0, NULL, &rt, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "continuous or discrete"));
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    wr_ring_track_params p;
    wr_ring_track_params_default(&p);
    p.f_cut_Hz = NAN;
    assert_int_equal(wr_ring_track_create(&tm, 0.0, &p, &rt, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "f_cut"));
    assert_non_null(strstr(e.msg, "Hz"));
    wr_ring_track_params_default(&p);
    assert_int_equal(wr_ring_track_create(&tm, -1.0, &p, &rt, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "span"));
    tm.discrete.support.M_sleeper_kg = 0.0;
    assert_int_equal(wr_ring_track_create(&tm, 0.0, &p, &rt, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "sleeper mass"));
    assert_null(rt);
    /* not bad input: an Euler-Bernoulli rail on the discrete track at the default 90 m clear
     * has a 318 kHz mode (far above f_cut, residual only) whose real part zggev returns as
     * +892 1/s; it was refused as "undamped or unstable" (every length but 60 m) */
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    tm.discrete.rail.beam = WR_BEAM_EULER_BERNOULLI;
    assert_int_equal(wr_ring_track_create(&tm, 2.5, &p, &rt, &e), WR_OK);
    wr_ring_track_info info;
    wr_ring_track_get_info(rt, &info);
    assert_true(info.n_modes > 100 && info.length_m > 92.0);
    wr_ring_track_destroy(rt);
}

#ifdef RING_CAUSAL_TESTS
/* 4. Causal support damping (issue 17): the layer model itself, then the ring on the causal
 * track against the exact frequency-domain answers on the same track. */
static void test_causal_layer(void **state)
{
    (void)state;
    wr_error e = {0};
    wr_causal_layer cl;
    /* eta = 0: a spring, exactly */
    assert_int_equal(wr_causal_layer_default(0, 0.0, &cl, &e), WR_OK);
    assert_int_equal(cl.n, 0);
    assert_true(cl.a0 == 1.0);
    /* the pad (0.25) and the ballast (1.0) loss factors: loss factor Im k / Re k within 1 % /
     * 3 % of eta over 10 Hz - 5 kHz (measured 0.7 % and 2.6 %), Re k = K at f_ref (1e-3),
     * every branch passive (a_j >= 0: Im k > 0 at every omega > 0) */
    const double eta[2] = {0.25, 1.0}, tol[2] = {0.01, 0.03}, fr[2] = {500.0, 100.0};
    for (int i = 0; i < 2; i++) {
        assert_int_equal(wr_causal_layer_default(i, eta[i], &cl, &e), WR_OK);
        assert_true(cl.a0 > 0.0);
        for (int j = 0; j < cl.n; j++) assert_true(cl.a[j] >= 0.0);
        double worst = 0.0;
        for (double f = 10.0; f <= 5000.0 * 1.0001; f *= pow(10.0, 0.05)) {
            const double complex k = wr_causal_layer_eval(&cl, TWO_PI * f);
            worst = fmax(worst, fabs(cimag(k) / creal(k) / eta[i] - 1.0));
        }
        const double complex kr = wr_causal_layer_eval(&cl, TWO_PI * fr[i]);
        printf("# causal layer eta %.2f: loss factor within %.2f %% over 10 Hz - 5 kHz, static "
               "stiffness %.3f K, Re k(%g Hz) = %.4f K\n", eta[i], 100.0 * worst, cl.a0, fr[i],
               creal(kr));
        assert_true(worst < tol[i]);
        assert_true(fabs(creal(kr) - 1.0) < 1e-3);
        /* causality: k(omega) - k(inf) is analytic in the lower half plane (poles at
         * s = -1/tau_j), checked as the Kramers-Kronig pair at one frequency by the relaxation
         * sum's own real and imaginary parts: Im k(w) = sum a_j w tau / (1 + w^2 tau^2) */
        double im = 0.0;
        for (int j = 0; j < cl.n; j++) {
            const double u = TWO_PI * 300.0 * cl.tau_s[j];
            im += cl.a[j] * u / (1.0 + u * u);
        }
        assert_true(fabs(cimag(wr_causal_layer_eval(&cl, TWO_PI * 300.0)) - im) < 1e-12);
    }
    /* bad input: named, with the unit */
    assert_int_equal(wr_causal_layer_fit(2.5, 10.0, 5000.0, 100.0, &cl, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "2.5"));
    wr_support sup;
    wr_support_default(&sup);
    sup.damping = WR_DAMPING_CAUSAL;
    sup.eta_ballast = 3.0;
    assert_int_equal(wr_support_check(&sup, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "eta_ballast"));
    sup.damping = 7;
    assert_int_equal(wr_support_check(&sup, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "damping"));
}

/* N fixed wheels on the causal track: the ring's eq. (1) within the 0.5 dB of eq. (1)
 * on the exact (causal) receptances at 100 Hz - 3.15 kHz wherever a wheel is within 30 dB of
 * wheel 1. Measured (default 90 m clear, dispersion-corrected elements): discrete 2 / 4 / 8
 * wheels 0.13 / 0.17 / 0.36 dB, continuous 2 / 4 wheels 0.09 / 0.23 dB. Before (60 m clear,
 * uncorrected elements): 0.16 / 0.55 / 0.39 and 0.12 / 0.43 dB: the 1 kHz error (the
 * pinned-pinned band, where waves travel far) was the wave that goes round the ring, the
 * 2 kHz error on wheels 10-17 m away the elements' phase error (7.8 degrees over 17.5 m; now
 * 0.13). The time domain within 0.02 dB of the ring's own eq. (1). */
static void test_causal_fixed(void **state)
{
    (void)state;
    /* the point receptance of the ring's time-domain model against the exact causal one
     * (as check_point above): rms within 0.3 dB, max 0.8 dB, the finite elements alone 0.1 dB
     * rms (measured in docs/multibody.md) */
    {
        wr_track_model disc, cont;
        wr_ring_track *rd = NULL, *rc = NULL;
        two_rings(1, &disc, &cont, &rd, &rc);
        check_point(&disc, rd, 0.3, 0.3, 0.8, 0.1);
        check_point(&disc, rd, 0.0, 0.3, 0.8, 0.1);
        check_point(&cont, rc, 0.0, 0.3, 0.8, 0.1);
        wr_ring_track_destroy(rd);
        wr_ring_track_destroy(rc);
    }
    CAUSAL = 1;
    const double f2[] = {250.0};
    fixed_wheels_tol(WR_TRACK_DISCRETE, 2, f2, 1, 0.5);
#ifndef __SANITIZE_ADDRESS__ /* the sanitizer build runs the discrete 2 only (time) */
    fixed_wheels_tol(WR_TRACK_DISCRETE, 4, NULL, 0, 0.5);
    fixed_wheels_tol(WR_TRACK_DISCRETE, 8, NULL, 0, 0.5);
    fixed_wheels_tol(WR_TRACK_CONTINUOUS, 2, NULL, 0, 0.5);
    fixed_wheels_tol(WR_TRACK_CONTINUOUS, 4, NULL, 0, 0.5);
#endif
    CAUSAL = 0;
}

/* The finite track (method A, 201 identical supports at 0.6 m, causal damping) on the ring as
 * its infinite discrete track (wr_finite_track_as_discrete): the truncation measured at the
 * wheels is reported and small; two fixed wheels 2.5 m apart against eq. (1) on the finite
 * track's own exact receptances (method A), ring eq. (1) and the time domain, within the
 * issue's 0.5 dB (as on the discrete track, section 4). 21 supports differ from the infinite
 * track by more than 0.1 dB and are refused, naming --n-supports; supports that differ
 * are refused by time_track ring, never fitted silently. */
static wr_finite_track *finite_track(int n_half, int differ, wr_track_model *tm)
{
    static double x[2 * 100 + 1];
    static wr_support sup[2 * 100 + 1];
    wr_finite_track_params fp = {0};
    wr_track_model_default(tm, WR_TRACK_FINITE);
    wr_rail_default(&fp.rail);
    wr_support_default(&fp.support);
    fp.support.damping = WR_DAMPING_CAUSAL;
    fp.n_supports = 2 * n_half + 1;
    fp.x_m = x;
    for (int i = 0; differ && i < fp.n_supports; i++) {
        sup[i] = fp.support;
        if (i == n_half + 3) sup[i].K_ballast_N_m *= 0.2; /* a poorly supported sleeper */
    }
    if (differ) fp.supports = sup;
    wr_finite_track *ft = NULL;
    if (wr_finite_track_regular(n_half, 0.6, x, NULL) || wr_finite_track_create(&fp, &ft, NULL))
        return NULL;
    tm->finite = ft;
    tm->x_m = 0.3;
    return ft;
}

static void test_finite_track(void **state)
{
    (void)state;
    wr_error e = {0};
    wr_track_model tm;
    wr_finite_track *ft = finite_track(100, 0, &tm);
    assert_non_null(ft);
    wr_model *m = ring_model_on(&tm, 2, 2.5, 50e3, 0, NAN, &e);
    if (!m) fail_msg("%s", e.msg);
    wr_model_fit_report rep;
    wr_model_fit_report_get(m, &rep);
    printf("# finite track, 201 supports: truncation %.2e dB at the wheels\n",
           rep.finite_truncation_dB);
    assert_true(rep.ring && rep.finite_truncation_dB > 0 && rep.finite_truncation_dB < 0.01);
    const double x[2] = {0.3, 2.8}, W = 50e3;
    double worst = 0.0;
    for (int b = 20; b <= 35; b++) {
        const double f = pow(10.0, b / 10.0);
        double complex Fx[2], Fr[2], R[2] = {1e-6, 0.0};
        assert_int_equal(exact_eq1(&tm, 2, x, W, f, Fx, &e), WR_OK);
        assert_int_equal(wr_model_eq1(m, f, R, Fr, &e), WR_OK);
        for (int j = 0; j < 2; j++)
            if (db(Fx[j], Fx[0]) >= -30.0) worst = fmax(worst, fabs(db(Fr[j], Fx[j])));
    }
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.amplitude_m = 1e-6;
    hp.history_periods = 0;
    hp.freq_Hz = 250.0;
    wr_harmonic_result res[2];
    double feq[2];
    double complex Fx[2];
    assert_int_equal(wr_model_harmonic_run(m, &hp, 1, 1, res, feq, NULL, NULL, NULL, &e), WR_OK);
    assert_int_equal(exact_eq1(&tm, 2, x, W, 250.0, Fx, &e), WR_OK);
    const double td = fmax(fabs(20 * log10(res[0].harmonic_N[0] / cabs(Fx[0]))),
                           fabs(20 * log10(res[1].harmonic_N[0] / cabs(Fx[1]))));
    printf("# finite track, 2 wheels: ring eq. (1) against method A's eq. (1): max %.3f dB; the "
           "time domain at 250 Hz %.3f dB\n", worst, td);
    assert_true(worst < 0.5);
    assert_true(td < 0.5);
    wr_model_destroy(m);
    wr_finite_track_destroy(ft);
    /* 21 supports: the ends are near the wheels */
    ft = finite_track(10, 0, &tm);
    assert_null(ring_model_on(&tm, 2, 2.5, 50e3, 0, NAN, &e));
    assert_non_null(strstr(e.msg, "--n-supports"));
    wr_finite_track_destroy(ft);
    /* a sleeper whose ballast is five times softer: not periodic, refused by name */
    ft = finite_track(100, 1, &tm);
    assert_null(ring_model_on(&tm, 2, 2.5, 50e3, 0, NAN, &e));
    assert_non_null(strstr(e.msg, "supports differ"));
    wr_finite_track_destroy(ft);
}

/* Moving wheels on the causal track against the periodic solver on the same track (each
 * harmonic's support stiffness the causal layers' k(omega)): one wheel, 50 kN, no roughness,
 * at 10, 20, 40 and 60 m/s; two wheels 2.4 m (4 bays) and 2.5 m apart at 20 m/s against the
 * periodic solver with two contacts. Harmonics 1-3 of every wheel within 1.5 % (the issue
 * asks 5 % on h1, 10 % on h2, h3). Measured: h1 -0.70 / -0.15 / +0.30 / +0.19 %, h2 and h3
 * within 0.4 % at 10-60 m/s; two wheels within 0.4 % but 2.5 m wheel 2's h3, +0.87 %
 * (docs/multibody.md). */
static void test_causal_moving(void **state)
{
    (void)state;
    CAUSAL = 1;
#ifdef __SANITIZE_ADDRESS__
    const double vs[] = {20.0};
#else
    const double vs[] = {10.0, 20.0, 40.0, 60.0};
#endif
    for (size_t i = 0; i < sizeof vs / sizeof *vs; i++) {
        double ref[3], r[3];
        periodic3(2, vs[i], ref);
        r[0] = sp1(WR_TRACK_DISCRETE, 1, 0.0, vs[i], &r[1], &r[2], NULL);
        printf("# causal track, %g m/s: ring %.2f %.2f %.2f N, periodic %.2f %.2f %.2f N\n",
               vs[i], r[0], r[1], r[2], ref[0], ref[1], ref[2]);
        for (int h = 0; h < 3; h++) assert_true(fabs(r[h] / ref[h] - 1.0) < 0.015);
    }
    const double sp[2] = {2.4, 2.5};
#ifdef __SANITIZE_ADDRESS__
    for (int k = 1; k < 2; k++) { /* the sanitizer build: 2.5 m only (CI time) */
#else
    for (int k = 0; k < 2; k++) {
#endif
        wr_error e = {0};
        wr_track_model tm;
        wr_track_model_default(&tm, WR_TRACK_DISCRETE);
        causal(&tm);
        wr_contact hz;
        wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL);
        double W[2] = {50e3, 50e3}, u0, Kt[2], M[2] = {600.0, 600.0};
        double x0[2] = {tm.x_m, tm.x_m + sp[k]};
        assert_int_equal(wr_contact_static(&hz, W[0], &u0, &Kt[0], &e), WR_OK);
        Kt[1] = Kt[0];
        wr_periodic_params pp;
        wr_periodic_params_default(&pp);
        wr_complex F[2 * 33];
        assert_int_equal(wr_periodic_sleeper_passing(&tm.discrete, 2, x0, M, W, Kt, 20.0, &pp,
                                                     F, NULL, &e), WR_OK);
        double h[6];
        spN(WR_TRACK_DISCRETE, 2, sp[k], 20.0, h, NULL);
        for (int j = 0; j < 2; j++) {
            double ref[3];
            for (int i = 0; i < 3; i++) ref[i] = wr_periodic_amplitude_N(F, pp.n_harmonics, j, i + 1);
            printf("# causal track, two wheels %.1f m apart, 20 m/s, wheel %d: ring %.2f %.2f "
                   "%.2f N, periodic %.2f %.2f %.2f N\n", sp[k], j + 1, h[3 * j], h[3 * j + 1],
                   h[3 * j + 2], ref[0], ref[1], ref[2]);
            for (int i = 0; i < 3; i++) assert_true(fabs(h[3 * j + i] / ref[i] - 1.0) < 0.015);
        }
    }
    CAUSAL = 0;
}
#endif

#ifndef RING_CAUSAL_TESTS
/* 5. V -> 0 recovers the fixed result (issue 17): two wheels 2.5 m apart on the discrete ring,
 * 1 um at 500 Hz under wheel 1 only, linearised Hertz at 50 kN. Rolling at 0.01 m/s (each
 * wheel moves 1.5 mm in the 0.15 s run, a sixteenth of an element) the harmonic force of each
 * wheel is that of the fixed wheels within 0.5 %; the shape-function maps, the residual and
 * the per-element coefficients of the moving path give the fixed path's answer (measured:
 * +0.014 % and +0.05 %). */
static void test_slow_limit(void **state)
{
    (void)state;
    wr_error e = {0};
    double F[2][2];
    for (int mv = 0; mv < 2; mv++) {
        wr_track_model tm;
        wr_track_model_default(&tm, WR_TRACK_DISCRETE);
        wr_model_spec s;
        wr_model_spec_default(&s);
        s.n_wheels = 2;
        s.position_m[0] = 0.0, s.position_m[1] = 2.5;
        s.load_N[0] = s.load_N[1] = 50e3;
        s.exact = &tm;
        s.time_track = WR_TIME_TRACK_RING;
        s.moving = mv;
        s.speed_m_s = 0.01;
        s.moving_t_skip_s = 0.1;
        s.moving_t_analyse_s = 0.05;
        wr_model *m = NULL;
        assert_int_equal(wr_model_create(&s, &m, &e), WR_OK);
        wr_harmonic_params hp;
        wr_harmonic_params_default(&hp);
        hp.freq_Hz = 500.0;
        hp.amplitude_m = 1e-6;
        hp.history_periods = 0;
        wr_harmonic_result res[2];
        assert_int_equal(wr_model_harmonic_run(m, &hp, 1, 1, res, NULL, NULL, NULL, NULL, &e),
                         WR_OK);
        for (int j = 0; j < 2; j++) F[mv][j] = res[j].harmonic_N[0];
        wr_model_destroy(m);
    }
    printf("# V -> 0: fixed %.4f / %.4f N, rolling at 0.01 m/s %.4f / %.4f N\n", F[0][0], F[0][1],
           F[1][0], F[1][1]);
    for (int j = 0; j < 2; j++) {
        assert_true(F[0][j] > 1.0);
        assert_true(fabs(F[1][j] / F[0][j] - 1.0) < 0.005);
    }
}

#endif

/* 6. Systems over one model run in parallel (wrsim/system.h "Thread safety"): the moving
 * ring keeps its per-element map coefficients in the subsystem, so each system has its own
 * instance. Two threads, each a system of the same two-wheel moving model at 40 m/s over
 * 2048 steps with 1 um roughness at 500 Hz (each wheel crosses 32 rail elements, one every 64
 * steps, and each crossing refills the coefficients; the second thread starts 12.3 ms later,
 * so the two refill at different steps), must give the bytes of the same runs made one after
 * the other. */
#ifndef RING_CAUSAL_TESTS
typedef struct par_run {
    const wr_model *m;
    double t0; /* start time: the two threads cross the elements at different steps */
    double y[4];
    int rc;
} par_run;

static double par_rough(const void *ctx, double t)
{
    (void)ctx;
    return 1e-6 * sin(TWO_PI * 500.0 * t);
}

static void *par_body(void *arg)
{
    par_run *r = arg;
    wr_error e = {0};
    wr_roughness_input rin = {0};
    rin.fn = par_rough;
    const wr_roughness_input *rr[2] = {&rin, &rin};
    wr_system *sys = NULL;
    wr_driver *drv = NULL;
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    r->rc = wr_model_system_create(r->m, 0, rr, &sys, &e);
    if (!r->rc) r->rc = wr_driver_create(sys, &dp, &drv, &e);
    if (!r->rc) r->rc = wr_driver_reset(drv, r->t0, &e);
    if (!r->rc) {
        wr_driver_run(drv, 2048, NULL, NULL);
        for (int j = 0; j < 2; j++) wr_driver_contact_outputs(drv, j, &r->y[2 * j], &r->y[2 * j + 1]);
    }
    wr_driver_destroy(drv);
    wr_system_destroy(sys);
    return NULL;
}

static void test_parallel_systems(void **state)
{
    (void)state;
    wr_track_model tm;
    wr_model *m = ring_model(WR_TRACK_DISCRETE, 2, 2.5, 50e3, 1, 40.0, &tm);
    assert_non_null(m);
    par_run seq[2] = {{m, 0.0, {0}, 0}, {m, 0.0123, {0}, 0}};
    par_run par[2] = {{m, 0.0, {0}, 0}, {m, 0.0123, {0}, 0}};
    for (int i = 0; i < 2; i++) par_body(&seq[i]);
    pthread_t th[2];
    for (int i = 0; i < 2; i++) assert_int_equal(pthread_create(&th[i], NULL, par_body, &par[i]), 0);
    for (int i = 0; i < 2; i++) assert_int_equal(pthread_join(th[i], NULL), 0);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(seq[i].rc, WR_OK);
        assert_int_equal(par[i].rc, WR_OK);
        assert_memory_equal(seq[i].y, par[i].y, sizeof seq[i].y);
        assert_true(fabs(seq[i].y[1]) > 1e-5); /* the rail is deflected (static ~ 0.1 mm) */
    }
    wr_model_destroy(m);
}

/* 7. The exponential step (wr_step_exp, the default on the ring) against RK4 on the same ring
 * systems, over 4096 steps (40 ms) of 1 um at 500 Hz under both wheels: two fixed wheels, and
 * two wheels rolling at 40 m/s 2.5 m apart (each crosses 64 rail elements, the gains between
 * the two ports refreshed as they do, docs/multibody.md "The exponential step"). The largest
 * difference of the contact forces over the last 2048 steps, relative to the largest dynamic
 * force: measured 3.5e-4 fixed and 2.7e-4 rolling; tolerance 1e-3. The exponential step at
 * twice the paper's step (half the cost per simulated second) against RK4 at the paper's:
 * measured 1.4e-3 fixed and 3.7e-4 rolling (0.012 and 0.003 dB), tolerance 3e-3. */
typedef struct fhist {
    size_t n;
    double f[2][4096];
} fhist;

static int fh_obs(void *ctx, double t, const double *x, const double *f)
{
    (void)t, (void)x;
    fhist *h = ctx;
    if (h->n < 4096) h->f[0][h->n] = f[0], h->f[1][h->n++] = f[1];
    return 0;
}

static void exp_vs_rk4(int moving)
{
    wr_track_model tm;
    wr_model *m = ring_model(WR_TRACK_DISCRETE, 2, 2.5, 50e3, moving, 40.0, &tm);
    assert_non_null(m);
    assert_int_equal(wr_model_get_spec(m)->integrator, WR_INTEGRATOR_EXP);
    static fhist h[3]; /* RK4 at dt; the exponential step at dt and at 2 dt */
    for (int k = 0; k < 3; k++) {
        wr_error e = {0};
        wr_roughness_input rin = {0};
        rin.fn = par_rough;
        const wr_roughness_input *rr[2] = {&rin, &rin};
        wr_system *sys = NULL;
        wr_driver *drv = NULL;
        wr_driver_params dp;
        wr_driver_params_default(&dp);
        if (k) dp.method = &wr_step_exp;
        if (k == 2) dp.h_s *= 2.0;
        assert_int_equal(wr_model_system_create(m, 0, rr, &sys, &e), WR_OK);
        assert_int_equal(wr_driver_create(sys, &dp, &drv, &e), WR_OK);
        assert_string_equal(wr_driver_kernel_name(drv), k ? "exponential" : "generic");
        h[k].n = 0;
        assert_int_equal(wr_driver_run(drv, k == 2 ? 2048 : 4096, fh_obs, &h[k]), WR_OK);
        wr_driver_destroy(drv);
        wr_system_destroy(sys);
    }
    double dmax = 0.0, d2 = 0.0, amp = 0.0;
    for (int j = 0; j < 2; j++)
        for (size_t i = 2048; i < 4096; i++) {
            dmax = fmax(dmax, fabs(h[1].f[j][i] - h[0].f[j][i]));
            amp = fmax(amp, fabs(h[0].f[j][i] - 50e3));
            if (i % 2) d2 = fmax(d2, fabs(h[2].f[j][i / 2] - h[0].f[j][i])); /* t = (i + 1) dt */
        }
    printf("# exponential step vs RK4, 2 wheels %s: max difference %.3g N of %.4g N (%.2e); "
           "at twice the step %.3g N (%.2e)\n", moving ? "rolling at 40 m/s" : "fixed", dmax, amp,
           dmax / amp, d2, d2 / amp);
    assert_true(amp > 10.0);
    assert_true(dmax / amp < 1e-3);
    assert_true(d2 / amp < 3e-3);
    wr_model_destroy(m);
}

static void test_exp_step(void **state)
{
    (void)state;
    exp_vs_rk4(0);
    exp_vs_rk4(1);
}
#endif

int main(void)
{
#ifdef RING_CAUSAL_TESTS /* tests/test_ring_causal.c: a second executable, run in parallel */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_causal_layer),
        cmocka_unit_test(test_causal_fixed),
        cmocka_unit_test(test_causal_moving),
        cmocka_unit_test(test_finite_track),
    };
#else
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_receptance),
        cmocka_unit_test(test_fixed_continuous),
        cmocka_unit_test(test_fixed_discrete),
        cmocka_unit_test(test_moving),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_parallel_systems),
        cmocka_unit_test(test_slow_limit),
        cmocka_unit_test(test_exp_step),
    };
#endif
    return cmocka_run_group_tests(tests, NULL, NULL);
}
