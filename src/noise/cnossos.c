/*
 * The CNOSSOS-EU railway rolling and impact noise source (Directive (EU) 2015/996, Annex II
 * 2.3.2, amended by (EU) 2021/1226), per vehicle and per metre of line. Formulas and symbols:
 * wrsim/noise.h. Symbols: v speed (m/s; km/h in the per-metre term), N_a axles per vehicle,
 * Q vehicles per hour, n_J joints per 100 m, lambda_i wavelength-band centres (m), f_j
 * frequency-band centres (Hz).
 *
 * Method. Everything that is summed in the wavelength domain (wheel + rail, + impact, + the
 * contact filter A_3 in dB) is summed there, band by band; the total is then mapped to the 24
 * frequency bands at the speed, f = v/lambda, by interpolation between the images v/lambda_i
 * of the exact wavelength-band centres, evaluated at the exact frequency-band centres
 * (wr_cnossos_interp: the band energy 10^(L/10) or the level L, linear in log f). The
 * transfer functions are then added per frequency band.
 *
 * Valid range: speeds whose images cover 50 Hz .. 10 kHz need v/2 m <= 44.7 Hz and
 * v/0.8 mm >= 11.2 kHz, i.e. 9 m/s <= v <= 89 m/s (32 .. 322 km/h); outside it the end
 * values are held (counted in n_held).
 */
#include "wrsim/noise.h"

#include <math.h>
#include <string.h>

/* IEC 61672-1:2013 Table 3: A-weighting at the nominal 1/3-octave centres 10 Hz .. 20 kHz. */
static const double a_nominal_Hz[] = {10,   12.5, 16,   20,   25,    31.5,  40,    50,  63,
                                      80,   100,  125,  160,  200,   250,   315,   400, 500,
                                      630,  800,  1000, 1250, 1600,  2000,  2500,  3150,
                                      4000, 5000, 6300, 8000, 10000, 12500, 16000, 20000};
static const double a_weight_dB[] = {-70.4, -63.4, -56.7, -50.5, -44.7, -39.4, -34.6, -30.2, -26.2,
                                     -22.5, -19.1, -16.1, -13.4, -10.9, -8.6,  -6.6,  -4.8,  -3.2,
                                     -1.9,  -0.8,  0.0,   0.6,   1.0,   1.2,   1.3,   1.2,
                                     1.0,   0.5,   -0.1,  -1.1,  -2.5,  -4.3,  -6.6,  -9.3};
#define NA_TABLE ((int)(sizeof a_weight_dB / sizeof a_weight_dB[0]))

double wr_noise_a_weighting_dB(double nominal_Hz)
{
    for (int i = 0; i < NA_TABLE; i++)
        if (fabs(nominal_Hz / a_nominal_Hz[i] - 1.0) < 1e-6) return a_weight_dB[i];
    return NAN;
}

/* IEC 61672-1 eq. (6): A(f) = 20 lg[f4^2 f^4 / ((f^2 + f1^2) sqrt((f^2 + f2^2)(f^2 + f3^2))
 * (f^2 + f4^2))] - A1000, with the pole frequencies f1 = 20.598997, f2 = 107.65265,
 * f3 = 737.86223, f4 = 12194.217 Hz and A1000 = -2.000 dB (0 dB at 1 kHz). */
double wr_noise_a_weighting_exact_dB(double f)
{
    const double f1 = 20.598997, f2 = 107.65265, f3 = 737.86223, f4 = 12194.217;
    double f2s = f * f;
    double r = f4 * f4 * f2s * f2s /
               ((f2s + f1 * f1) * sqrt((f2s + f2 * f2) * (f2s + f3 * f3)) * (f2s + f4 * f4));
    return 20.0 * log10(r) + 2.000;
}

double wr_noise_energy_sum_dB(const double *L, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++) s += pow(10.0, 0.1 * L[i]);
    return 10.0 * log10(s);
}

double wr_noise_total_dBA(const double *L, const double *nominal_Hz, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++) s += pow(10.0, 0.1 * (L[i] + wr_noise_a_weighting_dB(nominal_Hz[i])));
    return 10.0 * log10(s);
}

static double esum2(double a, double b) { return 10.0 * log10(pow(10.0, 0.1 * a) + pow(10.0, 0.1 * b)); }

/* Interpolation between the images x_i = lg(v/lambda_i) (ascending in i) of the wavelength-band
 * centres, evaluated at x = lg f_j; beyond the ends the end value is held. */
int wr_cnossos_lambda_to_freq(const double Lw[WR_CNOSSOS_NLAMBDA], double v, int interp,
                              double Lf[WR_CNOSSOS_NFREQ], int *n_held, wr_error *err)
{
    int rc = wr_check_positive(err, "speed v", v, "m/s");
    if (rc) return rc;
    if (interp != WR_CNOSSOS_INTERP_ENERGY && interp != WR_CNOSSOS_INTERP_LEVEL)
        return wr_error_set(err, WR_EINVAL, "interpolation = %d: must be energy (0) or level (1)",
                            interp);
    double x[WR_CNOSSOS_NLAMBDA];
    for (int i = 0; i < WR_CNOSSOS_NLAMBDA; i++) x[i] = log10(v / wr_cnossos_lambda_m(i));
    int held = 0;
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        double xf = log10(wr_cnossos_freq_Hz(j));
        if (xf <= x[0] || xf >= x[WR_CNOSSOS_NLAMBDA - 1]) {
            int e = xf <= x[0] ? 0 : WR_CNOSSOS_NLAMBDA - 1;
            if (fabs(xf - x[e]) > 1e-12) held++;
            Lf[j] = Lw[e];
            continue;
        }
        int i = 0;
        while (x[i + 1] < xf) i++;
        double t = (xf - x[i]) / (x[i + 1] - x[i]);
        if (interp == WR_CNOSSOS_INTERP_ENERGY) {
            double e0 = pow(10.0, 0.1 * Lw[i]), e1 = pow(10.0, 0.1 * Lw[i + 1]);
            Lf[j] = 10.0 * log10(e0 + t * (e1 - e0));
        } else {
            Lf[j] = Lw[i] + t * (Lw[i + 1] - Lw[i]);
        }
    }
    if (n_held) *n_held = held;
    return WR_OK;
}

void wr_cnossos_input_default(wr_cnossos_input *in)
{
    memset(in, 0, sizeof *in);
    in->speed_m_s = 80.0 / 3.6;
    in->axles = 4;
    in->joint_density_per_100m = NAN;
    in->flow_veh_h = NAN;
    in->interp = WR_CNOSSOS_INTERP_ENERGY;
}

static int need(const wr_cnossos_row *r, int table, const char *what, int optional,
                wr_error *err)
{
    if (!r) {
        if (optional) return WR_OK;
        return wr_error_set(err, WR_EINVAL, "CNOSSOS emission: no %s (%s) given", what,
                            wr_cnossos_table_file(table));
    }
    int nv = wr_cnossos_table_is_wavelength(table) ? WR_CNOSSOS_NLAMBDA : WR_CNOSSOS_NFREQ;
    if (r->table != table)
        return wr_error_set(err, WR_EINVAL, "CNOSSOS emission: the %s row (%s) is from %s, not %s",
                            what, r->source, wr_cnossos_table_file(r->table),
                            wr_cnossos_table_file(table));
    if (r->nvalues != nv && !(table == WR_CNOSSOS_BRIDGE && isfinite(r->constant_dB)))
        return wr_error_set(err, WR_EINVAL, "CNOSSOS emission: the %s row (%s) has %d values, "
                            "not %d", what, r->source, r->nvalues, nv);
    return WR_OK;
}

int wr_cnossos_emission(const wr_cnossos_input *in, wr_cnossos_result *res, wr_error *err)
{
    int rc;
    if (!in || !res) return wr_error_set(err, WR_EINVAL, "CNOSSOS emission: no input or result");
    if ((rc = wr_check_positive(err, "speed v", in->speed_m_s, "m/s"))) return rc;
    if (in->speed_m_s < WR_CNOSSOS_SPEED_MIN_M_S || in->speed_m_s > WR_CNOSSOS_SPEED_MAX_M_S)
        return wr_error_set(err, WR_EINVAL, "speed v = %g m/s (%g km/h): the emission takes "
                            "%g..%g m/s (%g..%g km/h)", in->speed_m_s, 3.6 * in->speed_m_s,
                            WR_CNOSSOS_SPEED_MIN_M_S, WR_CNOSSOS_SPEED_MAX_M_S,
                            3.6 * WR_CNOSSOS_SPEED_MIN_M_S, 3.6 * WR_CNOSSOS_SPEED_MAX_M_S);
    if ((rc = wr_check_positive(err, "axles per vehicle N_a", in->axles, "axles"))) return rc;
    if (in->axles != floor(in->axles) || in->axles > WR_CNOSSOS_MAX_AXLES)
        return wr_error_set(err, WR_EINVAL, "axles per vehicle N_a = %g axles: a whole number "
                            "1..%d", in->axles, WR_CNOSSOS_MAX_AXLES);
    if ((rc = need(in->wheel_roughness, WR_CNOSSOS_WHEEL_ROUGHNESS, "wheel roughness", 0, err)) ||
        (rc = need(in->rail_roughness, WR_CNOSSOS_RAIL_ROUGHNESS, "rail roughness", 0, err)) ||
        (rc = need(in->contact_filter, WR_CNOSSOS_CONTACT_FILTER, "contact filter", 0, err)) ||
        (rc = need(in->vehicle_transfer, WR_CNOSSOS_VEHICLE_TRANSFER, "vehicle transfer", 0, err)) ||
        (rc = need(in->track_transfer, WR_CNOSSOS_TRACK_TRANSFER, "track transfer", 0, err)) ||
        (rc = need(in->impact, WR_CNOSSOS_IMPACT_ROUGHNESS, "impact roughness", 1, err)) ||
        (rc = need(in->superstructure, WR_CNOSSOS_SUPERSTRUCTURE, "superstructure transfer", 1, err)) ||
        (rc = need(in->bridge, WR_CNOSSOS_BRIDGE, "bridge", 1, err)))
        return rc;
    if (!isnan(in->flow_veh_h) && (rc = wr_check_positive(err, "flow Q", in->flow_veh_h, "vehicles/h")))
        return rc;
    double nJ = NAN;
    if (in->impact) {
        nJ = in->joint_density_per_100m;
        if (isnan(nJ)) {
            nJ = in->impact->join_density_per_100m;
            if (!(nJ > 0)) nJ = 1.0; /* an empty or zero JoinDensity counts as one per 100 m */
        }
        if ((rc = wr_check_positive(err, "joint density n_J", nJ, "joints per 100 m"))) return rc;
        if (nJ > WR_CNOSSOS_MAX_JOINT_DENSITY)
            return wr_error_set(err, WR_EINVAL, "joint density n_J = %g joints per 100 m: at "
                                "most %g (one a metre)", nJ, WR_CNOSSOS_MAX_JOINT_DENSITY);
    }
    memset(res, 0, sizeof *res);
    res->speed_m_s = in->speed_m_s;
    const double *A3 = in->contact_filter->value_dB;
    double Ltot[WR_CNOSSOS_NLAMBDA], Lall[WR_CNOSSOS_NLAMBDA];
    for (int i = 0; i < WR_CNOSSOS_NLAMBDA; i++) {
        /* L_R,TOT,i = (wheel (+) rail) + A_3,i */
        Ltot[i] = esum2(in->wheel_roughness->value_dB[i], in->rail_roughness->value_dB[i]) + A3[i];
        Lall[i] = Ltot[i];
        if (in->impact) /* L_R,IMPACT,i = L_r,IMPACT,i + 10 lg n_J + A_3,i, energy-summed */
            Lall[i] = esum2(Ltot[i], in->impact->value_dB[i] + 10.0 * log10(nJ) + A3[i]);
        res->roughness_lambda_dB[i] = Lall[i];
    }
    int held = 0;
    if ((rc = wr_cnossos_lambda_to_freq(Ltot, in->speed_m_s, in->interp, res->roughness_rolling_dB,
                                        NULL, err)) ||
        (rc = wr_cnossos_lambda_to_freq(Lall, in->speed_m_s, in->interp, res->roughness_total_dB,
                                        &held, err)))
        return rc;
    res->n_held = held;
    res->has_impact = in->impact != NULL;
    res->impact_joint_density_per_100m = nJ;
    res->has_superstructure = in->superstructure != NULL;
    res->has_bridge = in->bridge != NULL;
    res->has_flow = !isnan(in->flow_veh_h);
    const double lgNa = 10.0 * log10(in->axles);
    const double v_km_h = 3.6 * in->speed_m_s;
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        res->f_nominal_Hz[j] = wr_cnossos_freq_nominal_Hz(j);
        res->f_centre_Hz[j] = wr_cnossos_freq_Hz(j);
        double c = in->roughness_correction_dB ? in->roughness_correction_dB[j] : 0.0;
        if (isnan(c)) c = 0.0;
        double LR = res->roughness_total_dB[j] += c;
        res->lw_track_dB[j] = LR + in->track_transfer->value_dB[j] + lgNa;
        res->lw_vehicle_dB[j] = LR + in->vehicle_transfer->value_dB[j] + lgNa;
        double roll = esum2(res->lw_track_dB[j], res->lw_vehicle_dB[j]);
        res->lw_superstructure_dB[j] = NAN;
        if (in->superstructure) {
            res->lw_superstructure_dB[j] = LR + in->superstructure->value_dB[j] + lgNa;
            roll = esum2(roll, res->lw_superstructure_dB[j]);
        }
        res->lw_rolling_dB[j] = roll;
        res->lw_bridge_dB[j] = NAN;
        if (in->bridge)
            res->lw_bridge_dB[j] = in->bridge->nvalues == WR_CNOSSOS_NFREQ
                                       ? LR + in->bridge->value_dB[j] + lgNa
                                       : res->lw_track_dB[j] + in->bridge->constant_dB;
        res->lw_per_metre_dB[j] = NAN;
        if (res->has_flow) {
            double all = in->bridge ? esum2(roll, res->lw_bridge_dB[j]) : roll;
            res->lw_per_metre_dB[j] = all + 10.0 * log10(in->flow_veh_h / (1000.0 * v_km_h));
        }
    }
    const double *fn = res->f_nominal_Hz;
    const int n = WR_CNOSSOS_NFREQ;
    res->lw_track_dBA = wr_noise_total_dBA(res->lw_track_dB, fn, n);
    res->lw_vehicle_dBA = wr_noise_total_dBA(res->lw_vehicle_dB, fn, n);
    res->lw_rolling_dBA = wr_noise_total_dBA(res->lw_rolling_dB, fn, n);
    res->lw_superstructure_dBA =
        in->superstructure ? wr_noise_total_dBA(res->lw_superstructure_dB, fn, n) : (double)NAN;
    res->lw_bridge_dBA = in->bridge ? wr_noise_total_dBA(res->lw_bridge_dB, fn, n) : (double)NAN;
    res->lw_per_metre_dBA = res->has_flow ? wr_noise_total_dBA(res->lw_per_metre_dB, fn, n) : (double)NAN;
    return WR_OK;
}
