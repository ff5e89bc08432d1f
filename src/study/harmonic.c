/*
 * The harmonic roughness study of TM 852 section 3 and the linear model of eq. (1).
 *
 * Eq. (1): F = -R/(alpha_W + alpha_C + alpha_R), alpha_W = -1/(M_w w^2), alpha_C = 1/K_t.
 * Then X_w = -alpha_W F, X_r = alpha_R F and U = alpha_C F (model.md 1.2).
 *
 * Time domain: r(t) = R sin(2 pi f t), run from static equilibrium by RK4 with
 * dt = T/N, T = 1/f, N = max(min_steps_per_period, ceil(T/dt_max)), so that every period
 * has the same sample phases. The roughness is tabulated once per run at dt/2 over one
 * period (exact at every RK4 stage time, no interpolation error).
 *
 * Steady state. After each period p the response over the last q periods is compared with
 * the q periods before it (q = 1..max_multiple, which catches period-doubled, bouncing
 * responses): d_p = max |f_p - f_(p-q)| / (f_max - f_min). The transient decays
 * geometrically, so with rho = d_p/d_(p-q) the remaining error is bounded by about
 * d_p/(1 - rho) (the tail of a geometric series). Steady state is declared when that bound
 * is below tol for confirm_periods successive comparisons with the same q; the smallest
 * such q is reported. Once d_p has fallen to round-off (8 N eps |f|max / range for N steps
 * per period) rho is noise, so the bound is d_p itself. The analysed block is the last q periods.
 *
 * Peak force: the largest sample and a parabola through it and its neighbours (the peak
 * lies between samples). Harmonic amplitudes: DFT bins h q of the q-period block,
 * |c_h| = (2/(qN)) |sum_j f_j exp(-2 pi i h q j/(qN))|.
 */
#include "wrsim/harmonic.h"
#include "study/harmonic_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The steady-state test's round-off floor: rounding of about this many ulps of |f| per RK4
 * step, accumulated over one period of N steps (a period-to-period change below it is noise,
 * not transient; 1 Hz needs ~1e5 steps per period and shows ~1e-11). */
#define ROUNDOFF_ULPS 8.0
/* A run may take at most this many periods (--t-max / T; beyond it a long would overflow). */
#define WR_HARMONIC_MAX_PERIODS 1e9

int wr_eq1_eval(double f_Hz, double wheel_mass_kg, double K_t_N_m, double complex alpha_R_m_N,
                wr_eq1 *o, wr_error *err)
{
    int rc;
    if ((rc = wr_check_positive(err, "frequency", f_Hz, "Hz"))) return rc;
    if ((rc = wr_check_positive(err, "wheel mass M_w", wheel_mass_kg, "kg"))) return rc;
    if ((rc = wr_check_positive(err, "contact stiffness K_t", K_t_N_m, "N/m"))) return rc;
    double w = 2.0 * M_PI * f_Hz;
    o->alpha_W = -1.0 / (wheel_mass_kg * w * w);
    o->alpha_C = 1.0 / K_t_N_m;
    o->alpha_R = alpha_R_m_N;
    double complex sum = o->alpha_W + o->alpha_C + o->alpha_R;
    o->F_over_R = -1.0 / sum;
    o->U_over_R = o->alpha_C * o->F_over_R;
    o->Xw_over_R = -o->alpha_W * o->F_over_R;
    o->Xr_over_R = o->alpha_R * o->F_over_R;
    return WR_OK;
}

double wr_fig4_amplitude_m(double f_Hz, double scale) { return 10e-6 * (1000.0 / f_Hz) * scale; }

void wr_harmonic_params_default(wr_harmonic_params *p)
{
    wr_sim_params_default(&p->sim);
    p->freq_Hz = 180.0;
    p->amplitude_m = wr_fig4_amplitude_m(180.0, 1.0);
    p->min_steps_per_period = 128;
    p->tol = 1e-7;
    p->confirm_periods = 3;
    p->t_max_s = 10.0;
    p->max_multiple = 4;
    p->history_periods = 2;
}

typedef wr_hring ring;

int wr_harmonic_ring_obs_(void *ctx, const wr_sim_sample *s)
{
    ring *r = ctx;
    r->s[r->head] = *s;
    r->f2[r->head] = r->f2[r->head + r->len] = s->force_N;
    r->pos++;
    if (++r->head == r->len) r->head = 0;
    return 0;
}

#define ring_back wr_hring_back

int wr_harmonic_check_params(const wr_harmonic_params *p, wr_error *err)
{
    int rc;
    if ((rc = wr_sim_params_check(&p->sim, err))) return rc;
    if ((rc = wr_check_positive(err, "frequency", p->freq_Hz, "Hz"))) return rc;
    if ((rc = wr_check_nonnegative(err, "roughness amplitude", p->amplitude_m, "m"))) return rc;
    if ((rc = wr_check_positive(err, "steady-state tolerance", p->tol, "-"))) return rc;
    if ((rc = wr_check_positive(err, "maximum simulated time", p->t_max_s, "s"))) return rc;
    if (p->min_steps_per_period < 8 || p->min_steps_per_period > 1 << 20)
        return wr_error_set(err, WR_EINVAL, "steps per period = %d: must be 8..%d",
                            p->min_steps_per_period, 1 << 20);
    if (p->max_multiple < 1 || p->max_multiple > 16)
        return wr_error_set(err, WR_EINVAL, "max period multiple = %d: must be 1..16",
                            p->max_multiple);
    if (p->confirm_periods < 1 || p->history_periods < 0 || p->history_periods > 64)
        return wr_error_set(err, WR_EINVAL, "confirm_periods %d / history_periods %d out of range",
                            p->confirm_periods, p->history_periods);
    double T = 1.0 / p->freq_Hz;
    if (T / p->sim.dt_s > 1e7)
        return wr_error_set(err, WR_EINVAL,
                            "frequency = %g Hz: one period needs %.3g RK4 steps of dt = %g s "
                            "(at most 1e7; the lowest frequency is %.3g Hz)",
                            p->freq_Hz, T / p->sim.dt_s, p->sim.dt_s, 1.0 / (1e7 * p->sim.dt_s));
    if (p->t_max_s / T > WR_HARMONIC_MAX_PERIODS)
        return wr_error_set(err, WR_EINVAL,
                            "maximum simulated time = %g s: %.3g periods of %g Hz, more than the "
                            "%.0e a run may take",
                            p->t_max_s, p->t_max_s / T, p->freq_Hz, WR_HARMONIC_MAX_PERIODS);
    if (p->t_max_s < 4.0 * T)
        return wr_error_set(err, WR_EINVAL,
                            "maximum simulated time = %g s: must cover at least 4 periods of "
                            "%g Hz (%g s) to judge steady state",
                            p->t_max_s, p->freq_Hz, 4.0 * T);
    if (T / p->min_steps_per_period < 1e-9)
        return wr_error_set(err, WR_EINVAL,
                            "frequency = %g Hz: too high for %d steps per period (dt < 1 ns)",
                            p->freq_Hz, p->min_steps_per_period);
    return WR_OK;
}

void wr_harmonic_analyse(const ring *rg, size_t nb, int q, double W, double R,
                         wr_harmonic_result *res)
{
    double fhi = -HUGE_VAL, flo = HUGE_VAL, sum = 0.0;
    double umax = -HUGE_VAL, umin = HUGE_VAL, wmax = -HUGE_VAL, wmin = HUGE_VAL;
    double rmax = -HUGE_VAL, rmin = HUGE_VAL;
    size_t imax = 0, out = 0, seps = 0;
    double complex c[WR_HARMONIC_NHARM] = {0};
    for (size_t i = 0; i < nb; i++) {
        const wr_sim_sample *s = ring_back(rg, nb - 1 - i); /* oldest first */
        double f = s->force_N;
        if (f > fhi) {
            fhi = f;
            imax = i;
        }
        if (f < flo) flo = f;
        sum += f;
        umax = fmax(umax, s->deflection_m);
        umin = fmin(umin, s->deflection_m);
        wmax = fmax(wmax, s->wheel_m);
        wmin = fmin(wmin, s->wheel_m);
        rmax = fmax(rmax, s->rail_m);
        rmin = fmin(rmin, s->rail_m);
        if (f <= 0.0) out++;
        const wr_sim_sample *prev = ring_back(rg, (nb - i) % nb); /* cyclic predecessor */
        if (f <= 0.0 && prev->force_N > 0.0) seps++;
        for (int h = 0; h < WR_HARMONIC_NHARM; h++) {
            double ph = -2.0 * M_PI * (double)((h + 1) * q) * (double)i / (double)nb;
            c[h] += f * CMPLX(cos(ph), sin(ph));
        }
    }
    /* parabolic peak through the neighbours of the largest sample (cyclic block) */
    double fl = ring_back(rg, (nb - 1 - ((imax + nb - 1) % nb)))->force_N;
    double fr = ring_back(rg, (nb - 1 - ((imax + 1) % nb)))->force_N;
    double den = fl - 2.0 * fhi + fr;
    double peak = fhi;
    if (den < 0.0) {
        double d = 0.5 * (fl - fr) / den;
        if (fabs(d) <= 1.0) peak = fhi - 0.25 * (fl - fr) * d;
    }
    res->max_force_N = peak;
    res->min_force_N = flo;
    res->mean_force_N = sum / (double)nb;
    res->max_dynamic_force_N = peak - W;
    res->loss_of_contact_fraction = (double)out / (double)nb;
    res->separations_per_period = (double)seps / q;
    for (int h = 0; h < WR_HARMONIC_NHARM; h++) res->harmonic_N[h] = 2.0 * cabs(c[h]) / (double)nb;
    res->deflection_over_roughness = R > 0 ? (umax - umin) / (2.0 * R) : 0.0;
    res->wheel_amplitude_m = 0.5 * (wmax - wmin);
    res->rail_amplitude_m = 0.5 * (rmax - rmin);
}

void wr_hsteady_init(wr_hsteady *s)
{
    for (int q = 0; q <= 16; q++) {
        s->last_d[q] = HUGE_VAL;
        s->agree[q] = 0;
    }
    s->q_found = 0;
    s->resid = HUGE_VAL;
}

/* max_i |a_i - a_(i+n)| over i < n of the forces a_i = P[-i] counted back from the newest.
 * The maximum of finite values does not depend on the order (a NaN never gets here: the run
 * stops on it), so four running maxima break the dependency chain. */
static double max_change(const double *P, size_t n)
{
    double m0 = 0.0, m1 = 0.0, m2 = 0.0, m3 = 0.0;
    const double *A = P, *B = P - n;
    size_t i = 0;
    for (; i + 4 <= n; i += 4, A -= 4, B -= 4) {
        double d0 = fabs(A[0] - B[0]), d1 = fabs(A[-1] - B[-1]);
        double d2 = fabs(A[-2] - B[-2]), d3 = fabs(A[-3] - B[-3]);
        m0 = d0 > m0 ? d0 : m0;
        m1 = d1 > m1 ? d1 : m1;
        m2 = d2 > m2 ? d2 : m2;
        m3 = d3 > m3 ? d3 : m3;
    }
    for (; i < n; i++, A--, B--) {
        double d = fabs(A[0] - B[0]);
        m0 = d > m0 ? d : m0;
    }
    double a = m0 > m1 ? m0 : m1, b = m2 > m3 ? m2 : m3;
    return a > b ? a : b;
}

/* The criterion for period multiple q from the block's largest change dmax, largest and
 * smallest force and force sum over the last nq = q N steps. */
static void hsteady_update(wr_hsteady *s, int q, double dmax, double fmx, double fmn, double fsum,
                           size_t nq, size_t N, const wr_harmonic_params *p)
{
    double *last_d = s->last_d;
    int *agree = s->agree;
    int q_found = s->q_found;
    double resid = s->resid;
    double range = fmx - fmn;
    if (range < 1e-9 * p->sim.load_N) range = 1e-9 * p->sim.load_N;
    double d = dmax / range;
    /* In periodic steady state the mean force is W (the wheel's mean acceleration is
     * zero): a repeating block with another mean is not steady (e.g. a wheel in free
     * flight, f = 0 throughout), nor is a non-finite one. */
    double mean_err = fabs(fsum / (double)nq - p->sim.load_N);
    if (!(mean_err <= 1e-3 * fmax(range, 1e-6 * p->sim.load_N))) d = HUGE_VAL;
    double rho = last_d[q] > 0 && isfinite(last_d[q]) ? d / last_d[q] : 1.0;
    double bound = rho < 0.99 ? d / (1.0 - rho) : (d == 0.0 ? 0.0 : HUGE_VAL);
    /* At round-off the change no longer decays (rho ~ 1 or above, noise): there is no
     * transient left to extrapolate, and d itself is the residual. The floor is the
     * rounding accumulated over one period, ROUNDOFF_ULPS ulps of |f| per step. */
    double fabs_max = fmax(fabs(fmx), fabs(fmn));
    double floor_d = ROUNDOFF_ULPS * (double)N * DBL_EPSILON * fabs_max / range;
    if (d <= floor_d) bound = d;
    last_d[q] = d;
    if (q == 1) resid = d;
    if (bound < p->tol) {
        if (++agree[q] >= p->confirm_periods) q_found = q;
    } else {
        agree[q] = 0;
    }
    if (q_found) resid = d;
    s->q_found = q_found;
    s->resid = resid;
}

int wr_hsteady_period(wr_hsteady *s, const ring *rgp, size_t N, const wr_harmonic_params *p)
{
    const ring rg = *rgp;
    const int qmax = p->max_multiple;
    int qtop = 0; /* the multiples with two blocks of history */
    while (qtop < qmax && rg.pos >= 2 * (size_t)(qtop + 1) * N) qtop++;
    if (rg.f2 && rg.stride == 1) {
        /* The forces newest first: a_i = P[-i], i < len. The sum, largest and smallest over
         * the last q periods are running values over i (the sum in the order i = 0, 1, ...,
         * as below), taken at i = q N; the largest change is order-free (max_change). */
        const double *P = rg.f2 + rg.len + (rg.head ? rg.head - 1 : rg.len - 1);
        double fsum_q[17], fmx_q[17], fmn_q[17];
        double fmx = -HUGE_VAL, fmn = HUGE_VAL, fsum = 0.0;
        size_t i = 0;
        for (int q = 1; q <= qtop; q++) {
            for (const size_t nq = (size_t)q * N; i < nq; i++) {
                double a = P[-(ptrdiff_t)i];
                if (a > fmx) fmx = a;
                if (a < fmn) fmn = a;
                fsum += a;
            }
            fsum_q[q] = fsum;
            fmx_q[q] = fmx;
            fmn_q[q] = fmn;
        }
        for (int q = 1; q <= qtop && !s->q_found; q++)
            hsteady_update(s, q, max_change(P, (size_t)q * N), fmx_q[q], fmn_q[q], fsum_q[q],
                           (size_t)q * N, N, p);
        return s->q_found;
    }
    for (int q = 1; q <= qtop && !s->q_found; q++) {
        size_t nq = (size_t)q * (size_t)N;
        double dmax = 0.0, fmx = -HUGE_VAL, fmn = HUGE_VAL, fsum = 0.0;
        for (size_t i = 0; i < nq; i++) {
            double a = ring_back(&rg, i)->force_N, b = ring_back(&rg, i + nq)->force_N;
            double d = fabs(a - b);
            if (d > dmax) dmax = d;
            if (a > fmx) fmx = a;
            if (a < fmn) fmn = a;
            fsum += a;
        }
        hsteady_update(s, q, dmax, fmx, fmn, fsum, nq, N, p);
    }
    return s->q_found;
}

int wr_hsteady_refine(const ring *rgp, int q_found, size_t N, const wr_harmonic_params *p)
{
    const ring rg = *rgp;
    /* A slowly decaying transient can satisfy the test for a multiple q before q = 1 (its
     * per-block decay is rho^q); report the smallest divisor of q over which the found
     * block is itself periodic to within 10 tol. */
    for (int q = 1; q_found > 1 && q < q_found; q++) {
        if (q_found % q) continue;
        size_t nq = (size_t)q * (size_t)N, nb = (size_t)q_found * (size_t)N;
        double dmax = 0.0, fmx = -HUGE_VAL, fmn = HUGE_VAL;
        for (size_t i = 0; i + nq < nb; i++) {
            double a = ring_back(&rg, i)->force_N, b = ring_back(&rg, i + nq)->force_N;
            dmax = fmax(dmax, fabs(a - b));
            fmx = fmax(fmx, a);
            fmn = fmin(fmn, a);
        }
        double range = fmax(fmx - fmn, 1e-9 * p->sim.load_N);
        if (dmax / range < 10.0 * p->tol) {
            q_found = q;
            break;
        }
    }
    return q_found;
}

void wr_harmonic_buf_free_(wr_harmonic_buf *b)
{
    free(b->s);
    free(b->f2);
    memset(b, 0, sizeof *b);
}

int wr_harmonic_begin_(wr_harmonic_state *h, const wr_harmonic_params *p, const wr_contact *law,
                       const wr_track_ops *track, wr_harmonic_result *res, wr_harmonic_buf *buf,
                       wr_error *err)
{
    memset(h, 0, sizeof *h);
    int rc = wr_harmonic_check_params(p, err);
    if (rc) return rc;
    memset(res, 0, sizeof *res);
    h->p = *p;
    const double T = 1.0 / p->freq_Hz;
    int N = (int)ceil(T / p->sim.dt_s - 1e-9);
    if (N < p->min_steps_per_period) N = p->min_steps_per_period;
    h->N = N;
    h->dt = T / N;
    const int qmax = p->max_multiple;
    int ring_periods = 2 * qmax;
    if (p->history_periods * qmax > ring_periods) ring_periods = p->history_periods * qmax;

    h->rtab = malloc(sizeof(double) * (size_t)(2 * N));
    const size_t len = (size_t)ring_periods * (size_t)N;
    /* not zeroed: only written samples are read (the newest pos of them) */
    if (buf && buf->cap < len) {
        wr_harmonic_buf_free_(buf);
        buf->s = malloc(len * sizeof(wr_sim_sample));
        buf->f2 = malloc(2 * len * sizeof(double));
        buf->cap = buf->s && buf->f2 ? len : 0;
    }
    h->ring_lent = buf != NULL;
    h->rg = (ring){NULL, len, 0, 1, 0, NULL, 0};
    h->rg.s = buf ? buf->s : malloc(len * sizeof(wr_sim_sample));
    h->rg.f2 = buf ? buf->f2 : malloc(2 * len * sizeof(double));
    if (!h->rtab || !h->rg.s || !h->rg.f2) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory for %d steps per period", N);
        goto fail;
    }
    for (int k = 0; k < 2 * N; k++) h->rtab[k] = p->amplitude_m * sin(M_PI * k / N);
    h->rin.samples_m = h->rtab;
    h->rin.n_samples = (size_t)(2 * N);
    h->rin.sample_dt_s = 0.5 * h->dt;
    h->rin.periodic = 1;
    wr_sim_params sp = p->sim;
    sp.dt_s = h->dt;
    if ((rc = wr_sim_create(&sp, law, track, &h->rin, &h->sim, err))) goto fail;
    wr_hsteady_init(&h->hs);
    h->max_periods = (long)ceil(p->t_max_s / T); /* <= WR_HARMONIC_MAX_PERIODS (checked) */
    return WR_OK;
fail:
    free(h->rtab);
    if (!h->ring_lent) {
        free(h->rg.s);
        free(h->rg.f2);
    }
    memset(h, 0, sizeof *h);
    return rc;
}

int wr_harmonic_period_done_(wr_harmonic_state *h)
{
    h->period++;
    return wr_hsteady_period(&h->hs, &h->rg, (size_t)h->N, &h->p) || h->period >= h->max_periods;
}

int wr_harmonic_finish_(wr_harmonic_state *h, int rc, wr_harmonic_result *res,
                        wr_sim_observer obs, void *obs_ctx, wr_error *err)
{
    const wr_harmonic_params *p = &h->p;
    const int N = h->N;
    const ring *rg = &h->rg;
    if (rc) {
        if (rc == WR_ENUMERIC) wr_sim_error(h->sim, err);
        goto done;
    }
    int q_found = wr_hsteady_refine(rg, h->hs.q_found, (size_t)N, p);
    res->freq_Hz = p->freq_Hz;
    res->amplitude_m = p->amplitude_m;
    res->dt_s = h->dt;
    res->steps_per_period = N;
    res->converged = q_found > 0;
    res->period_multiple = q_found > 0 ? q_found : 1;
    res->t_steady_s = wr_sim_time(h->sim);
    res->residual = h->hs.resid;
    wr_harmonic_analyse(rg, (size_t)res->period_multiple * (size_t)N, res->period_multiple,
                        p->sim.load_N, p->amplitude_m, res);
    if (obs && p->history_periods > 0) {
        size_t nh = (size_t)p->history_periods * (size_t)res->period_multiple * (size_t)N;
        if (nh > rg->pos) nh = rg->pos;
        for (size_t i = 0; i < nh; i++)
            if (obs(obs_ctx, ring_back(rg, nh - 1 - i))) {
                rc = WR_ESTOP;
                break;
            }
    }
done:
    wr_sim_destroy(h->sim);
    free(h->rtab);
    if (!h->ring_lent) {
        free(h->rg.s);
        free(h->rg.f2);
    }
    h->sim = NULL;
    h->rtab = NULL;
    h->rg.s = NULL;
    h->rg.f2 = NULL;
    return rc;
}

int wr_harmonic_run(const wr_harmonic_params *p, const wr_contact *law,
                    const wr_track_ops *track, wr_harmonic_result *res, wr_sim_observer obs,
                    void *obs_ctx, wr_error *err)
{
    wr_harmonic_state h;
    int rc = wr_harmonic_begin_(&h, p, law, track, res, NULL, err);
    if (rc) return rc;
    do
        rc = wr_sim_run(h.sim, (size_t)h.N, wr_harmonic_ring_obs_, &h.rg);
    while (!rc && !wr_harmonic_period_done_(&h));
    return wr_harmonic_finish_(&h, rc, res, obs, obs_ctx, err);
}

int wr_harmonic_sweep(const wr_harmonic_params *base, const double *f_Hz, int nf,
                      double amp_scale, const wr_contact *nl, const wr_contact *lin,
                      const wr_track_ops *track, wr_receptance_fn alpha_R, const void *ctx,
                      wr_sweep_row *rows, wr_error *err)
{
    int rc = wr_check_nonnegative(err, "roughness scale factor", amp_scale, "-");
    if (rc) return rc;
    if (wr_contact_get_kind(lin) != WR_CONTACT_LINEAR)
        return wr_error_set(err, WR_EINVAL, "sweep: the comparison law must be linear");
    return wr_harmonic_sweep_lanes_(base, f_Hz, nf, amp_scale, nl, lin, track, alpha_R, ctx, rows,
                                    WR_HARMONIC_SWEEP_LANES, err);
}
