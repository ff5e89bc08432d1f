/*
 * A wheel moving over the sleepers (wrsim/moving.h, docs/multibody.md "Moving wheel"): bay
 * receptances, the LTV track fitted with common poles, its three residue splits, the moving
 * Green's function, and the sleeper-passing harmonics. Tolerances are stated at each check.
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

#include "wrsim.h"
#include "wrsim/moving.h"

#define TWO_PI 6.283185307179586476925286766559
#define D_M 0.6 /* Table 1 sleeper spacing */

typedef struct fixture {
    wr_track_model disc, cont;
    wr_moving_track *md, *mc; /* fitted bay models: discrete, continuous */
    wr_contact hz, lin;
} fixture;

static fixture FX;

static int setup(void **state)
{
    wr_track_model_default(&FX.disc, WR_TRACK_DISCRETE);
    wr_track_model_default(&FX.cont, WR_TRACK_CONTINUOUS);
    wr_moving_fit_params p;
    wr_moving_fit_params_default(&p);
    wr_error e = {0};
    if (wr_moving_track_create(&FX.disc, D_M, &p, &FX.md, &e)) {
        fprintf(stderr, "%s\n", e.msg);
        return -1;
    }
    p.n_positions = 4; /* a uniform track: every position the same */
    if (wr_moving_track_create(&FX.cont, D_M, &p, &FX.mc, &e)) {
        fprintf(stderr, "%s\n", e.msg);
        return -1;
    }
    wr_contact_hertz(WR_TABLE1_C_H, &FX.hz, NULL);
    wr_contact_linearise(&FX.hz, 25e3, &FX.lin, NULL);
    *state = &FX;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    wr_moving_track_destroy(FX.md);
    wr_moving_track_destroy(FX.mc);
    return 0;
}

static double zero_roughness(const void *ctx, double t)
{
    (void)ctx;
    (void)t;
    return 0.0;
}

/* Wheel (rigid, 600 kg, 25 kN) on a moving track. */
typedef struct mov_sys {
    wr_subsys sub[2];
    wr_system *sys;
    wr_driver *drv;
    wr_roughness_input rin;
} mov_sys;

static void mov_create(mov_sys *m, const wr_moving_track *mt, wr_moving_split split, double x0,
                       double V, const wr_contact *law, const wr_roughness_input *rin)
{
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    wr_error e = {0};
    assert_int_equal(wr_subsys_track_moving(mt, split, x0, V, &m->sub[0], &e), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &m->sub[1], NULL), WR_OK);
    m->rin = *rin;
    wr_system_contact c = {1, 0, 0, 0, *law, &m->rin};
    assert_int_equal(wr_system_create(2, m->sub, 1, &c, &m->sys, NULL), WR_OK);
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    assert_int_equal(wr_driver_create(m->sys, &dp, &m->drv, NULL), WR_OK);
    int rc = wr_driver_reset(m->drv, 0.0, &e);
    if (rc) fprintf(stderr, "%s\n", e.msg);
    assert_int_equal(rc, WR_OK);
}

static void mov_destroy(mov_sys *m)
{
    wr_driver_destroy(m->drv);
    wr_system_destroy(m->sys);
    wr_subsys_destroy(&m->sub[0]);
    wr_subsys_destroy(&m->sub[1]);
}

typedef struct hist {
    size_t n, cap;
    double *f, *y; /* force, rail displacement */
    mov_sys *m;
} hist;

static int rec(void *ctx, double t, const double *x, const double *f)
{
    hist *h = ctx;
    if (h->n >= h->cap) return 1;
    double yw, yt;
    wr_system_contact_outputs(h->m->sys, t, x, 0, &yw, &yt);
    h->f[h->n] = f[0];
    h->y[h->n++] = yt;
    return 0;
}

static void run(mov_sys *m, size_t n, hist *h)
{
    h->n = 0;
    h->cap = n;
    h->f = malloc(sizeof(double) * n);
    h->y = malloc(sizeof(double) * n);
    h->m = m;
    assert_non_null(h->f);
    assert_non_null(h->y);
    assert_int_equal(wr_driver_run(m->drv, n, rec, h), WR_OK);
}

static void hist_free(hist *h)
{
    free(h->f);
    free(h->y);
}

/* Exact point receptance of the discrete track at xi (method B). */
static double complex exact_point(double xi, double f)
{
    double complex a;
    assert_int_equal(wr_track_discrete_receptance(&FX.disc.discrete, xi, f, &a, NULL, NULL),
                     WR_OK);
    return a;
}

/* The static receptance Re alpha(xi) at 0.01 Hz by method A (161 sleepers; method B would
 * need ~1e8 quadrature points there). */
static double exact_static(double xi)
{
    double xs[161];
    wr_finite_track_params fp = {0};
    wr_finite_track *ft = NULL;
    fp.rail = FX.disc.discrete.rail;
    fp.n_supports = 161;
    fp.x_m = xs;
    fp.support = FX.disc.discrete.support;
    assert_int_equal(wr_finite_track_regular(80, D_M, xs, NULL), WR_OK);
    assert_int_equal(wr_finite_track_create(&fp, &ft, NULL), WR_OK);
    double complex a;
    assert_int_equal(wr_finite_track_receptance(ft, xi, xi, 0.01, &a, NULL), WR_OK);
    wr_finite_track_destroy(ft);
    return creal(a);
}

/* Step 1: the bay matrix. Its diagonal is the point receptance (the same quadrature rule,
 * converged to rel_tol = 1e-9: allow 1e-7), it is symmetric (reciprocity, exact by
 * construction) and mirror-symmetric about mid-span (alpha(d/4 <- 0) = alpha(3d/4 <- 0)... on
 * the point receptances: alpha(d/4) = alpha(3d/4), 1e-7). The point-only layout equals the
 * diagonal exactly (the same calls). */
static void bay_receptances_are_point_transfer_and_symmetric(void **state)
{
    (void)state;
    const int M = 4, K = 2;
    const double f[2] = {287.0, 1213.0};
    double complex H[2 * 16], P[2 * 4];
    assert_int_equal(wr_track_bay_receptances(&FX.disc, D_M, M, K, f, 1, H, NULL), WR_OK);
    assert_int_equal(wr_track_bay_receptances(&FX.disc, D_M, M, K, f, 0, P, NULL), WR_OK);
    for (int k = 0; k < K; k++) {
        const double complex *Hk = H + k * M * M;
        for (int i = 0; i < M; i++) {
            double complex a = exact_point(D_M * i / M, f[k]);
            assert_true(cabs(Hk[i * M + i] - a) <= 1e-7 * cabs(a));
            assert_true(P[k * M + i] == Hk[i * M + i]);
            for (int j = 0; j < M; j++) assert_true(Hk[i * M + j] == Hk[j * M + i]);
        }
        assert_true(cabs(Hk[1 * M + 1] - Hk[3 * M + 3]) <= 1e-7 * cabs(Hk[1 * M + 1]));
        /* transfer from a sleeper to either neighbouring quarter point: mirror images */
        assert_true(cabs(Hk[1 * M + 2] - Hk[3 * M + 2]) <= 1e-7 * cabs(Hk[1 * M + 2]));
    }
    /* the pinned-pinned effect: the point receptances above a sleeper and at mid-span differ */
    assert_true(cabs(P[1 * M + 0] - P[1 * M + 2]) > 0.1 * cabs(P[1 * M + 2]));
}

/* Step 2: the common-pole fit, frozen, against method B at grid and off-grid positions over
 * 50 Hz - 3 kHz: rms of 20 log10|fit/exact| below 1.5 dB (measured 1.32 dB; the fit reports
 * 0.8 dB over its own points, 20 Hz - 5 kHz; 30 poles do not do better). Its static
 * receptance against method A at 0.01 Hz (real part): 0.3 %. */
static void fitted_bay_model_matches_method_b_across_the_bay(void **state)
{
    (void)state;
    const double xis[6] = {0.0, D_M / 16, 3 * D_M / 16, D_M / 4, 5 * D_M / 16, D_M / 2};
    double s2 = 0.0;
    int cnt = 0;
    for (int i = 0; i < 6; i++)
        for (int k = 0; k < 8; k++) {
            double f = 50.0 * pow(60.0, k / 7.0);
            double complex a = exact_point(xis[i], f);
            double dB = 20.0 * log10(cabs(wr_moving_track_receptance(FX.md, xis[i], TWO_PI * f) / a));
            s2 += dB * dB;
            cnt++;
        }
    double rms = sqrt(s2 / cnt), frms, fmax;
    wr_moving_track_fit_error(FX.md, &frms, &fmax);
    printf("fit: %d poles, own points rms %.3f dB max %.3f dB; method B at 6 positions x 8 "
           "frequencies rms %.3f dB\n", wr_moving_track_n_poles(FX.md), frms, fmax, rms);
    assert_true(rms < 1.5);
    for (int i = 0; i < 6; i++) {
        double a = exact_static(xis[i]), st = wr_moving_track_static(FX.md, xis[i]);
        assert_true(fabs(st - a) <= 3e-3 * a);
    }
}

static const double DT = 0.2 / 20480; /* the driver's default step */

/* |complex amplitude| at f_Hz of the last n_cyc whole cycles of x (x[i] at (i + 1) DT). */
static double amplitude_at(const double *x, size_t n, double f_Hz, int n_cyc)
{
    size_t m = (size_t)floor(n_cyc / f_Hz / DT + 0.5), i0 = n - m;
    double mean = 0.0;
    for (size_t i = i0; i < n; i++) mean += x[i] / (double)m;
    double complex s = 0.0;
    for (size_t i = i0; i < n; i++) s += (x[i] - mean) * cexp(-TWO_PI * f_Hz * (double)(i + 1) * DT * CMPLX(0.0, 1.0));
    return 2.0 * cabs(s) / (double)m;
}

/* V -> 0 reproduces the fixed-position results at positions across the bay (on and between
 * the grid points). Linearised contact, 10 um harmonic roughness at 413 Hz, 0.12 s; amplitude
 * over the last 0.05 s (the start-up transient has decayed by > 60 dB there).
 *  - the three residue splits give the same force history at V = 0 (a change of state
 *    coordinates only): 1e-9 of the dynamic amplitude;
 *  - the steady amplitude equals eq. (1) of the frozen fitted track to 0.2 % (RK4 at 10 us is
 *    accurate to ~1e-6 at 413 Hz; the window's leakage of the decayed transient dominates);
 *  - frozen eq. (1) of the fit against eq. (1) of the exact method-B receptance there: within
 *    1 dB (the fit's error);
 *  - V = 0.01 m/s (the contact moves 1.2 mm) stays within 0.5 % of V = 0. */
static void zero_speed_reproduces_fixed_positions(void **state)
{
    (void)state;
    const double xis[3] = {0.0, 3 * D_M / 16, D_M / 2}, fr = 413.0, amp = 10e-6;
    wr_harmonic_roughness hr = {amp, fr, 0.0};
    wr_roughness_input rin = {0};
    rin.fn = wr_roughness_harmonic;
    rin.ctx = &hr;
    const size_t n = 12288;
    for (int i = 0; i < 3; i++) {
        hist h[4];
        double A[4];
        for (int s = 0; s < 4; s++) {
            mov_sys m;
            mov_create(&m, FX.md, s < 3 ? (wr_moving_split)s : WR_MOVING_SPLIT_SQRT, xis[i],
                       s < 3 ? 0.0 : 0.01, &FX.lin, &rin);
            run(&m, n, &h[s]);
            A[s] = amplitude_at(h[s].f, n, fr, 20);
            if (s == 0) {
                double complex R = amp, F;
                assert_int_equal(wr_system_eq1(m.sys, fr, &R, &F, NULL, NULL, NULL, NULL), WR_OK);
                wr_subsys ex[2];
                wr_wheel_params wp;
                wr_wheel_params_default(&wp);
                assert_int_equal(wr_subsys_track_receptance(&FX.disc, 1, &xis[i], &ex[0], NULL),
                                 WR_OK);
                assert_int_equal(wr_subsys_wheel(&wp, &ex[1], NULL), WR_OK);
                wr_system_contact c = {1, 0, 0, 0, FX.lin, &rin};
                wr_system *se = NULL;
                double complex Fe;
                assert_int_equal(wr_system_create(2, ex, 1, &c, &se, NULL), WR_OK);
                assert_int_equal(wr_system_eq1(se, fr, &R, &Fe, NULL, NULL, NULL, NULL), WR_OK);
                printf("xi = %.4f m: time domain %.4f N, eq. (1) fitted %.4f N, exact %.4f N "
                       "(%.2f dB)\n", xis[i], A[0], cabs(F), cabs(Fe),
                       20 * log10(cabs(F) / cabs(Fe)));
                assert_true(fabs(A[0] - cabs(F)) <= 2e-3 * cabs(F));
                assert_true(fabs(20 * log10(cabs(F) / cabs(Fe))) < 1.0);
                wr_system_destroy(se);
                wr_subsys_destroy(&ex[0]);
                wr_subsys_destroy(&ex[1]);
            }
            mov_destroy(&m);
        }
        double dmax = 0.0, dslow = 0.0;
        for (size_t k = 0; k < n; k++) {
            dmax = fmax(dmax, fabs(h[1].f[k] - h[0].f[k]));
            dmax = fmax(dmax, fabs(h[2].f[k] - h[0].f[k]));
        }
        dslow = fabs(A[3] - A[2]);
        assert_true(dmax <= 1e-9 * A[0]);
        assert_true(dslow <= 5e-3 * A[2]);
        for (int s = 0; s < 4; s++) hist_free(&h[s]);
    }
}

/* Quasi-static limit: no roughness, rigid wheel, Hertz contact, V = 2 m/s (V/d = 3.3 Hz, far
 * below every resonance) over one bay (0.3 s). For every split the force stays at W to 0.1 %
 * and the deflection's variation over the bay (sleeper to mid-span) is that of the exact
 * static receptance (method A, 0.01 Hz) to 5 %. The rail deflection follows W alpha_static(xi(t))
 * of the model: with all of r in C (y = c(xi(t)) z, z fed by a constant force) exactly but
 * for inertia, 0.05 % of the deflection; with b = r or sqrt(r) the input map of the force
 * applied a time constant tau ago at xi - V tau lags: error ~ V tau |d alpha/d xi| W, measured
 * 0.2-0.5 %: 1 % allowed (docs/multibody.md). */
static void quasi_static_limit_follows_static_receptance(void **state)
{
    (void)state;
    const double V = 2.0, W = 25e3;
    wr_roughness_input rin = {0};
    rin.fn = zero_roughness;
    const double var_exact = W * (exact_static(D_M / 2) - exact_static(0.0));
    const double a0 = W * wr_moving_track_static(FX.md, 0.0);
    const size_t n = 30720;
    for (int s = 0; s < 3; s++) {
        mov_sys m;
        mov_create(&m, FX.md, (wr_moving_split)s, 0.0, V, &FX.hz, &rin);
        hist h;
        run(&m, n, &h);
        double df = 0.0, dy = 0.0, ymin = HUGE_VAL, ymax = -HUGE_VAL;
        for (size_t k = 0; k < n; k++) {
            double xi = V * (double)(k + 1) * DT, ys = W * wr_moving_track_static(FX.md, xi);
            df = fmax(df, fabs(h.f[k] - W));
            dy = fmax(dy, fabs(h.y[k] - ys));
            ymin = fmin(ymin, h.y[k]);
            ymax = fmax(ymax, h.y[k]);
        }
        printf("quasi-static, split %d: max |f - W| %.3g N, max |y - W a_static| %.3g m of "
               "%.4g m; variation over the bay %.4g m (exact %.4g m)\n",
               s, df, dy, a0, ymax - ymin, var_exact);
        assert_true(df <= 1e-3 * W);
        assert_true(dy <= (s == WR_MOVING_SPLIT_C ? 5e-4 : 1e-2) * a0);
        assert_true(fabs((ymax - ymin) - var_exact) <= 0.05 * var_exact);
        hist_free(&h);
        mov_destroy(&m);
    }
}

/* Sleeper-passing force with no roughness (Hertz, rigid wheel), 0.25 s at V = 20, 40, 80 m/s
 * (V/d = 33, 67, 133 Hz), amplitude at V/d over the whole periods after 0.08 s: it grows with
 * speed for every split. The splits' amplitudes are
 * printed: their spread is the method's error (docs/multibody.md). */
static void sleeper_passing_force_grows_with_speed(void **state)
{
    (void)state;
    wr_roughness_input rin = {0};
    rin.fn = zero_roughness;
    const double Vs[3] = {20.0, 40.0, 80.0};
    for (int s = 0; s < 3; s++) {
        double prev = 0.0;
        for (int iv = 0; iv < 3; iv++) {
            mov_sys m;
            mov_create(&m, FX.md, (wr_moving_split)s, 0.0, Vs[iv], &FX.hz, &rin);
            hist h;
            run(&m, 25600, &h);
            double sp;
            wr_harmonic_amplitude ha[3];
            assert_int_equal(wr_sleeper_passing(h.f, h.n, DT, Vs[iv], D_M, 0.08, 3, &sp, ha,
                                                NULL),
                             WR_OK);
            printf("split %d, V = %g m/s: sleeper passing %.2f Hz, harmonics %.2f, %.2f, "
                   "%.2f N\n", s, Vs[iv], sp, ha[0].amplitude_N, ha[1].amplitude_N,
                   ha[2].amplitude_N);
            assert_true(fabs(sp - Vs[iv] / D_M) < 1e-12 * sp);
            assert_true(ha[0].amplitude_N > prev);
            prev = ha[0].amplitude_N;
            hist_free(&h);
            mov_destroy(&m);
        }
    }
}

/* The continuous (uniform) track with a moving contact equals the fixed case: no parametric
 * excitation. Hertz, 30 um at 613 Hz, V = 40 m/s against V = 0, 0.1 s: every residue is the
 * same at every position (the same data fitted by the same least squares), so the histories
 * agree to rounding: 1e-9 of the dynamic force. */
static void continuous_track_moving_equals_fixed(void **state)
{
    (void)state;
    wr_harmonic_roughness hr = {30e-6, 613.0, 0.4};
    wr_roughness_input rin = {0};
    rin.fn = wr_roughness_harmonic;
    rin.ctx = &hr;
    const size_t n = 10240;
    hist h[2];
    for (int s = 0; s < 2; s++) {
        mov_sys m;
        mov_create(&m, FX.mc, WR_MOVING_SPLIT_SQRT, 0.0, s ? 40.0 : 0.0, &FX.hz, &rin);
        run(&m, n, &h[s]);
        mov_destroy(&m);
    }
    double d = 0.0, dyn = 0.0;
    for (size_t k = 0; k < n; k++) {
        d = fmax(d, fabs(h[1].f[k] - h[0].f[k]));
        dyn = fmax(dyn, fabs(h[0].f[k] - 25e3));
    }
    printf("continuous: max |f_moving - f_fixed| = %.3g N of a dynamic force %.4g N\n", d, dyn);
    assert_true(dyn > 1e3);
    assert_true(d <= 1e-9 * dyn);
    for (int s = 0; s < 2; s++) hist_free(&h[s]);
}

/* The extractor on a synthetic history: W + 123.4 cos(w t + 0.3) + 45.6 sin(2 w t) + 7.8
 * cos(3 w t - 1) + a decaying transient before t_skip, w = 2 pi V/d: amplitudes to 1e-9
 * relative (exact harmonics over whole periods, least squares). Errors: no whole period. */
static void sleeper_passing_extracts_harmonics(void **state)
{
    (void)state;
    const double V = 37.3, w = TWO_PI * V / D_M;
    const size_t n = 20000;
    double *f = malloc(sizeof(double) * n);
    assert_non_null(f);
    for (size_t i = 0; i < n; i++) {
        double t = (double)(i + 1) * DT;
        f[i] = 25e3 + 123.4 * cos(w * t + 0.3) + 45.6 * sin(2 * w * t) + 7.8 * cos(3 * w * t - 1);
        if (t < 0.02) f[i] += 5e3 * exp(-t / 0.002);
    }
    double sp;
    wr_harmonic_amplitude ha[3];
    assert_int_equal(wr_sleeper_passing(f, n, DT, V, D_M, 0.05, 3, &sp, ha, NULL), WR_OK);
    assert_true(fabs(ha[0].amplitude_N - 123.4) < 1e-9 * 123.4);
    assert_true(fabs(ha[1].amplitude_N - 45.6) < 1e-9 * 123.4);
    assert_true(fabs(ha[2].amplitude_N - 7.8) < 1e-9 * 123.4);
    assert_true(fabs(ha[1].f_Hz - 2 * V / D_M) < 1e-12 * V);
    wr_error e = {0};
    assert_int_equal(wr_sleeper_passing(f, 100, DT, V, D_M, 0.0, 3, &sp, ha, &e), WR_EINVAL);
    assert_non_null(strstr(e.msg, "whole period"));
    free(f);
}

/* Step 3, the second method on the continuous track, where the exact answer is eq. (1):
 * the moving Green's function (closed-form transfer receptances, 1024-point inverse FFT at
 * dt = 50 us, Catmull-Rom/linear table interpolation), linearised contact, 10 um at 413 Hz,
 * 0.25 s. At V = 0 its steady amplitude equals eq. (1) within 4 % (measured 5.4, 2.9, 1.7 %
 * at dt = 100, 50, 25 us: the method converges slowly, about as dt^0.8, from the explicit
 * convolution that drops the current sample and the band limit 1/(2 dt)). At V = 40 m/s it sees the transfer
 * receptance over the distance travelled during the impulse response, which the point-receptance
 * LTV model omits (it gives exactly the fixed result on a uniform track): the difference is
 * printed and must stay below 3 % (measured in docs/multibody.md). */
static void green_function_on_continuous_track(void **state)
{
    (void)state;
    const double fr = 413.0, amp = 10e-6;
    wr_harmonic_roughness hr = {amp, fr, 0.0};
    wr_roughness_input rin = {0};
    rin.fn = wr_roughness_harmonic;
    rin.ctx = &hr;
    wr_moving_green_params gp;
    wr_moving_green_params_default(&gp);
    gp.n_positions = 4;
    gp.dt_s = 5e-5;
    gp.n_fft = 1024;
    wr_moving_green *g = NULL;
    assert_int_equal(wr_moving_green_create(&FX.cont, D_M, &gp, &g, NULL), WR_OK);
    const size_t n = 5000;
    double *f0 = malloc(sizeof(double) * n), *f1 = malloc(sizeof(double) * n);
    assert_non_null(f0);
    assert_non_null(f1);
    assert_int_equal(wr_moving_green_run(g, &FX.lin, 600.0, 25e3, &rin, 0.0, 0.0, n, f0, NULL),
                     WR_OK);
    assert_int_equal(wr_moving_green_run(g, &FX.lin, 600.0, 25e3, &rin, 0.0, 40.0, n, f1, NULL),
                     WR_OK);
    /* amplitude at fr over the last 40 cycles (samples at (i + 1) 0.1 ms) */
    double complex s0 = 0.0, s1 = 0.0;
    const size_t m = (size_t)floor(40.0 / fr / 5e-5 + 0.5);
    for (size_t i = n - m; i < n; i++) {
        double complex e = cexp(-TWO_PI * fr * (double)(i + 1) * 5e-5 * CMPLX(0.0, 1.0));
        s0 += (f0[i] - 25e3) * e;
        s1 += (f1[i] - 25e3) * e;
    }
    double A0 = 2.0 * cabs(s0) / (double)m, A1 = 2.0 * cabs(s1) / (double)m;
    wr_subsys ex[2];
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    const double x0 = 0.0;
    assert_int_equal(wr_subsys_track_receptance(&FX.cont, 1, &x0, &ex[0], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &ex[1], NULL), WR_OK);
    wr_system_contact c = {1, 0, 0, 0, FX.lin, &rin};
    wr_system *se = NULL;
    double complex R = amp, Fe;
    assert_int_equal(wr_system_create(2, ex, 1, &c, &se, NULL), WR_OK);
    assert_int_equal(wr_system_eq1(se, fr, &R, &Fe, NULL, NULL, NULL, NULL), WR_OK);
    printf("Green's function, continuous track: V = 0 %.2f N, eq. (1) %.2f N (%.2f %%); "
           "V = 40 m/s %.2f N (%.2f %% from V = 0)\n", A0, cabs(Fe),
           100 * (A0 / cabs(Fe) - 1), A1, 100 * (A1 / A0 - 1));
    assert_true(fabs(A0 - cabs(Fe)) <= 0.04 * cabs(Fe));
    assert_true(fabs(A1 - A0) <= 0.03 * A0);
    wr_system_destroy(se);
    wr_subsys_destroy(&ex[0]);
    wr_subsys_destroy(&ex[1]);
    wr_moving_green_destroy(g);
    free(f0);
    free(f1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bay_receptances_are_point_transfer_and_symmetric),
        cmocka_unit_test(fitted_bay_model_matches_method_b_across_the_bay),
        cmocka_unit_test(zero_speed_reproduces_fixed_positions),
        cmocka_unit_test(quasi_static_limit_follows_static_receptance),
        cmocka_unit_test(sleeper_passing_force_grows_with_speed),
        cmocka_unit_test(continuous_track_moving_equals_fixed),
        cmocka_unit_test(sleeper_passing_extracts_harmonics),
        cmocka_unit_test(green_function_on_continuous_track),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
