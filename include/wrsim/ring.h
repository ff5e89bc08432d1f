/*
 * wrsim/ring.h: the exact time-domain track (issue 17, docs/multibody.md "The ring track").
 *
 * The infinite track is represented by a long ring of identical cells (a sleeper bay of the
 * discrete track, one element of the continuous track) discretised by finite elements: the
 * rail as Timoshenko (linear elements, one-point shear) or Euler-Bernoulli (Hermite cubic)
 * beam elements, the supports (pad, sleeper mass, ballast) as the track model's own springs,
 * masses and loss factors. The ring's modes are Bloch waves, one small eigenproblem per
 * wavenumber kappa = 2 pi k / L (LAPACKE zggev on the cell's linearised pencil, the hysteretic
 * stiffness k (1 + i eta) exact). A time-domain model must be causal, the hysteretic one is
 * not: every mode keeps its resonant pole lambda (Im lambda > 0) and its conjugate, with
 * output weights fitted per mode to the exact (hysteretic) pair over fit_fmin..fit_fmax
 * (exact for viscous damping). Modes above f_cut_Hz are kept as their static (residual)
 * flexibility at each contact.
 *
 * With causal support damping (wr_support.damping = WR_DAMPING_CAUSAL) the supports carry
 * their relaxation branches as states and the causal form is exact: the ring is then exact to
 * the track model up to the element discretisation, the ring's length and the rail's own
 * (small) hysteretic loss factor (docs/multibody.md "The ring track").
 *
 * What the model is exact to: the track model's receptance up to the element discretisation,
 * the ring's finite length (waves that go round the ring come back attenuated by its length)
 * and the causal substitution; measured against the exact receptances in docs/multibody.md.
 * Contacts may sit anywhere and move at a speed: the modal input and output maps are the
 * element shape functions at each contact's position x_p(t) = x_p0 + V t, so a wheel rolling
 * over the sleepers sees the transfer between where the force acted and where it is now,
 * for any number of wheels.
 *
 * Thread safety: a wr_ring_track is read-only after create; any number of subsystems and
 * runs may share it from any thread. Ownership: the subsystem borrows the ring track (it
 * must outlive the subsystem).
 */
#ifndef WRSIM_RING_H
#define WRSIM_RING_H

#include "wrsim/common.h"
#include "wrsim/system.h"
#include "wrsim/track.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_ring_track_params {
    double clear_length_m;  /* ring length beyond the contacts' span (default 90 m) */
    int elements_per_bay;   /* discrete track: rail elements per sleeper bay (default 24) */
    double element_m;       /* continuous track: element length = cell (default 0.025 m) */
    double f_cut_Hz;        /* modes kept up to |lambda| = 2 pi f_cut (default 8 kHz) */
    double fit_fmin_Hz, fit_fmax_Hz; /* band of each mode's causal fit (default 10 Hz - 5 kHz) */
    int relaxation_terms;   /* 0..6 real poles below each heavily damped mode (modal loss
                               factor > 0.05) in its causal fit (default 0; docs/multibody.md) */
} wr_ring_track_params;

WR_API void wr_ring_track_params_default(wr_ring_track_params *p);
WR_API int wr_ring_track_params_check(const wr_ring_track_params *p, wr_error *err);

typedef struct wr_ring_track wr_ring_track;

/* The ring over tm (WR_TRACK_CONTINUOUS or WR_TRACK_DISCRETE; tm->x_m ignored) long enough
 * for contacts spread over span_m (>= 0): L = span_m + clear_length_m rounded up to whole
 * cells. WR_EINVAL (named) for another track kind or bad parameters, WR_EUNSTABLE if a mode
 * is not damped, WR_ENUMERIC if an eigenproblem fails. */
WR_API int wr_ring_track_create(const wr_track_model *tm, double span_m,
                                const wr_ring_track_params *p, wr_ring_track **out,
                                wr_error *err);
WR_API void wr_ring_track_destroy(wr_ring_track *rt);

typedef struct wr_ring_track_info {
    double length_m;     /* ring length L */
    double cell_m;       /* cell length (bay d, or the element of the continuous track) */
    int n_cells;         /* L / cell */
    int n_modes;         /* complex modes kept */
    int n_states;        /* their real states (4 per mode, 2 more per relaxation term, 2 per real pole) */
    int n_modes_total;   /* modes before truncation */
    double lambda_max;   /* largest |lambda| kept, 1/s */
    double tau_residual_s; /* lag of the residual flexibility state */
} wr_ring_track_info;

WR_API void wr_ring_track_get_info(const wr_ring_track *rt, wr_ring_track_info *info);

/* The time-domain model's receptance alpha(x_resp <- x_force) at omega > 0 (rad/s), m/N: the
 * kept modes with their causal partners, plus the residual flexibility when x_resp_m ==
 * x_force_m (as its lag state realises it). */
WR_API int wr_ring_track_receptance(const wr_ring_track *rt, double x_resp_m, double x_force_m,
                                    double omega_rad_s, wr_complex *alpha_m_N, wr_error *err);
/* The finite-element ring's own hysteretic receptance (every mode, no causal substitution, no
 * truncation): what the element discretisation alone gives, for the error budget. */
WR_API int wr_ring_track_receptance_fe(const wr_ring_track *rt, double x_resp_m,
                                       double x_force_m, double omega_rad_s,
                                       wr_complex *alpha_m_N, wr_error *err);

/* The track subsystem (kind WR_SUBSYS_TRACK_RING): n ports (1..WR_RING_MAX_PORTS), port p at
 * x0_m[p] + speed_m_s t along the rail (speed 0: fixed contacts). States: info.n_states, then
 * one residual state per port. rt is borrowed. */
#define WR_SUBSYS_TRACK_RING 6
#define WR_RING_MAX_PORTS 64
WR_API int wr_subsys_track_ring(const wr_ring_track *rt, int n, const double *x0_m,
                                double speed_m_s, wr_subsys *out, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
