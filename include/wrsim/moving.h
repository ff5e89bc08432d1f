/*
 * wrsim/moving.h: a wheel moving over the sleepers (issue #9 section 3; docs/multibody.md
 * "Moving wheel"). On the discrete track the receptance depends on the contact position
 * xi = x mod d within the bay; a wheel rolling at V sees xi(t) = xi0 + V t, so the track it
 * stands on varies at the sleeper-passing frequency V/d (parametric excitation).
 *
 * Thread safety: a wr_moving_track is read-only once built (any number of subsystems and
 * systems over it may run in parallel); its subsystem's deriv/output only read their self.
 *
 *   1. Bay receptances: alpha(xi_i <- xi_j) of a track model at M positions xi_i = i d/M over
 *      one bay (method B, exact), the point receptances alone or the whole M x M matrix.
 *   2. The linear time-varying (LTV) track: the M point receptances fitted with one set of
 *      common poles p_k (the track's natural frequencies do not depend on where it is forced)
 *      and residues r_k(xi) per position, interpolated in xi by periodic cubic splines:
 *          alpha(xi; s) = sum_k r_k(xi) / (s - p_k).
 *      Realised as x' = A x + B(xi(t)) f, y = C(xi(t)) x with b_k(xi) c_k(xi) = r_k(xi) (one
 *      complex mode per pole pair, realised in two real states). The split of r between the
 *      input map b and the output map c is not unique (wr_moving_split); frozen (V = 0) every
 *      split is the same receptance; moving, they differ (docs/multibody.md gives the measured
 *      difference): the exact response involves the transfer receptance between where the
 *      force acted and where the wheel is now, which no split of a point receptance carries.
 *   3. A second method: the moving Green's function (wr_moving_green_*): the track's impulse
 *      responses tabulated over the bay, convolved in time under the moving contact.
 *   4. The sleeper-passing frequency V/d and the amplitudes of its harmonics in a force history.
 */
#ifndef WRSIM_MOVING_H
#define WRSIM_MOVING_H

#include <complex.h>
#include <stddef.h>

#include "wrsim/common.h"
#include "wrsim/system.h"
#include "wrsim/track.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- 1. position-dependent receptances over one bay ---------------------------------------- */

/* M positions xi_i = i period_m / M (0 = above a sleeper for the discrete track), K
 * frequencies f_Hz. transfers = 0: h[k * M + i] = alpha(xi_i <- xi_i) (point receptances);
 * transfers = 1: h[k * M * M + i * M + j] = alpha(xi_i <- xi_j) (response at xi_i, force at
 * xi_j, both in the same bay; symmetric). Any track model with transfer receptances
 * (continuous: period_m is any length; discrete: period_m should be tm->discrete.d_m). */
WR_API int wr_track_bay_receptances(const wr_track_model *tm, double period_m, int M, int K,
                             const double *f_Hz, int transfers, wr_complex *h,
                             wr_error *err);

/* ---- 2. the linear time-varying track -------------------------------------------------------- */

typedef struct wr_moving_fit_params {
    int n_positions; /* M grid points over the bay (even, 4..256, default 8) */
    int n_poles;     /* common poles (2..WR_MIMO_MAX_POLES, default 20) */
    double fmin_Hz;  /* fit band (default 20 Hz .. 5 kHz), log-spaced */
    double fmax_Hz;
    int n_freq;      /* fit frequencies including the static anchor (default 60) */
} wr_moving_fit_params;

WR_API void wr_moving_fit_params_default(wr_moving_fit_params *p);

typedef struct wr_moving_track wr_moving_track; /* opaque: poles and residue splines */

/* Fit the point receptances of tm over one bay of length period_m with common poles. Data:
 * n_freq - 1 log-spaced frequencies over the band and a static anchor, the real part of the
 * receptance at 0.01 Hz (a hysteretic loss factor leaves Im alpha finite at omega -> 0, which
 * no causal real model follows; method A for the discrete track there). Poles by common-pole vector fitting (wr_mimo_fit_create) of the 2 x 2 matrix at xi = 0 and
 * xi = period/2 (above and between the sleepers), then the residues at each of the M positions
 * by linear least squares with those poles. The model must be stable (every pole in the open
 * left half-plane, enforced by vector fitting). */
WR_API int wr_moving_track_create(const wr_track_model *tm, double period_m,
                           const wr_moving_fit_params *p, wr_moving_track **out,
                           wr_error *err);
WR_API void wr_moving_track_destroy(wr_moving_track *mt);
WR_API double wr_moving_track_period(const wr_moving_track *mt);
WR_API int wr_moving_track_n_poles(const wr_moving_track *mt); /* every pole (conjugates counted) */
/* the poles its fit held at WR_FIT_POLE_MAX_FACTOR x its top frequency (conjugates counted) */
WR_API int wr_moving_track_n_poles_held(const wr_moving_track *mt);
/* Fit error over the M grid positions and the fit frequencies: rms and max of
 * 20 log10 |alpha_fit / alpha| (dB). */
WR_API void wr_moving_track_fit_error(const wr_moving_track *mt, double *rms_dB, double *max_dB);
/* The fitted (frozen) receptance at position xi_m (any real, reduced mod the period). */
WR_API wr_complex wr_moving_track_receptance(const wr_moving_track *mt, double xi_m,
                                          double omega_rad_s);
/* Its static value, alpha(xi; 0) = -sum_k r_k(xi) / p_k (m/N). */
double wr_moving_track_static(const wr_moving_track *mt, double xi_m);

/* The split of each residue r = b c between the input map b (in B) and the output map c
 * (in C): all in C (b = 1), all in B (c = 1), or the square root b = sqrt(r) (branch continuous
 * over the bay, interpolated), c = r / b. For a modal system r_k(xi_R, xi_F) =
 * phi_k(xi_R) phi_k(xi_F) and the square root is the modal split. */
typedef enum wr_moving_split {
    WR_MOVING_SPLIT_C = 0,
    WR_MOVING_SPLIT_B = 1,
    WR_MOVING_SPLIT_SQRT = 2
} wr_moving_split;

/* The LTV track subsystem (kind WR_SUBSYS_TRACK_MOVING, one port): contact at
 * x(t) = x0_m + speed_m_s t, xi = x mod period. mt is borrowed (must outlive it). Its static
 * equilibrium and freqresp are those at xi(0) = x0_m: start runs at t0 = 0. */
#define WR_SUBSYS_TRACK_MOVING 5
WR_API int wr_subsys_track_moving(const wr_moving_track *mt, wr_moving_split split, double x0_m,
                           double speed_m_s, wr_subsys *out, wr_error *err);

/* ---- 3. the moving Green's function (second method) ----------------------------------------- */

typedef struct wr_moving_green_params {
    int n_positions; /* Mg force positions xi_j = j delta over the bay, delta = period/Mg (8) */
    int n_dist;      /* distances l delta, l = 0..n_dist-1, ahead of the force (16) */
    double dt_s;     /* sample step of the impulse responses and of the run (1e-4 s) */
    int n_fft;       /* inverse FFT length N (even); the first N/2 samples are kept (512) */
} wr_moving_green_params;

WR_API void wr_moving_green_params_default(wr_moving_green_params *p);

typedef struct wr_moving_green wr_moving_green; /* opaque: the impulse-response table */

/* Tabulate g(t; xi_j + l delta <- xi_j), the rail displacement at l delta ahead of a unit
 * impulse at xi_j, by inverse FFT of the exact transfer receptance wr_track_transfer at
 * f_k = k/(N dt), k = 1..N/2 (k = 0: the real part at f_1; the hysteretic model has no real
 * static value). Cost: Mg n_dist (N/2) transfer receptances. */
WR_API int wr_moving_green_create(const wr_track_model *tm, double period_m,
                           const wr_moving_green_params *p, wr_moving_green **out,
                           wr_error *err);
WR_API void wr_moving_green_destroy(wr_moving_green *g);

/* A rigid wheel (mass_kg, load_N) on the moving contact x(t) = x0_m + V t, by direct
 * convolution: y(t_n) = dt sum_{i >= 1} g(i dt; x(t_n) <- x(t_{n-i})) f_{n-i} (g(0) = 0, so y_n
 * needs the forces before t_n only), the distance V i dt and the force position interpolated
 * in the table (linear in distance, periodic Catmull-Rom cubic in xi); f_n = law(x_w - y_n -
 * r(t_n)); wheel by symplectic Euler. Before t = 0 the wheel is taken to have rolled at V with
 * f = W. f_N[0..n) receives f at t = (i + 1) dt. Needs V (N/2) dt <= (n_dist - 1) delta. */
WR_API int wr_moving_green_run(const wr_moving_green *g, const wr_contact *law, double mass_kg,
                        double load_N, const wr_roughness_input *rough, double x0_m,
                        double speed_m_s, size_t n, double *f_N, wr_error *err);

/* ---- 4. sleeper-passing harmonics ------------------------------------------------------------- */

typedef struct wr_harmonic_amplitude {
    double f_Hz;
    double amplitude_N;
} wr_harmonic_amplitude;

/* sleeper_passing_Hz = V/d and the amplitudes of its harmonics h V/d, h = 1..n_harm, in the
 * force history f_N[0..n) sampled at dt_s (f_N[i] at t = (i + 1) dt_s, as the driver's
 * observer sees it). Method: least-squares fit of mean + sum_h (a_h cos + b_h sin)(2 pi h V t/d)
 * over the largest whole number of passing periods that ends at the last sample and starts
 * after t_skip_s (the start-up transient); amplitude_N = sqrt(a_h^2 + b_h^2). Needs at least one
 * whole period after t_skip_s. */
WR_API int wr_sleeper_passing(const double *f_N, size_t n, double dt_s, double speed_m_s, double d_m,
                       double t_skip_s, int n_harm, double *sleeper_passing_Hz,
                       wr_harmonic_amplitude *harm, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
