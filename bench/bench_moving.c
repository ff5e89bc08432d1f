/*
 * Moving-wheel benchmark (docs/multibody.md "Moving wheel", "Cost"): set-up cost of the bay
 * fit, cost per simulated second of the LTV track for each residue split (rigid wheel, Hertz,
 * no roughness, V = 40 m/s, dt = 0.2 s / 20480), and the sleeper-passing harmonics of each
 * split; against it the same track standing still: the LTV subsystem at V = 0 (same code, the
 * maps still evaluated at every stage) and a fixed LTI track of the same states (A, B, C of the
 * frozen model at mid-span, read by probing, through wr_subsys_track_lss). CPU time of the
 * thread (CLOCK_THREAD_CPUTIME_ID: another process holding the core does not count), best of
 * 3 runs of 0.25 s.
 * With the argument --green-discrete [V_m_s [W_N]] (default 40 m/s, 25 kN) it also tabulates
 * the moving Green's function of the discrete track (~1 min) and prints its harmonics beside
 * the splits' at that speed and load (the comparison quoted in docs/multibody.md).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "wrsim.h"

#include "bench_util.h"

#define D_M 0.6
#define V_BENCH 40.0

static double zero(const void *ctx, double t)
{
    (void)ctx;
    (void)t;
    return 0.0;
}

typedef struct rec {
    size_t n;
    double *f;
} rec;

static int obs(void *ctx, double t, const double *x, const double *f)
{
    (void)t;
    (void)x;
    rec *r = ctx;
    r->f[r->n++] = f[0];
    return 0;
}

/* The fixed LTI track standing in for mt at x0 (split s): A, B, C of the frozen subsystem read
 * by probing deriv and output with unit vectors (it is linear, no constant part). */
static int frozen_lss(const wr_subsys *mv, wr_subsys *out, wr_error *e)
{
    const int n = mv->nstate;
    wr_lss *L = NULL;
    double *x = calloc((size_t)n, sizeof *x), *dx = calloc((size_t)n, sizeof *dx), u = 0.0, y;
    int rc = x && dx ? wr_lss_create(n, 1, &L, e) : WR_ENOMEM;
    for (int j = 0; !rc && j < n; j++) {
        x[j] = 1.0;
        mv->ops->deriv(mv->self, 0.0, x, &u, dx);
        for (int i = 0; i < n; i++) L->A[i * n + j] = dx[i];
        mv->ops->output(mv->self, 0.0, x, &y);
        L->C[j] = y;
        x[j] = 0.0;
    }
    if (!rc) {
        u = 1.0;
        mv->ops->deriv(mv->self, 0.0, x, &u, dx);
        for (int i = 0; i < n; i++) L->B[i] = dx[i];
        rc = wr_subsys_track_lss(L, out, e);
    }
    wr_lss_destroy(L);
    free(x);
    free(dx);
    return rc;
}

/* CPU seconds per simulated second of one wheel on track subsystem trk (best of 3 runs of
 * steps), the force history of the last run in r. */
static double cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double run_cost(const wr_subsys *trk, const wr_contact *hz, const wr_roughness_input *rin,
                       size_t steps, rec *r, double *h_s)
{
    wr_subsys sub[2] = {*trk};
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    wr_system *sys = NULL;
    wr_driver *d = NULL;
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    wr_system_contact c = {1, 0, 0, 0, *hz, rin};
    wr_error e = {0};
    double best = INFINITY;
    if (wr_subsys_wheel(&wp, &sub[1], &e) || wr_system_create(2, sub, 1, &c, &sys, &e) ||
        wr_driver_create(sys, &dp, &d, &e)) {
        fprintf(stderr, "bench_moving: %s\n", e.msg);
        exit(1);
    }
    for (int k = 0; k < 3; k++) {
        if (wr_driver_reset(d, 0.0, &e)) {
            fprintf(stderr, "bench_moving: %s\n", e.msg);
            exit(1);
        }
        r->n = 0;
        double t0 = cpu_s();
        wr_driver_run(d, steps, obs, r);
        best = fmin(best, (cpu_s() - t0) / ((double)steps * dp.h_s));
    }
    *h_s = dp.h_s;
    wr_driver_destroy(d);
    wr_system_destroy(sys);
    wr_subsys_destroy(&sub[1]);
    return best;
}

int main(int argc, char **argv)
{
    char cpu[256];
    bench_cpu_model(cpu, sizeof cpu);
    printf("bench_moving on %s\n", cpu);
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_DISCRETE);
    wr_moving_fit_params fp;
    wr_moving_fit_params_default(&fp);
    wr_moving_track *mt = NULL;
    wr_error e = {0};
    double t0 = bench_now_s();
    if (wr_moving_track_create(&tm, D_M, &fp, &mt, &e)) {
        fprintf(stderr, "bench_moving: %s\n", e.msg);
        return 1;
    }
    printf("bay fit (%d positions, %d poles): %.2f s\n", fp.n_positions,
           wr_moving_track_n_poles(mt), bench_now_s() - t0);
    wr_contact hz;
    wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL);
    wr_roughness_input rin = {0};
    rin.fn = zero;
    const size_t steps = 25600;
    rec r = {0, malloc(sizeof(double) * steps)};
    if (!r.f) return 1;
    const char *names[3] = {"C", "B", "SQRT"};
    for (int s = 0; s < 3; s++) {
        wr_subsys mv, still, lti;
        double h, sp;
        if (wr_subsys_track_moving(mt, (wr_moving_split)s, 0.0, V_BENCH, &mv, &e) ||
            wr_subsys_track_moving(mt, (wr_moving_split)s, 0.0, 0.0, &still, &e) ||
            frozen_lss(&still, &lti, &e)) {
            fprintf(stderr, "bench_moving: %s\n", e.msg);
            return 1;
        }
        double c_lti = run_cost(&lti, &hz, &rin, steps, &r, &h);
        double c_still = run_cost(&still, &hz, &rin, steps, &r, &h);
        double cost = run_cost(&mv, &hz, &rin, steps, &r, &h);
        wr_harmonic_amplitude ha[3];
        wr_sleeper_passing(r.f, r.n, h, V_BENCH, D_M, 0.08, 3, &sp, ha, NULL);
        printf("split %-4s: %d states; CPU s per simulated second: moving %.3f, the same LTV "
               "track at V = 0 %.3f, fixed LTI track %.3f (moving / fixed = %.1f); %.0f ns per "
               "step moving; V/d = %.2f Hz, harmonics %.1f, %.1f, %.1f N\n",
               names[s], mv.nstate, cost, c_still, c_lti, cost / c_lti, cost * h * 1e9, sp,
               ha[0].amplitude_N, ha[1].amplitude_N, ha[2].amplitude_N);
        wr_subsys_destroy(&mv);
        wr_subsys_destroy(&still);
        wr_subsys_destroy(&lti);
    }
    if (argc > 1 && !strcmp(argv[1], "--green-discrete")) {
        const double V = argc > 2 ? atof(argv[2]) : V_BENCH, W = argc > 3 ? atof(argv[3]) : 25e3;
        if (!(V > 0) || !(W > 0)) {
            fprintf(stderr, "bench_moving: --green-discrete V_m_s W_N: both positive\n");
            return 1;
        }
        wr_moving_green_params gp;
        wr_moving_green_params_default(&gp);
        wr_moving_green *g = NULL;
        t0 = bench_now_s();
        if (wr_moving_green_create(&tm, D_M, &gp, &g, &e)) {
            fprintf(stderr, "bench_moving: %s\n", e.msg);
            return 1;
        }
        const size_t n = 2500;
        double *f = malloc(sizeof(double) * n), sp;
        wr_harmonic_amplitude ha[3];
        if (!f || wr_moving_green_run(g, &hz, 600.0, W, &rin, 0.0, V, n, f, &e) ||
            wr_sleeper_passing(f, n, gp.dt_s, V, D_M, 0.08, 3, &sp, ha, &e)) {
            fprintf(stderr, "bench_moving: %s\n", e.msg);
            return 1;
        }
        printf("Green's function at %g m/s, %g N (table %.1f s): harmonics %.1f, %.1f, %.1f N\n",
               V, W, bench_now_s() - t0, ha[0].amplitude_N, ha[1].amplitude_N, ha[2].amplitude_N);
        free(f);
        wr_moving_green_destroy(g);
    }
    free(r.f);
    wr_moving_track_destroy(mt);
    return 0;
}
