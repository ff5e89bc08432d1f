/*
 * The derived quantities of a model that `wrsim params` and the binding's params report
 * (wr_model_summary_get, wrsim/model.h).
 */
#include <math.h>

#include "wrsim/model.h"
#include "wrsim/system.h"
#include "wrsim/track_spec.h"

/*
 * Wheel 1's static contact deflection and tangent stiffness (TM 852 eq. 8: u0 = (W/C_H)^(2/3),
 * K_t = 1.5 C_H u0^0.5), the wheel-on-contact-spring frequency f = sqrt(K_t/M_w)/(2 pi) (Hz),
 * the rational track H(s) = B(s)/A(s) the model's one-wheel track is made of (TM 852 eq. 2
 * / Table 2, or the fit of an exact track), its poles (1/s) and static receptance H(0) (m/N),
 * and RK4's limit on this model: max |lambda| (1/s) of the linearised coupled system without
 * roughness and the largest stable step WR_SYS_RK4_STABLE_Z / max |lambda| (s; NAN where the
 * eigenvalues are not computed); dt_s: the step checked (s).
 */
int wr_model_summary_get(const wr_model *m, double dt_s, wr_model_summary *s, wr_error *err)
{
    const wr_model_spec *spec = wr_model_get_spec(m);
    s->tf = *wr_track_tf(wr_model_track(m));
    int rc = wr_tf_poles(&s->tf, s->poles, err);
    if (rc) return rc;
    s->n_poles = s->tf.n;
    s->H0_m_N = wr_tf_static_gain(&s->tf);
    wr_model_contact_static(m, 0, &s->u0_m, &s->K_t_N_m);
    s->f_contact_Hz = wr_contact_resonance_Hz(s->K_t_N_m, spec->wheel.mass_kg);
    static const double zs[2] = {0.0, 0.0}; /* no roughness */
    const wr_roughness_input r0 = {.samples_m = zs, .n_samples = 2, .sample_dt_s = 1.0};
    const wr_roughness_input *rough[WR_MODEL_MAX_WHEELS];
    for (int j = 0; j < spec->n_wheels; j++) rough[j] = &r0;
    double lmax = NAN;
    wr_system *sys = NULL;
    wr_error se = {0}; /* a step RK4 cannot take is reported, not an error */
    if (!wr_model_system_create(m, 0, rough, &sys, &se))
        wr_system_check_step(sys, dt_s, &lmax, &se);
    wr_system_destroy(sys);
    s->rk4_lambda_max_1_s = lmax;
    s->rk4_dt_max_s = lmax > 0 ? WR_SYS_RK4_STABLE_Z / lmax : (double)NAN;
    return WR_OK;
}
