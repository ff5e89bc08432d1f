/*
 * examples/bogie.c: two wheels of a bogie on one discrete track (docs/multibody.md).
 *
 * One track is built once (wr_track_create: the discretely supported Timoshenko rail of
 * Table 1 with its exact receptances) and borrowed by two models: the paper's one wheel, and
 * two wheels 2.5 m apart (axle spacing) whose N x N point and transfer receptances the model
 * fits with common poles. Both run harmonic rail roughness r(t) = R sin(2 pi f t) at
 * f = 500 Hz with the Fig. 4 amplitude R = 10 um (1000 Hz / f); the rail roughness reaches
 * wheel 2 tau = 2.5 m / V later, V = 30 m/s. Each wheel: rigid 600 kg, W = 25 kN, Hertz
 * contact of Table 1. Prints the peak dynamic contact force of the single wheel and of each
 * wheel of the bogie (N), as `wrsim harmonic --track discrete --freq 500` and
 * `wrsim harmonic --wheels 2 --axle-spacing 2.5 --track discrete --speed 30 --freq 500 --json`.
 * Usage: bogie   Prints "key value" lines; exit 0 or 2 with the library's message.
 */
#include <stdio.h>

#include <wrsim.h>

int main(void)
{
    wr_blas_serial(); /* the CLI's bytes whatever OPENBLAS_NUM_THREADS says */
    const double f_Hz = 500.0, V_m_s = 30.0, spacing_m = 2.5, W_N = 25e3;
    wr_error err = {0};
    wr_track *track = NULL;
    wr_model *one = NULL, *bogie = NULL;
    wr_contact hertz;
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    ts.model = "discrete";
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    hp.freq_Hz = f_Hz;
    hp.amplitude_m = wr_fig4_amplitude_m(f_Hz, 1.0);
    wr_harmonic_result r1, rb[2];
    if (wr_contact_hertz(WR_TABLE1_C_H, &hertz, &err) || wr_track_create(&ts, &track, &err))
        goto fail;

    /* the paper's single wheel on the borrowed track */
    wr_model_spec ms;
    wr_model_spec_default(&ms);
    ms.law = hertz;
    ms.load_N[0] = W_N;
    ms.track = track;
    if (wr_model_create(&ms, &one, &err) ||
        wr_model_harmonic_run(one, &hp, 0, 0, &r1, NULL, NULL, NULL, NULL, &err))
        goto fail;

    /* two wheels on the same track, rail roughness delayed by spacing / V at wheel 2 */
    ms.n_wheels = 2;
    ms.position_m[0] = 0.0;
    ms.position_m[1] = spacing_m;
    ms.load_N[1] = W_N;
    ms.speed_m_s = V_m_s;
    if (wr_model_create(&ms, &bogie, &err) ||
        wr_model_harmonic_run(bogie, &hp, 0, 0, rb, NULL, NULL, NULL, NULL, &err))
        goto fail;

    printf("single_max_dynamic_force_N %.17g\n", r1.max_dynamic_force_N);
    for (int j = 0; j < 2; j++)
        printf("wheel%d_max_dynamic_force_N %.17g\n", j + 1, rb[j].max_dynamic_force_N);
    wr_model_destroy(bogie);
    wr_model_destroy(one);
    wr_track_destroy(track); /* after the models that borrow it */
    return 0;
fail:
    fprintf(stderr, "bogie: %s\n", err.msg);
    wr_model_destroy(bogie);
    wr_model_destroy(one);
    wr_track_destroy(track);
    return 2;
}
