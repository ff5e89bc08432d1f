/*
 * examples/receptance_fit.c: the exact receptance of the continuous track and its rational fit
 * (TM 852 eq. 3; docs/track.md).
 *
 * Table 1 rail on a two-layer foundation, point receptance alpha(f) = w/F (m/N) at 300
 * log-spaced frequencies 50..5000 Hz; fitted by invfreqs with m = 3, n = 4 (the paper's orders)
 * and relative-error weights. Prints the fit errors, the poles and the static receptance.
 * Usage: receptance_fit        Exit 0, or 2 with the library's message.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>

#include <wrsim.h>

#define NPTS 300

int main(void)
{
    wr_blas_serial(); /* the CLI's bytes whatever OPENBLAS_NUM_THREADS says */
    wr_error err = {0};
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    static double f_Hz[NPTS];
    static double complex alpha[NPTS];
    wr_fit_params fp;
    wr_fit_params_default(&fp); /* invfreqs, n = 4, m = 3 */
    static wr_fit_result fit;
    if (wr_track_sample_log(&tm, 50.0, 5000.0, NPTS, f_Hz, alpha, &err) ||
        wr_fit(&fp, NPTS, f_Hz, alpha, &fit, &err)) {
        fprintf(stderr, "receptance_fit: %s\n", err.msg);
        return 2;
    }
    printf("alpha_100Hz_m_N %.6g%+.6gi\n", creal(alpha[100]), cimag(alpha[100]));
    printf("rms_error_dB %.6g\nmax_error_dB %.6g\n", fit.rms_dB, fit.max_dB);
    for (int i = 0; i < fit.n_poles; i++)
        printf("pole_rad_s %.10g %.10g\n", creal(fit.poles[i]), cimag(fit.poles[i]));
    printf("static_receptance_m_N %.6g\n", wr_tf_static_gain(&fit.tf));
    return 0;
}
