/*
 * bench_random: wall time of the whole TM 852 section 4 study (4 spectra x 7 loads, both
 * contact models, REALISATIONS realisations per case) on 1 and 2 threads, and the simulated
 * seconds per wall second per core (simulated time = (transient + analysed) x 2 models, summed
 * over runs). No assertions on time. Usage: bench_random [realisations, default 1]
 */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wrsim.h"

#include "bench_util.h"

static wr_tf tf;
static double complex alpha_R(const void *ctx, double f_Hz)
{
    (void)ctx;
    return wr_tf_eval(&tf, 2.0 * M_PI * f_Hz);
}

int main(int argc, char **argv)
{
    int nreal = argc > 1 ? atoi(argv[1]) : 1;
    if (nreal < 1) nreal = 1;
    const double *loads = wr_tm852_loads_N(); /* the paper's 7 loads */
    wr_band_spectrum bs[4];
    wr_error err = {0};
    for (int i = 0; i < 4; i++)
        if (wr_random_spectrum_bands(wr_tm852_spectrum_name(i), NULL, NAN, 50, 5000, &bs[i], NULL, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
    wr_tf_table2(&tf);
    wr_ss *ss = NULL;
    wr_track_ops ops;
    wr_contact hz;
    if (wr_ss_from_tf(&tf, WR_SS_AUTO, &ss, &err) || wr_contact_hertz(WR_TABLE1_C_H, &hz, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    wr_track_ops_from_ss(ss, &ops);
    wr_random_params p;
    wr_random_params_default(&p);
    wr_random_grid grid;
    wr_random_grid_default(&grid);
    grid.spectra = bs;
    grid.nspectra = 4;
    grid.loads_N = loads;
    grid.nloads = 7;
    grid.nrealisations = nreal;
    wr_random_case *cases = calloc(28, sizeof *cases);
    if (!cases) return 1;
    printf("bench_random: study 4 spectra x 7 loads x %d realisation(s), both models\n", nreal);
    for (int threads = 1; threads <= 2; threads++) {
        omp_set_num_threads(threads);
        double t0 = bench_now_s();
        int rc = wr_random_study(&p, &hz, &ops, alpha_R, NULL, &grid, NULL, NULL, cases, &err);
        double wall = bench_now_s() - t0;
        if (rc) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
        double sim = 0.0; /* per realisation, both models; realisations alike in length */
        for (int c = 0; c < 28; c++)
            sim += 2.0 * (cases[c].first.nl.transient_s + cases[c].first.analysed_s);
        sim *= nreal;
        printf("  %d thread(s): %.3f s wall, %.1f simulated s, %.1f simulated s per wall s per "
               "core\n",
               threads, wall, sim, sim / wall / threads);
    }
    free(cases);
    wr_ss_destroy(ss);
    return 0;
}
