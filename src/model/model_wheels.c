/*
 * The wheel options of the CLI and the binding (--wheels .. --bogie-mass, docs/multibody.md)
 * resolved into a model spec, with their rules in one place (wr_wheels_resolve,
 * wrsim/model.h). Messages name the CLI's options; the binding's settings have the same names.
 */
#include <math.h>
#include <string.h>

#include "wrsim/model.h"

void wr_wheels_options_default(wr_wheels_options *o)
{
    memset(o, 0, sizeof *o);
    o->wheels = 1;
    o->axle_spacing_m = NAN;
    o->speed_m_s = NAN;
    o->time_track_default = WR_TIME_TRACK_AUTO;
}

/* N, the positions and the loads: counts agree, positions finite and distinct, loads > 0. */
static int positions(const wr_wheels_options *o, wr_wheels_resolved *r, wr_error *err)
{
    if (o->wheels < 1 || o->wheels > WR_MODEL_MAX_WHEELS)
        return wr_error_set(err, WR_EINVAL, "--wheels %d: must be 1..%d", o->wheels,
                            WR_MODEL_MAX_WHEELS);
    int N = o->wheels;
    if (!isnan(o->axle_spacing_m) && o->n_positions)
        return wr_error_set(err, WR_EINVAL, "give --axle-spacing (equal spacing) or "
                            "--wheel-positions, not both");
    if (o->n_positions && !o->wheels_given) N = o->n_positions;
    if (o->n_positions && o->n_positions != N)
        return wr_error_set(err, WR_EINVAL, "--wheel-positions holds %d positions for --wheels "
                            "%d", o->n_positions, N);
    if (o->n_loads && o->n_loads != N)
        return wr_error_set(err, WR_EINVAL, "--loads holds %d loads for --wheels %d (one per "
                            "wheel)", o->n_loads, N);
    if (o->n_loads && o->load_given)
        return wr_error_set(err, WR_EINVAL, "give --load (every wheel) or --loads W1,W2,.. (one "
                            "per wheel), not both");
    if (N > 1 && isnan(o->axle_spacing_m) && !o->n_positions)
        return wr_error_set(err, WR_EINVAL, "--wheels %d: give --axle-spacing L or "
                            "--wheel-positions X1,X2,..", N);
    if (N == 1 && !isnan(o->axle_spacing_m))
        return wr_error_set(err, WR_EINVAL, "--axle-spacing needs --wheels N > 1");
    if (!isnan(o->axle_spacing_m) && !(o->axle_spacing_m > 0 && isfinite(o->axle_spacing_m)))
        return wr_error_set(err, WR_EINVAL, "--axle-spacing %g m: must be positive",
                            o->axle_spacing_m);
    for (int j = 0; j < N; j++) {
        r->position_m[j] = o->n_positions ? o->positions_m[j]
                                          : j * (isnan(o->axle_spacing_m) ? 0.0 : o->axle_spacing_m);
        if (!isfinite(r->position_m[j]))
            return wr_error_set(err, WR_EINVAL, "--wheel-positions: position %d is not finite",
                                j + 1);
        for (int i = 0; i < j; i++)
            if (r->position_m[i] == r->position_m[j])
                return wr_error_set(err, WR_EINVAL, "--wheel-positions: wheels %d and %d both "
                                    "at %g m", i + 1, j + 1, r->position_m[j]);
        if (o->n_loads && !(o->loads_N[j] > 0 && isfinite(o->loads_N[j])))
            return wr_error_set(err, WR_EINVAL, "--loads: load %d = %g N must be positive",
                                j + 1, o->loads_N[j]);
    }
    r->n_wheels = N;
    return WR_OK;
}

/* A name among names (the index), else -1. */
static int pick(const char *s, const char *const *names, int n)
{
    for (int i = 0; s && i < n; i++)
        if (!strcmp(s, names[i])) return i;
    return -1;
}

/* The time-domain track, the integrator and the moving split (names as the options). */
static int kernels(const wr_wheels_options *o, wr_wheels_resolved *r, wr_error *err)
{
    static const char *const tt[] = {"fit", "ring", "auto"}; /* WR_TIME_TRACK_FIT, RING, AUTO */
    static const char *const ig[] = {"auto", "rk4", "exp"};  /* WR_INTEGRATOR_AUTO, RK4, EXP */
    static const char *const sn[] = {"C", "B", "SQRT"};      /* WR_MOVING_SPLIT_C, B, SQRT */
    const int N = r->n_wheels;
    r->time_track = o->time_track ? pick(o->time_track, tt, 3) : o->time_track_default;
    if (r->time_track < 0)
        return wr_error_set(err, WR_EINVAL, "--time-track %s: must be auto, fit or ring",
                            o->time_track);
    r->integrator = o->integrator ? pick(o->integrator, ig, 3) : WR_INTEGRATOR_AUTO;
    if (r->integrator < 0)
        return wr_error_set(err, WR_EINVAL, "--integrator %s: must be auto, rk4 or exp",
                            o->integrator);
    if (o->moving && N > 1 && r->time_track == WR_TIME_TRACK_FIT && !o->periodic)
        return wr_error_set(err, WR_EINVAL, "--moving with --wheels %d: the fitted moving track "
                            "carries one wheel; --time-track ring (or auto, the default) carries "
                            "any number", N);
    /* a split names the fitted moving track: auto then means it (one wheel) */
    if (o->moving_split && r->time_track == WR_TIME_TRACK_AUTO && N == 1)
        r->time_track = WR_TIME_TRACK_FIT;
    if (o->moving_split && (r->time_track == WR_TIME_TRACK_RING ||
                            (r->time_track == WR_TIME_TRACK_AUTO && o->moving && N > 1)))
        return wr_error_set(err, WR_EINVAL, "--moving-split applies to the fitted moving track "
                            "of one wheel, not to the ring track (its modes carry the transfer "
                            "exactly)");
    r->moving_split = WR_MOVING_SPLIT_B;
    if (o->moving_split) {
        if (!o->moving)
            return wr_error_set(err, WR_EINVAL, "--moving-split applies to a moving contact: "
                                "give --moving");
        if ((r->moving_split = pick(o->moving_split, sn, 3)) < 0)
            return wr_error_set(err, WR_EINVAL, "--moving-split %s: must be B, C or SQRT",
                                o->moving_split);
    }
    return WR_OK;
}

/* The suspension and bogie: non-negative, the suspension with the bogie. */
static int suspension(const wr_wheels_options *o, wr_error *err)
{
    const double k = o->k_susp_N_m, c = o->c_susp_N_s_m, M = o->bogie_mass_kg;
    if (!(k >= 0 && isfinite(k)) || !(c >= 0 && isfinite(c)) || !(M >= 0 && isfinite(M)))
        return wr_error_set(err, WR_EINVAL, "--suspension-stiffness %g N/m, "
                            "--suspension-damping %g N s/m, --bogie-mass %g kg: must be "
                            "non-negative", k, c, M);
    if ((k > 0 || c > 0) != (M > 0))
        return wr_error_set(err, WR_EINVAL, "%s: the primary suspension joins the wheel to a "
                            "bogie: give --suspension-stiffness and --bogie-mass together",
                            M > 0 ? "--bogie-mass" : "--suspension-stiffness/-damping");
    if (M > 0 && !(k > 0))
        return wr_error_set(err, WR_EINVAL, "--bogie-mass %g kg needs --suspension-stiffness > 0",
                            M);
    return WR_OK;
}

int wr_wheels_resolve(const wr_wheels_options *o, wr_wheels_resolved *r, wr_error *err)
{
    memset(r, 0, sizeof *r);
    int rc;
    if ((rc = positions(o, r, err))) return rc;
    const int N = r->n_wheels;
    if (o->excite_applies && o->excite_given && (o->excite < 1 || o->excite > N))
        return wr_error_set(err, WR_EINVAL, "--excite %d: must name a wheel 1..%d", o->excite,
                            N);
    if (o->excite_applies && N > 1 && !o->excite_given && isnan(o->speed_m_s))
        return wr_error_set(err, WR_EINVAL, "--wheels %d: the roughness reaches the wheels "
                            "through the rail, one after the other: give --speed V, or "
                            "--excite 1 (under wheel 1 only)", N);
    if (o->moving && isnan(o->speed_m_s))
        return wr_error_set(err, WR_EINVAL, "--moving needs --speed V (the contact travels at "
                            "V)");
    if ((rc = kernels(o, r, err))) return rc;
    if (o->rail_spectrum && N > 1 && isnan(o->speed_m_s))
        return wr_error_set(err, WR_EINVAL, "--rail-spectrum with --wheels %d: the profile "
                            "reaches wheel j after (x_j - x_1)/V: give --speed", N);
    return suspension(o, err);
}

void wr_model_spec_wheels(wr_model_spec *ms, const wr_wheels_options *o,
                          const wr_wheels_resolved *r, double load_N)
{
    ms->n_wheels = r->n_wheels;
    for (int j = 0; j < r->n_wheels; j++) {
        ms->position_m[j] = r->position_m[j];
        ms->load_N[j] = o->n_loads ? o->loads_N[j] : load_N;
    }
    ms->wheel.k_susp_N_m = o->k_susp_N_m;
    ms->wheel.c_susp_N_s_m = o->c_susp_N_s_m;
    ms->wheel.bogie_mass_kg = o->bogie_mass_kg;
    ms->moving = o->moving != 0;
    ms->speed_m_s = o->speed_m_s;
    ms->moving_split = r->moving_split;
    ms->time_track = r->time_track;
    ms->integrator = r->integrator;
}
