/*
 * Track-model and fitting benchmark: receptance evaluations per second for each model
 * (continuous, discrete method B at mid-span, finite method A with 201 supports, rational)
 * over 50..5000 Hz, and the wall time of each fit of the continuous / discrete Table 1
 * track; and the time step and cost of a stiff track's one-wheel run with and without the
 * fits' pole limit. Prints only; no timing assertions.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "wrsim.h"

#include "bench_util.h"

#define NPTS 300

static int bench_model(const char *name, const wr_track_model *tm, int reps)
{
    double f[NPTS];
    double complex h[NPTS];
    wr_error e;
    double t0 = bench_now_s();
    for (int r = 0; r < reps; r++) {
        if (wr_track_sample_log(tm, 50.0, 5000.0, NPTS, f, h, &e)) {
            fprintf(stderr, "%s: %s\n", name, e.msg);
            return 1;
        }
    }
    double dt = bench_now_s() - t0;
    printf("%-28s %12.0f evaluations/s  (%d x %d points, %.3f s)\n", name,
           (double)(reps * NPTS) / dt, reps, NPTS, dt);
    return 0;
}

static int bench_fit(const char *name, wr_fit_method method, int n, const double *f,
                     const double complex *h)
{
    wr_fit_params p;
    wr_fit_result r;
    wr_error e;
    wr_fit_params_default(&p);
    p.method = method;
    p.n = n;
    p.m = n - 1;
    double t0 = bench_now_s();
    int rc = wr_fit(&p, NPTS, f, h, &r, &e);
    double dt = bench_now_s() - t0;
    if (rc) {
        fprintf(stderr, "%s: %s\n", name, e.msg);
        return 1;
    }
    printf("%-36s %8.2f ms  rms %.3f dB  max %.3f dB  (%d iterations)\n", name, 1e3 * dt,
           r.rms_dB, r.max_dB, r.iterations);
    return 0;
}

static double no_roughness(const void *ctx, double t_s)
{
    (void)ctx;
    (void)t_s;
    return 0.0;
}

/* The one-wheel system's largest |lambda| (1/s) on ss, rigid 600 kg wheel at load_N, Hertz. */
static double lambda_max(const wr_ss *ss, double load_N)
{
    static const wr_roughness_input zero = {.fn = no_roughness};
    wr_subsys sub[2];
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    wp.load_N = load_N;
    wr_system_contact c = {.wheel = 1, .wheel_port = 0, .track = 0, .track_port = 0,
                           .roughness = &zero};
    wr_system *sys = NULL;
    double lmax = -1.0;
    if (wr_contact_hertz(9.37e10, &c.law, NULL) || wr_subsys_track_ss(ss, &sub[0], NULL) ||
        wr_subsys_wheel(&wp, &sub[1], NULL) || wr_system_create(2, sub, 1, &c, &sys, NULL))
        return -1.0;
    wr_system_check_step(sys, 1e-12, &lmax, NULL);
    wr_system_destroy(sys);
    wr_subsys_destroy(&sub[0]);
    wr_subsys_destroy(&sub[1]);
    return lmax;
}

/* CPU s per simulated s of the paper's kernel on ss at step dt (0.2 s simulated, 50 kN). */
static double cost_per_sim_s(const wr_ss *ss, double dt_s)
{
    wr_sim_params sp;
    wr_sim_params_default(&sp);
    sp.load_N = 50e3;
    sp.dt_s = dt_s;
    wr_contact law;
    wr_track_ops ops;
    wr_track_ops_from_ss(ss, &ops);
    wr_sim *sim = NULL;
    wr_error e = {0};
    static const wr_roughness_input zero = {.fn = no_roughness};
    if (wr_contact_hertz(9.37e10, &law, &e) || wr_sim_create(&sp, &law, &ops, &zero, &sim, &e)) {
        fprintf(stderr, "stiff track at dt %g s: %s\n", dt_s, e.msg);
        return -1.0;
    }
    const size_t n = (size_t)(0.2 / dt_s);
    double best = 1e300;
    for (int rep = 0; rep < 5; rep++) {
        wr_sim_reset(sim, NULL);
        double t0 = bench_cpu_s();
        wr_sim_run(sim, n, NULL, NULL);
        double c = (bench_cpu_s() - t0) / ((double)n * dt_s);
        if (c < best) best = c;
    }
    wr_sim_destroy(sim);
    return best;
}

/* Issues 17/18, "spurious fast poles": a UIC60 rail on 500 MN/m pads. The track's 16-pole
 * vector fit without a pole limit has a real pole at 61 kHz and RK4 needs a step below the
 * paper's; with the limit (the track fits' default, 20 kHz) it runs at the paper's step. */
static int bench_stiff_track(void)
{
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    ts.model = "discrete";
    wr_track *t = NULL;
    wr_error e = {0};
    if (wr_track_spec_set_text(&ts, "rail", "UIC60", &e) ||
        wr_track_spec_set(&ts, "pad-stiffness-per-support", 5e8, &e) ||
        wr_track_create(&ts, &t, &e)) {
        fprintf(stderr, "stiff track: %s\n", e.msg);
        return 1;
    }
    double f[NPTS];
    double complex h[NPTS];
    wr_fit_params fp;
    wr_fit_result fr;
    wr_ss *free_ss = NULL;
    wr_fit_params_default(&fp);
    fp.method = WR_FIT_VECTOR;
    fp.n = 16;
    fp.m = 15;
    if (wr_track_sample_log(wr_track_exact(t), 50.0, 5000.0, NPTS, f, h, &e) ||
        wr_fit(&fp, NPTS, f, h, &fr, &e) || wr_ss_from_tf(&fr.tf, WR_SS_AUTO, &free_ss, &e)) {
        fprintf(stderr, "stiff track, free fit: %s\n", e.msg);
        wr_track_destroy(t);
        return 1;
    }
    const double paper = 0.2 / 20480.0, z = 2.5; /* RK4's stable |lambda| dt, with margin */
    const double lh = lambda_max(wr_track_ss(t), 50e3), lf = lambda_max(free_ss, 50e3);
    const double dt_h = fmin(paper, z / lh), dt_f = fmin(paper, z / lf);
    const double ch = cost_per_sim_s(wr_track_ss(t), dt_h), cf = cost_per_sim_s(free_ss, dt_f);
    printf("stiff track (UIC60, 500 MN/m pads), one wheel, 50 kN, RK4 at its largest stable "
           "step (at most the paper's):\n");
    printf("  %-34s |lambda| %9.3g 1/s  dt %9.4g s  %.4f CPU s per simulated s\n",
           "fit without a pole limit", lf, dt_f, cf);
    printf("  %-34s |lambda| %9.3g 1/s  dt %9.4g s  %.4f CPU s per simulated s\n",
           "fit, poles held at 20 kHz", lh, dt_h, ch);
    printf("  ratio (without / with the limit): %.2f in cost, %.2f in steps\n", cf / ch,
           dt_h / dt_f);
    wr_ss_destroy(free_ss);
    wr_track_destroy(t);
    return ch < 0 || cf < 0;
}

int main(void)
{
    int bad = 0;
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    bad |= bench_model("continuous (Timoshenko)", &tm, 200);
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    bad |= bench_model("discrete B, mid-span", &tm, 3);
    wr_track_model_default(&tm, WR_TRACK_RATIONAL);
    bad |= bench_model("rational (Table 2)", &tm, 2000);

    double x[201];
    wr_finite_track_params fp = {0};
    wr_finite_track *ft = NULL;
    wr_track_model_default(&tm, WR_TRACK_FINITE);
    wr_rail_default(&fp.rail);
    wr_support_default(&fp.support);
    fp.n_supports = 201;
    fp.x_m = x;
    tm.x_m = 0.3;
    if (wr_finite_track_regular(100, 0.6, x, NULL) || wr_finite_track_create(&fp, &ft, NULL))
        return 1;
    tm.finite = ft;
    bad |= bench_model("finite A, 201 supports", &tm, 1);
    wr_finite_track_destroy(ft);

    double f[NPTS];
    double complex h[NPTS];
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    if (wr_track_sample_log(&tm, 50.0, 5000.0, NPTS, f, h, NULL))
        return 1;
    bad |= bench_fit("invfreqs 4/3, continuous", WR_FIT_INVFREQS, 4, f, h);
    bad |= bench_fit("vector fit 4, continuous", WR_FIT_VECTOR, 4, f, h);
    bad |= bench_fit("vector fit 8, continuous", WR_FIT_VECTOR, 8, f, h);
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    if (wr_track_sample_log(&tm, 50.0, 5000.0, NPTS, f, h, NULL))
        return 1;
    bad |= bench_fit("vector fit 16, discrete mid-span", WR_FIT_VECTOR, 16, f, h);
    bad |= bench_stiff_track();
    return bad;
}
