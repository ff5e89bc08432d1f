/*
 * Multibody core tests (wrsim/system.h, docs/multibody.md): the paper's configuration against
 * wr_sim, the generalised stability check and eq. (1), several wheels, the wheel assembly, and
 * transfer receptances. Tolerances are stated (and justified) at each check.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim.h"
#include "sim/sim_internal.h"

typedef struct fixture {
    wr_tf tf;
    wr_ss *ss;
    wr_contact hz, lin;
} fixture;

static fixture FX;

static int setup(void **state)
{
    wr_tf_table2(&FX.tf);
    if (wr_ss_from_tf(&FX.tf, WR_SS_OBSERVABLE, &FX.ss, NULL)) return -1;
    wr_contact_hertz(WR_TABLE1_C_H, &FX.hz, NULL);
    wr_contact_linearise(&FX.hz, 25e3, &FX.lin, NULL);
    *state = &FX;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    wr_ss_destroy(FX.ss);
    return 0;
}

/* A roughness input over a harmonic roughness (h must outlive it). */
static wr_roughness_input harmonic_input(const wr_harmonic_roughness *h)
{
    wr_roughness_input rin = {0};
    rin.fn = wr_roughness_harmonic;
    rin.ctx = h;
    return rin;
}

/* The paper's configuration: subsystem 0 the Table 2 track, 1 a rigid wheel. */
typedef struct paper_sys {
    wr_subsys sub[2];
    wr_system *sys;
} paper_sys;

static void paper_create(paper_sys *ps, const wr_contact *law, const wr_roughness_input *rin)
{
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    assert_int_equal(wr_subsys_track_ss(FX.ss, &ps->sub[0], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &ps->sub[1], NULL), WR_OK);
    wr_system_contact c = {1, 0, 0, 0, *law, rin};
    assert_int_equal(wr_system_create(2, ps->sub, 1, &c, &ps->sys, NULL), WR_OK);
}

static void paper_destroy(paper_sys *ps)
{
    wr_system_destroy(ps->sys);
    wr_subsys_destroy(&ps->sub[0]);
    wr_subsys_destroy(&ps->sub[1]);
}

#define NHIST 8192
typedef struct hist {
    size_t n;
    double f[NHIST];
} hist;

static int sim_rec(void *ctx, const wr_sim_sample *s)
{
    hist *h = ctx;
    if (h->n < NHIST) h->f[h->n++] = s->force_N;
    return 0;
}

static int drv_rec(void *ctx, double t, const double *x, const double *f)
{
    (void)t;
    (void)x;
    hist *h = ctx;
    if (h->n < NHIST) h->f[h->n++] = f[0];
    return 0;
}

/* N = 1 reproduces wr_sim: a bouncing harmonic case (150 um at 200 Hz, loss of contact) for
 * 8192 steps. The generic kernel does wr_sim's generic loop's arithmetic in the same order, so
 * the force histories must be identical (difference exactly 0). The registered fused kernel is
 * wr_sim's fused kernel, so it must equal wr_sim's default run exactly too. */
static void one_wheel_reproduces_wr_sim_force_history_exactly(void **state)
{
    (void)state;
    wr_harmonic_roughness h = {150e-6, 200.0, 0.3};
    wr_roughness_input rin = harmonic_input(&h);
    wr_sim_params sp;
    wr_sim_params_default(&sp);
    static hist hs_gen, hs_fused, hd_gen, hd_fused;
    hs_gen.n = hs_fused.n = hd_gen.n = hd_fused.n = 0;
    wr_track_ops ops;
    wr_track_ops_from_ss(FX.ss, &ops);
    wr_sim *a = NULL, *b = NULL;
    assert_int_equal(wr_sim_create(&sp, &FX.hz, &ops, &rin, &a, NULL), WR_OK);
    assert_int_equal(wr_sim_create(&sp, &FX.hz, &ops, &rin, &b, NULL), WR_OK);
    wr_sim_use_generic_kernel(b, 1);
    assert_int_equal(wr_sim_run(a, NHIST, sim_rec, &hs_fused), WR_OK);
    assert_int_equal(wr_sim_run(b, NHIST, sim_rec, &hs_gen), WR_OK);

    paper_sys ps;
    paper_create(&ps, &FX.hz, &rin);
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    wr_driver *dg = NULL, *df = NULL;
    dp.kernel = WR_KERNEL_GENERIC;
    assert_int_equal(wr_driver_create(ps.sys, &dp, &dg, NULL), WR_OK);
    dp.kernel = WR_KERNEL_AUTO;
    assert_int_equal(wr_driver_create(ps.sys, &dp, &df, NULL), WR_OK);
    assert_string_equal(wr_driver_kernel_name(dg), "generic");
    assert_string_equal(wr_driver_kernel_name(df), "rk4-fused-obs4-hertz");
    assert_int_equal(wr_driver_run(dg, NHIST, drv_rec, &hd_gen), WR_OK);
    assert_int_equal(wr_driver_run(df, NHIST, drv_rec, &hd_fused), WR_OK);
    double dgen = 0, dfus = 0, dcross = 0;
    size_t out = 0;
    for (size_t k = 0; k < NHIST; k++) {
        dgen = fmax(dgen, fabs(hd_gen.f[k] - hs_gen.f[k]));
        dfus = fmax(dfus, fabs(hd_fused.f[k] - hs_fused.f[k]));
        dcross = fmax(dcross, fabs(hd_gen.f[k] - hd_fused.f[k]));
        out += hs_gen.f[k] <= 0.0;
    }
    print_message("N=1 vs wr_sim: generic %.3g N, fused %.3g N; generic vs fused %.3g N; "
                  "%zu steps out of contact\n",
                  dgen, dfus, dcross, out);
    assert_true(out > 100); /* the case is non-linear: contact is lost */
    assert_true(dgen == 0.0);
    assert_true(dfus == 0.0);
    assert_true(dcross < 1e-9 * 25e3); /* fused vs generic: rounding (test_core) */
    const double *x = wr_driver_state(dg);
    double xs[6];
    wr_sim_get_state(b, xs);
    for (int i = 0; i < 6; i++) assert_true(x[i] == xs[i]);
    /* time statistics: the loss-of-contact fraction agrees with the step count to a step */
    wr_contact_stats st;
    wr_sim_stats ss;
    wr_driver_get_stats(dg, 0, &st);
    wr_sim_get_stats(b, &ss);
    assert_true(fabs(st.duration_s - NHIST * sp.dt_s) < 1e-12);
    assert_true(fabs(st.time_out_of_contact_s - (double)ss.steps_out_of_contact * sp.dt_s) <=
                (double)(2 * ss.separations + 2) * sp.dt_s);
    assert_true(st.max_force_N == ss.max_force_N && st.separations == ss.separations);
    wr_driver_destroy(dg);
    wr_driver_destroy(df);
    paper_destroy(&ps);
    wr_sim_destroy(a);
    wr_sim_destroy(b);
}

/* The generalised RK4 check sees the same largest eigenvalue as wr_sim's 6-state check: wr_sim
 * accepts dt just below 2.5/|lambda| and refuses just above, and so does the system. */
static void stability_check_matches_wr_sim_for_one_wheel(void **state)
{
    (void)state;
    wr_harmonic_roughness h = {1e-6, 100.0, 0.0};
    wr_roughness_input rin = harmonic_input(&h);
    paper_sys ps;
    paper_create(&ps, &FX.hz, &rin);
    double lmax = 0;
    wr_error err = {0};
    assert_int_equal(wr_system_check_step(ps.sys, 1e-6, &lmax, &err), WR_OK);
    print_message("largest |lambda| of the linearised 6-state system: %.6g 1/s\n", lmax);
    wr_track_ops ops;
    wr_track_ops_from_ss(FX.ss, &ops);
    wr_sim_params sp;
    wr_sim_params_default(&sp);
    wr_sim *s = NULL;
    for (int k = 0; k < 2; k++) {
        sp.dt_s = 2.5 / lmax * (k ? 1.0001 : 0.9999);
        int rs = wr_sim_create(&sp, &FX.hz, &ops, &rin, &s, NULL);
        int ry = wr_system_check_step(ps.sys, sp.dt_s, NULL, &err);
        assert_int_equal(rs, k ? WR_EINVAL : WR_OK);
        assert_int_equal(ry, rs);
        wr_sim_destroy(s);
        s = NULL;
    }
    assert_non_null(strstr(err.msg, "dt ="));
    paper_destroy(&ps);
}

/* Eq. (1) of the system with N = 1 equals TM 852 eq. (1) (wr_eq1_eval). The track's response
 * comes from the state space here and from the tf there: they agree to 1e-10 (test_core). */
static void one_contact_eq1_equals_tm852_eq1(void **state)
{
    (void)state;
    wr_roughness_input rin = {0};
    paper_sys ps;
    paper_create(&ps, &FX.hz, &rin);
    double K;
    double u0;
    wr_contact_static(&FX.hz, 25e3, &u0, &K, NULL);
    double worst = 0;
    for (int k = 0; k <= 40; k++) {
        double f = 20.0 * pow(250.0, k / 40.0);
        double complex R = 1e-6, F, U, Xw, Xr;
        assert_int_equal(wr_system_eq1(ps.sys, f, &R, &F, &U, &Xw, &Xr, NULL), WR_OK);
        wr_eq1 q;
        wr_eq1_eval(f, 600.0, K, wr_tf_eval(&FX.tf, 2 * M_PI * f), &q, NULL);
        worst = fmax(worst, cabs(F / (q.F_over_R * R) - 1));
        worst = fmax(worst, cabs(U / (q.U_over_R * R) - 1));
        worst = fmax(worst, cabs(Xw / (q.Xw_over_R * R) - 1));
        worst = fmax(worst, cabs(Xr / (q.Xr_over_R * R) - 1));
    }
    print_message("system eq. (1) vs wr_eq1_eval: worst relative difference %.2e\n", worst);
    assert_true(worst < 1e-9);
    paper_destroy(&ps);
}

/* A 2-port lumped track: two 30 kg masses on k = 1e8 N/m, c = 2e5 N s/m, coupled by
 * k12 = 5e7 N/m, c12 = 1e4 N s/m. Ports: force on mass i, output x_i. */
static void two_port_track(wr_lss **out)
{
    const double m = 30.0, k = 1e8, c = 2e5, k12 = 5e7, c12 = 1e4;
    assert_int_equal(wr_lss_create(4, 2, out, NULL), WR_OK);
    wr_lss *L = *out;
    for (int i = 0; i < 2; i++) {
        int x = 2 * i, v = x + 1, xo = 2 - x, vo = xo + 1;
        L->A[x * 4 + v] = 1.0;
        L->A[v * 4 + x] = -(k + k12) / m;
        L->A[v * 4 + v] = -(c + c12) / m;
        L->A[v * 4 + xo] = k12 / m;
        L->A[v * 4 + vo] = c12 / m;
        L->B[v * 2 + i] = 1.0 / m;
        L->C[i * 4 + x] = 1.0;
    }
}

/* Complex force amplitude F (f - W = Im(F e^{i w t})) over P periods of N steps each, after
 * settling, from the recorded forces of contact j. */
typedef struct line_rec {
    int nc;
    size_t k, k0;
    double w, W;
    double complex acc[4];
} line_rec;

static int line_obs(void *ctx, double t, const double *x, const double *f)
{
    (void)x;
    line_rec *r = ctx;
    if (r->k++ < r->k0) return 0;
    for (int j = 0; j < r->nc; j++) r->acc[j] += (f[j] - r->W) * cexp(CMPLX(0.0, -r->w * t));
    return 0;
}

/* Run a linear system with harmonic roughness at f to steady state and return the complex
 * force amplitudes at each contact (DFT over an integer number of periods). */
static void harmonic_amplitudes(wr_system *sys, double f, double complex *F)
{
    const int N = (int)fmax(128.0, ceil(1.0 / (f * 1e-5)));
    const double dt = 1.0 / (f * N);
    const size_t settle = (size_t)ceil(0.25 * f) * (size_t)N, P = (size_t)ceil(0.02 * f);
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    dp.h_s = dt;
    wr_driver *d = NULL;
    wr_error err = {0};
    assert_int_equal(wr_driver_create(sys, &dp, &d, &err), WR_OK);
    line_rec r = {wr_system_ncontact(sys), 0, settle, 2 * M_PI * f, 25e3, {0}};
    assert_int_equal(wr_driver_run(d, settle + P * (size_t)N, line_obs, &r), WR_OK);
    for (int j = 0; j < r.nc; j++) F[j] = CMPLX(0.0, 1.0) * 2.0 * r.acc[j] / (double)(P * N);
    wr_driver_destroy(d);
}

/* sub[0] the MIMO track L (copied), sub[1], sub[2] two default rigid wheels. */
static void two_wheels_on(const wr_lss *L, wr_subsys *sub)
{
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    assert_int_equal(wr_subsys_track_lss(L, &sub[0], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &sub[1], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &sub[2], NULL), WR_OK);
}

/* The linear time-domain N-wheel model against the matrix eq. (1), line by line: two wheels on
 * the 2-port track, rail roughness reaching wheel 2 delayed by L/V (L = 2.5 m, V = 30 m/s). The
 * time-domain result carries the RK4 error (~(w dt)^4, < 1e-6 at 128 steps a period) and the
 * decayed transient (e^-40 after 0.25 s): 1e-4 relative is a safe bound. */
static void two_wheel_linear_time_domain_equals_matrix_eq1(void **state)
{
    (void)state;
    wr_lss *L = NULL;
    two_port_track(&L);
    wr_subsys sub[3];
    two_wheels_on(L, sub);
    const double freqs[] = {40.0, 173.0, 611.0, 1910.0};
    double worst = 0;
    for (int i = 0; i < 4; i++) {
        const double f = freqs[i], R = 10e-6 * 100.0 / f, tau = 2.5 / 30.0;
        wr_harmonic_roughness h1 = {R, f, 0.0}, h2 = {R, f, -2 * M_PI * f * tau};
        wr_roughness_input r1 = harmonic_input(&h1), r2 = harmonic_input(&h2);
        wr_system_contact c[2] = {{1, 0, 0, 0, FX.lin, &r1}, {2, 0, 0, 1, FX.lin, &r2}};
        wr_system *sys = NULL;
        assert_int_equal(wr_system_create(3, sub, 2, c, &sys, NULL), WR_OK);
        double complex Rv[2] = {R * cexp(CMPLX(0.0, h1.phase_rad)),
                                R * cexp(CMPLX(0.0, h2.phase_rad))};
        double complex Fe[2], Ft[2];
        assert_int_equal(wr_system_eq1(sys, f, Rv, Fe, NULL, NULL, NULL, NULL), WR_OK);
        harmonic_amplitudes(sys, f, Ft);
        for (int j = 0; j < 2; j++) {
            double e = cabs(Ft[j] - Fe[j]) / cabs(Fe[j]);
            print_message("%6.0f Hz wheel %d: |F| eq.(1) %.5g N, time domain %.5g N, rel %.2e\n", f,
                          j + 1, cabs(Fe[j]), cabs(Ft[j]), e);
            worst = fmax(worst, e);
        }
        wr_system_destroy(sys);
    }
    assert_true(worst < 1e-4);
    for (int s = 0; s < 3; s++) wr_subsys_destroy(&sub[s]);
    wr_lss_destroy(L);
}

/* ---- transfer receptances ------------------------------------------------------------------ */

/* Method B transfer against method A (121 supports each side of the span, a second method with
 * its own truncation error, ~0.1 % up to 4 kHz: model.md 3.1), forces at mid-span and above a
 * sleeper, responses up to 2.5 m away; reciprocity and the zero-distance limit of method B. */
static void discrete_transfer_agrees_with_method_a_and_is_reciprocal(void **state)
{
    (void)state;
    wr_track_discrete td;
    wr_track_discrete_default(&td);
    const int nh = 120;
    double *xs = malloc(sizeof(double) * (2 * nh + 1));
    assert_int_equal(wr_finite_track_regular(nh, td.d_m, xs, NULL), WR_OK);
    wr_finite_track_params fp = {0};
    fp.rail = td.rail;
    fp.n_supports = 2 * nh + 1;
    fp.x_m = xs;
    fp.support = td.support;
    wr_finite_track *ft = NULL;
    assert_int_equal(wr_finite_track_create(&fp, &ft, NULL), WR_OK);
    const double xf[] = {0.3, 0.0}, dx[] = {0.0, 0.45, 1.8, 2.5};
    const double fr[] = {95.0, 480.0, 1020.0, 2600.0};
    double worst_ab = 0, worst_rec = 0, worst_pt = 0;
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 4; b++)
            for (int c = 0; c < 4; c++) {
                double complex B, Bt, A, P;
                assert_int_equal(wr_track_discrete_transfer(&td, xf[a], xf[a] + dx[b], fr[c], &B,
                                                            NULL, NULL),
                                 WR_OK);
                assert_int_equal(wr_track_discrete_transfer(&td, xf[a] + dx[b], xf[a], fr[c],
                                                            &Bt, NULL, NULL),
                                 WR_OK);
                assert_int_equal(
                    wr_finite_track_receptance(ft, xf[a], xf[a] + dx[b], fr[c], &A, NULL), WR_OK);
                worst_ab = fmax(worst_ab, cabs(B - A) / cabs(A));
                worst_rec = fmax(worst_rec, cabs(B - Bt) / cabs(B));
                if (b == 0) {
                    assert_int_equal(
                        wr_track_discrete_receptance(&td, xf[a], fr[c], &P, NULL, NULL), WR_OK);
                    worst_pt = fmax(worst_pt, cabs(B - P) / cabs(P));
                }
            }
    print_message("discrete transfer: B vs A %.2e, reciprocity %.2e, point limit %.2e\n",
                  worst_ab, worst_rec, worst_pt);
    assert_true(worst_ab < 2e-3);
    assert_true(worst_rec < 1e-7);  /* quadrature tolerance 1e-9, two quadratures */
    assert_true(worst_pt < 1e-7);
    wr_finite_track_destroy(ft);
    free(xs);
}

/* The continuous transfer receptance (closed form, model.md 2.4) against method A with supports
 * every 0.05 m carrying k d of the continuous foundation: the lumping error is O((k_b d)^2) with
 * k_b the bending wavenumber (< 3 1/m up to 1.2 kHz, so (k d)^2 < 0.02). */
static void continuous_transfer_agrees_with_densely_supported_rail(void **state)
{
    (void)state;
    wr_track_continuous tc;
    wr_track_continuous_default(&tc);
    const double d = 0.05;
    const int nh = 300;
    double *xs = malloc(sizeof(double) * (2 * nh + 1));
    assert_int_equal(wr_finite_track_regular(nh, d, xs, NULL), WR_OK);
    wr_finite_track_params fp = {0};
    fp.rail = tc.rail;
    fp.n_supports = 2 * nh + 1;
    fp.x_m = xs;
    assert_int_equal(wr_support_from_foundation(&tc.foundation, d, &fp.support, NULL), WR_OK);
    wr_finite_track *ft = NULL;
    assert_int_equal(wr_finite_track_create(&fp, &ft, NULL), WR_OK);
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    const double dx[] = {0.0, 0.7, 2.5}, fr[] = {150.0, 600.0, 1200.0};
    double worst = 0;
    for (int b = 0; b < 3; b++)
        for (int c = 0; c < 3; c++) {
            double complex C, A;
            /* force midway between two supports, as the continuous rail has no sleeper */
            assert_int_equal(wr_track_transfer(&tm, 0.025, 0.025 + dx[b], fr[c], &C, NULL), WR_OK);
            assert_int_equal(wr_finite_track_receptance(ft, 0.025, 0.025 + dx[b], fr[c], &A, NULL),
                             WR_OK);
            print_message("continuous %4.1f m %5.0f Hz: |a| %.4e, dense method A rel %.2e\n",
                          dx[b], fr[c], cabs(C), cabs(C - A) / cabs(C));
            worst = fmax(worst, cabs(C - A) / cabs(C));
        }
    assert_true(worst < 0.02);
    wr_finite_track_destroy(ft);
    free(xs);
}

static void transfer_rejects_a_distance_on_a_rational_track(void **state)
{
    (void)state;
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_RATIONAL);
    double complex a;
    wr_error err = {0};
    assert_int_equal(wr_track_transfer(&tm, 0.0, 2.5, 100.0, &a, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "2.5 m"));
    assert_int_equal(wr_track_transfer(&tm, 1.0, 1.0, 100.0, &a, &err), WR_OK);
    assert_true(cabs(a - wr_tf_eval(&FX.tf, 2 * M_PI * 100.0)) < 1e-15);
}

/* ---- several wheels in the frequency domain ------------------------------------------------ */

/* N rigid 600 kg wheels at x_m on a receptance track, linearised Hertz contacts at 25 kN. */
typedef struct fd_sys {
    int n;
    wr_subsys sub[5];
    wr_system *sys;
    wr_roughness_input rin;
} fd_sys;

static void fd_create(fd_sys *s, const wr_track_model *tm, int n, const double *x_m)
{
    memset(s, 0, sizeof *s);
    s->n = n;
    assert_int_equal(wr_subsys_track_receptance(tm, n, x_m, &s->sub[0], NULL), WR_OK);
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    wr_system_contact c[4];
    for (int j = 0; j < n; j++) {
        assert_int_equal(wr_subsys_wheel(&wp, &s->sub[1 + j], NULL), WR_OK);
        c[j] = (wr_system_contact){1 + j, 0, 0, j, FX.hz, &s->rin};
    }
    assert_int_equal(wr_system_create(1 + n, s->sub, n, c, &s->sys, NULL), WR_OK);
}

static void fd_destroy(fd_sys *s)
{
    wr_system_destroy(s->sys);
    for (int i = 0; i <= s->n; i++) wr_subsys_destroy(&s->sub[i]);
}

/* Two wheels 100 m apart behave as two single wheels. Below ~1 kHz the rail waves decay by
 * several dB/m and the coupling vanishes to rounding; at 1.5-3 kHz, with only the rail's loss
 * factor (0.01) left, the decay is ~0.4 dB/m, 40 dB over 100 m, and alpha_12 alpha_21/alpha_11^2
 * reaches ~1e-4 (measured 1.4e-4 continuous): the forces agree within 1e-3 (0.01 dB). */
static void wheels_100m_apart_behave_as_single_wheels(void **state)
{
    (void)state;
    for (int kind = 0; kind < 2; kind++) {
        wr_track_model tm;
        wr_track_model_default(&tm, kind ? WR_TRACK_DISCRETE : WR_TRACK_CONTINUOUS);
        const double x2[2] = {0.3, 100.5}, x1[1] = {0.3};
        fd_sys two, one;
        fd_create(&two, &tm, 2, x2);
        fd_create(&one, &tm, 1, x1);
        double worst = 0;
        for (int k = 0; k <= 8; k++) {
            double f = 50.0 * pow(100.0, k / 8.0);
            double complex R2[2] = {1e-6, CMPLX(0.0, 1e-6)}, F2[2], R1 = 1e-6, F1;
            assert_int_equal(wr_system_eq1(two.sys, f, R2, F2, NULL, NULL, NULL, NULL), WR_OK);
            assert_int_equal(wr_system_eq1(one.sys, f, &R1, &F1, NULL, NULL, NULL, NULL), WR_OK);
            double e = fmax(cabs(F2[0] / F1 - 1), cabs(F2[1] / (CMPLX(0.0, 1.0) * F1) - 1));
            worst = fmax(worst, e);
        }
        print_message("%s track, wheels 100 m apart vs one wheel: worst %.2e\n",
                      kind ? "discrete" : "continuous", worst);
        assert_true(worst < 1e-3);
        fd_destroy(&two);
        fd_destroy(&one);
    }
}

/* Wu & Thompson (JSV 239, 2001): a second wheel 1.8-2.5 m away suppresses the pinned-pinned
 * peak of the rail receptance seen at wheel 1 (mid-span on the Table 1 discrete track). The
 * effective receptance alpha_11 - alpha_12 alpha_21/(alpha_22 + alpha_W + alpha_C) is scanned
 * over 0.85-1.15 f_pp; its peak must lie at least 1 dB below the single-wheel peak. */
static void second_wheel_lowers_the_pinned_pinned_peak(void **state)
{
    (void)state;
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    double fpp;
    assert_int_equal(wr_rail_pinned_pinned_Hz(&tm.discrete.rail, tm.discrete.d_m, &fpp, NULL),
                     WR_OK);
    const double sep[] = {1.8, 2.4};
    for (int s = 0; s < 2; s++) {
        const double x[2] = {0.3, 0.3 + sep[s]};
        fd_sys two, one;
        fd_create(&two, &tm, 2, x);
        fd_create(&one, &tm, 1, x);
        double p1 = 0, p2 = 0, f1 = 0, f2 = 0;
        for (int k = 0; k <= 30; k++) {
            double f = fpp * (0.85 + 0.01 * k);
            double complex a1, a2;
            assert_int_equal(wr_system_effective_receptance(one.sys, f, 0, &a1, NULL), WR_OK);
            assert_int_equal(wr_system_effective_receptance(two.sys, f, 0, &a2, NULL), WR_OK);
            if (cabs(a1) > p1) p1 = cabs(a1), f1 = f;
            if (cabs(a2) > p2) p2 = cabs(a2), f2 = f;
        }
        double drop = 20 * log10(p1 / p2);
        print_message("second wheel at %.1f m: pinned-pinned peak %.3e m/N at %.0f Hz -> %.3e "
                      "m/N at %.0f Hz (%.1f dB lower)\n",
                      sep[s], p1, f1, p2, f2, drop);
        assert_true(f1 > 0.86 * fpp && f1 < 1.14 * fpp); /* the peak is inside the scan */
        assert_true(drop > 1.0);
        fd_destroy(&two);
        fd_destroy(&one);
    }
}

/* ---- the wheel assembly ---------------------------------------------------------------------- */

/* A wheel with two radial modes, a primary suspension and a bogie. */
static void full_wheel(wr_wheel_params *wp)
{
    wr_wheel_params_default(wp);
    wp->n_modes = 2;
    wp->modes[0] = (wr_wheel_mode){1130.0, 85.0, 0.012};
    wp->modes[1] = (wr_wheel_mode){2870.0, 140.0, 0.02};
    wp->k_susp_N_m = 1.2e6;
    wp->c_susp_N_s_m = 1.5e4;
    wp->bogie_mass_kg = 2400.0;
}

/* The closed-form alpha_W against C (i w I - A)^-1 B of the wheel's own time-domain equations
 * (A, B, C read by probing deriv and output): two independent evaluations, rounding only. */
static void wheel_receptance_closed_form_equals_its_state_space(void **state)
{
    (void)state;
    wr_wheel_params wp;
    full_wheel(&wp);
    wr_subsys w;
    assert_int_equal(wr_subsys_wheel(&wp, &w, NULL), WR_OK);
    const int n = w.nstate;
    assert_int_equal(n, 8);
    wr_lss *L = NULL;
    assert_int_equal(wr_lss_create(n, 1, &L, NULL), WR_OK);
    double x[8] = {0}, u0 = 0.0, u1 = 1.0, d0[8], d[8], y;
    w.ops->deriv(w.self, 0.0, x, &u0, d0);
    for (int j = 0; j < n; j++) {
        x[j] = 1.0;
        w.ops->deriv(w.self, 0.0, x, &u0, d);
        w.ops->output(w.self, 0.0, x, &y);
        x[j] = 0.0;
        for (int i = 0; i < n; i++) L->A[i * n + j] = d[i] - d0[i];
        L->C[j] = y;
    }
    w.ops->deriv(w.self, 0.0, x, &u1, d);
    for (int i = 0; i < n; i++) L->B[i] = d[i] - d0[i];
    double worst = 0;
    for (int k = 0; k <= 60; k++) {
        double om = 2 * M_PI * 10.0 * pow(1000.0, k / 60.0);
        double complex Hs, Hc = wr_wheel_receptance(&wp, om), Hf;
        assert_int_equal(wr_lss_freqresp(L, om, &Hs, NULL), WR_OK);
        assert_int_equal(w.ops->freqresp(w.self, om, &Hf, NULL), WR_OK);
        assert_true(Hf == Hc);
        worst = fmax(worst, cabs(Hs / Hc - 1));
    }
    print_message("wheel alpha_W closed form vs state space: %.2e\n", worst);
    assert_true(worst < 1e-9);
    wr_lss_destroy(L);
    wr_subsys_destroy(&w);
}

/* Static equilibrium with modes, suspension and bogie: with no roughness nothing moves
 * (0.1 s; the Hertz force stays W to rounding). */
static void wheel_assembly_equilibrium_stays_put(void **state)
{
    (void)state;
    wr_wheel_params wp;
    full_wheel(&wp);
    wr_subsys sub[2];
    assert_int_equal(wr_subsys_track_ss(FX.ss, &sub[0], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &sub[1], NULL), WR_OK);
    wr_roughness_input rin = {0};
    double zero[2] = {0, 0};
    rin.samples_m = zero;
    rin.n_samples = 2;
    rin.sample_dt_s = 1.0;
    wr_system_contact c = {1, 0, 0, 0, FX.hz, &rin};
    wr_system *sys = NULL;
    assert_int_equal(wr_system_create(2, sub, 1, &c, &sys, NULL), WR_OK);
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    wr_driver *d = NULL;
    assert_int_equal(wr_driver_create(sys, &dp, &d, NULL), WR_OK);
    assert_string_equal(wr_driver_kernel_name(d), "generic");
    double x0[12];
    memcpy(x0, wr_driver_state(d), sizeof(double) * 12);
    assert_int_equal(wr_driver_run(d, 10240, NULL, NULL), WR_OK);
    const double *x = wr_driver_state(d);
    double dmax = 0;
    for (int i = 0; i < 12; i++) dmax = fmax(dmax, fabs(x[i] - x0[i]));
    wr_contact_stats st;
    wr_driver_get_stats(d, 0, &st);
    print_message("equilibrium drift over 0.1 s: %.2e m; force %.9g..%.9g N\n", dmax,
                  st.min_force_N, st.max_force_N);
    assert_true(dmax < 1e-12);
    assert_true(fabs(st.max_force_N - 25e3) < 1e-6 && fabs(st.min_force_N - 25e3) < 1e-6);
    /* the bogie sits W/k_s above the wheel hub: static suspension deflection */
    assert_true(fabs(x0[10] - x0[4] - 25e3 / 1.2e6) < 1e-15);
    wr_driver_destroy(d);
    wr_system_destroy(sys);
    wr_subsys_destroy(&sub[0]);
    wr_subsys_destroy(&sub[1]);
}

/* Eq. (1) with the modal alpha_W against the linear time-domain model (Table 2 track, a wheel
 * with radial modes at 1130 and 2870 Hz), lines on and between the modes; tolerance as for
 * the two-wheel test (RK4 error and decayed transient, 1e-4). */
static void modal_wheel_eq1_equals_linear_time_domain(void **state)
{
    (void)state;
    wr_wheel_params wp;
    full_wheel(&wp);
    wp.k_susp_N_m = wp.c_susp_N_s_m = wp.bogie_mass_kg = 0.0; /* slow bogie transient: no */
    wr_subsys sub[2];
    assert_int_equal(wr_subsys_track_ss(FX.ss, &sub[0], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &sub[1], NULL), WR_OK);
    const double freqs[] = {310.0, 1130.0, 1700.0, 2870.0};
    double worst = 0;
    for (int i = 0; i < 4; i++) {
        const double f = freqs[i], R = 1e-6;
        wr_harmonic_roughness h = {R, f, 0.0};
        wr_roughness_input rin = harmonic_input(&h);
        wr_system_contact c = {1, 0, 0, 0, FX.lin, &rin};
        wr_system *sys = NULL;
        assert_int_equal(wr_system_create(2, sub, 1, &c, &sys, NULL), WR_OK);
        double complex Rv = R, Fe, Ft;
        assert_int_equal(wr_system_eq1(sys, f, &Rv, &Fe, NULL, NULL, NULL, NULL), WR_OK);
        harmonic_amplitudes(sys, f, &Ft);
        double K;
        double u0;
        wr_contact_static(&FX.lin, 25e3, &u0, &K, NULL);
        wr_eq1 rigid;
        wr_eq1_eval(f, 600.0, K, wr_tf_eval(&FX.tf, 2 * M_PI * f), &rigid, NULL);
        double e = cabs(Ft - Fe) / cabs(Fe);
        print_message("%6.0f Hz: |F| modal eq.(1) %.5g N, time domain %.5g N (rel %.2e); "
                      "rigid wheel %.5g N\n",
                      f, cabs(Fe), cabs(Ft), e, cabs(rigid.F_over_R) * R);
        worst = fmax(worst, e);
        wr_system_destroy(sys);
    }
    assert_true(worst < 1e-4);
    wr_subsys_destroy(&sub[0]);
    wr_subsys_destroy(&sub[1]);
}

/* max over 20 Hz - 5 kHz of |20 log10 |F_a/F_b|| for two wheels on the Table 2 track. */
static double force_change_dB(const wr_wheel_params *a, const wr_wheel_params *b, double fmin)
{
    double worst = 0;
    wr_roughness_input rin = {0};
    wr_subsys sa[2], sb[2];
    assert_int_equal(wr_subsys_track_ss(FX.ss, &sa[0], NULL), WR_OK);
    assert_int_equal(wr_subsys_track_ss(FX.ss, &sb[0], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(a, &sa[1], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(b, &sb[1], NULL), WR_OK);
    wr_system_contact c = {1, 0, 0, 0, FX.hz, &rin};
    wr_system *ya = NULL, *yb = NULL;
    assert_int_equal(wr_system_create(2, sa, 1, &c, &ya, NULL), WR_OK);
    assert_int_equal(wr_system_create(2, sb, 1, &c, &yb, NULL), WR_OK);
    for (int k = 0; k <= 100; k++) {
        double f = fmin * pow(5000.0 / fmin, k / 100.0);
        double complex R = 1e-6, Fa, Fb;
        assert_int_equal(wr_system_eq1(ya, f, &R, &Fa, NULL, NULL, NULL, NULL), WR_OK);
        assert_int_equal(wr_system_eq1(yb, f, &R, &Fb, NULL, NULL, NULL, NULL), WR_OK);
        worst = fmax(worst, fabs(20 * log10(cabs(Fa / Fb))));
    }
    wr_system_destroy(ya);
    wr_system_destroy(yb);
    for (int i = 0; i < 2; i++) {
        wr_subsys_destroy(&sa[i]);
        wr_subsys_destroy(&sb[i]);
    }
    return worst;
}

/* A radial mode at 50 kHz (m_n = 50 kg) adds 1/(m_n w_n^2) = 2e-13 m/N, 2e-4 of alpha_C: the
 * force changes by < 0.01 dB over 20 Hz - 5 kHz; but the stability check sees its eigenvalue
 * (|lambda| >= w_n) and refuses the paper's step. */
static void wheel_mode_far_above_the_band_changes_nothing(void **state)
{
    (void)state;
    wr_wheel_params rigid, modal;
    wr_wheel_params_default(&rigid);
    modal = rigid;
    modal.n_modes = 1;
    modal.modes[0] = (wr_wheel_mode){50e3, 50.0, 0.02};
    double dB = force_change_dB(&modal, &rigid, 20.0);
    print_message("mode at 50 kHz: largest force change %.2e dB\n", dB);
    assert_true(dB < 0.01);
    wr_roughness_input rin = {0};
    wr_subsys sub[2];
    assert_int_equal(wr_subsys_track_ss(FX.ss, &sub[0], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&modal, &sub[1], NULL), WR_OK);
    wr_system_contact c = {1, 0, 0, 0, FX.hz, &rin};
    wr_system *sys = NULL;
    assert_int_equal(wr_system_create(2, sub, 1, &c, &sys, NULL), WR_OK);
    double lmax;
    wr_error err = {0};
    assert_int_equal(wr_system_check_step(sys, 0.2 / 20480, &lmax, &err), WR_EINVAL);
    assert_true(lmax >= 2 * M_PI * 50e3);
    assert_non_null(strstr(err.msg, "8 states"));
    assert_int_equal(wr_system_check_step(sys, 2.4 / lmax, NULL, NULL), WR_OK);
    wr_system_destroy(sys);
    wr_subsys_destroy(&sub[0]);
    wr_subsys_destroy(&sub[1]);
}

/* A primary suspension (1.2 MN/m, lightly damped: 2 kN s/m) with a 2400 kg bogie carrying the
 * load: above 50 Hz the bogie is isolated and the suspension adds k_s/(M_w w^2) < 2 % to the
 * wheel's dynamic stiffness. The force is most sensitive at the low end, next to the
 * wheel-on-track resonance, where the change is ~0.3 dB; asserted: < 0.5 dB. (With a strongly
 * damped primary, 15 kN s/m, the change at 50 Hz reaches 1.07 dB: the damper's c w is 8 % of
 * M_w w^2 there.) */
static void stiff_suspension_with_heavy_bogie_changes_force_well_under_1dB(void **state)
{
    (void)state;
    wr_wheel_params rigid, susp;
    wr_wheel_params_default(&rigid);
    full_wheel(&susp);
    susp.n_modes = 0;
    susp.c_susp_N_s_m = 2e3;
    double dB = force_change_dB(&susp, &rigid, 50.0);
    double dB100 = force_change_dB(&susp, &rigid, 100.0);
    print_message("suspension and bogie: largest force change above 50 Hz %.3f dB, above "
                  "100 Hz %.3f dB\n",
                  dB, dB100);
    assert_true(dB < 0.5);
    assert_true(dB100 < dB);
}

/* Two wheels on a block-diagonal MIMO track (two uncoupled Table 2 tracks) are two single
 * wheels: non-linear Hertz runs, different roughness at each wheel, against two wr_sim runs.
 * The dense MIMO derivative sums in another order than the observable form, so the histories
 * agree to rounding (1e-9 of W over 4096 steps, no loss of contact). */
/* Two rigid wheels with Hertz contacts on the uncoupled (block-diagonal) two-Table-2 track:
 * run n steps from equilibrium, recording the forces after each step and wheel 2's stats. */
static void run_uncoupled_pair(const wr_roughness_input *r1, const wr_roughness_input *r2,
                               size_t n, double *f1, double *f2, wr_contact_stats *st2)
{
    const wr_ss *blocks[2] = {FX.ss, FX.ss};
    wr_lss *L = NULL;
    assert_int_equal(wr_lss_from_ss_blocks(2, blocks, &L, NULL), WR_OK);
    wr_subsys sub[3];
    two_wheels_on(L, sub);
    wr_system_contact c[2] = {{1, 0, 0, 0, FX.hz, r1}, {2, 0, 0, 1, FX.hz, r2}};
    wr_system *sys = NULL;
    assert_int_equal(wr_system_create(3, sub, 2, c, &sys, NULL), WR_OK);
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    wr_driver *d = NULL;
    assert_int_equal(wr_driver_create(sys, &dp, &d, NULL), WR_OK);
    for (size_t k = 0; k < n; k++) {
        double f[2];
        assert_int_equal(wr_driver_run(d, 1, NULL, NULL), WR_OK);
        wr_system_contact_state(sys, wr_driver_time(d), wr_driver_state(d), f, NULL);
        f1[k] = f[0];
        f2[k] = f[1];
    }
    wr_driver_get_stats(d, 1, st2);
    wr_driver_destroy(d);
    wr_system_destroy(sys);
    for (int i = 0; i < 3; i++) wr_subsys_destroy(&sub[i]);
    wr_lss_destroy(L);
}

static void uncoupled_two_wheel_track_reproduces_two_single_wheels(void **state)
{
    (void)state;
    wr_harmonic_roughness h[2] = {{20e-6, 210.0, 0.1}, {5e-6, 730.0, 1.3}};
    wr_roughness_input r[2] = {harmonic_input(&h[0]), harmonic_input(&h[1])};
    static hist two[2];
    wr_contact_stats st;
    run_uncoupled_pair(&r[0], &r[1], 4096, two[0].f, two[1].f, &st);
    wr_track_ops ops;
    wr_track_ops_from_ss(FX.ss, &ops);
    wr_sim_params sp;
    wr_sim_params_default(&sp);
    double worst = 0;
    for (int j = 0; j < 2; j++) {
        static hist one;
        one.n = 0;
        wr_sim *s = NULL;
        assert_int_equal(wr_sim_create(&sp, &FX.hz, &ops, &r[j], &s, NULL), WR_OK);
        assert_int_equal(wr_sim_run(s, 4096, sim_rec, &one), WR_OK);
        for (size_t k = 0; k < 4096; k++) worst = fmax(worst, fabs(one.f[k] - two[j].f[k]));
        wr_sim_destroy(s);
    }
    print_message("uncoupled two-wheel track vs two wr_sim runs: %.2e N (wheel 2: %.5g..%.5g N)\n",
                  worst, st.min_force_N, st.max_force_N);
    assert_true(st.min_force_N > 0.0 && st.max_force_N - st.min_force_N > 1e3);
    assert_true(worst < 1e-9 * 25e3);
}

/* The whole chain for several wheels in the time domain: the continuous track's 2 x 2
 * receptance (2.5 m apart) fitted with 30 common poles, realised as one 60-state, 2-port state
 * space, two wheels on it with linearised contacts. (a) The linear time domain equals eq. (1)
 * of the same fitted system line by line (1e-4, as above). (b) Eq. (1) with the fitted track
 * is within the fit error of eq. (1) with the exact receptances (asserted: 1.5 dB). */
static void fitted_two_port_track_carries_two_wheels_in_the_time_domain(void **state)
{
    (void)state;
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    const double x[2] = {0.0, 2.5};
    enum { NK = 120 };
    static double f[NK];
    static double complex h[4 * NK];
    wr_subsys exact[3];
    assert_int_equal(wr_subsys_track_receptance(&tm, 2, x, &exact[0], NULL), WR_OK);
    for (int k = 0; k < NK; k++) {
        f[k] = 20.0 * pow(250.0, k / (NK - 1.0));
        assert_int_equal(exact[0].ops->freqresp(exact[0].self, 2 * M_PI * f[k], h + 4 * k, NULL),
                         WR_OK);
    }
    wr_mimo_fit_params p;
    wr_mimo_fit_params_default(&p);
    p.n_poles = 30;
    wr_mimo_fit *m = NULL;
    assert_int_equal(wr_mimo_fit_create(&p, 2, NK, f, h, &m, NULL), WR_OK);
    wr_passivity_report rep;
    assert_int_equal(wr_mimo_fit_check_passivity(m, 20.0, 5000.0, 200, &rep, NULL), WR_OK);
    assert_true(rep.passive); /* passive in the band it is used in */
    wr_lss *L = NULL;
    assert_int_equal(wr_mimo_fit_realise(m, &L, NULL), WR_OK);
    wr_subsys sub[3];
    two_wheels_on(L, sub);
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    assert_int_equal(wr_subsys_wheel(&wp, &exact[1], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &exact[2], NULL), WR_OK);
    const double freqs[] = {95.0, 1250.0};
    double worst_td = 0, worst_fit = 0;
    for (int i = 0; i < 2; i++) {
        const double fq = freqs[i], R = 1e-6;
        wr_harmonic_roughness h1 = {R, fq, 0.0}, h2 = {R, fq, -2 * M_PI * fq * 2.5 / 30.0};
        wr_roughness_input r1 = harmonic_input(&h1), r2 = harmonic_input(&h2);
        wr_system_contact c[2] = {{1, 0, 0, 0, FX.lin, &r1}, {2, 0, 0, 1, FX.lin, &r2}};
        wr_system *sys = NULL, *sx = NULL;
        assert_int_equal(wr_system_create(3, sub, 2, c, &sys, NULL), WR_OK);
        assert_int_equal(wr_system_create(3, exact, 2, c, &sx, NULL), WR_OK);
        double complex Rv[2] = {R, R * cexp(CMPLX(0.0, h2.phase_rad))}, Ff[2], Fx[2], Ft[2];
        assert_int_equal(wr_system_eq1(sys, fq, Rv, Ff, NULL, NULL, NULL, NULL), WR_OK);
        assert_int_equal(wr_system_eq1(sx, fq, Rv, Fx, NULL, NULL, NULL, NULL), WR_OK);
        harmonic_amplitudes(sys, fq, Ft);
        for (int j = 0; j < 2; j++) {
            double etd = cabs(Ft[j] - Ff[j]) / cabs(Ff[j]);
            double efit = fabs(20 * log10(cabs(Ff[j] / Fx[j])));
            print_message("%6.0f Hz wheel %d: |F| exact %.5g N, fitted %.5g N (%.2f dB), time "
                          "domain rel %.1e\n",
                          fq, j + 1, cabs(Fx[j]), cabs(Ff[j]), efit, etd);
            worst_td = fmax(worst_td, etd);
            worst_fit = fmax(worst_fit, efit);
        }
        wr_system_destroy(sys);
        wr_system_destroy(sx);
    }
    assert_true(worst_td < 1e-4);
    assert_true(worst_fit < 1.5);
    for (int i = 0; i < 3; i++) {
        wr_subsys_destroy(&sub[i]);
        wr_subsys_destroy(&exact[i]);
    }
    wr_lss_destroy(L);
    wr_mimo_fit_destroy(m);
}

/* Rail roughness delayed to the second wheel: r_2(t) = r(t - tau) exactly for a function and a
 * sampled input; on an uncoupled two-wheel track with tau a whole number of steps, wheel 2's
 * force history is wheel 1's shifted by tau (after wheel 2 has seen the same roughness from the
 * same equilibrium: both start at the static state, r = 0 before the profile reaches them). */
static void delayed_rail_roughness_shifts_the_second_wheel(void **state)
{
    (void)state;
    const double dt = 0.2 / 20480, tau = 300 * dt;
    static double smp[4096];
    for (int k = 0; k < 4096; k++) smp[k] = k < 200 ? 0.0 : 30e-6 * sin(2 * M_PI * 0.004 * (k - 200));
    wr_roughness_input rs = {0};
    rs.samples_m = smp;
    rs.n_samples = 4096;
    rs.sample_dt_s = 0.5 * dt;
    wr_harmonic_roughness hh = {10e-6, 333.0, 0.2};
    wr_roughness_input rf = harmonic_input(&hh);
    wr_delayed_roughness ds, df;
    wr_roughness_input r2s, r2f;
    assert_int_equal(wr_roughness_delay(&rs, tau, &ds, &r2s, NULL), WR_OK);
    assert_int_equal(wr_roughness_delay(&rf, tau, &df, &r2f, NULL), WR_OK);
    for (int k = 0; k < 50; k++) {
        double t = 0.37e-3 * k;
        assert_true(wr_roughness_eval(&r2f, t) == wr_roughness_eval(&rf, t - tau));
        assert_true(fabs(wr_roughness_eval(&r2s, t) - wr_roughness_eval(&rs, t - tau)) < 1e-18);
    }
    wr_error err = {0};
    assert_int_equal(wr_roughness_delay(&rs, NAN, &ds, &r2s, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "delay"));
    assert_int_equal(wr_roughness_delay(&rs, tau, &ds, &r2s, NULL), WR_OK);

    static double f1[1800], f2[1800];
    wr_contact_stats st;
    run_uncoupled_pair(&rs, &r2s, 1800, f1, f2, &st);
    double worst = 0, range = 0;
    for (int k = 0; k + 300 < 1800; k++) {
        worst = fmax(worst, fabs(f2[k + 300] - f1[k]));
        range = fmax(range, fabs(f1[k] - 25e3));
    }
    print_message("delayed wheel 2 vs wheel 1 shifted by %.0f steps: %.2e N (dynamic force up to "
                  "%.0f N)\n",
                  tau / dt, worst, range);
    assert_true(range > 1e3);
    assert_true(worst < 1e-6 * range); /* rounding of t - tau in the interpolation only */
}

/* ---- errors --------------------------------------------------------------------------------- */

static void system_rejects_bad_wiring_and_parameters(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    wp.bogie_mass_kg = 2000.0;
    wr_subsys sub[3];
    assert_int_equal(wr_subsys_wheel(&wp, &sub[1], &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "2000 kg"));
    wp.bogie_mass_kg = 0.0;
    wp.n_modes = 1;
    wp.modes[0] = (wr_wheel_mode){-3.0, 10.0, 0.01};
    assert_int_equal(wr_subsys_wheel(&wp, &sub[1], &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "f_Hz"));
    wr_wheel_params_default(&wp);
    assert_int_equal(wr_subsys_track_ss(FX.ss, &sub[0], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &sub[1], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &sub[2], NULL), WR_OK);
    wr_roughness_input rin = {0};
    wr_system *sys = NULL;
    wr_system_contact c = {1, 0, 2, 0, FX.hz, &rin}; /* wheel to wheel */
    assert_int_equal(wr_system_create(3, sub, 1, &c, &sys, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "floating"));
    c = (wr_system_contact){1, 0, 0, 0, FX.hz, &rin}; /* wheel 2 left without a contact */
    assert_int_equal(wr_system_create(3, sub, 1, &c, &sys, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "has no contact"));
    wr_system_contact c2[2] = {c, c}; /* two contacts on one wheel port */
    c2[1].wheel = 1;
    assert_int_equal(wr_system_create(3, sub, 2, c2, &sys, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "already has a contact"));
    c.track_port = 1;
    assert_int_equal(wr_system_create(2, sub, 1, &c, &sys, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "port out of range"));
    for (int i = 0; i < 3; i++) wr_subsys_destroy(&sub[i]);
    /* a receptance track has no states: eq. (1) works, a time-domain driver is refused */
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    double x = 0.0;
    assert_int_equal(wr_subsys_track_receptance(&tm, 1, &x, &sub[0], NULL), WR_OK);
    assert_int_equal(wr_subsys_wheel(&wp, &sub[1], NULL), WR_OK);
    c = (wr_system_contact){1, 0, 0, 0, FX.hz, &rin};
    assert_int_equal(wr_system_create(2, sub, 1, &c, &sys, NULL), WR_OK);
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    wr_driver *d = NULL;
    assert_int_equal(wr_driver_create(sys, &dp, &d, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "fitted"));
    assert_null(d);
    wr_system_destroy(sys);
    for (int i = 0; i < 2; i++) wr_subsys_destroy(&sub[i]);
    wr_subsys_destroy(NULL);
    wr_system_destroy(NULL);
    wr_driver_destroy(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(one_wheel_reproduces_wr_sim_force_history_exactly),
        cmocka_unit_test(stability_check_matches_wr_sim_for_one_wheel),
        cmocka_unit_test(one_contact_eq1_equals_tm852_eq1),
        cmocka_unit_test(two_wheel_linear_time_domain_equals_matrix_eq1),
        cmocka_unit_test(discrete_transfer_agrees_with_method_a_and_is_reciprocal),
        cmocka_unit_test(continuous_transfer_agrees_with_densely_supported_rail),
        cmocka_unit_test(transfer_rejects_a_distance_on_a_rational_track),
        cmocka_unit_test(wheels_100m_apart_behave_as_single_wheels),
        cmocka_unit_test(second_wheel_lowers_the_pinned_pinned_peak),
        cmocka_unit_test(wheel_receptance_closed_form_equals_its_state_space),
        cmocka_unit_test(wheel_assembly_equilibrium_stays_put),
        cmocka_unit_test(modal_wheel_eq1_equals_linear_time_domain),
        cmocka_unit_test(wheel_mode_far_above_the_band_changes_nothing),
        cmocka_unit_test(stiff_suspension_with_heavy_bogie_changes_force_well_under_1dB),
        cmocka_unit_test(uncoupled_two_wheel_track_reproduces_two_single_wheels),
        cmocka_unit_test(fitted_two_port_track_carries_two_wheels_in_the_time_domain),
        cmocka_unit_test(delayed_rail_roughness_shifts_the_second_wheel),
        cmocka_unit_test(system_rejects_bad_wiring_and_parameters),
    };
    /* WR_TEST_FILTER=pattern: run only the matching tests (developer use) */
    if (getenv("WR_TEST_FILTER")) cmocka_set_test_filter(getenv("WR_TEST_FILTER"));
    return cmocka_run_group_tests(tests, setup, teardown);
}
