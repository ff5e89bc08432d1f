/*
 * examples/harmonic.c: one harmonic roughness case (TM 852 section 3).
 *
 * A one-wheel wr_model (the Table 2 rational track, which it realises as a state space and
 * owns; the Hertz contact of Table 1 under W = 25 kN), roughness r = R sin(2 pi f t) at
 * f = 180 Hz with the Fig. 4 amplitude R = 10 um (1000 Hz / f). Runs eq. (7) to periodic steady state and compares the peak dynamic
 * force with the linear frequency-domain model, eq. (1).
 * Usage: harmonic [FREQ_HZ]   Prints "key value" lines; exit 0 or 2 with the library's message.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <wrsim.h>

int main(int argc, char **argv)
{
    wr_blas_serial(); /* the CLI's bytes whatever OPENBLAS_NUM_THREADS says */
    double f_Hz = argc > 1 ? atof(argv[1]) : 180.0;
    wr_error err = {0};
    wr_track_spec ts;
    wr_track_spec_default(&ts); /* mdof: the Table 2 H(s) */
    wr_contact hertz;
    wr_model_spec ms;
    wr_model *m = NULL;
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp); /* dt <= 0.2 s / 20480 (mass and load: the model's) */
    hp.freq_Hz = f_Hz;
    hp.amplitude_m = wr_fig4_amplitude_m(f_Hz, 1.0);
    wr_harmonic_result r;
    double f_eq1_N;
    if (wr_contact_hertz(WR_TABLE1_C_H, &hertz, &err)) goto fail;
    /* one rigid 600 kg wheel under 25 kN: the model owns the track, its ops and eq. (1) */
    wr_model_spec_one_wheel(&ms, 600.0, 25e3, &hertz, &ts);
    /* the one harmonic entry of any model (excite 0: the one wheel; no observer); |F| of eq. (1) */
    if (wr_model_create(&ms, &m, &err) ||
        wr_model_harmonic_run(m, &hp, 0, 0, &r, &f_eq1_N, NULL, NULL, NULL, &err))
        goto fail;
    printf("freq_Hz %.17g\n", f_Hz);
    printf("max_dynamic_force_N %.17g\n", r.max_dynamic_force_N);
    printf("min_force_N %.17g\n", r.min_force_N);
    printf("loss_of_contact_fraction %.17g\n", r.loss_of_contact_fraction);
    printf("max_force_eq1_N %.17g\n", f_eq1_N);
    wr_model_destroy(m);
    return 0;
fail:
    fprintf(stderr, "harmonic: %s\n", err.msg);
    wr_model_destroy(m);
    return 2;
}
