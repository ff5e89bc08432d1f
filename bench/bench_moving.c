/*
 * Moving-wheel benchmark (docs/multibody.md "Moving wheel"): set-up cost of the bay fit, cost
 * per simulated second of the LTV track for each residue split (rigid wheel, Hertz, no
 * roughness, V = 40 m/s, dt = 0.2 s / 20480), and the sleeper-passing harmonics of each split.
 * With the argument --green-discrete it also tabulates the moving Green's function of the
 * discrete track (~1 min) and prints its harmonics beside the splits' (the comparison quoted in
 * docs/multibody.md).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim.h"

#include "bench_util.h"

#define D_M 0.6
#define V_M_S 40.0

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
        wr_subsys sub[2];
        wr_wheel_params wp;
        wr_wheel_params_default(&wp);
        wr_system *sys = NULL;
        wr_driver *d = NULL;
        wr_driver_params dp;
        wr_driver_params_default(&dp);
        wr_system_contact c = {1, 0, 0, 0, hz, &rin};
        if (wr_subsys_track_moving(mt, (wr_moving_split)s, 0.0, V_M_S, &sub[0], &e) ||
            wr_subsys_wheel(&wp, &sub[1], &e) || wr_system_create(2, sub, 1, &c, &sys, &e) ||
            wr_driver_create(sys, &dp, &d, &e) || wr_driver_reset(d, 0.0, &e)) {
            fprintf(stderr, "bench_moving: %s\n", e.msg);
            return 1;
        }
        r.n = 0;
        t0 = bench_now_s();
        wr_driver_run(d, steps, obs, &r);
        double cost = (bench_now_s() - t0) / ((double)steps * dp.h_s);
        double sp;
        wr_harmonic_amplitude ha[3];
        wr_sleeper_passing(r.f, r.n, dp.h_s, V_M_S, D_M, 0.08, 3, &sp, ha, NULL);
        printf("split %-4s: %.3f s per simulated second; V/d = %.2f Hz, harmonics %.1f, %.1f, "
               "%.1f N\n", names[s], cost, sp, ha[0].amplitude_N, ha[1].amplitude_N,
               ha[2].amplitude_N);
        wr_driver_destroy(d);
        wr_system_destroy(sys);
        wr_subsys_destroy(&sub[0]);
        wr_subsys_destroy(&sub[1]);
    }
    if (argc > 1 && !strcmp(argv[1], "--green-discrete")) {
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
        if (!f || wr_moving_green_run(g, &hz, 600.0, 25e3, &rin, 0.0, V_M_S, n, f, &e) ||
            wr_sleeper_passing(f, n, gp.dt_s, V_M_S, D_M, 0.08, 3, &sp, ha, &e)) {
            fprintf(stderr, "bench_moving: %s\n", e.msg);
            return 1;
        }
        printf("Green's function (table %.1f s): harmonics %.1f, %.1f, %.1f N\n",
               bench_now_s() - t0, ha[0].amplitude_N, ha[1].amplitude_N, ha[2].amplitude_N);
        free(f);
        wr_moving_green_destroy(g);
    }
    free(r.f);
    wr_moving_track_destroy(mt);
    return 0;
}
