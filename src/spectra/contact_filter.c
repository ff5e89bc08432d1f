/*
 * Contact filter (model.md 6; optional: TM 852 applies none).
 *
 * Hertz patch [Johnson 1985; model.md 6]:
 *   E* = E / (2 (1 - nu^2))              (two bodies of the same steel)
 *   R_e = sqrt(R_x R_y)                   (equivalent radius; 0.371 m for 0.46 m / 0.30 m)
 *   c = sqrt(a b) = (3 W R_e / (4 E*))^(1/3),  a/b = (R_x/R_y)^(2/3)  =>  a = c (R_x/R_y)^(1/3)
 * Symbols: W load (N), E Young's modulus (Pa), nu Poisson's ratio, R_x longitudinal (wheel
 * rolling) radius (m), R_y lateral (rail crown) radius (m), a longitudinal and b lateral
 * semi-axes (m). The aspect-ratio law is the usual estimate, not the elliptic-integral solution.
 *
 * 1-D line-averaging filter, roughness fully correlated across the width (Hertzian weighting
 * (2/(pi a)) sqrt(1 - x^2/a^2) over -a..a): H(k) = 2 J1(k a)/(k a), k = 2 pi f / V.
 * Band average (the pointwise nulls do not exist in band data):
 *   |H|^2_band = (1/ln(k2/k1)) int_{ln k1}^{ln k2} |H(k)|^2 d(ln k),
 * by composite Simpson in ln k with at least 64 panels and 32 per unit of k a, which resolves
 * the J1 oscillation (period ~ 2 pi in k a) to better than 1e-8 relative.
 */
#include <gsl/gsl_sf_bessel.h>
#include <math.h>

#include "wrsim/roughness_spectrum.h"

static const double TWO_PI = 6.283185307179586;

void wr_hertz_patch_params_default(wr_hertz_patch_params *p)
{
    p->load_N = 25e3;
    p->E_Pa = 2.1e11;
    p->poisson = 0.3;
    p->R_x_m = 0.46;
    p->R_y_m = 0.30;
}

int wr_hertz_patch(const wr_hertz_patch_params *p, double *a_m, double *b_m, double *c_m,
                   wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "load_N", p->load_N, "N"))) return rc;
    if ((rc = wr_check_positive(err, "E_Pa", p->E_Pa, "Pa"))) return rc;
    if ((rc = wr_check_positive(err, "R_x_m", p->R_x_m, "m"))) return rc;
    if ((rc = wr_check_positive(err, "R_y_m", p->R_y_m, "m"))) return rc;
    if (!(p->poisson >= 0.0 && p->poisson < 0.5))
        return wr_error_set(err, WR_EINVAL, "poisson = %g: must be in [0, 0.5)", p->poisson);
    double Es = p->E_Pa / (2.0 * (1.0 - p->poisson * p->poisson));
    double Re = sqrt(p->R_x_m * p->R_y_m);
    double c = cbrt(3.0 * p->load_N * Re / (4.0 * Es));
    double a = c * cbrt(p->R_x_m / p->R_y_m);
    if (a_m) *a_m = a;
    if (b_m) *b_m = c * c / a;
    if (c_m) *c_m = c;
    return WR_OK;
}

static double h2(double ka)
{
    if (ka < 1e-6) return 1.0 - ka * ka / 4.0; /* 2 J1(x)/x = 1 - x^2/8 + ..., squared */
    double h = 2.0 * gsl_sf_bessel_J1(ka) / ka;
    return h * h;
}

int wr_contact_filter_band_dB(double lower_Hz, double upper_Hz, double speed_m_s,
                              double a_m, double *filter_dB, wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "lower_Hz", lower_Hz, "Hz"))) return rc;
    if ((rc = wr_check_positive(err, "speed_m_s", speed_m_s, "m/s"))) return rc;
    if ((rc = wr_check_nonnegative(err, "a_m", a_m, "m"))) return rc;
    if (!(upper_Hz > lower_Hz))
        return wr_error_set(err, WR_EINVAL, "upper_Hz = %g Hz must exceed lower_Hz = %g Hz",
                            upper_Hz, lower_Hz);
    double x1 = TWO_PI * lower_Hz / speed_m_s * a_m, x2 = TWO_PI * upper_Hz / speed_m_s * a_m;
    double span = log(upper_Hz / lower_Hz);
    double need = ceil(32.0 * (x2 - x1));
    int n = need > 64.0 ? (int)fmin(need, 1e6) : 64;
    n += n % 2;
    double s = 0.0, h = span / n;
    for (int i = 0; i <= n; i++) {
        double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        s += w * h2(x1 * exp(h * i));
    }
    double mean = s * h / 3.0 / span;
    *filter_dB = 10.0 * log10(mean);
    return WR_OK;
}

int wr_contact_filter_apply(wr_band_spectrum *s, double speed_m_s, double a_m, wr_error *err)
{
    for (int b = 0; b < s->bands.n; b++) {
        double d;
        int rc = wr_contact_filter_band_dB(s->bands.band[b].lower_Hz, s->bands.band[b].upper_Hz,
                                           speed_m_s, a_m, &d, err);
        if (rc) return rc;
        s->level_dB[b] += d;
    }
    return WR_OK;
}

/* Filter at the patch of load W (header: default patch, a = c (R_x/R_y)^(1/3) of the file
 * comment), both checked before s is touched. */
int wr_contact_filter_hertz_load(wr_band_spectrum *s, double load_N, double speed_m_s,
                                 double *a_m, wr_error *err)
{
    wr_hertz_patch_params hpp;
    double a;
    int rc;
    wr_hertz_patch_params_default(&hpp);
    hpp.load_N = load_N;
    if ((rc = wr_check_positive(err, "speed_m_s", speed_m_s, "m/s"))) return rc;
    if ((rc = wr_hertz_patch(&hpp, &a, NULL, NULL, err))) return rc;
    if ((rc = wr_contact_filter_apply(s, speed_m_s, a, err))) return rc;
    if (a_m) *a_m = a;
    return WR_OK;
}
