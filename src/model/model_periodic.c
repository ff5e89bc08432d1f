/*
 * Steady sleeper passing of a model's wheels by the periodic solver (wrsim/model.h
 * wr_model_spec_sleeper_passing, issue 17 "--method periodic"): the frequency-domain answer
 * of the moving wheels on the exact infinite discrete track, beside the time-domain runs of
 * wr_model_harmonic_run.
 *
 * Method: wr_periodic_sleeper_passing (src/track/periodic.c: Floquet-Bloch moving-load
 * receptance and harmonic balance; the track's hysteretic or causal damping exact) with wheel
 * i at x_i = x_track + position_i (x_track the exact track's force position, as the time-domain
 * moving model starts), rigid mass M_w, static load W_i and the tangent contact stiffness
 * K_i of the model's law at W_i (wr_contact_static): the contacts linearised, no roughness.
 * Harmonic h of wheel i: amplitude 2 |F_{i,h}| at h V / d (the sqrt(a^2 + b^2) of
 * wr_model_sleeper_passing, as the time domain reports it).
 * Valid range: a moving spec on the discrete track (exact model given or on its built track),
 * rigid wheels (no modes, suspension or bogie: the solver's wheel is a mass), speed > 0.
 */
#include "wrsim/model.h"
#include "wrsim/periodic.h"
#include "wrsim/track_spec.h"

#include <math.h>
#include <string.h>

int wr_model_spec_sleeper_passing(const wr_model_spec *s, const wr_periodic_params *pp,
                                  wr_model_sleeper_passing *sp, wr_periodic_stats *stats,
                                  wr_error *err)
{
    int rc;
    if (!s || !sp) return wr_error_set(err, WR_EINVAL, "periodic sleeper passing: no spec or output");
    const wr_track_model *tm = s->exact ? s->exact : (s->track ? wr_track_exact(s->track) : NULL);
    if (!tm || tm->kind != WR_TRACK_DISCRETE)
        return wr_error_set(err, WR_EINVAL, "the periodic solver needs the exact discrete track "
                            "(sleepers at a spacing d): give --track discrete");
    if (!s->moving)
        return wr_error_set(err, WR_EINVAL, "the periodic solver computes wheels rolling over the "
                            "sleepers: give --moving and --speed");
    if ((rc = wr_check_positive(err, "speed", s->speed_m_s, "m/s"))) return rc;
    const int N = s->n_wheels;
    if (N < 1 || N > WR_PERIODIC_MAX_WHEELS)
        return wr_error_set(err, WR_EINVAL, "periodic sleeper passing: %d wheels, 1..%d", N,
                            WR_PERIODIC_MAX_WHEELS);
    if (s->wheel.n_modes > 0 || s->wheel.k_susp_N_m > 0 || s->wheel.bogie_mass_kg > 0)
        return wr_error_set(err, WR_EINVAL, "the periodic solver takes rigid wheels: no wheel "
                            "modes, suspension or bogie (%d modes, k_s %g N/m, M_b %g kg)",
                            s->wheel.n_modes, s->wheel.k_susp_N_m, s->wheel.bogie_mass_kg);
    if ((rc = wr_check_positive(err, "wheel mass", s->wheel.mass_kg, "kg"))) return rc;
    wr_periodic_params dp;
    if (!pp) {
        wr_periodic_params_default(&dp);
        pp = &dp;
    }
    if ((rc = wr_periodic_params_check(pp, err))) return rc;
    const int H = pp->n_harmonics;
    double x0[WR_PERIODIC_MAX_WHEELS], M[WR_PERIODIC_MAX_WHEELS], W[WR_PERIODIC_MAX_WHEELS],
        K[WR_PERIODIC_MAX_WHEELS];
    for (int i = 0; i < N; i++) {
        double u0;
        x0[i] = tm->x_m + s->position_m[i];
        M[i] = s->wheel.mass_kg;
        W[i] = s->load_N[i];
        if ((rc = wr_contact_static(&s->law, W[i], &u0, &K[i], err))) return rc;
    }
    wr_complex F[WR_PERIODIC_MAX_WHEELS * (WR_PERIODIC_MAX_HARMONICS + 1)];
    if ((rc = wr_periodic_sleeper_passing(&tm->discrete, N, x0, M, W, K, s->speed_m_s, pp, F,
                                          stats, err)))
        return rc;
    const double fsp = s->speed_m_s / tm->discrete.d_m;
    for (int i = 0; i < N; i++) {
        memset(&sp[i], 0, sizeof sp[i]);
        sp[i].valid = 1;
        sp[i].sleeper_passing_Hz = fsp;
        sp[i].n_harm = H < WR_MODEL_SP_MAX_HARM ? H : WR_MODEL_SP_MAX_HARM;
        sp[i].window_s = NAN; /* steady state: no history */
        for (int h = 0; h < sp[i].n_harm; h++) {
            sp[i].harm[h].f_Hz = (h + 1) * fsp;
            sp[i].harm[h].amplitude_N = wr_periodic_amplitude_N(F, H, i, h + 1);
        }
    }
    return WR_OK;
}
