/*
 * Multibody core benchmark (docs/multibody.md): cost per simulated second against the number
 * of wheels N and track states, Hertz contacts, harmonic roughness, dt = 0.2 s / 20480.
 *   - N = 1 on the SISO Table 2 track: the registered fused kernel (wr_sim's, bench_core) and
 *     the generic kernel of the integrator layer;
 *   - N = 1, 2, 4, 8 on an N-port block-diagonal MIMO track (N Table 2 blocks, 4N states): the
 *     generic kernel over the dense state space (O((4N)^2) per derivative).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "wrsim.h"

#include "bench_util.h"

/* Seconds of wall time per simulated second for a system, best of 3 runs of 0.1 s. */
static double cost(wr_system *sys, wr_kernel_policy k, const char **name)
{
    wr_driver_params dp;
    wr_driver_params_default(&dp);
    dp.kernel = k;
    wr_driver *d = NULL;
    if (wr_driver_create(sys, &dp, &d, NULL)) return -1;
    *name = wr_driver_kernel_name(d);
    const size_t steps = 10240;
    double best = 1e9;
    for (int rep = 0; rep < 3; rep++) {
        double t0 = bench_now_s();
        wr_driver_run(d, steps, NULL, NULL);
        best = fmin(best, bench_now_s() - t0);
    }
    wr_driver_destroy(d);
    return best / ((double)steps * dp.h_s);
}

int main(void)
{
    char cpu[256];
    bench_cpu_model(cpu, sizeof cpu);
    printf("CPU: %s\n", cpu);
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
    printf("%-10s %-8s %-8s %-22s %14s %12s\n", "track", "wheels", "states", "kernel",
           "s per sim. s", "ns/step");
    {
        wr_subsys sub[2];
        wr_subsys_track_ss(ss, &sub[0], NULL);
        wr_subsys_wheel(&wp, &sub[1], NULL);
        wr_system_contact c = {1, 0, 0, 0, hz, &rin};
        wr_system *sys = NULL;
        if (wr_system_create(2, sub, 1, &c, &sys, NULL)) return 1;
        for (int k = 0; k < 2; k++) {
            const char *name = "";
            double s = cost(sys, k ? WR_KERNEL_GENERIC : WR_KERNEL_AUTO, &name);
            printf("%-10s %-8d %-8d %-22s %14.4f %12.1f\n", "SISO", 1, 6, name, s,
                   1e9 * s / steps_per_s);
        }
        wr_system_destroy(sys);
        wr_subsys_destroy(&sub[0]);
        wr_subsys_destroy(&sub[1]);
    }
    for (int N = 1; N <= 8; N *= 2) {
        const wr_ss *blocks[8] = {ss, ss, ss, ss, ss, ss, ss, ss};
        wr_lss *L = NULL;
        if (wr_lss_from_ss_blocks(N, blocks, &L, NULL)) return 1;
        wr_subsys sub[9];
        wr_subsys_track_lss(L, &sub[0], NULL);
        wr_system_contact c[8];
        for (int j = 0; j < N; j++) {
            wr_subsys_wheel(&wp, &sub[1 + j], NULL);
            c[j] = (wr_system_contact){1 + j, 0, 0, j, hz, &rin};
        }
        wr_system *sys = NULL;
        if (wr_system_create(1 + N, sub, N, c, &sys, NULL)) return 1;
        const char *name = "";
        double s = cost(sys, WR_KERNEL_AUTO, &name);
        printf("%-10s %-8d %-8d %-22s %14.4f %12.1f\n", "MIMO", N, 6 * N, name, s,
               1e9 * s / steps_per_s);
        wr_system_destroy(sys);
        for (int i = 0; i <= N; i++) wr_subsys_destroy(&sub[i]);
        wr_lss_destroy(L);
    }
    wr_ss_destroy(ss);
    return 0;
}
