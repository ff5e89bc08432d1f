/*
 * The Floquet-Bloch moving-load receptance and the sleeper-passing harmonic balance
 * (wrsim/periodic.h, src/track/periodic.c). Every check compares with something the solver is
 * not built from: method B and method A receptances, the continuous track's moving-load
 * integral, the quasi-static wheel-inertia relation, published values; the tolerance and the
 * measured value are stated at each check. Table 1 discrete track (d = 0.6 m), rigid 600 kg
 * wheel, Hertz constant of Table 1 linearised at the static load.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wrsim.h"

#define TWO_PI 6.283185307179586476925286766559
#define D_M 0.6     /* Table 1 sleeper spacing */
#define M_W 600.0   /* wheel mass, kg */
#define W_50K 50e3  /* static load, N */
#define J CMPLX(0.0, 1.0) /* the imaginary unit as a double complex */

static double rel(double complex a, double complex b) { return cabs(a - b) / cabs(b); }

/* Tangent stiffness of the Table 1 Hertz contact at load_N (N/m). */
static double hertz_Kt(double load_N)
{
    wr_contact hz;
    double u0, Kt;
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL), WR_OK);
    assert_int_equal(wr_contact_static(&hz, load_N, &u0, &Kt, NULL), WR_OK);
    return Kt;
}

/* One wheel (600 kg, W, Hertz K_t(W)) at x0 = 0: F_N (H + 1 values). */
static void one_wheel(const wr_track_discrete *td, double V, double W, const wr_periodic_params *p,
                      double complex *F, wr_periodic_stats *st)
{
    double x0 = 0.0, M = M_W, K = hertz_Kt(W);
    wr_error e = {0};
    int rc = wr_periodic_sleeper_passing(td, 1, &x0, &M, &W, &K, V, p, F, st, &e);
    if (rc) fprintf(stderr, "%s\n", e.msg);
    assert_int_equal(rc, WR_OK);
}

/* Partial sum sum_{|n| <= n_max} Q_n e^{i 2 pi n s/d}: the moving receptance at bay offset s. */
static double complex q_sum(const double complex *Q, int n_max, double s)
{
    double complex sum = 0.0;
    for (int n = -n_max; n <= n_max; n++) sum += Q[n + n_max] * cexp(J * TWO_PI * n * s / D_M);
    return sum;
}

/* 1. At V -> 0 the moving receptance is method B's transfer receptance
 * alpha(x_R + s <- x_F + s; omega) for every bay offset s. V = 1e-6 m/s, 300 Hz, point
 * (x = 0.1 m) and transfer (0.05 m -> 1.42 m, and back). (a) The coefficients Q_0, Q_+-1,
 * Q_+-2 against the DFT over 256 offsets of method B: |Q_n - DFT_n| / |Q_0| measured
 * <= 1.3e-6, tolerance 1e-5. The DFT aliases the n^-2 coefficients (Q_n decays like n^-2 on
 * the Timoshenko rail: the deflection has a kink at the force); relative to each coefficient
 * the difference is 9e-6 (Q_1) and 6e-5 (Q_2) here and falls 16x per 4x offsets, to 5e-8 and
 * 3.5e-7 at 4096 (measured once; too slow for the suite). (b) The partial sum over |n| <= 48
 * against method B at s = 0, 0.15, 0.3, 0.45 m, truncated: measured <= 3.3e-5 (3.2e-4 at
 * |n| <= 32, falling like 1/n_max); tolerance 4e-4; also for the reversed transfer (negative
 * separation). Euler-Bernoulli (Q_n ~ n^-4), (b) only: measured 1.4e-8, tolerance 1e-5. */
static void moving_receptance_tends_to_method_b_at_low_speed(void **state)
{
    (void)state;
    enum { NM = 48, NT = 256 };
    const double xs[3][2] = {{0.1, 0.1}, {0.05, 1.42}, {1.42, 0.05}}; /* force, response */
    static double complex a[NT];
    for (int beam = 0; beam < 2; beam++) {
        wr_track_discrete td;
        wr_track_discrete_default(&td);
        if (beam) td.rail.beam = WR_BEAM_EULER_BERNOULLI;
        const double tol_c = 1e-5, tol_s = beam ? 1e-5 : 4e-4;
        double worst_c = 0.0, worst_s = 0.0;
        for (int c = 0; c < 3; c++) {
            /* the DFT (NT method B calls) for the point and one transfer; the reversed transfer
             * (negative separation) and the other beam at the four offsets only */
            const int dft = beam == 0 && c < 2, step = dft ? 1 : NT / 4;
            double complex Q[2 * NM + 1];
            wr_error e = {0};
            int rc = wr_periodic_receptance(&td, 1e-6, xs[c][0], xs[c][1], 300.0, NM, NULL, Q, &e);
            if (rc) fprintf(stderr, "%s\n", e.msg);
            assert_int_equal(rc, WR_OK);
            for (int k = 0; k < NT; k += step) {
                double s = D_M * k / NT;
                if (c == 0)
                    assert_int_equal(wr_track_discrete_receptance(&td, xs[c][0] + s, 300.0, &a[k],
                                                                  NULL, NULL), WR_OK);
                else
                    assert_int_equal(wr_track_discrete_transfer(&td, xs[c][0] + s, xs[c][1] + s,
                                                                300.0, &a[k], NULL, NULL), WR_OK);
            }
            for (int n = -2; n <= 2 && dft; n++) {
                double complex sum = 0.0;
                for (int k = 0; k < NT; k++) sum += a[k] * cexp(-J * TWO_PI * n * k / NT) / NT;
                double r = cabs(Q[NM + n] - sum) / cabs(Q[NM]);
                worst_c = fmax(worst_c, r);
                assert_true(r <= tol_c);
            }
            for (int k = 0; k < NT; k += NT / 4) {
                double r = rel(q_sum(Q, NM, D_M * k / NT), a[k]);
                worst_s = fmax(worst_s, r);
                assert_true(r <= tol_s);
            }
        }
        if (beam == 0)
            printf("V -> 0 against method B (Timoshenko): coefficients %.2e (tolerance %.0e), "
                   "sums %.2e (tolerance %.0e)\n", worst_c, tol_c, worst_s, tol_s);
        else
            printf("V -> 0 against method B (Euler-Bernoulli): sums %.2e (tolerance %.0e)\n",
                   worst_s, tol_s);
    }
}

/* The continuous track's moving-load receptance (1/2pi) int dk 1/(D(k; w) + s(w)),
 * w = omega - k V, by brute force (4-point Gauss-Legendre on panels of 0.005 /m over
 * |k| <= 3000 /m, breakpoint at w = 0, A/k^2 tails): the textbook moving-load integral,
 * hysteretic elements conjugated for w < 0. */
static double complex cont_integrand(const wr_rail *R, const wr_foundation *fd, double V,
                                     double om, double k)
{
    double w = om - k * V;
    double complex EI = R->E_Pa * (1.0 + J * R->eta) * R->I_m4;
    double complex kGA = R->kappa * R->G_Pa * (1.0 + J * R->eta) * R->A_m2;
    double complex s = wr_foundation_stiffness(fd, fabs(w) / TWO_PI);
    if (w < 0.0) EI = conj(EI), kGA = conj(kGA), s = conj(s);
    double rhoA = R->rho_kg_m3 * R->A_m2, rhoI = R->rho_kg_m3 * R->I_m4;
    double complex D =
        kGA * k * k * (EI * k * k - rhoI * w * w) / (EI * k * k + kGA - rhoI * w * w) -
        rhoA * w * w;
    return 1.0 / (D + s);
}

static double complex continuous_moving(double V, double f_Hz)
{
    wr_rail R;
    wr_foundation fd;
    wr_rail_default(&R);
    wr_foundation_default(&fd);
    const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                          0.8611363115940526};
    const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                          0.3478548451374538};
    const double Kc = 3000.0, h = 0.005, om = TWO_PI * f_Hz, ks = om / V;
    double complex sum = 0.0;
    for (long i = 0; i < (long)(2 * Kc / h); i++) {
        double a = -Kc + h * (double)i, b = a + h;
        double lo[2] = {a, ks}, hi[2] = {ks, b};
        int np = ks > a && ks < b ? 2 : 1;
        if (np == 1) hi[0] = b;
        for (int p = 0; p < np; p++) {
            double c = 0.5 * (lo[p] + hi[p]), r = 0.5 * (hi[p] - lo[p]);
            for (int q = 0; q < 4; q++)
                sum += r * gw[q] * cont_integrand(&R, &fd, V, om, c + r * gx[q]);
        }
    }
    sum += Kc * (cont_integrand(&R, &fd, V, om, Kc) + cont_integrand(&R, &fd, V, om, -Kc));
    return sum / TWO_PI;
}

/* 2. At speed: as d -> 0 with per-sleeper = per-metre x d, the bay mean Q_0 of the discrete
 * track tends to the continuous track's moving-load receptance. V = 40 m/s, 200 Hz and 0 Hz
 * (the moving static load). Measured: the difference falls 4x per halving of d (1.5e-2,
 * 3.6e-3, 8.8e-4, 2.2e-4 at d = 0.3 .. 0.0375 m, 200 Hz), 2.2e-4 and 4.0e-5 at d = 0.0375 m;
 * tolerance 5e-4. The check discriminates: the same integral at V -> 0 differs from the
 * V = 40 m/s one by 1.5 % at 200 Hz (asserted > 1 %). */
static void moving_receptance_tends_to_continuous_track_at_speed(void **state)
{
    (void)state;
    wr_foundation fd;
    wr_foundation_default(&fd);
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    td.d_m = 0.0375;
    assert_int_equal(wr_support_from_foundation(&fd, td.d_m, &td.support, NULL), WR_OK);
    const double f[2] = {200.0, 0.0};
    for (int k = 0; k < 2; k++) {
        double complex ref = continuous_moving(40.0, f[k]), Q;
        assert_int_equal(wr_periodic_receptance(&td, 40.0, 0.0, 0.0, f[k], 0, NULL, &Q, NULL),
                         WR_OK);
        printf("continuous limit at 40 m/s, %g Hz: %.6e%+.6ei against %.6e%+.6ei (%.2e)\n", f[k],
               creal(Q), cimag(Q), creal(ref), cimag(ref), rel(Q, ref));
        assert_true(rel(Q, ref) <= 5e-4);
    }
    double complex slow = continuous_moving(1e-6, 200.0), fast = continuous_moving(40.0, 200.0);
    assert_true(rel(fast, slow) > 1e-2);
}

/* Fourier coefficient n of the static point receptance Re alpha(xi) over the bay: method B at
 * 0.3 Hz (static to 5e-6: method A at 0.01 Hz agrees), 256 positions (aliasing of the n^-2
 * coefficients ~ 3e-5 of c_1). */
static double complex static_coefficient(const wr_track_discrete *td, int n)
{
    enum { NT = 256 };
    double complex c = 0.0;
    for (int k = 0; k < NT; k++) {
        double complex a;
        assert_int_equal(wr_track_discrete_receptance(td, D_M * k / NT, 0.3, &a, NULL, NULL),
                         WR_OK);
        c += creal(a) * cexp(-J * TWO_PI * n * k / NT) / NT;
    }
    return c;
}

/* 3. Quasi-static limit (V = 0.05 m/s). A rigid wheel under a dead load W cannot follow the
 * bay-periodic rail deflection W alpha(xi(t)) without accelerating: f - W = -M z'' with
 * z = (alpha(xi(t)) + 1/K) f, so to first order F_m = M (m Omega)^2 W q_m, q_m the Fourier
 * coefficients of the moving quasi-static receptance (the harmonic balance's
 * (alpha_W + 1/K + q_0) F_m = -q_m W with alpha_W = -1/(M w^2) -> -inf; the correction
 * M w^2 (1/K + q_0) is 1e-6 here). (The relation f = W/(1 + K(alpha - mean)) holds for a wheel
 * whose axle height is held, not for a free mass under a dead load.) Re q_m equals the
 * coefficient of Re alpha_static: measured 3.2e-5 (m = 1), 1.7e-4 (m = 2), tolerance 1e-3.
 * The amplitude 2|F_1| is 1.3 % above 2 M Omega^2 W |c_1(Re alpha)| (tolerance 2 %): q_m has
 * an imaginary part from the hysteretic lag (test 4) which the static real part lacks. */
static void quasi_static_force_is_wheel_inertia_times_receptance_variation(void **state)
{
    (void)state;
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    wr_periodic_params p;
    wr_periodic_params_default(&p);
    double complex F[9];
    const double V = 0.05, Om = TWO_PI * V / D_M;
    one_wheel(&td, V, W_50K, &p, F, NULL);
    for (int m = 1; m <= 2; m++) {
        double complex q = F[m] / (M_W * m * m * Om * Om * W_50K), c = static_coefficient(&td, m);
        double r = fabs(creal(q) - creal(c)) / cabs(c);
        printf("quasi-static m = %d: F/(M w^2 W) = %.6e%+.6ei, Re alpha_static coefficient "
               "%.6e (%.1e)\n", m, creal(q), cimag(q), creal(c), r);
        assert_true(r <= 1e-3);
        if (m == 1) {
            double amp = wr_periodic_amplitude_N(F, 8, 0, 1);
            double qs = 2.0 * M_W * Om * Om * W_50K * cabs(c);
            printf("quasi-static amplitude %.6e N against %.6e N (%+.2f %%)\n", amp, qs,
                   100.0 * (amp / qs - 1.0));
            assert_true(fabs(amp / qs - 1.0) <= 0.02);
        }
    }
}

/* 4. The hysteretic lag. A loss factor gives k(1 + i eta sgn w): rate-independent, so a load
 * crawling at V -> 0 still sees Im alpha, through the Hilbert transform of the moving load:
 *   q(xi) = Re alpha(xi <- xi) + (1/pi) PV int Im alpha(xi <- x')/(x' - xi) dx'
 * (components e^{i kappa x} with kappa < 0 have w > 0 and alpha, those with kappa > 0 have
 * conj alpha; the transform of -sgn kappa is -i/(pi y)). Its second term is odd in xi (the
 * mirror symmetry of the bay), so it is the sine series -2 sum_n Im q_n sin(2 pi n xi/d) of
 * the moving receptance at h = 0. Reference: method A (101 supports) at 0.01 Hz, the
 * principal value folded to int_0^L [f(xi + y) - f(xi - y)]/y dy, L = 9 m (the static
 * influence decays like e^{-1.3 y}), 8-point Gauss-Legendre between the supports' kinks
 * (method B at 0.3 Hz gives the same to 3e-6). xi = 0.15 m: measured 2.6743e-11 m/N against
 * 2.6748e-11 (1.8e-4 at |n| <= 32, 8e-5 at 48: the sine series' truncation), tolerance 1 %.
 * This checks the conjugation at negative frequencies: without it the h = 0 receptance would
 * not even be real (Q_{-n} = conj Q_n, checked to 1e-8 of Q_0). */
static void hysteretic_lag_is_hilbert_transform_of_static_receptance(void **state)
{
    (void)state;
    enum { NM = 32, NH = 50 };
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    double complex Q[2 * NM + 1];
    const double xi = 0.15, L = 9.0;
    assert_int_equal(wr_periodic_receptance(&td, 0.05, 0.0, 0.0, 0.0, NM, NULL, Q, NULL), WR_OK);
    double odd = 0.0, imag_max = 0.0;
    for (int n = 1; n <= NM; n++) odd += -2.0 * cimag(Q[NM + n]) * sin(TWO_PI * n * xi / D_M);
    for (int n = -NM; n <= NM; n++) /* a real q(t): Q_{-n} = conj Q_n */
        imag_max = fmax(imag_max, cabs(Q[NM - n] - conj(Q[NM + n])) / cabs(Q[NM]));
    assert_true(imag_max <= 1e-8);

    double xs[2 * NH + 1];
    wr_finite_track_params fp = {0};
    wr_finite_track *ft = NULL;
    fp.rail = td.rail;
    fp.n_supports = 2 * NH + 1;
    fp.x_m = xs;
    fp.support = td.support;
    assert_int_equal(wr_finite_track_regular(NH, D_M, xs, NULL), WR_OK);
    assert_int_equal(wr_finite_track_create(&fp, &ft, NULL), WR_OK);
    const double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                          -0.1834346424956498, 0.1834346424956498, 0.5255324099163290,
                          0.7966664774136267, 0.9602898564975363};
    const double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                          0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                          0.2223810344533745, 0.1012285362903763};
    double bp[64];
    int nb = 0;
    bp[nb++] = 0.0;
    for (int n = -20; n <= 20; n++) { /* kinks where xi +- y is a support */
        double y = fabs(n * D_M - xi);
        if (y > 0.0 && y < L) bp[nb++] = y;
    }
    bp[nb++] = L;
    for (int i = 0; i < nb; i++)
        for (int j = i + 1; j < nb; j++)
            if (bp[j] < bp[i]) {
                double t = bp[i];
                bp[i] = bp[j];
                bp[j] = t;
            }
    double pv = 0.0;
    for (int k = 0; k + 1 < nb; k++) {
        double a = bp[k], b = bp[k + 1];
        for (int q = 0; q < 8; q++) {
            double y = 0.5 * (a + b) + 0.5 * (b - a) * gx[q];
            double complex ap, am;
            assert_int_equal(wr_finite_track_receptance(ft, xi, xi + y, 0.01, &ap, NULL), WR_OK);
            assert_int_equal(wr_finite_track_receptance(ft, xi, xi - y, 0.01, &am, NULL), WR_OK);
            pv += 0.5 * (b - a) * gw[q] * (cimag(ap) - cimag(am)) / y;
        }
    }
    pv /= M_PI;
    wr_finite_track_destroy(ft);
    printf("hysteretic lag at xi = %g m: odd part %.6e m/N, Hilbert transform of Im alpha "
           "%.6e m/N (%.1e)\n", xi, odd, pv, fabs(odd / pv - 1.0));
    assert_true(fabs(odd / pv - 1.0) <= 1e-2);
}

/* 5. Convergence at 20 and 40 m/s, 50 kN: harmonics 1-3 with H = 8 against H = 12, and with
 * rel_tol 1e-6 against 1e-8, agree to 1e-3 relative (measured: H 5.7e-4 worst, at 20 m/s
 * h = 3 (the Q_n ~ n^-2 coupling converges slowly); rel_tol 1e-13: the |K15 - G7| error
 * estimate is pessimistic, the K15 sums are converged far below rel_tol). The balance's solution
 * has F_{-h} = conj F_h without it being imposed: defect <= 1e-10 (measured ~1e-14). The
 * thread count changes nothing (bit for bit). */
static void harmonics_converge_in_truncation_and_tolerance(void **state)
{
    (void)state;
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    const double V[2] = {20.0, 40.0};
    for (int k = 0; k < 2; k++) {
        wr_periodic_params p8, p12, pt;
        wr_periodic_params_default(&p8);
        p12 = pt = p8;
        p12.n_harmonics = 12;
        pt.rel_tol = 1e-8;
        double complex F8[9], F12[13], Ft[9];
        wr_periodic_stats st;
        one_wheel(&td, V[k], W_50K, &p8, F8, &st);
        assert_true(st.symmetry_defect <= 1e-10);
        assert_true(st.quad_rel_err <= p8.rel_tol);
        one_wheel(&td, V[k], W_50K, &p12, F12, NULL);
        one_wheel(&td, V[k], W_50K, &pt, Ft, NULL);
        for (int h = 1; h <= 3; h++) {
            double rH = rel(F8[h], F12[h]), rt = rel(F8[h], Ft[h]);
            printf("V = %g m/s h = %d: %.4f N; H 8 -> 12: %.1e, rel_tol 1e-6 -> 1e-8: %.1e\n",
                   V[k], h, 2.0 * cabs(F8[h]), rH, rt);
            assert_true(rH <= 1e-3);
            assert_true(rt <= 1e-3);
        }
        if (k == 0) {
            double complex F1[9];
            assert_int_equal(wr_set_num_threads(1, NULL), WR_OK);
            one_wheel(&td, V[k], W_50K, &p8, F1, NULL);
            assert_int_equal(wr_set_num_threads(0, NULL), WR_OK);
            assert_memory_equal(F1, F8, sizeof F8);
        }
    }
}

/* 6. Published values: rigid 600 kg wheel, 50 kN, Table 1 Hertz constant linearised at 50 kN
 * (K_t = 1.140e9 N/m), no roughness, Table 1 discrete track. An independent Floquet-Bloch
 * harmonic-balance study (cross-checked by a Newmark FE run to 0.05 %) gives a first
 * sleeper-passing harmonic of about 60 N at 10 m/s and about 280 N at 20 m/s. Measured 59.52 N
 * (-0.8 %) and 280.11 N (+0.04 %). Tolerance 2 %: the references are quoted to two or three
 * figures ("about 60 N" spans 59.5-60.5 N), and this solver's own truncation and quadrature
 * errors are below 1e-3 (test 5). */
static void first_harmonic_matches_published_values(void **state)
{
    (void)state;
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    const double V[2] = {10.0, 20.0}, ref[2] = {60.0, 280.0};
    for (int k = 0; k < 2; k++) {
        double complex F[9];
        one_wheel(&td, V[k], W_50K, NULL, F, NULL);
        double a = wr_periodic_amplitude_N(F, 8, 0, 1);
        printf("V = %g m/s: first harmonic %.3f N (reference about %.0f N, %+.2f %%)\n", V[k], a,
               ref[k], 100.0 * (a / ref[k] - 1.0));
        assert_true(fabs(a / ref[k] - 1.0) <= 0.02);
    }
}

/* Two wheels (600 kg, 50 kN each) at x0 = 0 and sep: F (2 x 9). */
static void two_wheels(const wr_track_discrete *td, double V, double sep, double complex *F)
{
    double x0[2] = {0.0, sep}, M[2] = {M_W, M_W}, W[2] = {W_50K, W_50K};
    double K[2] = {hertz_Kt(W_50K), hertz_Kt(W_50K)};
    wr_error e = {0};
    int rc = wr_periodic_sleeper_passing(td, 2, x0, M, W, K, V, NULL, F, NULL, &e);
    if (rc) fprintf(stderr, "%s\n", e.msg);
    assert_int_equal(rc, WR_OK);
}

/* 7. Two wheels. (a) 60 m apart (100 bays), 20 m/s: each has the one-wheel harmonics 1-3 to
 * 1e-3 (measured 3e-5: the hysteretic model couples far wheels weakly, ~1/distance, not
 * exponentially). (b) 60.1 m apart: |F| equal to 1e-3 and wheel 2 leads by the delay,
 * arg(F_2,h / F_1,h) = h Omega (x_2 - x_1)/V mod 2 pi to 1e-3 rad. (c) 2.4 m (4 bays) on a
 * viscously damped track (eta = 0, pads 1.4e5 N s/m, ballast 8e4 N s/m, rail 100 N s/m^2) at
 * V = 0.05 m/s: the pair is mirror-symmetric, leading and trailing amplitudes equal to 1e-4
 * (measured 3e-6). (d) The same on the hysteretic Table 1 track: the rate-independent lag
 * (test 4) breaks the fore-aft symmetry even at V -> 0: the leading wheel's (x = 2.4 m, ahead
 * in the direction of travel) harmonics are 2.1-3.0 % below the trailing one's (asserted:
 * more than 1 %). */
static void two_wheels_far_apart_and_whole_bays(void **state)
{
    (void)state;
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    const double V = 20.0, Om = TWO_PI * V / D_M;
    double complex F1[9], F2[18];
    one_wheel(&td, V, W_50K, NULL, F1, NULL);
    two_wheels(&td, V, 60.0, F2);
    for (int i = 0; i < 2; i++)
        for (int h = 1; h <= 3; h++) assert_true(rel(F2[i * 9 + h], F1[h]) <= 1e-3);
    two_wheels(&td, V, 60.1, F2);
    for (int h = 1; h <= 3; h++) {
        double dph = carg(F2[9 + h] / F2[h]) - fmod(h * Om * 60.1 / V, TWO_PI);
        dph = remainder(dph, TWO_PI);
        printf("60.1 m, h = %d: |F| %.4f / %.4f N, phase relation off by %.1e rad\n", h,
               cabs(F2[h]), cabs(F2[9 + h]), dph);
        assert_true(fabs(cabs(F2[9 + h]) / cabs(F2[h]) - 1.0) <= 1e-3);
        assert_true(fabs(dph) <= 1e-3);
    }
    wr_track_discrete vt = td;
    vt.rail.eta = 0.0;
    vt.rail.c_N_s_m2 = 100.0;
    vt.support.eta_pad = vt.support.eta_ballast = 0.0;
    vt.support.C_pad_N_s_m = 1.4e5;
    vt.support.C_ballast_N_s_m = 8e4;
    for (int t = 0; t < 2; t++) {
        two_wheels(t ? &td : &vt, 0.05, 2.4, F2);
        for (int h = 1; h <= 3; h++) {
            double ratio = cabs(F2[9 + h]) / cabs(F2[h]);
            printf("2.4 m, V = 0.05 m/s, %s track, h = %d: leading/trailing %.6f\n",
                   t ? "hysteretic" : "viscous", h, ratio);
            if (t == 0)
                assert_true(fabs(ratio - 1.0) <= 1e-4);
            else
                assert_true(fabs(ratio - 1.0) > 1e-2);
        }
    }
}

/* 8. Bad input is refused with WR_EINVAL naming the parameter, its value and its unit. */
static void bad_input_is_refused_naming_the_parameter(void **state)
{
    (void)state;
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    double x0[2] = {0.0, 2.5}, M[2] = {M_W, M_W}, W[2] = {W_50K, W_50K}, K[2] = {1.14e9, 1.14e9};
    double complex F[2 * 33], Q[3];
    wr_periodic_params p;
    wr_error e;
#define SP(tdp, n, v, pp) wr_periodic_sleeper_passing(tdp, n, x0, M, W, K, v, pp, F, NULL, &e)
#define REFUSED(call, text)                                                                        \
    do {                                                                                           \
        memset(&e, 0, sizeof e);                                                                   \
        assert_int_equal((call), WR_EINVAL);                                                       \
        if (!strstr(e.msg, (text))) fprintf(stderr, "message: %s\n", e.msg);                       \
        assert_non_null(strstr(e.msg, (text)));                                                    \
    } while (0)
    REFUSED(SP(&td, 0, 20.0, NULL), "n_wheels = 0");
    REFUSED(SP(&td, 17, 20.0, NULL), "n_wheels = 17");
    REFUSED(SP(&td, 2, 0.0, NULL), "speed_m_s = 0 m/s");
    REFUSED(SP(&td, 2, -3.0, NULL), "speed_m_s = -3 m/s");
    REFUSED(SP(&td, 2, NAN, NULL), "speed_m_s = nan m/s");
    M[1] = -600.0;
    REFUSED(SP(&td, 2, 20.0, NULL), "mass_kg[1] = -600 kg");
    M[1] = M_W;
    W[0] = 0.0;
    REFUSED(SP(&td, 2, 20.0, NULL), "load_N[0] = 0 N");
    W[0] = W_50K;
    K[1] = NAN;
    REFUSED(SP(&td, 2, 20.0, NULL), "K_contact_N_m[1] = nan N/m");
    K[1] = 1.14e9;
    x0[1] = INFINITY;
    REFUSED(SP(&td, 2, 20.0, NULL), "x0_m[1] = inf m");
    x0[1] = 2.5;
    wr_periodic_params_default(&p);
    p.n_harmonics = 0;
    REFUSED(SP(&td, 2, 20.0, &p), "n_harmonics = 0");
    p.n_harmonics = 33;
    REFUSED(SP(&td, 2, 20.0, &p), "n_harmonics = 33");
    wr_periodic_params_default(&p);
    p.rel_tol = 0.0;
    REFUSED(SP(&td, 2, 20.0, &p), "rel_tol = 0");
    REFUSED(wr_periodic_sleeper_passing(&td, 2, NULL, M, W, K, 20.0, NULL, F, NULL, &e), "x0_m");
    REFUSED(wr_periodic_sleeper_passing(&td, 2, x0, M, W, K, 20.0, NULL, NULL, NULL, &e), "F_N");
    wr_track_discrete bad = td;
    bad.d_m = -0.6;
    REFUSED(SP(&bad, 2, 20.0, NULL), "d_m = -0.6 m");
    REFUSED(wr_periodic_receptance(&td, 20.0, 0.0, 0.0, NAN, 1, NULL, Q, &e), "f_Hz = nan Hz");
    REFUSED(wr_periodic_receptance(&td, 20.0, 0.0, 0.0, 10.0, -1, NULL, Q, &e), "n_max = -1");
    REFUSED(wr_periodic_receptance(&td, 0.0, 0.0, 0.0, 10.0, 1, NULL, Q, &e), "speed_m_s = 0 m/s");
#undef REFUSED
#undef SP
    /* the amplitude helper: NAN out of range, 2|F| and W in range */
    F[0] = W_50K;
    F[1] = 3.0 + 4.0 * J;
    assert_true(isnan(wr_periodic_amplitude_N(F, 8, 0, 9)));
    assert_true(isnan(wr_periodic_amplitude_N(NULL, 8, 0, 1)));
    assert_true(wr_periodic_amplitude_N(F, 8, 0, 1) == 10.0);
    assert_true(wr_periodic_amplitude_N(F, 8, 0, 0) == W_50K);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(moving_receptance_tends_to_method_b_at_low_speed),
        cmocka_unit_test(moving_receptance_tends_to_continuous_track_at_speed),
        cmocka_unit_test(quasi_static_force_is_wheel_inertia_times_receptance_variation),
        cmocka_unit_test(hysteretic_lag_is_hilbert_transform_of_static_receptance),
        cmocka_unit_test(harmonics_converge_in_truncation_and_tolerance),
        cmocka_unit_test(first_harmonic_matches_published_values),
        cmocka_unit_test(two_wheels_far_apart_and_whole_bays),
        cmocka_unit_test(bad_input_is_refused_naming_the_parameter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
