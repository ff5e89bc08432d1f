/*
 * examples/harmonic.c: one harmonic roughness case (TM 852 section 3).
 *
 * The Table 2 rational track model realised as a state space, the Hertz contact of Table 1
 * under W = 25 kN, roughness r = R sin(2 pi f t) at f = 180 Hz with the Fig. 4 amplitude
 * R = 10 um (1000 Hz / f). Runs eq. (7) to periodic steady state and compares the peak dynamic
 * force with the linear frequency-domain model, eq. (1).
 * Usage: harmonic [FREQ_HZ]   Prints "key value" lines; exit 0 or 2 with the library's message.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <wrsim.h>

#define PI 3.14159265358979323846

int main(int argc, char **argv)
{
    double f_Hz = argc > 1 ? atof(argv[1]) : 180.0;
    wr_error err = {0};
    wr_ss *ss = NULL;
    wr_tf tf;
    wr_tf_table2(&tf);
    wr_contact hertz;
    wr_track_ops track;
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp); /* 600 kg wheel, 25 kN, dt <= 0.2 s / 20480 */
    hp.freq_Hz = f_Hz;
    hp.amplitude_m = wr_fig4_amplitude_m(f_Hz, 1.0);
    wr_harmonic_result r;
    double u0_m, K_t_N_m;
    wr_eq1 q;
    if (wr_ss_from_tf(&tf, WR_SS_AUTO, &ss, &err) ||
        wr_contact_hertz(WR_TABLE1_C_H, &hertz, &err))
        goto fail;
    wr_track_ops_from_ss(ss, &track);
    if (wr_harmonic_run(&hp, &hertz, &track, &r, NULL, NULL, &err) ||
        wr_contact_static(&hertz, hp.sim.load_N, &u0_m, &K_t_N_m, &err) ||
        wr_eq1_eval(f_Hz, hp.sim.wheel_mass_kg, K_t_N_m, wr_tf_eval(&tf, 2.0 * PI * f_Hz), &q,
                    &err))
        goto fail;
    printf("freq_Hz %.17g\n", f_Hz);
    printf("max_dynamic_force_N %.17g\n", r.max_dynamic_force_N);
    printf("min_force_N %.17g\n", r.min_force_N);
    printf("loss_of_contact_fraction %.17g\n", r.loss_of_contact_fraction);
    printf("max_force_eq1_N %.17g\n", cabs(q.F_over_R) * hp.amplitude_m);
    wr_ss_destroy(ss);
    return 0;
fail:
    fprintf(stderr, "harmonic: %s\n", err.msg);
    wr_ss_destroy(ss);
    return 2;
}
