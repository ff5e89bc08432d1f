/*
 * Multibody core benchmark (docs/multibody.md): cost per simulated second against the number
 * of wheels N and track states, Hertz contacts, harmonic roughness, dt = 0.2 s / 20480.
 *   - N = 1 on the SISO Table 2 track: the registered fused kernel (wr_sim's, bench_core) and
 *     the generic kernel of the integrator layer;
 *   - N = 1, 2, 4, 8 on an N-port block-diagonal MIMO track (N Table 2 blocks, 4N states): the
 *     generic kernel over the dense state space (O((4N)^2) per derivative);
 *   - N = 1, 2 wheels (0, 2.5 m: one bogie) on the continuous Table 1 track, its N x N
 *     receptance fitted with 16 and 32 common poles (20 Hz - 5 kHz, 80 points), made passive
 *     to 20 kHz and realised as one nN-state space (wr_mimo_fit_realise): the track a
 *     multi-wheel run uses; N = 4: two such bogies in one dense 4n-state space.
 * Reported: wall and CPU seconds per simulated second (best of 3 runs of 0.1 s), ns per step,
 * and the ratio to the paper's path (1 rigid wheel, 4-state Table 2 track, fused kernel). No
 * timing is asserted; the load average is printed because the machine may be shared.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "wrsim.h"

#include "bench_util.h"

/* Wall and CPU seconds per simulated second for a system, best of 3 runs of 0.1 s each;
 * max_dyn: max |f - W| over contact 0 in the last run (N), to show the run stayed bounded. */
typedef struct bcost {
    double wall, cpu, max_dyn;
} bcost;

static int cost(wr_system *sys, wr_kernel_policy k, const char **name, bcost *c)
{
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    dp.kernel = k;
    wr_driver *d = NULL;
    if (wr_driver_create(sys, &dp, &d, NULL)) return -1;
    *name = wr_driver_kernel_name(d);
    const size_t steps = 10240;
    double best = 1e9, best_cpu = 1e9;
    for (int rep = 0; rep < 3; rep++) {
        double t0 = bench_now_s(), c0 = bench_cpu_s();
        wr_driver_reset_stats(d);
        wr_driver_run(d, steps, NULL, NULL);
        best = fmin(best, bench_now_s() - t0);
        best_cpu = fmin(best_cpu, bench_cpu_s() - c0);
    }
    wr_contact_stats st;
    wr_driver_get_stats(d, 0, &st);
    c->max_dyn = fmax(st.max_force_N - 25e3, 25e3 - st.min_force_N);
    wr_driver_destroy(d);
    c->wall = best / ((double)steps * dp.h_s);
    c->cpu = best_cpu / ((double)steps * dp.h_s);
    return 0;
}

static void row(const char *track, int N, int states, const char *kernel, const bcost *c,
                double steps_per_s, double ref)
{
    printf("%-24s %-7d %-7d %-22s %12.4f %12.4f %10.1f %8.1f %10.0f\n", track, N, states, kernel,
           c->wall, c->cpu, 1e9 * c->cpu / steps_per_s, ref > 0 ? c->cpu / ref : 1.0, c->max_dyn);
}

/* The continuous Table 1 track's N x N receptance at x[0..N-1] fitted with n_poles common
 * poles (20 Hz - 5 kHz, 80 log points), made passive on 20 Hz - 20 kHz (residue perturbation)
 * and realised; prints the fit error and what passivity needed. */
static wr_lss *fitted_track(int N, const double *x, int n_poles)
{
    enum { NK = 80 };
    static double f[NK];
    static double complex h[4 * NK];
    double t0 = bench_now_s();
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    for (int k = 0; k < NK; k++) {
        f[k] = 20.0 * pow(250.0, k / (NK - 1.0));
        for (int p = 0; p < N; p++)
            for (int q = 0; q < N; q++)
                if (wr_track_transfer(&tm, x[q], x[p], f[k], &h[k * N * N + p * N + q], NULL))
                    return NULL;
    }
    wr_mimo_fit_params prm;
    wr_mimo_fit_params_default(&prm);
    prm.n_poles = n_poles;
    wr_mimo_fit *m = NULL;
    wr_lss *L = NULL;
    wr_passivity_report rep;
    wr_error err = {0};
    int prc = WR_OK;
    if (wr_mimo_fit_create(&prm, N, NK, f, h, &m, &err) ||
        ((prc = wr_mimo_fit_enforce_passivity(m, NK, f, h, 20.0, 20000.0, 400, 10, &rep, &err)) &&
         prc != WR_ECONVERGE) ||
        wr_mimo_fit_realise(m, &L, &err)) {
        printf("  fit N = %d, %d poles: %s\n", N, n_poles, err.msg);
        wr_mimo_fit_destroy(m);
        return NULL;
    }
    printf("  fit %d-port, %d poles: rms %.2f dB (%.2f dB before passivity), %s on 20 Hz-20 kHz; "
           "set-up %.2f s\n",
           N, n_poles, rep.rms_dB_after, rep.rms_dB_before,
           prc ? "NOT passive (refused; timed all the same, its force is not meaningful)"
           : rep.enforced ? "made passive" : "passive as fitted",
           bench_now_s() - t0);
    wr_mimo_fit_destroy(m);
    return L;
}

/* Block-diagonal union of two MIMO state spaces (ports of a, then of b). */
static wr_lss *lss_union(const wr_lss *a, const wr_lss *b)
{
    wr_lss *L = NULL;
    int n = a->n + b->n, p = a->p + b->p;
    if (wr_lss_create(n, p, &L, NULL)) return NULL;
    for (int k = 0; k < 2; k++) {
        const wr_lss *s = k ? b : a;
        int o = k ? a->n : 0, q = k ? a->p : 0;
        for (int i = 0; i < s->n; i++) {
            for (int j = 0; j < s->n; j++) L->A[(o + i) * n + o + j] = s->A[i * s->n + j];
            for (int j = 0; j < s->p; j++) L->B[(o + i) * p + q + j] = s->B[i * s->p + j];
        }
        for (int i = 0; i < s->p; i++)
            for (int j = 0; j < s->n; j++) L->C[(q + i) * n + o + j] = s->C[i * s->n + j];
    }
    return L;
}

/* N rigid wheels on the MIMO track L, Hertz contacts, the same harmonic roughness. */
static int run_mimo(const wr_lss *L, int N, const wr_wheel_params *wp, wr_contact hz,
                    wr_roughness_input *rin, const char *track, double steps_per_s, double ref)
{
    wr_subsys sub[9];
    wr_system_contact c[8];
    if (wr_subsys_track_lss(L, &sub[0], NULL)) return 1;
    for (int j = 0; j < N; j++) {
        wr_subsys_wheel(wp, &sub[1 + j], NULL);
        c[j] = (wr_system_contact){1 + j, 0, 0, j, hz, rin};
    }
    wr_system *sys = NULL;
    int rc = wr_system_create(1 + N, sub, N, c, &sys, NULL);
    const char *name = "";
    bcost bc;
    if (!rc && !(rc = cost(sys, WR_KERNEL_AUTO, &name, &bc)))
        row(track, N, L->n + 2 * N, name, &bc, steps_per_s, ref);
    wr_system_destroy(sys);
    for (int i = 0; i <= N; i++) wr_subsys_destroy(&sub[i]);
    return rc;
}

int main(void)
{
    char cpu[256], load[64];
    bench_cpu_model(cpu, sizeof cpu);
    bench_loadavg(load, sizeof load);
    printf("CPU: %s; load average %s\n", cpu, load);
    wr_tf tf;
    wr_tf_table2(&tf);
    wr_ss *ss = NULL;
    if (wr_ss_from_tf(&tf, WR_SS_OBSERVABLE, &ss, NULL)) return 1;
    wr_contact hz;
    wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL);
    wr_harmonic_roughness h = {20e-6, 180.0, 0.0};
    wr_roughness_input rin = {0};
    rin.fn = wr_roughness_harmonic;
    rin.ctx = &h;
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    const double steps_per_s = 20480.0 / 0.2;
    printf("%-24s %-7s %-7s %-22s %12s %12s %10s %8s %10s\n", "track", "wheels", "states",
           "kernel", "wall s/sim s", "CPU s/sim s", "ns/step", "x paper", "max|f-W| N");
    double ref = 0;
    {
        wr_subsys sub[2];
        wr_subsys_track_ss(ss, &sub[0], NULL);
        wr_subsys_wheel(&wp, &sub[1], NULL);
        wr_system_contact c = {1, 0, 0, 0, hz, &rin};
        wr_system *sys = NULL;
        if (wr_system_create(2, sub, 1, &c, &sys, NULL)) return 1;
        for (int k = 0; k < 2; k++) {
            const char *name = "";
            bcost bc;
            if (cost(sys, k ? WR_KERNEL_GENERIC : WR_KERNEL_AUTO, &name, &bc)) return 1;
            if (!k) ref = bc.cpu;
            row("Table 2 SISO", 1, 6, name, &bc, steps_per_s, ref);
        }
        wr_system_destroy(sys);
        wr_subsys_destroy(&sub[0]);
        wr_subsys_destroy(&sub[1]);
    }
    for (int N = 1; N <= 8; N *= 2) {
        const wr_ss *blocks[8] = {ss, ss, ss, ss, ss, ss, ss, ss};
        wr_lss *L = NULL;
        if (wr_lss_from_ss_blocks(N, blocks, &L, NULL)) return 1;
        int rc = run_mimo(L, N, &wp, hz, &rin, "Table 2 blocks (4/port)", steps_per_s, ref);
        wr_lss_destroy(L);
        if (rc) return 1;
    }
    /* N = 4: two bogies (0, 2.5 m and 17.5, 20 m), each bogie's 2-port fit; one dense
     * 4n-state space as a 4-port fit would be (a common-pole fit over 17.5 m is ill-conditioned:
     * the near-delay of the long transfer, docs/multibody.md), uncoupled between the bogies */
    const double x[2] = {0.0, 2.5};
    const int poles[2] = {16, 32};
    for (int ip = 0; ip < 2; ip++)
        for (int N = 1; N <= 4; N *= 2) {
            wr_lss *L = N < 4 ? fitted_track(N, x, poles[ip]) : NULL;
            if (N == 4) {
                wr_lss *b = fitted_track(2, x, poles[ip]);
                L = b ? lss_union(b, b) : NULL;
                wr_lss_destroy(b);
            }
            if (!L) continue;
            char name[64];
            snprintf(name, sizeof name, "continuous fit %d poles", poles[ip]);
            int rc = run_mimo(L, N, &wp, hz, &rin, name, steps_per_s, ref);
            wr_lss_destroy(L);
            if (rc) return 1;
        }
    bench_loadavg(load, sizeof load);
    printf("load average at the end %s (x paper: CPU time per simulated second over the fused "
           "4-state kernel's)\n", load);
    wr_ss_destroy(ss);
    return 0;
}
