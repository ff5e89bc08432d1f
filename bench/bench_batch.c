/*
 * Batched kernel benchmark (issue 11 part 4): case-steps per second of the scalar fused kernel
 * and of wr_sim_batch_run() with 4, 8 and 16 cases (and 32, and 8 NL + 8 linearised), on one
 * and on two OpenMP threads, and the ratio to the scalar kernel on one thread (timed beside
 * each repetition, the median of the ratios).
 * Each case: Table 2 track, Hertz contact, its own load and harmonic roughness table (the
 * harmonic study's input), 0.5 s simulated per repetition. Median of 7 repetitions (the
 * machine is shared: medians are robust to another process taking a core for a while);
 * one-thread runs are timed in thread CPU time (what a free core would give), two-thread
 * runs by the wall clock (they suffer from any other load: the best of 7 is reported, the
 * repetition least disturbed, with the median) and by process CPU time (2 x work / CPU time;
 * a thread spinning at a barrier counts, so it is disturbed too). The 2-thread ratios
 * are to 2 x the 1-thread scalar rate (two free cores of scalar runs; the scalar 2-thread line
 * shows how close two scalar threads come to it: 2x by CPU time means two real cores, not two
 * hyperthreads of one).
 * Target: >= 4x the scalar throughput on two cores.
 * Then the random study that uses the batch: 32 realisations of the corrugated spectrum at
 * 25 kN (wr_random_realisations: groups of realisations in lanes) against the same 32 runs one
 * at a time (wr_random_run: the scalar kernel), 1 and 2 threads, results compared bit for bit;
 * and the Fig. 5 sweep with its runs in lanes (harmonic_lanes.c) against one run at a time.
 */
#include <complex.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "wrsim.h"
#include "sim/sim_internal.h"
#include "study/harmonic_internal.h"

#include "bench_util.h"

#define NREP 7
#define MAXC 32

typedef struct bcase {
    double table[2 * 128];
    wr_roughness_input in;
    wr_sim_params p;
    wr_contact law;
} bcase;

static wr_ss *g_ss;
static wr_track_ops g_ops;
static bcase g_c[2 * MAXC];

static void make_case(int i, int linear)
{
    bcase *c = &g_c[i];
    wr_sim_params_default(&c->p);
    c->p.load_N = 25e3 * (0.8 + 0.02 * (i % 16));
    wr_contact hz;
    wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL);
    c->law = hz;
    if (linear) wr_contact_linearise(&hz, c->p.load_N, &c->law, NULL);
    const int N = 128; /* steps per period */
    for (int k = 0; k < 2 * N; k++)
        c->table[k] = (20e-6 + 1e-6 * (i % 7)) * sin(M_PI * k / N + 0.1 * i);
    memset(&c->in, 0, sizeof c->in);
    c->in.samples_m = c->table;
    c->in.n_samples = (size_t)(2 * N);
    c->in.sample_dt_s = 0.5 * c->p.dt_s;
    c->in.periodic = 1;
}

/* CPU time of the calling thread (s): on one thread, immune to the time other processes of
 * the shared machine take from it; two-thread runs are timed by the wall clock. */
static double thread_cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* CPU time of the whole process (s): on 2 threads, nthreads x work / (this time) is the rate
 * two free cores would give (what other processes take from the cores does not count; a
 * thread waiting at a barrier spins, which does). */
static double process_cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The 2-thread statistic: the best repetition (the one least disturbed by the other processes
 * of the shared machine); *med (if not NULL): the median. */
static double best_of(double *v, int n, double *med);

static double median(double *v, int n)
{
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && v[j] < v[j - 1]; j--) {
            double t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
    return v[n / 2];
}

static double best_of(double *v, int n, double *med)
{
    double m = median(v, n); /* sorts v */
    if (med) *med = m;
    return v[n - 1];
}

/* Scalar: nthreads independent cases, one per thread; case-steps per second (median); *cpu:
 * the rate by process CPU time (2 threads). */
static double scalar_rate(int nthreads, size_t steps, double *cpu)
{
    wr_sim *s[2] = {NULL, NULL};
    for (int t = 0; t < nthreads; t++)
        if (wr_sim_create(&g_c[t].p, &g_c[t].law, &g_ops, &g_c[t].in, &s[t], NULL)) return NAN;
    double r[NREP], c[NREP];
    double (*clk)(void) = nthreads == 1 ? thread_cpu_s : bench_now_s;
    for (int rep = 0; rep < NREP; rep++) {
        double t0 = clk(), c0 = process_cpu_s();
#pragma omp parallel for num_threads(nthreads) schedule(static, 1)
        for (int t = 0; t < nthreads; t++) wr_sim_run(s[t], steps, NULL, NULL);
        r[rep] = (double)nthreads * (double)steps / (clk() - t0);
        c[rep] = (double)nthreads * (double)nthreads * (double)steps / (process_cpu_s() - c0);
    }
    for (int t = 0; t < nthreads; t++) wr_sim_destroy(s[t]);
    if (nthreads == 1) {
        *cpu = median(c, NREP);
        return median(r, NREP);
    }
    *cpu = best_of(c, NREP, NULL);
    return best_of(r, NREP, NULL);
}

/* Batch of n cases (nlin of them linearised) on nthreads threads; *ratio: the median over
 * repetitions of the batch's rate over the scalar kernel's, each repetition timing one scalar
 * case on one thread just before the batch (so both see the same load on the shared machine).
 * *isa in: an instruction set to force, or -1; out: the one used. */
static double batch_rate(int n, int nlin, int nthreads, size_t steps, wr_simd_isa *isa,
                         double *ratio, double *cpu, double *med)
{
    int force = (int)*isa >= 0 && *isa <= WR_SIMD_GENERIC;
    wr_sim *s[MAXC], *ref = NULL;
    size_t ns[MAXC];
    for (int i = 0; i < n; i++) {
        make_case(i, i >= n - nlin);
        if (wr_sim_create(&g_c[i].p, &g_c[i].law, &g_ops, &g_c[i].in, &s[i], NULL)) return NAN;
        ns[i] = steps;
    }
    bcase *rc = &g_c[2 * MAXC - 1];
    *rc = g_c[0];
    rc->in.samples_m = rc->table;
    if (wr_sim_create(&rc->p, &rc->law, &g_ops, &rc->in, &ref, NULL)) return NAN;
    wr_sim_batch *b = NULL;
    if (force ? wr_sim_batch_create_isa(s, n, *isa, &b, NULL) : wr_sim_batch_create(s, n, &b, NULL))
        return NAN;
    *isa = wr_sim_batch_isa(b);
    omp_set_num_threads(nthreads);
    wr_sim_batch_run(b, ns, NULL, NULL, NULL); /* warm up */
    double r[NREP], q[NREP], c[NREP];
    double (*clk)(void) = nthreads == 1 ? thread_cpu_s : bench_now_s;
    for (int rep = 0; rep < NREP; rep++) {
        double t0 = thread_cpu_s();
        wr_sim_run(ref, steps, NULL, NULL);
        double scalar = (double)steps / (thread_cpu_s() - t0);
        t0 = clk();
        double c0 = process_cpu_s();
        wr_sim_batch_run(b, ns, NULL, NULL, NULL);
        r[rep] = (double)n * (double)steps / (clk() - t0);
        c[rep] = (double)nthreads * (double)n * (double)steps / (process_cpu_s() - c0);
        q[rep] = r[rep] / scalar;
    }
    wr_sim_batch_destroy(b);
    wr_sim_destroy(ref);
    for (int i = 0; i < n; i++) wr_sim_destroy(s[i]);
    if (nthreads == 1) {
        *cpu = median(c, NREP);
        *ratio = median(q, NREP);
        *med = median(r, NREP);
        return *med;
    }
    *cpu = best_of(c, NREP, NULL);
    *ratio = best_of(q, NREP, NULL);
    return best_of(r, NREP, med);
}

static double complex alpha_tf(const void *ctx, double f_Hz)
{
    return wr_tf_eval(ctx, 2 * M_PI * f_Hz);
}

/* The random study through the batch against one run at a time. */
static int random_study(void)
{
    enum { NREAL = 32 };
    wr_band_spectrum bs;
    wr_error err = {0};
    if (wr_random_spectrum_bands("corrugated", NULL, NAN, 50, 5000, &bs, NULL, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    wr_tf tf;
    wr_tf_table2(&tf);
    wr_contact hz;
    wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL);
    wr_random_params p;
    wr_random_params_default(&p);
    wr_synth_params sp;
    wr_synth_params_default(&sp);
    static wr_random_result one[NREAL], many[NREAL];
    for (int th = 1; th <= 2; th++) {
        omp_set_num_threads(th);
        double t_one[3], t_many[3];
        double (*clk)(void) = th == 1 ? thread_cpu_s : bench_now_s;
        for (int rep = 0; rep < 3; rep++) {
            double t0 = clk();
            int bad = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : bad)
            for (int j = 0; j < NREAL; j++) {
                wr_synth_params q = sp;
                q.seed = sp.seed + (uint32_t)j;
                wr_rough_series *s = NULL;
                bad += wr_rough_synth(&bs, &q, &s, NULL) != 0 ||
                       wr_random_run(&p, &hz, &g_ops, s, alpha_tf, &tf, NULL, NULL, &one[j],
                                     NULL) != 0;
                wr_rough_series_destroy(s);
            }
            t_one[rep] = clk() - t0;
            t0 = clk();
            bad += wr_random_realisations(&p, &hz, &g_ops, &bs, &sp, NREAL, alpha_tf, &tf, many,
                                          NULL, &err) != 0;
            t_many[rep] = clk() - t0;
            if (bad) {
                fprintf(stderr, "random study failed: %s\n", err.msg);
                return 1;
            }
        }
        int same = 1;
        for (int j = 0; j < NREAL; j++) same &= !memcmp(&one[j], &many[j], sizeof one[j]);
        double a = median(t_one, 3), b = median(t_many, 3);
        printf("random study, %d realisations (corrugated, 25 kN), %d thread(s): one at a time "
               "%.3f s, in SIMD groups %.3f s (%s): %.2fx; results %s\n",
               NREAL, th, a, b, th == 1 ? "CPU time" : "wall", a / b,
               same ? "bit-identical" : "DIFFER");
    }
    return 0;
}

/* The Fig. 5 sweep (21 TM 852 bands, 25 and 50 kN, roughness scales 1 and 3: 84 rows, 168
 * harmonic runs to steady state) with its runs one at a time per thread (1 lane: the scalar
 * kernel) and in lane groups of 16 per thread; rows compared bit for bit. Times: thread CPU
 * time on 1 thread, wall on 2; the best of 3. Case-steps: the RK4 steps of every run. */
static int sweep_study(void)
{
    wr_band b[WR_TM852_NBANDS];
    wr_bands_tm852(b);
    double f[WR_TM852_NBANDS];
    for (int i = 0; i < WR_TM852_NBANDS; i++) f[i] = b[i].centre_Hz;
    wr_tf tf;
    wr_tf_table2(&tf);
    wr_contact hz, lin;
    wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    static wr_sweep_row rows[2][4][WR_TM852_NBANDS];
    const int lanes[2] = {1, WR_HARMONIC_SWEEP_LANES};
    double base1 = 0.0;
    for (int th = 1; th <= 2; th++) {
        wr_set_num_threads(th, NULL);
        double (*clk)(void) = th == 1 ? thread_cpu_s : bench_now_s;
        double t[2];
        size_t nsteps = 0;
        for (int k = 0; k < 2; k++) {
            t[k] = HUGE_VAL;
            for (int rep = 0; rep < 3; rep++) {
                double t0 = clk();
                nsteps = 0;
                for (int c = 0; c < 4; c++) {
                    hp.sim.load_N = c & 1 ? 50e3 : 25e3;
                    wr_contact_linearise(&hz, hp.sim.load_N, &lin, NULL);
                    wr_sweep_row *r = rows[k][c];
                    if (wr_harmonic_sweep_lanes_(&hp, f, WR_TM852_NBANDS, c & 2 ? 3.0 : 1.0, &hz,
                                                 &lin, &g_ops, alpha_tf, &tf, r, lanes[k], NULL))
                        return 1;
                    for (int i = 0; i < WR_TM852_NBANDS; i++)
                        nsteps += (size_t)llround(r[i].nl.t_steady_s / r[i].nl.dt_s) +
                                  (size_t)llround(r[i].lin.t_steady_s / r[i].lin.dt_s);
                }
                t[k] = fmin(t[k], clk() - t0);
            }
        }
        int same = !memcmp(rows[0], rows[1], sizeof rows[0]);
        if (th == 1) base1 = t[0];
        printf("Fig. 5 sweep, 84 rows (168 runs, %.1f M case-steps), %d thread(s) (%s): one run "
               "at a time %.3f s (%.1f M case-steps/s), %d lanes per thread %.3f s (%.1f M "
               "case-steps/s): %.2fx; %.2fx the one-at-a-time sweep on 1 thread; rows %s\n",
               1e-6 * (double)nsteps, th, th == 1 ? "CPU time" : "wall", t[0],
               1e-6 * (double)nsteps / t[0], lanes[1], t[1], 1e-6 * (double)nsteps / t[1],
               t[0] / t[1], base1 / t[1], same ? "bit-identical" : "DIFFER");
    }
    wr_set_num_threads(0, NULL);
    return 0;
}

int main(int argc, char **argv)
{
    (void)argc;
    /* OpenMP's default wait policy (spin a while, then sleep) made the 2-thread runs bimodal on
     * this virtual machine: a worker woken from sleep took ~6 ms to start, so a 2.3 ms
     * repetition measured 0.57x one thread in about half of the runs, 2.0x in the others (the
     * same with "passive" or "active": always 2.0x). libgomp reads the policy at start-up, so
     * the benchmark sets it and starts again. */
    if (!getenv("OMP_WAIT_POLICY")) {
        setenv("OMP_WAIT_POLICY", "passive", 1);
        execv("/proc/self/exe", argv);
    }
    char cpu[256];
    bench_cpu_model(cpu, sizeof cpu);
    double load[3] = {0, 0, 0};
    FILE *la = fopen("/proc/loadavg", "r");
    if (la) {
        if (fscanf(la, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = NAN;
        fclose(la);
    }
    printf("CPU: %s; best SIMD: %s; load average %.2f %.2f %.2f; OMP_WAIT_POLICY=%s\n", cpu,
           wr_simd_isa_name(wr_simd_isa_best()), load[0], load[1], load[2],
           getenv("OMP_WAIT_POLICY") ? getenv("OMP_WAIT_POLICY") : "(default)");
    wr_tf tf;
    wr_tf_table2(&tf);
    if (wr_ss_from_tf(&tf, WR_SS_OBSERVABLE, &g_ss, NULL)) return 1;
    wr_track_ops_from_ss(g_ss, &g_ops);
    for (int i = 0; i < 2; i++) make_case(i, 0);
    const size_t steps = 51200; /* 0.5 s */
    double c1, c2, s1 = scalar_rate(1, steps, &c1), s2 = scalar_rate(2, steps, &c2);
    printf("scalar fused kernel, 1 thread : %7.2f M case-steps/s (%.1f ns/step, thread CPU time)\n",
           s1 * 1e-6, 1e9 / s1);
    printf("scalar fused kernel, 2 threads: %7.2f M case-steps/s wall (%.2fx 1 thread); by CPU "
           "time %7.2f M case-steps/s (%.2fx)\n",
           s2 * 1e-6, s2 / s1, c2 * 1e-6, c2 / s1);
    printf("(ratios: to the scalar kernel on 1 thread timed beside each repetition, and on 2 "
           "threads to 2 x that, the scalar rate of two free cores)\n");
    const int sizes[5][2] = {{4, 0}, {8, 0}, {16, 0}, {32, 0}, {16, 8}};
    double best2 = 0.0, cpu2 = 0.0;
    for (int th = 1; th <= 2; th++)
        for (int k = 0; k < 5; k++) {
            wr_simd_isa isa = (wr_simd_isa)-1;
            double q, c, med, r = batch_rate(sizes[k][0], sizes[k][1], th, steps, &isa, &q, &c, &med);
            char label[64];
            snprintf(label, sizeof label, "%d cases%s", sizes[k][0],
                     sizes[k][1] ? " (8 NL + 8 lin)" : "");
            if (th == 1) {
                printf("batch %-6s %-20s 1 thread : %7.2f M case-steps/s = %5.2fx scalar\n",
                       wr_simd_isa_name(isa), label, r * 1e-6, q);
            } else {
                /* q: to one scalar thread; two free cores of scalar runs give at most 2x that */
                printf("batch %-6s %-20s 2 threads: %7.2f M case-steps/s wall (median %.2f) = "
                       "%5.2fx scalar (1 thread), %5.2fx scalar (2 threads); by CPU time %7.2f M "
                       "= %5.2fx scalar (2 threads)\n",
                       wr_simd_isa_name(isa), label, r * 1e-6, med * 1e-6, q, q / 2.0, c * 1e-6,
                       c / (2.0 * s1));
                if (sizes[k][0] == 16 && !sizes[k][1]) {
                    best2 = q / 2.0;
                    cpu2 = c / (2.0 * s1);
                }
            }
        }
    printf("target >= 4x the scalar throughput on two cores (16 cases, 2 threads against 2 scalar "
           "threads): wall %.2fx (%s), by CPU time %.2fx (%s)\n",
           best2, best2 >= 4.0 ? "met" : "NOT met", cpu2, cpu2 >= 4.0 ? "met" : "NOT met");
    for (int isa = wr_simd_isa_best(); isa <= WR_SIMD_GENERIC; isa++) {
        wr_simd_isa is = (wr_simd_isa)isa;
        double q, c, med, r = batch_rate(16, 0, 1, steps, &is, &q, &c, &med);
        printf("batch %-6s (forced) 16 cases, 1 thread: %7.2f M case-steps/s = %5.2fx scalar\n",
               wr_simd_isa_name(is), r * 1e-6, q);
    }
    if (random_study() != 0) return 1;
    if (sweep_study() != 0) return 1;
    wr_ss_destroy(g_ss);
    return 0;
}
