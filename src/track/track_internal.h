/*
 * Private to src/track (and the tests): the two-wave representation of an infinite
 * Timoshenko or Euler-Bernoulli rail, g(x) = sum_j c_j exp(-i k_j |x|), j = 1, 2
 * (model.md 2.4, 2.5). Shared by the continuous model (foundation s != 0) and the discrete
 * models (free rail, s = 0).
 */
#ifndef WRSIM_TRACK_INTERNAL_H
#define WRSIM_TRACK_INTERNAL_H

#include <complex.h>

#include "wrsim/track.h"

/* The imaginary unit as a double complex (complex.h's I is a float complex). */
#define WR_I CMPLX(0.0, 1.0)

/* Complex beam coefficients: EI = E(1 + i eta) I (N m^2), kGA = kappa G(1 + i eta) A (N),
 * rhoA (kg/m), rhoI (kg m), c rail viscous damping per metre (N s/m^2). timoshenko = 0
 * ignores kGA and rhoI. */
typedef struct wr_beam_coef {
    int timoshenko;
    double complex EI, kGA;
    double rhoA, rhoI, c;
} wr_beam_coef;

/* Wavenumbers k_j (1/m, Im k_j < 0) and amplitudes c_j (m/N). */
typedef struct wr_rail_waves {
    double complex k[2];
    double complex c[2];
} wr_rail_waves;

void wr_beam_coef_from_rail(const wr_rail *rail, wr_beam_coef *bc);
/* Waves of the rail on a foundation of stiffness s (N/m^2) at omega (rad/s). Returns
 * WR_ENUMERIC (message) when the wavenumbers are degenerate or not finite. */
int wr_rail_waves_compute(const wr_beam_coef *bc, double omega, double complex s,
                          wr_rail_waves *w, wr_error *err);
double complex wr_rail_waves_eval(const wr_rail_waves *w, double x_m);

/* k (1 + i eta) + i omega c: one spring element (N/m or N/m^2). */
double complex wr_track_element(double k, double eta, double c, double omega);
/* A support with its causal layers fitted once (wr_support_stiffness fits them per call):
 * for the callers that evaluate one support at many frequencies. */
typedef struct wr_support_eval {
    wr_support sup;
    wr_causal_layer pad, ballast; /* damping == WR_DAMPING_CAUSAL */
    int ok;                       /* 0: a causal fit failed (wr_support_eval_at gives NaN) */
} wr_support_eval;
void wr_support_eval_init(const wr_support *sup, wr_support_eval *se);
double complex wr_support_eval_at(const wr_support_eval *se, double f_Hz);
/* Two-layer series stiffness kp (kb - omega^2 m) / (kp + kb - omega^2 m) (model.md 2.1). */
double complex wr_track_two_layer(double complex kp, double complex kb, double m,
                                  double omega);

#include <stdio.h>

#endif
