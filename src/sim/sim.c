/*
 * The coupled wheel/contact/track model of TM 852 eq. (7), classical fixed-step RK4.
 *
 *   x_t' = track.deriv(x_t, f)          track states (7a); x_r = track.output(x_t)
 *   x_w' = v_w,  v_w' = (W - f)/M_w     wheel (7b); W is the whole static load on the wheel
 *   f    = law(u),  u = x_w - x_r - r(t)  (7c)
 *
 * Symbols: M_w wheel mass (kg), W static load (N), f contact force (N), u contact
 * deflection (m, compression positive), r roughness (m, positive = dip), dt step (s).
 *
 * RK4 (Butcher tableau 0 | 1/2 1/2 | 1/2 0 1/2 | 1 0 0 1; weights 1/6 1/3 1/3 1/6). The contact
 * force at the end of a step is evaluated once to produce the output sample; that force is
 * reused by the first stage of the next step, so each step evaluates the contact law four
 * times. (The force evaluations form the step's critical latency chain: sqrt and the
 * dependent multiply-adds, about 40 cycles each.) Invariant: f_now is always law(u(x, r_now)). The step never allocates: k1..k4 and the stage state live in the handle.
 *
 * Time is t_n = t_start + n dt (no accumulation of rounding).
 *
 * Static equilibrium (wr_sim_reset): the track state under a constant force W from the
 * track's equilibrium() (for a state-space track, x = -A^-1 B W, one LU solve plus one step of
 * iterative refinement), x_w = x_r + u0 + r(0) with f(u0) = W, v_w = 0.
 */
#include "wrsim/sim.h"
#include "sim/sim_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>



/* ---- state-space track ------------------------------------------------------------------ */

static void ss_deriv(const void *self, const double *x, double f, double *dx)
{
    const wr_ss *ss = self;
    int n = ss->n;
    const double *A = ss->A;
    for (int i = 0; i < n; i++) {
        double s = ss->B[i] * f;
        const double *Ai = A + i * n;
        for (int j = 0; j < n; j++) s += Ai[j] * x[j];
        dx[i] = s;
    }
}

/* Observable canonical form: A has -a in column 0 and ones on the superdiagonal. */
static void ss_deriv_observable(const void *self, const double *x, double f, double *dx)
{
    const wr_ss *ss = self;
    int n = ss->n;
    const double *A = ss->A;
    double x0 = x[0];
    for (int i = 0; i < n - 1; i++) dx[i] = A[i * n] * x0 + x[i + 1] + ss->B[i] * f;
    dx[n - 1] = A[(n - 1) * n] * x0 + ss->B[n - 1] * f;
}

static double ss_output(const void *self, const double *x)
{
    const wr_ss *ss = self;
    double y = 0.0;
    for (int i = 0; i < ss->n; i++) y += ss->C[i] * x[i];
    return y;
}

static int ss_equilibrium(const void *self, double f, double *x, wr_error *err)
{
    const wr_ss *ss = self;
    int rc = wr_ss_static_state(ss, f, x, err);
    if (rc) return rc;
    /* one step of iterative refinement: r = A x + B f; A dx = -r */
    int n = ss->n;
    double r[WR_TF_MAX_ORDER], dx[WR_TF_MAX_ORDER];
    ss_deriv(self, x, f, r);
    /* static_state solves A x = -B f: with B = r and f = 1 it solves A dx = -r */
    wr_ss tmp = *ss;
    tmp.B = r;
    if ((rc = wr_ss_static_state(&tmp, 1.0, dx, err))) return rc;
    for (int i = 0; i < n; i++) x[i] += dx[i];
    return WR_OK;
}

void wr_track_ops_from_ss(const wr_ss *ss, wr_track_ops *ops)
{
    ops->nstate = ss->n;
    ops->deriv = ss->form == WR_SS_OBSERVABLE ? ss_deriv_observable : ss_deriv;
    ops->output = ss_output;
    ops->equilibrium = ss_equilibrium;
    ops->self = ss;
}

/* ---- parameters --------------------------------------------------------------------------- */

void wr_sim_params_default(wr_sim_params *p)
{
    p->wheel_mass_kg = 600.0;
    p->load_N = 25e3;
    p->dt_s = 0.2 / 20480.0;
}

int wr_sim_params_check(const wr_sim_params *p, wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "wheel mass M_w", p->wheel_mass_kg, "kg"))) return rc;
    if ((rc = wr_check_positive(err, "static load W", p->load_N, "N"))) return rc;
    if ((rc = wr_check_positive(err, "time step dt", p->dt_s, "s"))) return rc;
    if (p->dt_s > 1e-3)
        return wr_error_set(err, WR_EINVAL,
                            "time step dt = %g s: above 1e-3 s RK4 is unstable for this model "
                            "(|lambda| up to ~6e3 1/s); use dt <= 1e-5 s for 5 kHz content",
                            p->dt_s);
    return WR_OK;
}

/* ---- the simulation -------------------------------------------------------------------- */

/* RK4 is stable for z = lambda dt inside a region that reaches |z| = 2.83 on the imaginary and
 * 2.79 on the negative real axis; 2.5 keeps every direction inside with a margin. */
#define WR_RK4_STABLE_Z 2.5

/* f = sqrt(K_t / M_w) / (2 pi) (header). */
double wr_contact_resonance_Hz(double K_t_N_m, double mass_kg)
{
    return sqrt(K_t_N_m / mass_kg) / (2 * M_PI);
}

/* The wheel on the contact spring alone: |lambda| = sqrt(K_t / M_w) (1/s; K_t in N/m, M_w in
 * kg), stable for |lambda| dt <= WR_RK4_STABLE_Z (dt in s). */
int wr_sim_check_contact_step(double K_t_N_m, double mass_kg, double dt_s, wr_error *err)
{
    if (!(dt_s > 0) || !isfinite(dt_s))
        return wr_error_set(err, WR_EINVAL, "time step dt = %g s: must be positive and finite",
                            dt_s);
    if (!(mass_kg > 0) || !isfinite(mass_kg))
        return wr_error_set(err, WR_EINVAL, "wheel mass M_w = %g kg: must be positive and finite",
                            mass_kg);
    if (!(K_t_N_m >= 0))
        return wr_error_set(err, WR_EINVAL, "contact stiffness K_t = %g N/m: must be non-negative",
                            K_t_N_m);
    double lam = sqrt(K_t_N_m / mass_kg);
    if (!isfinite(K_t_N_m) || !(lam * dt_s <= WR_RK4_STABLE_Z))
        return wr_error_set(err, WR_EINVAL,
                            "the contact stiffness K_t = %.3g N/m and M_w = %g kg resonate at "
                            "%.3g Hz, beyond what RK4 integrates at dt = %g s (needs dt <= %.3g "
                            "s): the load is outside the model's range",
                            K_t_N_m, mass_kg, wr_contact_resonance_Hz(K_t_N_m, mass_kg), dt_s,
                            WR_RK4_STABLE_Z / lam);
    return WR_OK;
}

/*
 * Refuse a step that RK4 cannot integrate stably. The coupled system linearised about the
 * static equilibrium (contact stiffness K = f'(u0)),
 *     x_t' = (A - K B C) x_t + K B x_w,   x_w' = v_w,   v_w' = (K C x_t - K x_w)/M_w,
 * is built from the track's own derivative and output (the track is linear), and its largest
 * eigenvalue modulus (LAPACK dgeev) must satisfy |lambda| dt <= WR_RK4_STABLE_Z. The Hertz
 * contact stiffens under compression (K ~ u^1/2), so deep dynamic compression needs some
 * margin beyond this check.
 */
static int check_step_stability(const wr_sim *s, wr_error *err)
{
    const int nt = s->nt, n = s->ns;
    double K;
    s->law.force(&s->law, s->u0, &K);
    double *J = calloc((size_t)(n * n + 4 * n), sizeof(double));
    if (!J) return wr_error_set(err, WR_ENOMEM, "out of memory");
    double *e = J + n * n, *d = e + n, *wr = d + n, *wi = wr + n;
    double Bt[WR_TF_MAX_ORDER + 2], Ct[WR_TF_MAX_ORDER + 2];
    int rc = WR_OK;
    if (nt > WR_TF_MAX_ORDER) goto done; /* large user tracks: not checked */
    memset(e, 0, sizeof(double) * (size_t)nt);
    s->track.deriv(s->track.self, e, 1.0, Bt);
    for (int j = 0; j < nt; j++) {
        memset(e, 0, sizeof(double) * (size_t)nt);
        e[j] = 1.0;
        Ct[j] = s->track.output(s->track.self, e);
        s->track.deriv(s->track.self, e, 0.0, d);
        for (int i = 0; i < nt; i++) J[i * n + j] = d[i];
    }
    for (int i = 0; i < nt; i++) {
        for (int j = 0; j < nt; j++) J[i * n + j] -= K * Bt[i] * Ct[j];
        J[i * n + nt] = K * Bt[i];
    }
    J[nt * n + nt + 1] = 1.0;
    for (int j = 0; j < nt; j++) J[(nt + 1) * n + j] = K * Ct[j] * s->inv_M;
    J[(nt + 1) * n + nt] = -K * s->inv_M;
    if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, J, n, wr, wi, NULL, 1, NULL, 1) != 0) {
        rc = wr_error_set(err, WR_ENUMERIC, "eigenvalues of the linearised model: dgeev failed");
        goto done;
    }
    double lmax = 0.0;
    for (int i = 0; i < n; i++) lmax = fmax(lmax, hypot(wr[i], wi[i]));
    if (lmax * s->p.dt_s > WR_RK4_STABLE_Z)
        rc = wr_error_set(err, WR_EINVAL,
                          "time step dt = %g s: RK4 is unstable for this model (largest "
                          "eigenvalue |lambda| = %.4g 1/s needs dt <= %.3g s): give a smaller "
                          "dt, or the exponential step, which has no stability limit "
                          "(--integrator exp, wr_model_spec.integrator = WR_INTEGRATOR_EXP)",
                          s->p.dt_s, lmax, WR_RK4_STABLE_Z / lmax);
done:
    free(J);
    return rc;
}

/* n bytes, zeroed, on whole 64-byte cache lines (free() releases them). */
static void *zalloc_lines(size_t n)
{
    size_t m = (n + 63) / 64 * 64;
    void *p = aligned_alloc(64, m);
    if (p) memset(p, 0, m);
    return p;
}

int wr_sim_create(const wr_sim_params *p, const wr_contact *law, const wr_track_ops *track,
                  const wr_roughness_input *roughness, wr_sim **out, wr_error *err)
{
    *out = NULL;
    int rc = wr_sim_params_check(p, err);
    if (rc) return rc;
    if (!law || !law->force) return wr_error_set(err, WR_EINVAL, "no contact law given");
    if (!track || track->nstate < 1 || !track->deriv || !track->output || !track->equilibrium)
        return wr_error_set(err, WR_EINVAL, "incomplete track model");
    if (!roughness) return wr_error_set(err, WR_EINVAL, "no roughness input given");
    if (!roughness->fn) {
        if (!roughness->samples_m || roughness->n_samples < 2)
            return wr_error_set(err, WR_EINVAL, "roughness series has %zu samples: need >= 2",
                                roughness->n_samples);
        if ((rc = wr_check_positive(err, "roughness sample interval", roughness->sample_dt_s,
                                    "s")))
            return rc;
    }
    /* Handle and state on cache lines of their own: every step writes them, and two handles
     * run by two threads must not share a line (measured: two scalar runs on 2 threads went at
     * 0.58x the speed of one, a cache line passed back and forth at every step). */
    wr_sim *s = zalloc_lines(sizeof *s);
    if (!s) return wr_error_set(err, WR_ENOMEM, "out of memory");
    s->p = *p;
    s->inv_M = 1.0 / p->wheel_mass_kg;
    s->law = *law;
    s->track = *track;
    s->rough = roughness;
    s->nt = track->nstate;
    s->ns = s->nt + 2;
    s->x = zalloc_lines(sizeof(double) * (size_t)(6 * s->ns));
    if (!s->x) {
        free(s);
        return wr_error_set(err, WR_ENOMEM, "out of memory");
    }
    s->k1 = s->x + s->ns;
    s->k2 = s->k1 + s->ns;
    s->k3 = s->k2 + s->ns;
    s->k4 = s->k3 + s->ns;
    s->xs = s->k4 + s->ns;
    if (track->deriv == ss_deriv_observable) s->obs_ss = track->self;
    if (wr_contact_is_hertz(law)) s->C_H = wr_contact_hertz_constant(law);
    if ((rc = wr_sim_reset(s, err)) || (rc = check_step_stability(s, err))) {
        wr_sim_destroy(s);
        return rc;
    }
    *out = s;
    return WR_OK;
}

void wr_sim_destroy(wr_sim *sim)
{
    if (!sim) return;
    free(sim->x);
    free(sim);
}

static inline double force_at_n(const wr_sim *s, const double *x, double r, const int nt)
{
    double xr = s->obs_ss ? x[0] : s->track.output(s->track.self, x);
    double u = x[nt] - xr - r;
    if (s->C_H > 0.0) return u > 0.0 ? (s->C_H * u) * sqrt(u) : 0.0; /* C u in parallel with sqrt */
    return s->law.force(&s->law, u, NULL);
}

static double force_at(const wr_sim *s, const double *x, double r)
{
    return force_at_n(s, x, r, s->nt);
}

/* Right-hand side at state x given the contact force f there. */
static inline __attribute__((always_inline)) void rhs_f(const wr_sim *s, const double *x,
                                                        double f, double *dx, const int nt)
{
    if (s->obs_ss) {
        const wr_ss *ss = s->obs_ss;
        const double *A = ss->A, *B = ss->B;
        double x0 = x[0];
        for (int i = 0; i < nt - 1; i++) dx[i] = A[i * nt] * x0 + x[i + 1] + B[i] * f;
        dx[nt - 1] = A[(nt - 1) * nt] * x0 + B[nt - 1] * f;
    } else {
        s->track.deriv(s->track.self, x, f, dx);
    }
    dx[nt] = x[nt + 1];
    dx[nt + 1] = (s->p.load_N - f) * s->inv_M;
}

/* Right-hand side at (t, x) with roughness r. */
static inline __attribute__((always_inline)) void rhs(const wr_sim *s, const double *x,
                                                      double r, double *dx, const int nt)
{
    rhs_f(s, x, force_at_n(s, x, r, nt), dx, nt);
}

void wr_sim_reset_stats(wr_sim *sim)
{
    memset(&sim->st, 0, sizeof sim->st);
    sim->st.max_force_N = -HUGE_VAL;
    sim->st.min_force_N = HUGE_VAL;
    sim->in_contact = sim->f_now > 0.0;
}

/* Is the sampled roughness aligned with the step from time t_s (see struct wr_sim)? */
static void align_roughness(wr_sim *s, double t_s)
{
    const wr_roughness_input *in = s->rough;
    s->aligned = 0;
    if (in->fn || !in->samples_m || !in->periodic) return;
    double h = in->sample_dt_s;
    if (fabs(2.0 * h - s->p.dt_s) > 1e-12 * s->p.dt_s) return;
    double q = (t_s - in->t0_s) / h;
    double k = floor(q + 0.5);
    if (fabs(q - k) > 1e-9) return;
    double N = (double)in->n_samples;
    k -= N * floor(k / N);
    s->k_now = (size_t)k;
    s->aligned = 1;
}

int wr_sim_reset(wr_sim *sim, wr_error *err)
{
    double u0;
    int rc = wr_contact_static(&sim->law, sim->p.load_N, &u0, NULL, err);
    if (rc) return rc;
    sim->u0 = u0;
    if ((rc = sim->track.equilibrium(sim->track.self, sim->p.load_N, sim->x, err))) return rc;
    sim->t_start = 0.0;
    sim->n = 0;
    memset(&sim->err, 0, sizeof sim->err);
    align_roughness(sim, 0.0);
    sim->r_now = wr_roughness_eval(sim->rough, 0.0);
    double xr = sim->track.output(sim->track.self, sim->x);
    sim->x[sim->nt] = xr + u0 + sim->r_now;
    sim->x[sim->nt + 1] = 0.0;
    sim->f_now = force_at(sim, sim->x, sim->r_now);
    wr_sim_reset_stats(sim);
    return WR_OK;
}


/*
 * A step produced a non-finite (or overflowing) state, deflection or force: record where and
 * the likely cause on the handle. Cold path, called at most once per run. The statistics are
 * those up to the last good step; the handle keeps the failed state until reset.
 */
__attribute__((noinline, cold)) int wr_sim_nonfinite_(wr_sim *s, const double *x, double t1,
                                                      double r1, double f, const int nt)
{
    double xr = s->obs_ss ? x[0] : s->track.output(s->track.self, x);
    double xw = x[nt], vw = x[nt + 1];
    int states_ok = 1;
    for (int i = 0; i < nt + 2; i++) states_ok &= isfinite(x[i]) != 0;
    const char *cause;
    if (!isfinite(r1))
        cause = "the roughness input r(t) is not finite there";
    else if (fabs(r1) > 1.0)
        cause = "the roughness input r(t) is far outside the physical range (|r| > 1 m)";
    else if (states_ok && !isfinite(f))
        cause = "the contact law gave a non-finite force for a finite deflection (a roughness "
                "or deflection far outside its range?)";
    else if (states_ok)
        cause = "the contact deflection overflowed (a roughness far outside the physical range?)";
    else
        cause = "the integration diverged: a time step too large for the model (RK4 unstable), "
                "an unstable or ill-scaled track model, or an absurd input";
    wr_error_set(&s->err, WR_ENUMERIC,
                 "simulation: non-finite state at t = %.9g s (step %zu, dt = %g s): roughness r "
                 "= %g m, wheel x_w = %g m, v_w = %g m/s, rail x_r = %g m, contact force f = %g "
                 "N; likely cause: %s",
                 t1, s->n + 1, s->p.dt_s, r1, xw, vw, xr, f, cause);
    return WR_ENUMERIC;
}


/* The step loop, always inlined so that wr_sim_run() can instantiate it for the common
 * 4-state track with the state count as a compile-time constant and the state in local
 * arrays the compiler keeps in registers (no store-to-load round trips on the critical
 * path). x, xs, k1..k4 hold nt + 2 values; x is copied back by the caller. */
static inline __attribute__((always_inline)) int
run_steps(wr_sim *s, size_t nsteps, wr_sim_observer obs, void *ctx, const int nt, double *x,
          double *xs, double *k1, double *k2, double *k3, double *k4)
{
    const int ns = nt + 2;
    const double dt = s->p.dt_s, h2 = 0.5 * dt;
    for (size_t step = 0; step < nsteps; step++) {
        double t1 = s->t_start + (double)(s->n + 1) * dt;
        double rm, r1;
        step_roughness(s, t1, &rm, &r1);
        rhs_f(s, x, s->f_now, k1, nt); /* f at the step start: the last step's sample */
        for (int i = 0; i < ns; i++) xs[i] = x[i] + h2 * k1[i];
        rhs(s, xs, rm, k2, nt);
        for (int i = 0; i < ns; i++) xs[i] = x[i] + h2 * k2[i];
        rhs(s, xs, rm, k3, nt);
        for (int i = 0; i < ns; i++) xs[i] = x[i] + dt * k3[i];
        rhs(s, xs, r1, k4, nt);
        for (int i = 0; i < ns; i++) x[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        double f = force_at_n(s, x, r1, nt);
        double chk = f + r1;
        for (int i = 0; i < ns; i++) chk += x[i];
        int rc = end_step(s, x, t1, r1, f, chk, obs, ctx, nt);
        if (rc) return rc;
    }
    return WR_OK;
}

static inline double hertz(double C_H, double u) { return u > 0.0 ? (C_H * u) * sqrt(u) : 0.0; }

/*
 * Fused RK4 kernel for the paper's case: a 4-state observable-form track (x_r = x[0]) and the
 * Hertz law. Same method and stage values as run_steps(); only the contact deflection of each
 * stage is summed in another order, so the results agree to rounding (tested against the
 * generic kernel). The deflection of the next stage,
 *     u' = (x_w - x_0 - r) + c (k_w - k_0),   k_0 = P + b_1 f   (P = -a_1 x_0s + x_1s),
 * is formed as [(x_w - x_0 - r) + c (k_w - P)] - (c b_1) f, so that between two stages the only
 * dependent operations are f -> (c b_1) f -> u' -> sqrt -> f' (the step is latency-bound).
 */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
/* FMA shortens the multiply-add links of the chain; chosen at run time, plain x86-64 otherwise */
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
static int run_obs4_hertz(wr_sim *s, size_t nsteps, wr_sim_observer obs, void *ctx)
{
    const double *A = s->obs_ss->A, *B = s->obs_ss->B;
    const double a[4] = {A[0], A[4], A[8], A[12]}; /* -a_1 .. -a_4 */
    const double b[4] = {B[0], B[1], B[2], B[3]};
    const double C = s->C_H, W = s->p.load_N, iM = s->inv_M;
    const double dt = s->p.dt_s, h2 = 0.5 * dt, h6 = dt / 6.0;
    double x[6], k[4][6], xs[6], P[4];
    memcpy(x, s->x, sizeof x);
    int rc = WR_OK;
    for (size_t step = 0; step < nsteps; step++) {
        double t1 = s->t_start + (double)(s->n + 1) * dt;
        double rm, r1;
        step_roughness(s, t1, &rm, &r1);
        const double cst[4] = {0.0, h2, h2, dt};
        const double base_m = x[4] - x[0] - rm, base_1 = x[4] - x[0] - r1;
        double f = s->f_now;
        for (int i = 0; i < 4; i++) {
            const double *y = x;
            if (i > 0) {
                for (int j = 0; j < 6; j++) xs[j] = x[j] + cst[i] * k[i - 1][j];
                y = xs;
                double base = i < 3 ? base_m : base_1;
                double u = (base + cst[i] * (k[i - 1][4] - P[i - 1])) - (cst[i] * b[0]) * f;
                f = hertz(C, u);
            }
            P[i] = a[0] * y[0] + y[1];
            k[i][0] = P[i] + b[0] * f;
            k[i][1] = a[1] * y[0] + y[2] + b[1] * f;
            k[i][2] = a[2] * y[0] + y[3] + b[2] * f;
            k[i][3] = a[3] * y[0] + b[3] * f;
            k[i][4] = y[5];
            k[i][5] = (W - f) * iM;
        }
        /* x_0 at the step end without its b_1 f_4 term, then u_end as above */
        double sum0 = k[0][0] + 2.0 * (k[1][0] + k[2][0]);
        double x0p = x[0] + h6 * (sum0 + P[3]);
        for (int j = 1; j < 6; j++) x[j] += h6 * (k[0][j] + 2.0 * (k[1][j] + k[2][j]) + k[3][j]);
        x[0] += h6 * (sum0 + k[3][0]);
        double u = ((x[4] - x0p - r1)) - (h6 * b[0]) * f;
        double fe = hertz(C, u);
        /* u carries r1 (hertz() maps a NaN deflection to f = 0, so u itself is checked) */
        double chk = (u + fe) + ((x[0] + x[1]) + (x[2] + x[3])) + (x[4] + x[5]);
        if ((rc = end_step(s, x, t1, r1, fe, chk, obs, ctx, 4))) break;
    }
    memcpy(s->x, x, sizeof x);
    return rc;
}

int wr_sim_run(wr_sim *s, size_t nsteps, wr_sim_observer obs, void *ctx)
{
    int rc;
    if (s->err.status) return s->err.status; /* a non-finite state is final until reset */
    if (s->nt == 4 && s->obs_ss && s->C_H > 0.0 && !s->generic_only) {
        rc = run_obs4_hertz(s, nsteps, obs, ctx);
    } else if (s->nt == 4) {
        double x[6], xs[6], k1[6], k2[6], k3[6], k4[6];
        memcpy(x, s->x, sizeof x);
        rc = run_steps(s, nsteps, obs, ctx, 4, x, xs, k1, k2, k3, k4);
        memcpy(s->x, x, sizeof x);
    } else {
        rc = run_steps(s, nsteps, obs, ctx, s->nt, s->x, s->xs, s->k1, s->k2, s->k3, s->k4);
    }
    return rc;
}

int wr_sim_error(const wr_sim *s, wr_error *err)
{
    if (s->err.status) return wr_error_set(err, s->err.status, "%s", s->err.msg);
    return WR_OK;
}

void wr_sim_current(const wr_sim *s, wr_sim_sample *smp)
{
    smp->t_s = s->t_start + (double)s->n * s->p.dt_s;
    smp->roughness_m = s->r_now;
    smp->wheel_m = s->x[s->nt];
    smp->rail_m = s->track.output(s->track.self, s->x);
    smp->deflection_m = smp->wheel_m - smp->rail_m - s->r_now;
    smp->force_N = s->f_now;
}

void wr_sim_get_stats(const wr_sim *s, wr_sim_stats *st)
{
    *st = s->st;
    st->loss_of_contact_fraction =
        st->steps ? (double)st->steps_out_of_contact / (double)st->steps : 0.0;
}

double wr_sim_time(const wr_sim *s) { return s->t_start + (double)s->n * s->p.dt_s; }
double wr_sim_static_deflection(const wr_sim *s) { return s->u0; }
int wr_sim_nstate(const wr_sim *s) { return s->ns; }
void wr_sim_get_state(const wr_sim *s, double *x) { memcpy(x, s->x, sizeof(double) * (size_t)s->ns); }

void wr_sim_set_state(wr_sim *s, double t_s, const double *x)
{
    memcpy(s->x, x, sizeof(double) * (size_t)s->ns);
    s->t_start = t_s;
    s->n = 0;
    memset(&s->err, 0, sizeof s->err);
    align_roughness(s, t_s);
    s->r_now = wr_roughness_eval(s->rough, t_s);
    s->f_now = force_at(s, s->x, s->r_now);
    s->in_contact = s->f_now > 0.0;
}

void wr_sim_use_generic_kernel(wr_sim *s, int on) { s->generic_only = on != 0; }
