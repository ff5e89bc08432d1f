/*
 * The impact study on a model (wrsim/noise.h, wr_model_impact_run): one passage of a wheel
 * flat, a step joint or a dipped joint through the model's contact law, its time-domain track
 * and its eq. (1) receptance, so that the simulated force and the linear transfer that turns it
 * into an equivalent roughness come from one model (src/noise/impact.c, wr_impact_run).
 *
 * Method (docs/noise.md section 3): the impact's profile z(x) rolled at V is the input r(t) of
 * the coupled model (eq. 7) from static equilibrium; the force energy per passage in each
 * 1/3-octave band times the passage rate nu (V/(2 pi R) for a flat, V n_J/100 m for joints) is
 * the force spectrum F_b^2 = nu E_b; the equivalent roughness is
 * L_R,eq,b = 10 lg(nu E_b / <|1/(alpha_W + alpha_C + alpha_R)|^2>_b / (1 um)^2).
 * Symbols: V speed (m/s), R wheel radius (m), n_J joints per 100 m, E_b force energy per
 * passage in band b (N^2 s), alpha_W = -1/(M_w omega^2) the wheel's receptance, alpha_C = 1/K_t
 * the contact's (K_t the tangent stiffness about W, N/m), alpha_R the rail's (m/N).
 * Valid for one rigid wheel that does not move (the paper's model); any other is refused.
 */
#include <math.h>

#include "wrsim/model.h"
#include "wrsim/noise.h"
#include "model_internal.h"

int wr_model_impact_run(const wr_model *m, int linear, const wr_impact_params *p,
                        const wr_impact *imp, const double *contact_filter_dB,
                        wr_impact_result *r, wr_error *err)
{
    if (!m || !p || !imp || !r)
        return wr_error_set(err, WR_EINVAL, "impact run: missing model, parameters, impact or "
                            "result");
    const wr_model_spec *s = wr_model_get_spec(m);
    if (s->n_wheels != 1 || s->moving || s->wheel.n_modes > 0 || s->wheel.bogie_mass_kg > 0 ||
        s->wheel.k_susp_N_m > 0)
        return wr_error_set(err, WR_EINVAL, "impact run on a model of %d wheel%s%s%s: the impact "
                            "runs one rigid wheel that does not move", s->n_wheels,
                            s->n_wheels > 1 ? "s" : "", s->moving ? ", moving" : "",
                            s->wheel.n_modes > 0 || s->wheel.bogie_mass_kg > 0 ||
                                    s->wheel.k_susp_N_m > 0
                                ? ", with radial modes or a suspension"
                                : "");
    wr_model_siso v; /* the law, its tangent, the track ops and eq. (1) of the model */
    int rc = wr_model_siso_get(m, p->sim.dt_s, &v, err);
    if (rc) return rc;
    wr_impact_params ip = *p;
    ip.sim = v.sim; /* the model's mass and load; the step as given */
    return wr_impact_run(&ip, imp, linear ? &v.law_lin : &v.law_nl, &v.ops, v.alpha_R,
                         v.alpha_ctx, contact_filter_dB, r, err);
}
