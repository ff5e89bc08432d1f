/*
 * The vehicle-track model (wrsim/model.h): N wheel assemblies on one track subsystem.
 *
 * Track for N > 1 (docs/multibody.md "MIMO fitting"): the exact matrix
 *   h_k[i][j] = alpha(x_i <- x_j; f_k),  x_i = x_1 + (p_i - p_1),  x_1 = exact->x_m,
 * at fit_points log-spaced f_k over fit_fmin..fit_fmax (wr_track_transfer, reciprocal so
 * only i <= j is computed), fitted with fit_poles common poles (wr_mimo_fit_create), made
 * passive on pass_fmin..pass_fmax (wr_mimo_fit_enforce_passivity: residue perturbation, or
 * WR_ECONVERGE: the order is refused) and realised as one real state space (N inputs, N
 * outputs; wr_mimo_fit_realise -> wr_subsys_track_lss).
 * Moving (N = 1): wr_moving_track_create over one bay (period d for the discrete track, 1 m for
 * the continuous one, where every position is alike), split B (docs/multibody.md: closest to
 * the moving Green's function on the Table 1 track), x(t) = x_1 + V t.
 * Eq. (1): wr_system_eq1 of a system with the tangent contact laws and no roughness.
 */
#include "wrsim/model.h"
#include "wrsim/moving.h"
#include "wrsim/track_transfer.h"
#include "model/model_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double zero_roughness(const void *ctx, double t_s)
{
    (void)ctx;
    (void)t_s;
    return 0.0;
}

void wr_model_spec_default(wr_model_spec *s)
{
    memset(s, 0, sizeof *s);
    wr_wheel_params_default(&s->wheel);
    s->n_wheels = 1;
    s->load_N[0] = s->wheel.load_N;
    wr_contact_hertz(WR_TABLE1_C_H, &s->law, NULL);
    s->fit_poles = 20;
    s->fit_fmin_Hz = 20.0;
    s->fit_fmax_Hz = 5000.0;
    s->fit_points = 80;
    s->pass_fmin_Hz = 20.0;
    s->pass_fmax_Hz = 20000.0;
    s->pass_points = 400;
    s->speed_m_s = NAN;
}

static int check_spec(const wr_model_spec *s, wr_error *err)
{
    int rc;
    if (s->n_wheels < 1 || s->n_wheels > WR_MODEL_MAX_WHEELS)
        return wr_error_set(err, WR_EINVAL, "number of wheels = %d: must be 1..%d", s->n_wheels,
                            WR_MODEL_MAX_WHEELS);
    for (int j = 0; j < s->n_wheels; j++) {
        if ((rc = wr_check_positive(err, "wheel load", s->load_N[j], "N"))) return rc;
        if ((rc = wr_check_finite(err, "wheel position", s->position_m[j], "m"))) return rc;
        for (int i = 0; i < j; i++)
            if (s->position_m[i] == s->position_m[j])
                return wr_error_set(err, WR_EINVAL,
                                    "wheel positions %d and %d are both %g m: two wheels cannot "
                                    "stand on one point", i + 1, j + 1, s->position_m[j]);
    }
    if (!isnan(s->speed_m_s) && (rc = wr_check_positive(err, "speed", s->speed_m_s, "m/s")))
        return rc;
    if (s->moving) {
        if (isnan(s->speed_m_s))
            return wr_error_set(err, WR_EINVAL, "a moving contact needs a speed (m/s)");
        if (s->n_wheels > 1)
            return wr_error_set(err, WR_EINVAL,
                                "a moving contact with %d wheels: the moving track model carries "
                                "one wheel", s->n_wheels);
        if (!s->exact || (s->exact->kind != WR_TRACK_DISCRETE &&
                          s->exact->kind != WR_TRACK_CONTINUOUS))
            return wr_error_set(err, WR_EINVAL, "a moving contact needs the exact continuous or "
                                                "discrete track");
    }
    if (s->n_wheels > 1 && !s->exact)
        return wr_error_set(err, WR_EINVAL,
                            "%d wheels need an exact track model with transfer receptances "
                            "(continuous, discrete or finite)", s->n_wheels);
    if (s->n_wheels > 1 && s->exact->kind == WR_TRACK_RATIONAL)
        return wr_error_set(err, WR_EINVAL, "%d wheels: a rational track model has no transfer "
                                            "receptances", s->n_wheels);
    if (s->n_wheels == 1 && !s->moving && !s->ss)
        return wr_error_set(err, WR_EINVAL, "one wheel: the rational track state space is missing");
    if (s->fit_points < 8 || !(s->fit_fmin_Hz > 0 && s->fit_fmax_Hz > s->fit_fmin_Hz) ||
        s->pass_points < 2 || !(s->pass_fmin_Hz > 0 && s->pass_fmax_Hz > s->pass_fmin_Hz))
        return wr_error_set(err, WR_EINVAL,
                            "fit band %g..%g Hz (%d points), passivity band %g..%g Hz (%d "
                            "points): need 0 < fmin < fmax and >= 8 / 2 points", s->fit_fmin_Hz,
                            s->fit_fmax_Hz, s->fit_points, s->pass_fmin_Hz, s->pass_fmax_Hz,
                            s->pass_points);
    if (s->fit_poles < 2 || s->fit_poles > WR_MIMO_MAX_POLES)
        return wr_error_set(err, WR_EINVAL, "common poles = %d: must be 2..%d", s->fit_poles,
                            WR_MIMO_MAX_POLES);
    wr_wheel_params wp = s->wheel;
    wp.load_N = s->load_N[0];
    return wr_wheel_params_check(&wp, err);
}

static int fit_mimo(wr_model *m, wr_error *err)
{
    const wr_model_spec *s = &m->spec;
    const int N = s->n_wheels, K = s->fit_points;
    double *f = malloc(sizeof(double) * (size_t)K);
    wr_complex *h = malloc(sizeof(wr_complex) * (size_t)K * (size_t)(N * N));
    double x[WR_MODEL_MAX_WHEELS];
    int rc = WR_OK;
    if (!f || !h) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory for the %d x %d track fit", N, N);
        goto done;
    }
    for (int j = 0; j < N; j++) x[j] = s->exact->x_m + s->position_m[j] - s->position_m[0];
    for (int k = 0; k < K; k++)
        f[k] = s->fit_fmin_Hz * pow(s->fit_fmax_Hz / s->fit_fmin_Hz, (double)k / (K - 1));
    for (int k = 0; k < K && !rc; k++)
        for (int i = 0; i < N && !rc; i++)
            for (int j = i; j < N && !rc; j++) {
                wr_complex a;
                rc = wr_track_transfer(s->exact, x[j], x[i], f[k], &a, err);
                h[(size_t)k * N * N + (size_t)i * N + j] = a;
                h[(size_t)k * N * N + (size_t)j * N + i] = a;
            }
    if (rc) goto done;
    wr_mimo_fit_params fp;
    wr_mimo_fit_params_default(&fp);
    fp.n_poles = s->fit_poles;
    if ((rc = wr_mimo_fit_create(&fp, N, K, f, h, &m->fit, err))) goto done;
    m->rep.fitted = 1;
    m->rep.n_poles = m->fit->n;
    rc = wr_mimo_fit_enforce_passivity(m->fit, K, f, h, s->pass_fmin_Hz, s->pass_fmax_Hz,
                                       s->pass_points, 20, &m->rep.passivity, err);
    if (rc == WR_ECONVERGE) {
        rc = wr_error_set(err, WR_ECONVERGE,
                          "the %d x %d track fit with %d common poles is not passive on %g..%g Hz "
                          "(smallest eigenvalue %.3g at %g Hz) and residue perturbation did not "
                          "make it passive: the order is refused (change the number of poles or "
                          "the fit band)", N, N, m->fit->n, s->pass_fmin_Hz, s->pass_fmax_Hz,
                          m->rep.passivity.min_eig, m->rep.passivity.f_worst_Hz);
        goto done;
    }
    if (rc) goto done;
    if ((rc = wr_mimo_fit_assess(m->fit, K, f, h, err))) goto done;
    m->rep.rms_dB = m->fit->rms_dB;
    m->rep.max_dB = m->fit->max_dB;
    if ((rc = wr_mimo_fit_realise(m->fit, &m->lss, err))) goto done;
    m->rep.n_states = m->lss->n;
    rc = wr_subsys_track_lss(m->lss, &m->track, err);
done:
    free(f);
    free(h);
    return rc;
}

static int make_moving(wr_model *m, wr_error *err)
{
    const wr_model_spec *s = &m->spec;
    double d = s->exact->kind == WR_TRACK_DISCRETE ? s->exact->discrete.d_m : 1.0;
    wr_moving_fit_params fp;
    wr_moving_fit_params_default(&fp);
    int rc = wr_moving_track_create(s->exact, d, &fp, &m->mt, err);
    if (rc) return rc;
    double rms, mx;
    wr_moving_track_fit_error(m->mt, &rms, &mx);
    m->rep.fitted = 1;
    m->rep.n_poles = wr_moving_track_n_poles(m->mt);
    m->rep.n_states = m->rep.n_poles;
    m->rep.rms_dB = rms;
    m->rep.max_dB = mx;
    m->rep.passivity.passive = -1; /* not checked for the time-varying model */
    return wr_subsys_track_moving(m->mt, WR_MOVING_SPLIT_B, s->exact->x_m, s->speed_m_s,
                                  &m->track, err);
}

int wr_model_create(const wr_model_spec *spec, wr_model **out, wr_error *err)
{
    *out = NULL;
    wr_model_spec resolved;
    wr_track *own = NULL;
    int rc = wr_model_resolve_track(spec, &resolved, &own, err);
    if (rc) return rc;
    spec = &resolved;
    if ((rc = check_spec(spec, err))) {
        wr_track_destroy(own);
        return rc;
    }
    wr_model *m = calloc(1, sizeof *m);
    if (!m) {
        wr_track_destroy(own);
        return wr_error_set(err, WR_ENOMEM, "out of memory");
    }
    m->own_track = own;
    m->spec = *spec;
    m->zero.fn = zero_roughness;
    const int N = spec->n_wheels;
    if (spec->moving) rc = make_moving(m, err);
    else if (N > 1) rc = fit_mimo(m, err);
    else rc = wr_subsys_track_ss(spec->ss, &m->track, err);
    for (int j = 0; j < N && !rc; j++) {
        wr_wheel_params wp = spec->wheel;
        wp.load_N = spec->load_N[j];
        rc = wr_subsys_wheel(&wp, &m->wheel[j], err);
        if (!rc) rc = wr_contact_static(&spec->law, spec->load_N[j], &m->u0[j], &m->K_t[j], err);
    }
    const wr_roughness_input *zero[WR_MODEL_MAX_WHEELS];
    for (int j = 0; j < N; j++) zero[j] = &m->zero;
    if (!rc) rc = wr_model_system_create(m, 1, zero, &m->sys_eq1, err);
    if (rc) {
        wr_model_destroy(m);
        return rc;
    }
    *out = m;
    return WR_OK;
}

void wr_model_destroy(wr_model *m)
{
    if (!m) return;
    wr_system_destroy(m->sys_eq1);
    for (int j = 0; j < m->spec.n_wheels; j++) wr_subsys_destroy(&m->wheel[j]);
    wr_subsys_destroy(&m->track);
    wr_lss_destroy(m->lss);
    wr_mimo_fit_destroy(m->fit);
    wr_moving_track_destroy(m->mt);
    wr_track_destroy(m->own_track);
    free(m);
}

const wr_model_spec *wr_model_get_spec(const wr_model *m) { return &m->spec; }

void wr_model_fit_report_get(const wr_model *m, wr_model_fit_report *rep) { *rep = m->rep; }

int wr_model_law(const wr_model *m, int j, int linear, wr_contact *law, wr_error *err)
{
    if (!linear) {
        *law = m->spec.law;
        return WR_OK;
    }
    return wr_contact_linearise(&m->spec.law, m->spec.load_N[j], law, err);
}

void wr_model_contact_static(const wr_model *m, int j, double *u0_m, double *K_t_N_m)
{
    if (u0_m) *u0_m = m->u0[j];
    if (K_t_N_m) *K_t_N_m = m->K_t[j];
}

/* Subsystems: 0 the track, 1..N the wheels; contact j joins wheel j+1 port 0 to track port j. */
int wr_model_system_create(const wr_model *m, int linear, const wr_roughness_input *const *rough,
                           wr_system **out, wr_error *err)
{
    const int N = m->spec.n_wheels;
    wr_subsys subs[WR_MODEL_MAX_WHEELS + 1];
    wr_system_contact c[WR_MODEL_MAX_WHEELS];
    subs[0] = m->track;
    for (int j = 0; j < N; j++) {
        subs[j + 1] = m->wheel[j];
        c[j].wheel = j + 1;
        c[j].wheel_port = 0;
        c[j].track = 0;
        c[j].track_port = j;
        c[j].roughness = rough[j];
        int rc = wr_model_law(m, j, linear, &c[j].law, err);
        if (rc) return rc;
    }
    return wr_system_create(N + 1, subs, N, c, out, err);
}

int wr_model_eq1(wr_model *m, double f_Hz, const wr_complex *R, wr_complex *F, wr_error *err)
{
    return wr_system_eq1(m->sys_eq1, f_Hz, R, F, NULL, NULL, NULL, err);
}

wr_complex wr_model_wheel_receptance(const wr_model *m, int j, double f_Hz)
{
    wr_wheel_params wp = m->spec.wheel;
    wp.load_N = m->spec.load_N[j];
    return wr_wheel_receptance(&wp, 2.0 * M_PI * f_Hz);
}

double wr_model_delay_s(const wr_model *m, int j)
{
    const wr_model_spec *s = &m->spec;
    if (j == 0 || isnan(s->speed_m_s)) return 0.0;
    return (s->position_m[j] - s->position_m[0]) / s->speed_m_s;
}

/* ---- driving a system and recording one sample per wheel ------------------------------------ */

int wr_model_samples(const wr_driver *drv, const wr_roughness_input *const *rough, int N,
                     double t, const double *f, wr_sim_sample *s)
{
    for (int j = 0; j < N; j++) {
        double yw, yt;
        wr_driver_contact_outputs(drv, j, &yw, &yt);
        s[j].t_s = t;
        s[j].roughness_m = wr_roughness_eval(rough[j], t);
        s[j].wheel_m = yw;
        s[j].rail_m = yt;
        s[j].deflection_m = yw - yt - s[j].roughness_m;
        s[j].force_N = f[j];
    }
    return 0;
}
