/*
 * The effective rail receptance at wheel 1 with the other wheels of a train present but
 * unexcited (wrsim/system.h, wr_track_effective_receptance; Wu & Thompson, JSV 239 (2001)).
 * From eq. (1) for N contacts with R_k = 0 for k != 1 (docs/multibody.md "Eq. (1) for N
 * contacts"):
 *     alpha_eff = X_r,1 / F_1 = alpha_11 + sum_{k != 1} alpha_1k F_k / F_1,
 * the F_k / F_1 from rows k != 1 of (A_W + A_C + A_R) F = 0, i.e.
 *     alpha_eff = alpha_11 - a_1^T (A_W + A_C + A_R)_rest^-1 a_1.
 * A_R[i][j] = alpha(x_i <- x_j) of the exact track (m/N; wr_subsys_track_receptance: closed
 * form or method B), A_W = diag(alpha_W) of the wheels (m/N), A_C = diag(1/K_j), K_j the
 * tangent stiffness of the law (N/m) at the static load of wheel j. Positions x_j in m: wheel 1
 * at x0 (continuous: 0; discrete, finite: the force position tm->x_m), wheel j at
 * x0 + pos_j - pos_1. One wheel: alpha_eff = alpha_11. The system is assembled once and
 * wr_system_effective_receptance evaluated at every frequency (Hz).
 */
#include <stdlib.h>

#include "wrsim/system.h"

int wr_track_effective_receptance(const wr_track_model *tm, int n_wheels, const double *pos_m,
                                  const wr_wheel_params *wp, const double *load_N,
                                  const wr_contact *law, int nf, const double *f_Hz,
                                  wr_complex *alpha, wr_error *err)
{
    const int N = n_wheels;
    if (N < 1 || !pos_m || nf < 0 || (nf > 0 && (!f_Hz || !alpha)))
        return wr_error_set(err, WR_EINVAL, "effective receptance: %d wheels, %d frequencies: "
                            "need at least one wheel, its positions and the arrays", N, nf);
    double *x = malloc(sizeof *x * (size_t)N);
    wr_subsys *sub = calloc((size_t)N + 1, sizeof *sub);
    wr_system_contact *c = malloc(sizeof *c * (size_t)N);
    wr_roughness_input rin = {0}; /* unused: eq. (1) takes its own roughness */
    wr_system *sys = NULL;
    int ns = 0, rc = WR_OK;
    if (!x || !sub || !c) rc = wr_error_set(err, WR_ENOMEM, "out of memory for %d wheels", N);
    const double x0 = tm->kind == WR_TRACK_CONTINUOUS ? 0.0 : tm->x_m;
    for (int j = 0; !rc && j < N; j++) x[j] = x0 + pos_m[j] - pos_m[0];
    if (!rc && !(rc = wr_subsys_track_receptance(tm, N, x, &sub[0], err))) ns = 1;
    for (int j = 0; !rc && j < N; j++) {
        wr_wheel_params w = *wp;
        w.load_N = load_N ? load_N[j] : wp->load_N;
        if (!(rc = wr_subsys_wheel(&w, &sub[1 + j], err))) ns++;
        c[j] = (wr_system_contact){1 + j, 0, 0, j, *law, &rin};
    }
    if (!rc) rc = wr_system_create(ns, sub, N, c, &sys, err);
    for (int i = 0; !rc && i < nf; i++) {
        wr_complex v;
        rc = wr_system_effective_receptance(sys, f_Hz[i], 0, &v, err);
        alpha[i] = v;
    }
    wr_system_destroy(sys);
    for (int i = 0; i < ns; i++) wr_subsys_destroy(&sub[i]);
    free(x);
    free(sub);
    free(c);
    return rc;
}
