/*
 * The integrator layer (wrsim/system.h, docs/multibody.md), in the layers of GSL odeiv2:
 * a step type applies one method to a wr_ode over a flat state vector; the driver runs
 * n fixed steps, calls the observer and accumulates the statistics in time.
 *
 * RK4 (Butcher 0 | 1/2 1/2 | 1/2 0 1/2 | 1 0 0 1; weights 1/6 1/3 1/3 1/6), written in the
 * arithmetic order of the generic loop of src/sim/sim.c, so a system that is the paper's
 * configuration reproduces wr_sim bit for bit: stage times t, t + h/2, t + h/2, t_end with
 * t_end = t0 + (n+1) h from the driver (no accumulated rounding).
 *
 * Kernel registry: {name, matches(system, step type), run}; the first entry that matches is
 * used (WR_KERNEL_GENERIC forces the last). Matching reads what the system is (subsystem kinds
 * and structural facts, the contact law's kind, the step type's id), never function pointers.
 * "rk4-fused-obs4-hertz" is the paper's 4-state Hertz kernel of src/sim/sim.c, reached through
 * wr_sim (it keeps its speed, bench_core); "generic" is any system with any step type.
 *
 * Statistics in time, per contact, over each step [t_a, t_b] with end values f_a, f_b:
 *   int f dt and int (f - W)^2 dt by the trapezoid rule; time out of contact from the
 *   separation indicator q (the deflection u for a separating law, u <= 0 out of contact;
 *   the force f otherwise, f <= 0 out), its zero crossing interpolated linearly within the step.
 * Max/min force and the time of the max are taken over the step-end samples.
 */
#include "wrsim/system.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- RK4 step type ------------------------------------------------------------------------ */

static size_t rk4_work_size(int n) { return 5 * (size_t)n; }

static int rk4_apply(const wr_ode *ode, double t, double h, double t_end, double *x,
                     double *work)
{
    const int n = ode->n;
    double *k1 = work, *k2 = k1 + n, *k3 = k2 + n, *k4 = k3 + n, *xs = k4 + n;
    const double h2 = 0.5 * h;
    int rc;
    if ((rc = ode->rhs(ode->ctx, t, x, k1))) return rc;
    for (int i = 0; i < n; i++) xs[i] = x[i] + h2 * k1[i];
    if ((rc = ode->rhs(ode->ctx, t + 0.5 * h, xs, k2))) return rc;
    for (int i = 0; i < n; i++) xs[i] = x[i] + h2 * k2[i];
    if ((rc = ode->rhs(ode->ctx, t + 0.5 * h, xs, k3))) return rc;
    for (int i = 0; i < n; i++) xs[i] = x[i] + h * k3[i];
    if ((rc = ode->rhs(ode->ctx, t_end, xs, k4))) return rc;
    for (int i = 0; i < n; i++) x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    return 0;
}

const wr_step_type wr_step_rk4 = {WR_STEP_ID_RK4, "rk4", 4, rk4_work_size, rk4_apply};

/* ---- driver ------------------------------------------------------------------------------ */

typedef struct acc {
    double int_f, int_d2, t_out, f_prev, q_prev, t_prev, t_start;
    int in_contact;
} acc;

struct wr_driver;
typedef struct kernel {
    const char *name;
    int (*matches)(const wr_system *sys, const wr_step_type *m);
    int (*setup)(struct wr_driver *d, wr_error *err);
    int (*run)(struct wr_driver *d, size_t nsteps, wr_driver_observer obs, void *ctx);
} kernel;

struct wr_driver {
    wr_system *sys;
    wr_driver_params p;
    const kernel *k;
    wr_ode ode;
    int n, nc;
    double *x, *work, *f, *u, *W;
    int *separating;
    double t0;
    size_t nstep;
    wr_contact_stats *st;
    acc *a;
    wr_sim *sim; /* fused kernel */
    wr_sim_observer sim_obs;
    wr_driver_observer user_obs;
    void *user_ctx;
    int fused_fresh;    /* reset at t0 = 0: the fused kernel starts by wr_sim_reset (wr_sim's own
                           equilibrium, so the run is wr_sim's bit for bit) */
    int fused_synced;   /* the sim holds d->x at the driver's time: no re-synchronisation */
    wr_sim_sample last; /* fused kernel: the sample of the last step */
};

void wr_driver_params_default(wr_driver_params *p)
{
    p->method = &wr_step_rk4;
    p->h_s = 0.2 / 20480.0;
    p->kernel = WR_KERNEL_AUTO;
}

static inline double indicator(const wr_driver *d, int j)
{
    return d->separating[j] ? d->u[j] : d->f[j];
}

/* Statistics after a step ending at t with forces d->f and deflections d->u. */
static void accumulate(wr_driver *d, double t)
{
    for (int j = 0; j < d->nc; j++) {
        wr_contact_stats *st = &d->st[j];
        acc *a = &d->a[j];
        const double f = d->f[j], q = indicator(d, j), dt = t - a->t_prev;
        const double da = a->f_prev - d->W[j], db = f - d->W[j];
        a->int_f += 0.5 * (a->f_prev + f) * dt;
        a->int_d2 += 0.5 * (da * da + db * db) * dt;
        if (a->q_prev <= 0.0 && q <= 0.0)
            a->t_out += dt;
        else if (a->q_prev > 0.0 && q <= 0.0)
            a->t_out += dt * (-q) / (a->q_prev - q);
        else if (a->q_prev <= 0.0 && q > 0.0)
            a->t_out += dt * (-a->q_prev) / (q - a->q_prev);
        int contact = f > 0.0;
        if (!contact && a->in_contact) st->separations++;
        a->in_contact = contact;
        if (f > st->max_force_N) {
            st->max_force_N = f;
            st->t_max_force_s = t;
        }
        if (f < st->min_force_N) st->min_force_N = f;
        st->steps++;
        a->f_prev = f;
        a->q_prev = q;
        a->t_prev = t;
    }
}

void wr_driver_reset_stats(wr_driver *d)
{
    double t = wr_driver_time(d);
    wr_system_contact_state(d->sys, t, d->x, d->f, d->u);
    for (int j = 0; j < d->nc; j++) {
        memset(&d->st[j], 0, sizeof d->st[j]);
        d->st[j].max_force_N = -HUGE_VAL;
        d->st[j].min_force_N = HUGE_VAL;
        d->a[j] = (acc){0.0, 0.0, 0.0, d->f[j], indicator(d, j), t, t, d->f[j] > 0.0};
    }
}

int wr_driver_get_stats(const wr_driver *d, int j, wr_contact_stats *st)
{
    if (j < 0 || j >= d->nc) return WR_EINVAL;
    *st = d->st[j];
    const acc *a = &d->a[j];
    const double T = a->t_prev - a->t_start;
    st->duration_s = T;
    st->time_out_of_contact_s = a->t_out;
    if (T > 0.0) {
        st->mean_force_N = a->int_f / T;
        st->rms_dynamic_force_N = sqrt(a->int_d2 / T);
        st->loss_of_contact_fraction = a->t_out / T;
    }
    return WR_OK;
}

/* ---- generic kernel ----------------------------------------------------------------------- */

static int match_any(const wr_system *sys, const wr_step_type *m)
{
    (void)sys;
    (void)m;
    return 1;
}

static int setup_generic(wr_driver *d, wr_error *err)
{
    (void)d;
    (void)err;
    return WR_OK;
}

static int run_generic(wr_driver *d, size_t nsteps, wr_driver_observer obs, void *ctx)
{
    const double h = d->p.h_s;
    for (size_t s = 0; s < nsteps; s++) {
        double t = d->t0 + (double)d->nstep * h;
        double t1 = d->t0 + (double)(d->nstep + 1) * h;
        int rc = d->p.method->apply(&d->ode, t, h, t1, d->x, d->work);
        if (rc) return rc > 0 ? WR_ECONVERGE : WR_ESTOP;
        d->nstep++;
        wr_system_contact_state(d->sys, t1, d->x, d->f, d->u);
        accumulate(d, t1);
        if (obs && obs(ctx, t1, d->x, d->f)) return WR_ESTOP;
    }
    return WR_OK;
}

/* ---- the paper's fused kernel, through wr_sim ----------------------------------------------- */

static int match_fused(const wr_system *sys, const wr_step_type *m)
{
    if (m->id != WR_STEP_ID_RK4 || wr_system_ncontact(sys) != 1) return 0;
    const wr_system_contact *c = wr_system_get_contact(sys, 0);
    const wr_subsys *t = wr_system_subsys(sys, c->track), *w = wr_system_subsys(sys, c->wheel);
    return c->track == 0 && c->wheel == 1 && wr_system_offset(sys, 1) == 4 &&
           wr_system_nstate(sys) == 6 && t->kind == WR_SUBSYS_TRACK_SS && t->siso_obs4 &&
           w->kind == WR_SUBSYS_WHEEL && w->rigid && wr_contact_get_kind(&c->law) == WR_CONTACT_HERTZ;
}

static int setup_fused(wr_driver *d, wr_error *err)
{
    const wr_system_contact *c = wr_system_get_contact(d->sys, 0);
    const wr_wheel_params *wp = wr_system_subsys(d->sys, 1)->borrowed;
    wr_track_ops ops;
    wr_track_ops_from_ss(wr_system_subsys(d->sys, 0)->borrowed, &ops);
    wr_sim_params sp = {wp->mass_kg, wp->load_N, d->p.h_s};
    return wr_sim_create(&sp, &c->law, &ops, c->roughness, &d->sim, err);
}

static int fused_obs(void *ctx, const wr_sim_sample *s)
{
    wr_driver *d = ctx;
    d->nstep++;
    d->last = *s;
    d->f[0] = s->force_N;
    d->u[0] = s->deflection_m;
    accumulate(d, s->t_s);
    if (!d->user_obs) return 0;
    wr_sim_get_state(d->sim, d->x);
    return d->user_obs(d->user_ctx, s->t_s, d->x, d->f);
}

static int run_fused(wr_driver *d, size_t nsteps, wr_driver_observer obs, void *ctx)
{
    if (d->fused_fresh) {
        wr_error e = {0};
        if (wr_sim_reset(d->sim, &e)) wr_sim_set_state(d->sim, wr_driver_time(d), d->x);
    } else if (!d->fused_synced) {
        wr_sim_set_state(d->sim, wr_driver_time(d), d->x);
    }
    d->fused_fresh = 0;
    d->fused_synced = 1;
    d->user_obs = obs;
    d->user_ctx = ctx;
    int rc = wr_sim_run(d->sim, nsteps, fused_obs, d);
    wr_sim_get_state(d->sim, d->x);
    return rc;
}

static const kernel kernels[] = {
    {"rk4-fused-obs4-hertz", match_fused, setup_fused, run_fused},
    {"generic", match_any, setup_generic, run_generic},
};
#define NKERNELS (sizeof kernels / sizeof kernels[0])

/* ---- driver life cycle ------------------------------------------------------------------- */

int wr_driver_create(wr_system *sys, const wr_driver_params *p, wr_driver **out, wr_error *err)
{
    *out = NULL;
    int rc;
    if (!sys || !p || !p->method || !p->method->apply)
        return wr_error_set(err, WR_EINVAL, "driver: system and method must be given");
    if ((rc = wr_check_positive(err, "time step h", p->h_s, "s"))) return rc;
    if (!wr_system_has_states(sys))
        return wr_error_set(err, WR_EINVAL,
                            "driver: a subsystem has no time-domain states (a receptance track "
                            "must be fitted as a state space first)");
    wr_driver *d = calloc(1, sizeof *d);
    if (!d) return wr_error_set(err, WR_ENOMEM, "out of memory");
    d->sys = sys;
    d->p = *p;
    d->n = wr_system_nstate(sys);
    d->nc = wr_system_ncontact(sys);
    wr_system_ode(sys, &d->ode);
    size_t nw = p->method->work_size(d->n);
    d->x = calloc((size_t)d->n + nw + 3 * (size_t)d->nc, sizeof(double));
    d->st = calloc((size_t)d->nc, sizeof *d->st);
    d->a = calloc((size_t)d->nc, sizeof *d->a);
    d->separating = calloc((size_t)d->nc, sizeof(int));
    if (!d->x || !d->st || !d->a || !d->separating) {
        wr_driver_destroy(d);
        return wr_error_set(err, WR_ENOMEM, "out of memory");
    }
    d->work = d->x + d->n;
    d->f = d->work + nw;
    d->u = d->f + d->nc;
    d->W = d->u + d->nc;
    for (int j = 0; j < d->nc; j++) {
        wr_contact_kind k = wr_contact_get_kind(&wr_system_get_contact(sys, j)->law);
        d->separating[j] = k == WR_CONTACT_HERTZ || k == WR_CONTACT_POWER;
    }
    d->k = &kernels[NKERNELS - 1];
    if (p->kernel == WR_KERNEL_AUTO)
        for (size_t i = 0; i < NKERNELS; i++)
            if (kernels[i].matches(sys, p->method)) {
                d->k = &kernels[i];
                break;
            }
    if ((rc = d->k->setup(d, err)) || (rc = wr_driver_reset(d, 0.0, err))) {
        wr_driver_destroy(d);
        return rc;
    }
    *out = d;
    return WR_OK;
}

void wr_driver_destroy(wr_driver *d)
{
    if (!d) return;
    wr_sim_destroy(d->sim);
    free(d->x);
    free(d->st);
    free(d->a);
    free(d->separating);
    free(d);
}

int wr_driver_reset(wr_driver *d, double t0, wr_error *err)
{
    int rc;
    if ((rc = wr_check_finite(err, "start time t0", t0, "s"))) return rc;
    if ((rc = wr_system_equilibrium(d->sys, t0, d->x, d->W, NULL, err))) return rc;
    if ((rc = wr_system_check_step(d->sys, d->p.h_s, NULL, err))) return rc;
    d->t0 = t0;
    d->nstep = 0;
    d->fused_fresh = t0 == 0.0;
    d->fused_synced = 0;
    wr_driver_reset_stats(d);
    return WR_OK;
}

int wr_driver_set_state(wr_driver *d, double t, const double *x, wr_error *err)
{
    int rc;
    if ((rc = wr_check_finite(err, "time t", t, "s"))) return rc;
    memcpy(d->x, x, sizeof(double) * (size_t)d->n);
    d->t0 = t;
    d->nstep = 0;
    d->fused_fresh = 0;
    d->fused_synced = 0;
    wr_driver_reset_stats(d);
    return WR_OK;
}

int wr_driver_run(wr_driver *d, size_t nsteps, wr_driver_observer obs, void *ctx)
{
    return d->k->run(d, nsteps, obs, ctx);
}

const double *wr_driver_state(const wr_driver *d) { return d->x; }
double wr_driver_time(const wr_driver *d) { return d->t0 + (double)d->nstep * d->p.h_s; }
const char *wr_driver_kernel_name(const wr_driver *d) { return d->k->name; }

void wr_driver_contact_outputs(const wr_driver *d, int j, double *y_wheel_m, double *y_track_m)
{
    if (d->sim) { /* fused kernel (one contact): the state lives in the kernel during a run */
        *y_wheel_m = d->last.wheel_m;
        *y_track_m = d->last.rail_m;
        return;
    }
    wr_system_contact_outputs(d->sys, wr_driver_time(d), d->x, j, y_wheel_m, y_track_m);
}
