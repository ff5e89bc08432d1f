/*
 * wrsim/contact.h: wheel/rail contact laws f(u), u = x_w - x_r - r (m, positive = compression).
 *
 * A law is a small value type holding a force function and its parameters, so the integrator
 * calls law->force(law, u, &K) without knowing which law it drives. Built-in laws:
 *   - Hertz (TM 852 eq. 2, 7c):  f = C_H u^(3/2) for u > 0, else 0 (loss of contact).
 *   - Power law:                f = C u^p for u > 0, else 0 (Hertz is p = 3/2).
 *   - Linearised (TM 852 3.1):  f = W + K_t (u - u0), never separates, may go negative.
 * Static deflection u0 = (W/C_H)^(2/3), tangent stiffness K_t = 1.5 C_H u0^(1/2) (eq. 8).
 *
 * Access: a law is held by value (in wr_sim_params-style structs, wr_model_spec, the system's
 * contacts), so its type stays complete, but its fields are private to src/contact/: build a
 * law with a constructor and read it with the getters below. tests/contact_opaque.sh fails
 * the build's tests on a field read (law.p[k], law.kind) anywhere else.
 *
 * Thread safety: the constructors write only their output; a built law is read-only to the
 * force function, so one law may be shared by any number of threads and simulations.
 */
#ifndef WRSIM_CONTACT_H
#define WRSIM_CONTACT_H

#include "wrsim/common.h"

#ifdef __cplusplus
extern "C" {
#endif

struct wr_contact;
/* Contact force in N at deflection u_m; if dfdu_N_m is not NULL, also df/du in N/m. */
typedef double (*wr_contact_force_fn)(const struct wr_contact *law, double u_m,
                                      double *dfdu_N_m);

typedef enum wr_contact_kind {
    WR_CONTACT_HERTZ = 0,
    WR_CONTACT_POWER = 1,
    WR_CONTACT_LINEAR = 2,
    WR_CONTACT_USER = 3
} wr_contact_kind;

typedef struct wr_contact { /* private: use the constructors and getters */
    wr_contact_force_fn force;
    wr_contact_kind kind;
    double p[4];     /* parameters of the built-in laws (see constructors) */
    const void *ctx; /* for user laws */
} wr_contact;

/* The built-in force function of the Hertz and power laws (f = p[0] u^p[1], u > 0). */
WR_API double wr_contact_power_force(const wr_contact *law, double u_m, double *dfdu_N_m);

/* TM 852 Table 1: C_H = 9.37e10 N/m^(3/2) (the table's "N/m^(2/3)" is a typo). */
#define WR_TABLE1_C_H 9.37e10

/* f = C_H u^1.5; p[0] = C_H (N/m^1.5), p[1] = 1.5. */
WR_API int wr_contact_hertz(double C_H_N_m1p5, wr_contact *law, wr_error *err);
/* f = C u^exponent, exponent >= 1; p[0] = C (N/m^exponent), p[1] = exponent. */
WR_API int wr_contact_power(double C, double exponent, wr_contact *law, wr_error *err);
/* f = W + K_t (u - u0); p[0] = W (N), p[1] = K_t (N/m), p[2] = u0 (m). */
WR_API int wr_contact_linear(double load_N, double K_t_N_m, double u0_m, wr_contact *law,
                      wr_error *err);
/* A user law f = force(law, u, &dfdu) (kind WR_CONTACT_USER); ctx is handed back by
 * wr_contact_user_ctx. The static deflection is found by a safeguarded Newton iteration. */
WR_API int wr_contact_user(wr_contact_force_fn force, const void *ctx, wr_contact *law,
                           wr_error *err);
WR_API const void *wr_contact_user_ctx(const wr_contact *law);

/* ---- getters: the only supported access to a law's parameters ---- */
WR_API wr_contact_kind wr_contact_get_kind(const wr_contact *law);
/* 1 for the built-in power-law force with exponent 3/2 (wr_contact_hertz, or
 * wr_contact_power(C, 1.5)): the law the fused RK4 kernels integrate in closed form. */
WR_API int wr_contact_is_hertz(const wr_contact *law);
/* C (N/m^p; C_H in N/m^1.5 for Hertz) and p of a built-in power law; NAN for other laws. */
WR_API double wr_contact_hertz_constant(const wr_contact *law);
WR_API double wr_contact_exponent(const wr_contact *law);
/* W (N), K_t (N/m) and u0 (m) of a linear law f = W + K_t (u - u0); NAN for other laws. */
WR_API double wr_contact_linear_load(const wr_contact *law);
WR_API double wr_contact_linear_stiffness(const wr_contact *law);
WR_API double wr_contact_linear_deflection(const wr_contact *law);

/* The linearisation of any separating law about its static deflection under load_N. */
WR_API int wr_contact_linearise(const wr_contact *law, double load_N, wr_contact *lin, wr_error *err);

/* Static deflection u0 with f(u0) = load_N: closed form for Hertz and power laws, a
 * safeguarded Newton iteration otherwise. Also returns K_t = f'(u0) if K_t_N_m != NULL. */
WR_API int wr_contact_static(const wr_contact *law, double load_N, double *u0_m, double *K_t_N_m,
                      wr_error *err);

/* Convenience: f(u) and df/du. */
static inline double wr_contact_force(const wr_contact *law, double u_m, double *dfdu_N_m)
{
    return law->force(law, u_m, dfdu_N_m);
}

#ifdef __cplusplus
}
#endif
#endif
