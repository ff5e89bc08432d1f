/*
 * wrsim's non-linear correction of a CNOSSOS roughness spectrum (docs/noise.md).
 *
 *   dL_F,j = L_F,NL,j - L_F,L,j       (TM 852 Fig. 14; model.md 8.3)
 *   L_R,eff,j = L_R,j + dL_F,j         (the roughness that, through the linear model, gives
 *                                       the non-linear force: both pass through the same
 *                                       linear force-to-sound transfer, so the sound power
 *                                       changes by dL_F too)
 * Symbols: L_R,j band roughness in frequency band j at the speed (dB re 1 um), L_F force band
 * levels of f - W (dB re 1 N), W static load (N), u0 = (W/C_H)^(2/3) static contact deflection.
 *
 * Method: L_R is synthesised as random-phase lines (TM 852 4.1; wr_rough_synth) in the bands
 * 50 Hz .. fmax; the non-linear Hertz and the linearised contact are driven by the same series
 * (wr_random_realisations: nreal realisations, seeds seed .. seed + nreal - 1, exact periodic
 * analysis). The mean dL_F per band and its spread are reported; the verdict is
 * max_j |mean dL_F,j| < threshold_dB, cross-checked with TM 852's rms/u0 < 0.35 criterion (rms
 * over the bands 250 Hz .. fmax).
 * Limitation: ONE wheel on one rail (the multi-wheel core has not landed); wheels_per_rail must
 * be 1. The bands above fmax (default 5 kHz, TM 852's range) get no correction.
 */
#include "wrsim/noise.h"

#include <math.h>
#include <string.h>

void wr_noise_nl_params_default(wr_noise_nl_params *p)
{
    memset(p, 0, sizeof *p);
    wr_random_params_default(&p->random);
    wr_synth_params_default(&p->synth);
    p->nreal = 5;
    p->wheels_per_rail = 1;
    p->fmax_Hz = 5000.0;
    p->threshold_dB = 1.0;
    p->rms_u0_threshold = 0.35;
}

int wr_noise_nl_correction(const wr_noise_nl_params *p, const wr_contact *law_nl,
                           const wr_track_ops *track, const double L[WR_CNOSSOS_NFREQ],
                           wr_receptance_fn alpha_R, const void *alpha_ctx,
                           wr_noise_nl_result *res, wr_error *err)
{
    int rc;
    if (!p || !law_nl || !track || !L || !res)
        return wr_error_set(err, WR_EINVAL, "non-linear correction: missing argument");
    if (p->wheels_per_rail != 1)
        return wr_error_set(err, WR_EINVAL,
                            "wheels per rail = %d: only 1 is supported (the multi-wheel core "
                            "has not landed)", p->wheels_per_rail);
    if (p->nreal < 1 || p->nreal > 10000)
        return wr_error_set(err, WR_EINVAL, "realisations = %d: must be 1..10000", p->nreal);
    if ((rc = wr_check_positive(err, "threshold", p->threshold_dB, "dB"))) return rc;
    if ((rc = wr_check_positive(err, "rms/u0 threshold", p->rms_u0_threshold, "-"))) return rc;
    wr_band all[WR_CNOSSOS_NFREQ];
    wr_cnossos_bands(all);
    int nsim = 0;
    while (nsim < WR_CNOSSOS_NFREQ && all[nsim].nominal_Hz <= p->fmax_Hz * (1 + 1e-9)) nsim++;
    if (nsim < 8)
        return wr_error_set(err, WR_EINVAL, "top band fmax = %g Hz: must be 250 .. 10000 Hz",
                            p->fmax_Hz);
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++)
        if (!isfinite(L[j]))
            return wr_error_set(err, WR_EINVAL, "roughness level in the %g Hz band = %g dB: not "
                                "finite", all[j].nominal_Hz, L[j]);
    wr_random_params rp = p->random;
    rp.bands.n = nsim;
    memcpy(rp.bands.band, all, sizeof(wr_band) * (size_t)nsim);
    wr_band_spectrum spec;
    memset(&spec, 0, sizeof spec);
    spec.bands.n = nsim;
    memcpy(spec.bands.band, all, sizeof(wr_band) * (size_t)nsim);
    for (int j = 0; j < nsim; j++) spec.level_dB[j] = L[j];
    wr_random_stats st;
    if ((rc = wr_random_realisations(&rp, law_nl, track, &spec, &p->synth, p->nreal, alpha_R,
                                     alpha_ctx, NULL, &st, err)))
        return rc;
    memset(res, 0, sizeof *res);
    double u0, K_t;
    if ((rc = wr_contact_static(law_nl, rp.sim.load_N, &u0, &K_t, err))) return rc;
    double rms;
    if ((rc = wr_band_spectrum_rms(&spec, 250.0, p->fmax_Hz, &rms, err))) return rc;
    res->nsim = nsim;
    res->nreal = p->nreal;
    res->first_seed = p->synth.seed;
    res->load_N = rp.sim.load_N;
    res->threshold_dB = p->threshold_dB;
    res->rms_u0_threshold = p->rms_u0_threshold;
    res->u0_m = u0;
    res->rms_roughness_m = rms;
    res->rms_over_u0 = rms / u0;
    res->loss_of_contact_percent = st.loss_of_contact_percent.mean;
    res->max_force_over_load = st.max_force_over_load.mean;
    double worst = -1.0;
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        res->f_nominal_Hz[j] = all[j].nominal_Hz;
        res->roughness_dB[j] = L[j];
        if (j < nsim) {
            res->delta_dB[j] = st.diff_dB[j].mean;
            res->delta_spread_dB[j] = st.diff_dB[j];
            res->roughness_effective_dB[j] = L[j] + st.diff_dB[j].mean;
            if (fabs(res->delta_dB[j]) > worst) {
                worst = fabs(res->delta_dB[j]);
                res->max_abs_delta_f_Hz = all[j].nominal_Hz;
            }
        } else {
            res->delta_dB[j] = NAN;
            wr_spread none = {NAN, NAN, NAN, NAN, NAN};
            res->delta_spread_dB[j] = none;
            res->roughness_effective_dB[j] = L[j];
        }
    }
    res->max_abs_delta_dB = worst;
    res->linear_adequate = worst < p->threshold_dB;
    res->rms_criterion_linear = res->rms_over_u0 < p->rms_u0_threshold;
    return WR_OK;
}

/* L_R,eff,j = L_R,j + dL_F,j through the CNOSSOS chain again (the formulas above). */
int wr_cnossos_emission_corrected(const wr_cnossos_input *in, const wr_cnossos_result *lin,
                                  const wr_noise_nl_params *p, const wr_contact *law_nl,
                                  const wr_track_ops *track, wr_receptance_fn alpha_R,
                                  const void *alpha_ctx, wr_cnossos_result *res,
                                  wr_noise_nl_result *nl, wr_error *err)
{
    int rc = wr_noise_nl_correction(p, law_nl, track, lin->roughness_total_dB, alpha_R, alpha_ctx,
                                    nl, err);
    if (rc) return rc;
    wr_cnossos_input c = *in;
    c.roughness_correction_dB = nl->delta_dB;
    return wr_cnossos_emission(&c, res, err);
}
