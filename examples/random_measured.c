/*
 * examples/random_measured.c: a random roughness case from a roughness spectrum file
 * (TM 852 section 4).
 *
 * Reads a roughness spectrum CSV in the format of data/roughness/ (wavelength_m or f_Hz,
 * level_dB_re_1um; e.g. a measured rail roughness), maps it to the 1/3-octave bands 50..5000 Hz
 * at the train speed, synthesises one random-phase realisation (MT19937, seed 1), runs the
 * Hertz and the linearised contact on the Table 2 track and prints the band levels of the
 * dynamic contact force (dB re 1 N) and the loss of contact.
 * Usage: random_measured SPECTRUM.csv [SPEED_M_S]   Exit 0, or 2 with the library's message.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <wrsim.h>

#define PI 3.14159265358979323846

/* eq. (1) needs the rail receptance: H(i omega) of the same rational model. */
static double complex alpha_R(const void *ctx, double f_Hz)
{
    return wr_tf_eval((const wr_tf *)ctx, 2.0 * PI * f_Hz);
}

int main(int argc, char **argv)
{
    wr_blas_serial(); /* the CLI's bytes whatever OPENBLAS_NUM_THREADS says */
    if (argc < 2) {
        fprintf(stderr, "usage: random_measured SPECTRUM.csv [SPEED_M_S]\n");
        return 1;
    }
    double speed_m_s = argc > 2 ? atof(argv[2]) : NAN; /* NAN: the file's own speed */
    wr_error err = {0};
    wr_ss *ss = NULL;
    wr_rough_series *rough = NULL;
    static wr_band_spectrum spec;
    static wr_random_result res;
    wr_tf tf;
    wr_tf_table2(&tf);
    wr_track_ops track;
    wr_contact hertz;
    wr_synth_params sp;
    wr_synth_params_default(&sp); /* 5 Hz lines, fs = 204.8 kHz, seed 1 */
    wr_random_params rp;
    wr_random_params_default(&rp); /* 600 kg, 25 kN, one analysed period */
    if (wr_random_spectrum_bands(argv[1], NULL, speed_m_s, 50.0, 5000.0, &spec, NULL, &err) ||
        wr_rough_synth(&spec, &sp, &rough, &err) || wr_ss_from_tf(&tf, WR_SS_AUTO, &ss, &err) ||
        wr_contact_hertz(WR_TABLE1_C_H, &hertz, &err))
        goto fail;
    wr_track_ops_from_ss(ss, &track);
    if (wr_random_run(&rp, &hertz, &track, rough, alpha_R, &tf, NULL, NULL, &res, &err))
        goto fail;
    printf("band_Hz level_nl_dB level_lin_dB diff_dB\n");
    for (int b = 0; b < res.bands.n; b++)
        printf("%g %.4f %.4f %.4f\n", res.bands.band[b].nominal_Hz, res.nl.level_dB[b],
               res.lin.level_dB[b], res.diff_dB[b]);
    printf("mean_abs_diff_dB %.17g\n", res.mean_abs_diff_dB);
    printf("loss_of_contact_percent %.17g\n", 100.0 * res.nl.loss_of_contact_fraction);
    printf("max_force_over_load %.17g\n", res.max_force_over_load);
    wr_rough_series_destroy(rough);
    wr_ss_destroy(ss);
    return 0;
fail:
    fprintf(stderr, "random_measured: %s\n", err.msg);
    wr_rough_series_destroy(rough);
    wr_ss_destroy(ss);
    return 2;
}
