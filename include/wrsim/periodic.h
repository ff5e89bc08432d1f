/*
 * wrsim/periodic.h: the steady sleeper-passing response of wheels moving at constant speed
 * over the infinite periodically supported rail (the method B track, wr_track_discrete), in
 * the frequency domain: a Floquet-Bloch moving-load receptance and a harmonic balance, with
 * the hysteretic damping exact (src/track/periodic.c has the derivation).
 *
 * Conventions as wrsim/track.h: e^{+i omega t}, displacements and forces positive downward,
 * receptances in m/N; hysteretic elements k(1 + i eta) for omega > 0 and their conjugate for
 * omega < 0 (the structure is real).
 *
 * Set-up: wheel i at x_i + V t along the rail (supports at n d, d = td->d_m), rigid mass M_i on
 * a linear contact spring K_i (the tangent Hertz stiffness; wr_contact_static gives it), static
 * load W_i, no roughness. In steady state every contact force is periodic with the
 * sleeper-passing period T = d/V:
 *     f_i(t) = W_i + sum_{h = 1..H} 2 Re(F_{i,h} e^{i h Omega t}),   Omega = 2 pi V/d,
 * t = 0 being the instant wheel i stands at x_i. The amplitude of harmonic h (the
 * sqrt(a^2 + b^2) of a cos + b sin, as wr_sleeper_passing in wrsim/moving.h) is 2 |F_{i,h}|.
 *
 * Moving-load receptance: a force F e^{i omega t} moving with the wheels, at x_F + V t, gives
 * under the point x_R + V t the rail displacement
 *     u(t) = F e^{i omega t} sum_n Q_n e^{i n Omega t},
 * and Q_n (m/N) are the Fourier coefficients computed by wr_periodic_receptance. As V -> 0
 * sum_n Q_n e^{i 2 pi n s/d} tends to the method B transfer receptance
 * alpha(x_R + s <- x_F + s; omega) (wr_track_discrete_transfer).
 *
 * Cost: one wavenumber integral per harmonic h = 0..H (adaptive Gauss-Kronrod, convergence
 * verified), run on wr_get_num_threads() threads; results do not depend on the thread count.
 * Memory is allocated inside the calls (its size follows the adaptive quadrature) and freed
 * before they return. Thread safety: pure functions, safe from any thread.
 */
#ifndef WRSIM_PERIODIC_H
#define WRSIM_PERIODIC_H

#include "wrsim/common.h"
#include "wrsim/track.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WR_PERIODIC_MAX_WHEELS 16
#define WR_PERIODIC_MAX_HARMONICS 32

typedef struct wr_periodic_params {
    int n_harmonics; /* H: force harmonics 1..H solved (1..WR_PERIODIC_MAX_HARMONICS, default 8) */
    double rel_tol;  /* wavenumber quadrature, per coefficient (default 1e-6; in (0, 1e-2]) */
    int max_points;  /* cap on quadrature points per harmonic (default 2^18; >= 4096) */
} wr_periodic_params;

/* Run statistics (optional output). */
typedef struct wr_periodic_stats {
    long n_points;           /* wavenumber points evaluated, all harmonics */
    double kappa_max_rad_m;  /* the numerical wavenumber range is [-kappa_max, kappa_max] */
    double quad_rel_err;     /* largest quadrature error estimate / tolerance scale (<= rel_tol) */
    double symmetry_defect;  /* max_i,h |F_{i,-h} - conj F_{i,h}| / max |F_{i,h}| (the real
                                force's symmetry, not imposed: a check of the solve) */
} wr_periodic_stats;

WR_API void wr_periodic_params_default(wr_periodic_params *p);
WR_API int wr_periodic_params_check(const wr_periodic_params *p, wr_error *err);

/* Moving-load receptance coefficients Q_n, n = -n_max..n_max, into Q_m_N[n + n_max]
 * (2 n_max + 1 values; 0 <= n_max <= 2 WR_PERIODIC_MAX_HARMONICS): force moving at
 * x_force_m + V t with time dependence e^{i 2 pi f_Hz t} (f_Hz any finite value, 0 included),
 * response at x_resp_m + V t (see above). speed_m_s > 0. p may be NULL (defaults; its
 * n_harmonics is not used here). */
WR_API int wr_periodic_receptance(const wr_track_discrete *td, double speed_m_s, double x_force_m,
                                  double x_resp_m, double f_Hz, int n_max,
                                  const wr_periodic_params *p, wr_complex *Q_m_N, wr_error *err);

/* The sleeper-passing forces of n_wheels (1..WR_PERIODIC_MAX_WHEELS) wheels: x0_m positions at
 * t = 0 (finite, any order), mass_kg, load_N (W_i) and K_contact_N_m (K_i) positive;
 * speed_m_s > 0. F_N receives n_wheels x (H + 1) values, F_N[i (H + 1) + h] = F_{i,h} for
 * h = 0..H (F_{i,0} = W_i), H = p->n_harmonics. p may be NULL (defaults); stats may be NULL.
 * Errors: WR_EINVAL naming the parameter, its value and unit; WR_ECONVERGE when a wavenumber
 * integral needs more than max_points; WR_ENUMERIC for a singular balance; WR_ENOMEM. */
WR_API int wr_periodic_sleeper_passing(const wr_track_discrete *td, int n_wheels,
                                       const double *x0_m, const double *mass_kg,
                                       const double *load_N, const double *K_contact_N_m,
                                       double speed_m_s, const wr_periodic_params *p,
                                       wr_complex *F_N, wr_periodic_stats *stats, wr_error *err);

/* The real amplitude of harmonic h of wheel i from F_N of wr_periodic_sleeper_passing with
 * n_harmonics H: 2 |F_{i,h}| for 1 <= h <= H, the static load for h = 0; NAN if F_N is NULL
 * or h, H out of range. */
WR_API double wr_periodic_amplitude_N(const wr_complex *F_N, int n_harmonics, int wheel, int h);

#ifdef __cplusplus
}
#endif
#endif
