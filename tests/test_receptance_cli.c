/*
 * `wrsim receptance` against closed forms derived here (issue 9).
 *
 * 1. `--wheel`: the wheel receptance alpha_W = -1/(M_w omega^2) of a rigid wheel, to the 9
 *    digits printed; with radial modes (--wheel-modes) each adds 1/(m_n (w_n^2 - w^2 +
 *    2 i zeta_n w_n w)); with a primary suspension (k_s, c_s) and a bogie M_b the rigid part is
 *    1/D, D = -M_w w^2 + Z_s (-M_b w^2)/(Z_s - M_b w^2), Z_s = k_s + i w c_s (issue 9, sec. 4).
 *    Tolerance 1e-7 relative to |alpha_W| (9 printed digits, cancellation near a mode).
 *
 * 2. `--transfer X` on the continuous Timoshenko track (TM 852 Table 1, two-layer
 * foundation) against a closed form derived here independently of src/track/rail.c.
 *
 * Second method: the Timoshenko rail on a foundation of stiffness s(omega) per metre,
 *   -rhoA w omega^2 - kGA (w'' - phi') + s w = F delta(x),
 *   -rhoI phi omega^2 - EI phi'' - kGA (w' - phi) = 0,
 * EI = E(1 + i eta_r) I, kGA = kappa G(1 + i eta_r) A, e^{+i omega t}, w downward. For x > 0,
 * w = sum_j A_j e^{-i k_j x} with Im k_j < 0 and phi = P_j w, P_j = i kGA k_j / (rhoI omega^2 -
 * EI k_j^2 - kGA); the wavenumbers solve, in K = k^2,
 *   -kGA EI K^2 + (kGA rhoI omega^2 - EI D) K + D (rhoI omega^2 - kGA) = 0,  D = s - rhoA omega^2.
 * w is even and phi odd, so the force enters as two conditions at x = 0+:
 *   phi(0) = sum_j A_j P_j = 0,   kGA w'(0+) = -F/2  ->  sum_j A_j (-i k_j) = -F / (2 kGA),
 * a 2x2 linear system for A_1, A_2 (rail.c instead evaluates the contour-integral formula of
 * model.md 2.4). The foundation: a pad k_p(1 + i eta_p) in series with (a ballast spring
 * k_b(1 + i eta_b) minus the sleeper mass m_s omega^2), per metre (model.md 2.1), from the
 * Table 1 values of wr_track_continuous_default.
 *
 * Tolerance: relative 1e-6 of |alpha| (the CLI prints 9 significant digits; the two closed forms
 * differ only in rounding).
 */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "wrsim/track.h"

#define J CMPLX(0.0, 1.0)

static double complex closed_form(const wr_track_continuous *tc, double x_m, double f_Hz)
{
    const wr_rail *r = &tc->rail;
    const wr_foundation *fd = &tc->foundation;
    double w = 2 * M_PI * f_Hz;
    double complex EI = r->E_Pa * (1 + J * r->eta) * r->I_m4;
    double complex kGA = r->kappa * r->G_Pa * (1 + J * r->eta) * r->A_m2;
    double rhoA = r->rho_kg_m3 * r->A_m2, rhoI = r->rho_kg_m3 * r->I_m4;
    double complex kp = fd->k_pad_N_m2 * (1 + J * fd->eta_pad);
    double complex kb = fd->k_ballast_N_m2 * (1 + J * fd->eta_ballast) - fd->m_sleeper_kg_m * w * w;
    double complex s = kp * kb / (kp + kb);
    double complex D = s - rhoA * w * w;
    double complex a = -kGA * EI, b = kGA * rhoI * w * w - EI * D, c = D * (rhoI * w * w - kGA);
    double complex disc = csqrt(b * b - 4 * a * c), K[2] = {(-b + disc) / (2 * a), (-b - disc) / (2 * a)};
    double complex k[2], P[2];
    for (int j = 0; j < 2; j++) {
        k[j] = csqrt(K[j]);
        if (cimag(k[j]) > 0) k[j] = -k[j];
        P[j] = J * kGA * k[j] / (rhoI * w * w - EI * K[j] - kGA);
    }
    /* [P1 P2; -i k1 -i k2] [A1; A2] = [0; -1/(2 kGA)] for F = 1 N (Cramer) */
    double complex det = P[0] * (-J * k[1]) - P[1] * (-J * k[0]);
    double complex rhs = -1.0 / (2 * kGA);
    double complex A1 = -P[1] * rhs / det, A2 = P[0] * rhs / det;
    double ax = fabs(x_m);
    return A1 * cexp(-J * k[0] * ax) + A2 * cexp(-J * k[1] * ax);
}

/* Runs `wrsim receptance ARGS`; reads the rows f_Hz,re,im,... into f[], a[] (at most max). */
static int run_cli(const char *args, double *f, double complex *a, int max)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s receptance %s", WRSIM_CLI, args);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    char line[512];
    int n = 0;
    assert_non_null(fgets(line, sizeof line, p));
    assert_string_equal(line, "f_Hz,re_m_N,im_m_N,mag_m_N,phase_deg\n");
    while (n < max && fgets(line, sizeof line, p)) {
        double re, im;
        assert_int_equal(sscanf(line, "%lf,%lf,%lf", &f[n], &re, &im), 3);
        a[n++] = re + J * im;
    }
    assert_int_equal(pclose(p), 0);
    return n;
}

static void transfer_matches_independent_closed_form(void **state)
{
    (void)state;
    wr_track_continuous tc;
    wr_track_continuous_default(&tc);
    const double X[] = {0.0, 0.6, 2.5, -2.5, 10.0};
    const char *freqs = "30,100,300,1000,3000,8000";
    double worst = 0;
    for (size_t i = 0; i < sizeof X / sizeof X[0]; i++) {
        char args[256];
        snprintf(args, sizeof args, "--track continuous --freqs %s --transfer %g", freqs, X[i]);
        double f[16];
        double complex a[16];
        int n = run_cli(args, f, a, 16);
        assert_int_equal(n, 6);
        for (int j = 0; j < n; j++) {
            double complex ref = closed_form(&tc, X[i], f[j]);
            double rel = cabs(a[j] - ref) / cabs(ref);
            if (rel > worst) worst = rel;
            if (rel > 1e-6)
                fail_msg("X = %g m, f = %g Hz: CLI %.8e%+.8ei, closed form %.8e%+.8ei (rel %.2e)",
                         X[i], f[j], creal(a[j]), cimag(a[j]), creal(ref), cimag(ref), rel);
        }
    }
    print_message("continuous transfer, CLI vs independent closed form: worst rel %.2e\n", worst);
}

/* The same closed form with the Table 1 values changed through the CLI (a one-layer pad, a
 * stiffer pad): the option reaches the transfer path. */
static void transfer_follows_track_options(void **state)
{
    (void)state;
    wr_track_continuous tc;
    wr_track_continuous_default(&tc);
    tc.foundation.k_pad_N_m2 = 7e8;
    tc.foundation.m_sleeper_kg_m = 200;
    double f[8];
    double complex a[8];
    int n = run_cli("--track continuous --freqs 200,1500 --transfer 1.8 --pad-stiffness 7e8 --sleeper-mass 200", f,
                    a, 8);
    assert_int_equal(n, 2);
    for (int j = 0; j < n; j++) {
        double complex ref = closed_form(&tc, 1.8, f[j]);
        assert_true(cabs(a[j] - ref) <= 1e-6 * cabs(ref));
    }
}

/* A rigid wheel: alpha_W = -1/(M_w omega^2), real and negative (mass-like), for the default
 * 600 kg and a given mass, on a list and on the log grid. */
static void rigid_wheel_is_a_mass(void **state)
{
    (void)state;
    const struct {
        const char *args;
        double M;
        int n;
    } cases[] = {{"--wheel --freqs 10,100,1kHz,5000", 600.0, 4},
                 {"--wheel --wheel-mass 437.5 --points 7 --fmin 20 --fmax 20000", 437.5, 7}};
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        double f[16];
        double complex a[16];
        int n = run_cli(cases[c].args, f, a, 16);
        assert_int_equal(n, cases[c].n);
        for (int j = 0; j < n; j++) {
            double w = 2 * M_PI * f[j], ref = -1.0 / (cases[c].M * w * w);
            if (fabs(creal(a[j]) - ref) > 1e-8 * fabs(ref) || cimag(a[j]) != 0.0)
                fail_msg("%s: f = %g Hz: %.8e%+.8ei, expected %.8e", cases[c].args, f[j],
                         creal(a[j]), cimag(a[j]), ref);
        }
    }
}

/* Two radial modes (one near 1 kHz) and a suspension with a bogie, against the closed form. */
static void modal_wheel_on_a_suspension_matches_closed_form(void **state)
{
    (void)state;
    char path[] = "/tmp/wrsim_modes_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    assert_non_null(fp);
    fprintf(fp, "f_Hz,modal_mass_kg,damping_ratio\n1000,100,0.01\n2500,60,0.002\n");
    fclose(fp);
    const double fm[2] = {1000, 2500}, mm[2] = {100, 60}, zm[2] = {0.01, 0.002};
    const struct {
        const char *extra;
        int modes;
        double k, c, Mb;
    } cases[] = {{"", 1, 0, 0, 0},
                 {"--suspension-stiffness 1.2e6 --suspension-damping 1e4 --bogie-mass 1200", 1,
                  1.2e6, 1e4, 1200},
                 {"--wheel-mass 450 --suspension-stiffness 2e6 --bogie-mass 800", 0, 2e6, 0, 800}};
    double worst = 0;
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        char args[512];
        snprintf(args, sizeof args, "--wheel %s%s --freqs 5,20,400,990,1000,1010,2500,8000 %s",
                 cases[c].modes ? "--wheel-modes " : "", cases[c].modes ? path : "",
                 cases[c].extra);
        double M = strstr(cases[c].extra, "--wheel-mass 450") ? 450.0 : 600.0;
        double f[16];
        double complex a[16];
        int n = run_cli(args, f, a, 16);
        assert_int_equal(n, 8);
        for (int j = 0; j < n; j++) {
            double w = 2 * M_PI * f[j];
            double complex D = -M * w * w;
            if (cases[c].Mb > 0) {
                double complex Zs = cases[c].k + J * w * cases[c].c, Zb = -cases[c].Mb * w * w;
                D += Zs * Zb / (Zs + Zb);
            }
            double complex ref = 1.0 / D;
            for (int k = 0; cases[c].modes && k < 2; k++) {
                double wn = 2 * M_PI * fm[k];
                ref += 1.0 / (mm[k] * (wn * wn - w * w + 2 * J * zm[k] * wn * w));
            }
            double rel = cabs(a[j] - ref) / cabs(ref);
            worst = fmax(worst, rel);
            if (rel > 1e-7)
                fail_msg("%s: f = %g Hz: %.8e%+.8ei, closed form %.8e%+.8ei (rel %.2e)", args,
                         f[j], creal(a[j]), cimag(a[j]), creal(ref), cimag(ref), rel);
        }
    }
    unlink(path);
    print_message("wheel receptance, CLI vs closed form: worst rel %.2e\n", worst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rigid_wheel_is_a_mass),
        cmocka_unit_test(modal_wheel_on_a_suspension_matches_closed_form),
        cmocka_unit_test(transfer_matches_independent_closed_form),
        cmocka_unit_test(transfer_follows_track_options),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
