/*
 * wrsim's non-linear correction of a CNOSSOS-EU emission on a model (wrsim/noise.h,
 * wr_model_emission_corrected; `wrsim emission --nonlinear`, wr_api_emission): the model's
 * Hertz law, its linearisation about W, its time-domain track and its eq. (1) receptance run
 * the correction of src/noise/nonlinear.c, so that the contact the correction simulates and the
 * model every other study runs are one.
 *
 *   dL_F,j = L_F,NL,j - L_F,L,j        per 1/3-octave band j, 50 Hz .. fmax (TM 852 Fig. 14)
 *   L_R,eff,j = L_R,j + dL_F,j          then the CNOSSOS chain again (wr_cnossos_emission)
 * Symbols: L_R,j total roughness of the linear emission in band j at the speed (dB re 1 um),
 * L_F force band levels of f - W (dB re 1 N) of the non-linear (NL) and linearised (L)
 * contact driven by the same synthesised roughness, W the model's static load (N), M_w its
 * wheel mass (kg).
 * Valid for one rigid wheel that does not move (the correction's limitation, noise.h): any
 * other model is refused by wr_model_siso_get (WR_EINVAL naming the model).
 */
#include "wrsim/model.h"
#include "wrsim/noise.h"
#include "model_internal.h"

int wr_model_emission_corrected(const wr_model *m, const wr_cnossos_input *in,
                                const wr_cnossos_result *lin, const wr_noise_nl_params *p,
                                wr_cnossos_result *res, wr_noise_nl_result *nl, wr_error *err)
{
    if (!m || !in || !lin || !p || !res || !nl)
        return wr_error_set(err, WR_EINVAL, "emission correction: missing model, input, linear "
                            "emission, parameters or result");
    wr_model_siso v; /* the law, the track ops and eq. (1) of the model */
    int rc = wr_model_siso_get(m, p->random.sim.dt_s, &v, err);
    if (rc) return rc;
    wr_noise_nl_params q = *p;
    q.random.sim = v.sim; /* the model's mass and load; the step as given */
    return wr_cnossos_emission_corrected(in, lin, &q, &v.law_nl, &v.ops, v.alpha_R, v.alpha_ctx,
                                         res, nl, err);
}
