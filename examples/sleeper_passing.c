/*
 * examples/sleeper_passing.c: the sleeper-passing force of a wheel rolling over the Table 1
 * discrete track at 50 kN with no roughness, by three methods (docs/engineering.md section 5,
 * docs/multibody.md "The ring track"):
 *   - periodic: the steady Floquet-Bloch harmonic balance of the infinite exact track, the
 *     hysteretic damping exact (wr_periodic_sleeper_passing; the reference);
 *   - ring: the modal ring track in the time domain (wr_model_spec.time_track =
 *     WR_TIME_TRACK_RING, wr_model_harmonic_run, 0.1 s transient skipped);
 *   - fit B: the fitted one-wheel LTV bay model, split B (--moving-split B; the default of
 *     --moving until issue 17 made it the ring);
 * then, on the same track with causal support damping (the pad and ballast as relaxation
 * layers of the same loss factors, wr_support.damping = WR_DAMPING_CAUSAL, docs/track.md),
 * the periodic solver and the ring again: there the ring is exact to the track model.
 * Rigid 600 kg wheel starting at mid-span, contact the tangent of the Table 1 Hertz law at
 * 50 kN (a linear spring, as the periodic solver needs), harmonics h V/d, h = 1..3, as
 * amplitudes in N. Usage: sleeper_passing [V_m_s ...] (default 10 15 ... 60). Prints a CSV on
 * stdout: speed_m_s, then h1..h3 of each method (hysteretic track), then of the periodic
 * solver and the ring on the causal track. Exit 2 with the library's message on error.
 * Cost: a few seconds per speed (the ring's eigenproblems and its time run dominate).
 */
#include <stdio.h>
#include <stdlib.h>

#include <wrsim.h>

/* h1..h3 of a time-domain run on the model of time track tt at speed V. */
static int time_domain(int tt, const wr_track_model *tm, double V, double a[3], wr_error *err)
{
    wr_model_spec s;
    wr_model_spec_default(&s);
    s.exact = tm;
    s.time_track = tt;
    s.moving = 1;
    s.speed_m_s = V;
    s.load_N[0] = 50e3;
    wr_model *m = NULL;
    int rc = wr_model_create(&s, &m, err);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.freq_Hz = 100.0; /* sets the analysis period only */
    hp.amplitude_m = 0.0;
    hp.history_periods = 0;
    wr_harmonic_result res[1];
    double feq[1];
    wr_model_sleeper_passing sp[1];
    if (!rc) rc = wr_model_harmonic_run(m, &hp, 1, 0, res, feq, sp, NULL, NULL, err);
    for (int h = 0; h < 3 && !rc; h++) a[h] = sp[0].valid ? sp[0].harm[h].amplitude_N : -1.0;
    wr_model_destroy(m);
    return rc;
}

int main(int argc, char **argv)
{
    wr_blas_serial(); /* the CLI's bytes whatever OPENBLAS_NUM_THREADS says */
    double speeds[64];
    int n = 0;
    for (int i = 1; i < argc && n < 64; i++) speeds[n++] = atof(argv[i]);
    if (!n)
        for (double V = 10.0; V <= 60.0; V += 5.0) speeds[n++] = V;
    wr_error err = {0};
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_DISCRETE); /* Table 1, d = 0.6 m, x_m = mid-span */
    wr_contact hertz;
    wr_contact_hertz(WR_TABLE1_C_H, &hertz, NULL);
    double W = 50e3, M = 600.0, u0, K_t, x0 = tm.x_m;
    if (wr_contact_static(&hertz, W, &u0, &K_t, &err)) goto fail;
    wr_track_model tc = tm; /* the causal track */
    tc.discrete.support.damping = WR_DAMPING_CAUSAL;
    wr_periodic_params pp;
    wr_periodic_params_default(&pp);
    printf("speed_m_s,periodic_h1_N,periodic_h2_N,periodic_h3_N,ring_h1_N,ring_h2_N,ring_h3_N,"
           "fit_B_h1_N,fit_B_h2_N,fit_B_h3_N,causal_periodic_h1_N,causal_periodic_h2_N,"
           "causal_periodic_h3_N,causal_ring_h1_N,causal_ring_h2_N,causal_ring_h3_N\n");
    for (int i = 0; i < n; i++) {
        wr_complex F[33], Fc[33];
        double ring[3], fit[3], ringc[3];
        if (wr_periodic_sleeper_passing(&tm.discrete, 1, &x0, &M, &W, &K_t, speeds[i], &pp, F,
                                        NULL, &err) ||
            time_domain(WR_TIME_TRACK_RING, &tm, speeds[i], ring, &err) ||
            time_domain(WR_TIME_TRACK_FIT, &tm, speeds[i], fit, &err) ||
            wr_periodic_sleeper_passing(&tc.discrete, 1, &x0, &M, &W, &K_t, speeds[i], &pp, Fc,
                                        NULL, &err) ||
            time_domain(WR_TIME_TRACK_RING, &tc, speeds[i], ringc, &err))
            goto fail;
        printf("%g", speeds[i]);
        for (int h = 1; h <= 3; h++) printf(",%.6g", wr_periodic_amplitude_N(F, pp.n_harmonics, 0, h));
        for (int h = 0; h < 3; h++) printf(",%.6g", ring[h]);
        for (int h = 0; h < 3; h++) printf(",%.6g", fit[h]);
        for (int h = 1; h <= 3; h++) printf(",%.6g", wr_periodic_amplitude_N(Fc, pp.n_harmonics, 0, h));
        for (int h = 0; h < 3; h++) printf(",%.6g", ringc[h]);
        printf("\n");
        fflush(stdout);
    }
    return 0;
fail:
    fprintf(stderr, "sleeper_passing: %s\n", err.msg);
    return 2;
}
